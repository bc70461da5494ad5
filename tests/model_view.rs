//! Model pictures that scale (`docs/formats.md`): the constraints every
//! world shares are listed once ("In every world") and each world lists only
//! the ones that differ; worlds built by updates get names for people.

use epike::agents::{AgentKind, RunOptions, RunSession, StateRequest};
use epike::files::load_model;
use epike::view::{evaluate, model_view};
use runs::registered as case;

mod runs;

/// The real situation of an EPike run of `id` after its last step, as a model view.
fn last_truth(id: &str) -> epike::view::ModelView {
    let options = RunOptions { iterations: 300, seed: 0, max_steps: 12, ..RunOptions::default() };
    let mut s = RunSession::new(case(id), &[AgentKind::Epike, AgentKind::Epike], options).unwrap();
    s.advance_to_end(&mut |_| false).unwrap();
    let v = s.state_view(&StateRequest::Truth { step: None }).unwrap();
    let mut m = v.to_model(&s);
    model_view(&mut m, vec![], Some(&v.words), v.true_world).unwrap()
}

#[test]
fn shared_constraints_are_folded_once_and_worlds_list_what_differs() {
    for id in ["breakfast/case2", "word_puzzle/hat_or_cap", "sar/three_rooms"] {
        let v = last_truth(id);
        let n = v.graph.worlds.len();
        let shared: Vec<usize> = (0..v.graph.worlds[0].constraints.len())
            .filter(|&j| {
                let c = &v.graph.worlds[0].constraints[j];
                !c.differs && c.kind != "encoding"
            })
            .collect();
        if n < 2 || shared.is_empty() {
            assert!(v.common.is_empty(), "{id}");
            assert_eq!(v.picture_dot, v.picture_dot_unfolded, "{id}");
            continue;
        }
        assert_eq!(v.common.len(), shared.len(), "{id}");
        assert!(v.picture_dot.contains("In every world"), "{id}");
        assert!(!v.picture_dot_unfolded.contains("In every world"), "{id}");
        // Each shared constraint's words appear once in the folded picture, in every box unfolded.
        let first = v.words[0][shared[0]].clone();
        let count = |dot: &str| dot.matches(first.split_whitespace().next().unwrap()).count();
        assert!(count(&v.picture_dot_unfolded) >= count(&v.picture_dot), "{id}");
        assert!(v.picture_dot.contains("of every world"), "{id}: the boxes count what they fold");
    }
}

#[test]
fn worlds_after_updates_have_names_for_people() {
    let v = last_truth("breakfast/case1");
    for w in &v.graph.worlds {
        assert!(!w.label.contains(".exec") && !w.label.contains("before_"), "{} → {}", w.name, w.label);
        assert!(w.label.starts_with(w.name.split('.').next().unwrap()), "{} → {}", w.name, w.label);
        assert!(v.picture_dot.contains(&format!("tooltip=\"{}\"", w.name)), "the internal name on demand");
    }
    let labels: std::collections::HashSet<&str> = v.graph.worlds.iter().map(|w| w.label.as_str()).collect();
    assert_eq!(labels.len(), v.graph.worlds.len(), "labels tell the worlds apart");
}

#[test]
fn an_evaluation_reads_the_formula_and_its_reading_in_words() {
    let text = include_str!("../domains/models/breakfast_case1.json");
    let mut m = load_model(text, "breakfast_case1.json").unwrap();
    let e = evaluate(&mut m, "!in((mug & coffee) | (glass & juice))", vec!["R".into(), "H".into()]).unwrap();
    assert!(!e.sentence.contains("in(") && !e.sentence.contains('!'), "{}", e.sentence);
    assert!(e.reading_sentence.starts_with("R believes that H believes that"), "{}", e.reading_sentence);
    let e = evaluate(&mut m, "B[R] in(drink=coffee)", vec![]).unwrap();
    assert_eq!(e.sentence, "R believes that the drink is coffee");
}

/// The model view of `request` in an EPike run of `id` (run to its end).
fn view_of(id: &str, request: StateRequest) -> epike::view::ModelView {
    let options = RunOptions { iterations: 300, seed: 0, max_steps: 12, ..RunOptions::default() };
    let mut s = RunSession::new(case(id), &[AgentKind::Epike, AgentKind::Epike], options).unwrap();
    s.advance_to_end(&mut |_| false).unwrap();
    let v = s.state_view(&request).unwrap();
    let mut m = v.to_model(&s);
    model_view(&mut m, vec![], Some(&v.words), v.true_world).unwrap()
}

#[test]
fn worlds_where_an_unseen_execution_did_not_happen_are_marked_and_drawn_dashed() {
    // After the robot picks up the glass unseen, the human's model has the
    // world where it did and the one the human believes: nothing happened.
    let v =
        view_of("breakfast/unseen_mug", StateRequest::Agent { step: Some(1), agent: "H".into(), without_truth: false });
    let skip: Vec<&epike::view::WorldNode> = v.graph.worlds.iter().filter(|w| w.name.ends_with(".skip")).collect();
    assert!(!skip.is_empty(), "{:?}", v.graph.worlds.iter().map(|w| &w.name).collect::<Vec<_>>());
    for w in &v.graph.worlds {
        let from_skip = w.name.split('.').any(|p| p == "skip");
        assert_eq!(w.nothing_happened.is_some(), from_skip, "{}", w.name);
        if from_skip {
            assert_eq!(w.not_happened, ["e_glass"], "{}", w.name);
            assert_eq!(w.nothing_happened.as_deref(), Some("as if ‘pick up the glass’ had not happened"));
            assert!(w.label.ends_with(", if nothing happened"), "{}", w.label);
            assert!(!w.label.contains("skip"), "{}", w.label);
        }
    }
    for dot in [&v.dot, &v.picture_dot, &v.picture_dot_unfolded] {
        assert!(dot.contains("STYLE=\"dashed\""), "{dot}");
        assert!(dot.contains("as if ‘pick up the glass’ had not"), "{dot}");
    }
    assert_eq!(v.dot.matches("STYLE=\"dashed\"").count(), skip.len(), "only those worlds are dashed");
    assert!(v.graph.legend.iter().any(|l| l == epike::view::NOTHING_HAPPENED_LEGEND));
    assert_eq!(v.nothing_happened_legend, Some(epike::view::NOTHING_HAPPENED_LEGEND), "the page's legend line");
    // A case in which everybody sees everything has no such world, and no legend line for one.
    let public = last_truth("breakfast/case1");
    assert!(public.graph.worlds.iter().all(|w| w.nothing_happened.is_none()));
    assert!(!public.dot.contains("dashed") && !public.graph.legend.iter().any(|l| l.contains("dashed")));
    assert_eq!(public.nothing_happened_legend, None);
}

#[test]
fn a_world_after_an_execution_before_a_predecessor_names_the_executed_step() {
    // At the end of unseen_mug the true world is w1.exec.exec.before_e_mug:
    // the glass was fetched, then the juice taken before ‘pick up the mug’.
    let v = view_of("breakfast/unseen_mug", StateRequest::Truth { step: None });
    let truth = &v.graph.worlds[v.true_world.unwrap()];
    assert_eq!(truth.name, "w1.exec.exec.before_e_mug");
    assert_eq!(truth.label, "w1, ‘take the orange juice from the fridge’ done before ‘pick up the mug’");
}

#[test]
fn a_model_files_picture_folds_the_constraints_every_world_shares() {
    let text = include_str!("../domains/models/breakfast_case2.json");
    let mut m = load_model(text, "breakfast_case2.json").unwrap();
    let v = model_view(&mut m, vec![], None, None).unwrap();
    assert!(!v.common.is_empty(), "C1 is in every world");
    let boxes = |dot: &str| -> Vec<String> {
        dot.lines()
            .filter(|l| l.trim_start().starts_with('w') && l.contains(" [label=") && !l.contains("->"))
            .map(String::from)
            .collect()
    };
    assert!(v.picture_dot.contains("common [label=\"In every world\\n"), "{}", v.picture_dot);
    for b in boxes(&v.picture_dot) {
        assert!(!b.contains("C1 ="), "a world's box does not repeat a shared constraint: {b}");
        assert!(b.contains("+ 1 constraint of every world"), "{b}");
    }
    let common_line = v.picture_dot.lines().find(|l| l.contains("common [")).unwrap();
    assert!(common_line.contains("C1 = "), "{common_line}");
    // Unfolded, every box lists it again and there is no shared box.
    assert!(!v.picture_dot_unfolded.contains("In every world"));
    for b in boxes(&v.picture_dot_unfolded) {
        assert!(b.contains("C1 ="), "{b}");
    }
}
