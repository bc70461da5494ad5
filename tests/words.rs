//! People's words (`src/agents/words.rs`): formulas, questions, negated
//! intents and nested beliefs in plain English over the Breakfast and Word
//! Puzzle cases, decisions and steps of runs in words beside their record,
//! world names after updates (`docs/algorithm.md`, "The run session").

use epike::agents::{AgentKind, RunCursor, RunOptions, RunSession, StateWords};
use epike::cases::Case;
use epike::logic::parse_formula;
use runs::registered as case;

mod runs;

/// The words of `id`'s case and a sentence reader of formulas typed in its language.
fn reader(id: &str) -> (Case, StateWords) {
    let c = case(id);
    let words = StateWords::of(&c.language, &c.reasoner, &c.text, &c.initial);
    (c, words)
}

fn said(c: &Case, w: &StateWords, formula: &str) -> String {
    let mut language = c.language.clone();
    let f = parse_formula(formula, &mut language).unwrap_or_else(|e| panic!("{formula}: {e:?}"));
    w.sentence(&language, &f)
}

fn asked(c: &Case, w: &StateWords, formula: &str) -> String {
    let mut language = c.language.clone();
    let f = parse_formula(formula, &mut language).unwrap();
    w.question(&language, &f)
}

#[test]
fn breakfast_formulas_read_as_sentences() {
    let (c, w) = reader("breakfast/case1");
    assert_eq!(said(&c, &w, "in(drink=coffee)"), "the drink is coffee");
    assert_eq!(said(&c, &w, "!in(drink=coffee)"), "coffee has not been chosen for the drink");
    assert_eq!(
        said(&c, &w, "B[R] B[H] !in(C1)"),
        "Robot believes that Human believes that “the mug has to go with the coffee and the glass has to go with the orange juice” is not a rule of the task"
    );
    assert_eq!(said(&c, &w, "!B[H] in(C1)").split(" that ").next(), Some("Human does not believe"));
    assert_eq!(said(&c, &w, "suc | !suc"), "the task has succeeded or the task has not succeeded");
    assert_eq!(
        said(&c, &w, "in(drink=coffee) & (suc | in(container=mug))"),
        "the drink is coffee and either the task has succeeded or the container is the mug"
    );
    assert_eq!(
        said(&c, &w, "in(drink=coffee) -> B[R] entailed(mug)"),
        "if the drink is coffee, then Robot believes that it follows that the container is the mug"
    );
    assert_eq!(
        said(&c, &w, "!sat(mug & juice)"),
        "it is impossible that the container is the mug and the drink is orange juice"
    );
    assert_eq!(
        said(&c, &w, "!(suc -> in(drink=coffee))"),
        "the task has succeeded, but coffee has not been chosen for the drink"
    );
    assert_eq!(
        said(&c, &w, "B[R | in(drink=coffee)] suc"),
        "Robot, supposing that the drink is coffee, believes that the task has succeeded"
    );
    assert_eq!(
        said(&c, &w, "!(suc | in(drink=juice))"),
        "neither the task has succeeded nor the drink is orange juice"
    );
    // No machine syntax is left in any of them.
    for f in ["B[R] B[H] !in(C1)", "in(mug & coffee) <-> sat(juice)", "true & !false"] {
        let s = said(&c, &w, f);
        assert!(!s.contains("B[") && !s.contains("in(") && !s.contains('&'), "{f}: {s}");
    }
}

#[test]
fn questions_are_plain() {
    let (c, w) = reader("breakfast/case1");
    assert_eq!(asked(&c, &w, "in(drink=coffee)"), "Is the drink coffee?");
    assert_eq!(asked(&c, &w, "in(container=glass)"), "Is the container the glass?");
    assert_eq!(asked(&c, &w, "B[H] in(drink=coffee)"), "Does Human believe that the drink is coffee?");
    assert!(asked(&c, &w, "in(C1)").starts_with("Is it a rule of the task that the mug has to go"));
    assert_eq!(asked(&c, &w, "suc"), "Has the task succeeded?");
    let (p, pw) = reader("word_puzzle/hat_or_cap");
    assert_eq!(asked(&p, &pw, "in(first=h)"), "Is the first letter H?");
    assert!(!asked(&p, &pw, "!in(first=h)").contains("Is it so that"));
}

#[test]
fn word_puzzle_negated_intents_and_nested_beliefs() {
    let (c, w) = reader("word_puzzle/hat_or_cap");
    assert_eq!(said(&c, &w, "!in(middle=a)"), "A has not been chosen for the middle letter");
    assert_eq!(said(&c, &w, "B[H] B[R] in(last=t)"), "Human believes that Robot believes that the last letter is T");
    assert!(said(&c, &w, "in(C1)").starts_with("the clue is 'something you wear on your head'"));
}

fn options(seed: u64) -> RunOptions {
    RunOptions { iterations: 300, seed, max_steps: 12, ..RunOptions::default() }
}

/// A whole EPike run of `id` and what a reader is sent of it.
fn run_words(id: &str, seed: u64) -> (RunSession, serde_json::Value) {
    let mut s = RunSession::new(case(id), &[AgentKind::Epike, AgentKind::Epike], options(seed)).unwrap();
    s.advance_to_end(&mut |_| false).unwrap();
    let change = serde_json::to_value(s.change_since(&mut RunCursor::default())).unwrap();
    (s, change)
}

#[test]
fn every_decision_of_a_run_has_its_words_and_a_wait_says_why() {
    let (s, change) = run_words("breakfast/case1", 0);
    let r = s.sim().record();
    let words = change["decision_words"].as_array().unwrap();
    assert_eq!(words.len(), r.decisions.len());
    for (d, w) in r.decisions.iter().zip(words) {
        let line = w["line"].as_str().unwrap();
        assert!(line.starts_with(&d.agent), "{line}");
        assert_eq!(w["root"].as_array().unwrap().len(), d.root.len());
        let reason = w["reason"].as_str().unwrap();
        match (&d.subroutine, &d.action) {
            (None, _) => assert!(reason.contains("nothing to decide") && w["subroutine"].is_null(), "{reason}"),
            (Some(sub), None) => {
                assert!(line.contains("waits") && line.contains(sub.as_str()), "{line}");
                assert!(reason.contains(sub.as_str()) && reason.contains("Waiting scored"), "{reason}");
                assert_eq!(w["choice"], "wait");
            }
            (Some(sub), Some(a)) => {
                assert!(!line.contains(a.as_str()), "no machine syntax: {line}");
                assert!(w["subroutine"].as_str().unwrap().starts_with(sub.as_str()));
            }
        }
        for said in w["root"].as_array().unwrap() {
            let said = said.as_str().unwrap();
            assert!(!said.starts_with("execute ") && said != "noop", "{said}");
        }
    }
    // Case 1: the robot waits first (the human is to act), and its words say so.
    assert!(r.decisions.iter().any(|d| d.subroutine.is_some() && d.action.is_none()), "case 1 has a wait");
}

#[test]
fn step_words_say_questions_and_belief_changes_plainly() {
    for (id, seed) in [("breakfast/case2", 0), ("word_puzzle/hat_or_cap", 0), ("breakfast/case1_distrust", 1)] {
        let (s, change) = run_words(id, seed);
        let r = s.sim().record();
        let steps = change["step_words"].as_array().unwrap();
        assert_eq!(steps.len(), r.steps.len(), "{id}");
        for (st, w) in r.steps.iter().zip(steps) {
            let line = w["line"].as_str().unwrap();
            assert!(!line.contains("Is it so that") && !line.contains("in("), "{id}: {line}");
            assert!(line.starts_with(&st.agent), "{id}: {line}");
            let changes = w["changes"].as_array().unwrap();
            assert_eq!(changes.len(), st.changes.len());
            for (c, said) in st.changes.iter().zip(changes) {
                let said = said.as_str().unwrap();
                let verb = if c.gained { "now believes that" } else { "no longer believes that" };
                assert!(said.starts_with(&format!("{} {verb} ", c.agent)), "{said}");
                assert!(!said.contains("it is not settled") && !said.contains("it is not the case"), "{said}");
            }
        }
    }
}

#[test]
fn world_labels_after_updates_are_readable() {
    let (c, w) = reader("breakfast/case1");
    let l = |name: &str| w.world_label(&c.language, name, &[]);
    assert_eq!(l("w1"), "w1");
    // Without the world's execution records, the executed step is not named: the words stay true.
    assert_eq!(l("w1.exec.before_e_mug"), "w1, a step done before ‘pick up the mug’");
    assert_eq!(l("w2.exec.noop.yes"), "w2, answered yes");
    assert_eq!(
        l("w1.exec.before_e_mug.before_e_glass.exec"),
        "w1, a step done before ‘pick up the mug’ and ‘pick up the glass’"
    );
    assert_eq!(l("w1.skip"), "w1, if nothing happened");
    assert_eq!(l("w1.exec.skip.unsure"), "w1, if nothing happened; answered “I don't know”");
    // With them, it is.
    let juice = c.language.vocabulary().time_point_id("e_juice").unwrap();
    let done = [epike::view::Executed { time_point: juice, before_some: true }];
    assert_eq!(
        w.world_label(&c.language, "w1.exec.exec.before_e_mug", &done),
        "w1, ‘take the orange juice from the fridge’ done before ‘pick up the mug’"
    );
}
