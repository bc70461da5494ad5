//! The run session (`docs/algorithm.md`, "The run session"): a run people step
//! through and play in is its events; replaying them rebuilds the same run,
//! rewinding replays a prefix, and a wrong move is an error that names it.

use epike::agents::{AgentKind, KeptTrees, RunEvent, RunOptions, RunSession, Status};
use runs::registered as case;

mod runs;

/// The page's options: every search tree kept.
fn options(seed: u64) -> RunOptions {
    RunOptions { iterations: 200, seed, max_steps: 12, keep_tree: KeptTrees::All, ..RunOptions::default() }
}

fn never(_: epike::agents::Progress) -> bool {
    false
}

/// The robot is EPike and the human a person who always takes their first
/// option and answers "yes": the session to the end, with its events.
fn played(id: &str, seed: u64) -> RunSession {
    played_looking(id, seed, |_| {})
}

/// [`played`], with `look` called at every turn before the move.
fn played_looking(id: &str, seed: u64, mut look: impl FnMut(&mut RunSession)) -> RunSession {
    let team = [AgentKind::Epike, AgentKind::Human];
    let mut s = RunSession::new(case(id), &team, options(seed)).unwrap();
    for _ in 0..100 {
        look(&mut s);
        match s.status().clone() {
            Status::Done => break,
            Status::HumanTurn => {
                let p = &s.people()[0];
                let (agent, action) = (p.agent.clone(), p.options.first().map(|o| o.action.clone()));
                s.act(&agent, action).unwrap();
            }
            Status::NeedsAnswer { .. } => s.answer(0).unwrap(),
            Status::Ready | Status::Acted => s.advance(&mut never).unwrap(),
        }
    }
    assert_eq!(s.status(), &Status::Done, "{id}: the run ends");
    s
}

const CASES: [&str; 3] = ["breakfast/case1", "breakfast/case2", "breakfast/case1_distrust"];

#[test]
fn replaying_the_events_rebuilds_the_same_run() {
    for id in CASES {
        for seed in 0..2 {
            let s = played(id, seed);
            assert!(s.events().iter().any(|e| matches!(e, RunEvent::Act { .. })), "{id}: a person acted");
            let mut again = RunSession::new(case(id), s.team(), options(seed)).unwrap();
            again.replay(s.events(), None, &mut never).unwrap();
            assert_eq!(again.sim().record(), s.sim().record(), "{id} seed {seed}");
            assert_eq!(again.events(), s.events());
            assert_eq!(again.positions(), s.positions());
            assert_eq!(again.sim().history(), s.sim().history());
        }
    }
}

#[test]
fn positions_cover_every_decision_once_in_order() {
    for id in CASES {
        let s = played(id, 0);
        let all: Vec<usize> = s.positions().concat();
        assert_eq!(all, (0..s.sim().record().decisions.len()).collect::<Vec<_>>(), "{id}");
        assert_eq!(s.positions().len(), s.steps() + 1);
    }
}

#[test]
fn rewinding_replays_a_prefix_of_the_run() {
    for id in CASES {
        let s = played(id, 1);
        assert!(s.steps() >= 2, "{id}: at least two steps");
        for k in 0..s.steps() {
            let mut r = played(id, 1);
            let fresh = || RunSession::new(case(id), s.team(), options(1));
            r.truncate(k, fresh, &mut never).unwrap();
            assert_eq!(r.steps(), k, "{id}: back to step {k}");
            assert_eq!(r.sim().record().steps[..], s.sim().record().steps[..k]);
            assert_eq!(r.sim().history()[..], s.sim().history()[..=k]);
            assert_eq!(r.events(), &s.events()[..r.events().len()]);
        }
    }
}

#[test]
fn moves_out_of_turn_and_unknown_moves_are_errors_that_name_them() {
    let team = [AgentKind::Epike, AgentKind::Human];
    let mut s = RunSession::new(case("breakfast/case1"), &team, options(0)).unwrap();
    let e = s.act("H", None).unwrap_err();
    assert_eq!(e.location, "action");
    let e = s.answer(0).unwrap_err();
    assert_eq!(e.location, "answer");
    while s.status() != &Status::HumanTurn {
        s.advance(&mut never).unwrap();
    }
    let e = s.act("H", Some("execute e_nothing".into())).unwrap_err();
    assert!(e.to_string().contains("execute e_nothing"), "{e}");
    let e = s.act("Z", None).unwrap_err();
    assert!(e.to_string().contains("\"Z\""), "{e}");
    let e = s.advance(&mut never).unwrap_err();
    assert_eq!(e.location, "advance");
    // A record that does not match the run is refused at the event.
    let mut fresh = RunSession::new(case("breakfast/case1"), &team, options(0)).unwrap();
    let e = fresh.replay(&[RunEvent::Advance { steps: 7 }], None, &mut never).unwrap_err();
    assert_eq!(e.location, "events[0]");
}

#[test]
fn a_stopped_search_reports_its_progress_and_the_session_goes_on() {
    let team = [AgentKind::Epike, AgentKind::Epike];
    let mut s = RunSession::new(case("breakfast/case1"), &team, options(0)).unwrap();
    let mut seen = Vec::new();
    s.advance(&mut |p| {
        seen.push(p);
        p.done >= 10
    })
    .unwrap();
    assert!(seen.iter().all(|p| p.total == 200 && p.steps == 0 && p.decision == 0));
    let searched: Vec<u32> = s.sim().record().decisions.iter().map(|d| d.iterations).collect();
    assert!(searched.iter().all(|&i| i <= 10), "{searched:?}");
    s.advance_to_end(&mut never).unwrap();
    assert_eq!(s.status(), &Status::Done);
}

/// A reader's copy of a run's lists, kept from [`epike::agents::RunChange`]s.
#[derive(Default)]
struct Copy {
    steps: Vec<serde_json::Value>,
    decisions: Vec<serde_json::Value>,
    transcript: Vec<String>,
    events: Vec<RunEvent>,
}

impl Copy {
    fn take(&mut self, c: &epike::agents::RunChange<'_>) {
        fn merge<T: Clone>(list: &mut Vec<T>, from: usize, new: &[T]) {
            assert!(from <= list.len(), "a change starts past what the reader has");
            list.truncate(from);
            list.extend_from_slice(new);
        }
        let json = |x: &[_]| -> Vec<serde_json::Value> { x.iter().map(|v| serde_json::to_value(v).unwrap()).collect() };
        merge(&mut self.steps, c.steps_from, &json(c.steps));
        let decisions: Vec<serde_json::Value> = c.decisions.iter().map(|d| serde_json::to_value(d).unwrap()).collect();
        merge(&mut self.decisions, c.decisions_from, &decisions);
        merge(&mut self.transcript, c.transcript_from, c.transcript);
        merge(&mut self.events, c.events_from, c.events);
    }

    fn is(&self, s: &RunSession) {
        let r = s.sim().record();
        assert_eq!(serde_json::to_value(&self.steps).unwrap(), serde_json::to_value(&r.steps).unwrap());
        assert_eq!(serde_json::to_value(&self.decisions).unwrap(), serde_json::to_value(&r.decisions).unwrap());
        assert_eq!(self.transcript, r.transcript);
        assert_eq!(self.events, s.events());
    }
}

#[test]
fn a_reader_kept_up_by_changes_has_the_whole_record_even_after_going_back() {
    let whole = played("breakfast/case1", 3);
    let events = whole.events().to_vec();
    let team = [AgentKind::Epike, AgentKind::Human];
    let mut s = RunSession::new(case("breakfast/case1"), &team, options(3)).unwrap();
    let mut cursor = epike::agents::RunCursor::default();
    let mut copy = Copy::default();
    copy.take(&s.change_since(&mut cursor));
    // One event at a time, the reader told each time what changed.
    for (i, _) in events.iter().enumerate() {
        let mut fresh = RunSession::new(case("breakfast/case1"), &team, options(3)).unwrap();
        fresh.replay(&events[..=i], None, &mut never).unwrap();
        s = fresh;
        copy.take(&s.change_since(&mut cursor));
        copy.is(&s);
    }
    assert_eq!(s.sim().record(), whole.sim().record());
    let nothing = s.change_since(&mut cursor);
    assert!(nothing.steps.is_empty() && nothing.transcript.is_empty() && nothing.events.is_empty());
    assert_eq!(nothing.outcome_label, nothing.outcome.label());
    // Back to step 1: the change starts at 1 and the copy is cut there.
    let fresh = || RunSession::new(case("breakfast/case1"), &team, options(3));
    s.truncate(1, fresh, &mut never).unwrap();
    let back = s.change_since(&mut cursor);
    assert_eq!(back.steps_from, 1);
    copy.take(&back);
    copy.is(&s);
}

/// "The task has succeeded and everybody believes it", the formula asked of
/// a copy of the truth in a reasoner of its own (as the page used to ask).
fn everybody_believes_success(s: &RunSession) -> bool {
    let v = s.state_view(&epike::agents::StateRequest::Truth { step: None }).unwrap();
    let mut m = v.to_model(s);
    let agents: Vec<String> = m.language.agents().to_vec();
    let formula = std::iter::once("suc".to_string())
        .chain(agents.iter().map(|a| format!("B[{a}] suc")))
        .collect::<Vec<_>>()
        .join(" & ");
    epike::view::evaluate(&mut m, &formula, vec![]).unwrap().holds
}

#[test]
fn success_known_is_the_truth_of_suc_and_everybody_believing_it_at_every_turn() {
    let mut seen = [false, false];
    for id in CASES {
        for seed in 0..2 {
            let s = played_looking(id, seed, |s| {
                let known = s.sim_mut().success_known();
                assert_eq!(known, everybody_believes_success(s), "{id} seed {seed} after {} steps", s.steps());
                seen[usize::from(known)] = true;
            });
            // Asking does not change the run.
            assert_eq!(s.sim().record(), played(id, seed).sim().record(), "{id} seed {seed}");
        }
    }
    assert_eq!(seen, [true, true], "both answers occur");
}
