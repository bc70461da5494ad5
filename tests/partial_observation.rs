//! Executions that some agents do not see (`docs/algorithm.md`, "Partially
//! observable execution (beyond the paper)"; `domains/README.md`,
//! "Unobserved executions"): the case format and its errors, the worked
//! example of an unseen "take the juice", and the behaviour of EPike and Pike
//! teams on the Breakfast cases with unobserved executions, over seeds.
//!
//! Budgets are iteration counts, so every run is reproducible; with
//! `--features slow-tests` the behaviour tests run more seeds.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::agents::{run_team, AgentKind, Outcome, RunOptions, RunRecord};
use epike::cases::{load_case, Case};
use epike::error::ErrorKind;
use epike::logic::{parse_formula, ConstraintKind, Expr, Formula};
use epike::model::State;
use epike::update::actions;
use serde_json::{json, Value};
use std::path::Path;
mod runs;
use runs::{error_of, message, registered, show, steps};

const E: AgentKind = AgentKind::Epike;
const P: AgentKind = AgentKind::Pike;
/// Iterations per decision.
const ITERATIONS: u32 = 300;

/// Seeds per behaviour test: a few by default, more in the slow tier.
fn seeds() -> std::ops::Range<u64> {
    if cfg!(feature = "slow-tests") {
        0..16
    } else {
        0..3
    }
}

fn case_text(id: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("domains/{id}.json"))).unwrap()
}

fn value(id: &str) -> Value {
    serde_json::from_str(&case_text(id)).unwrap()
}

fn assert_error(v: &Value, location: &str, says: &str) {
    runs::assert_error(&v.to_string(), location, says);
}

fn holds(case: &mut Case, s: &State, text: &str) -> bool {
    let f = parse_formula(text, &mut case.language).unwrap_or_else(|e| panic!("{text}: {e}"));
    s.satisfies(&case.language, &mut case.reasoner, &f)
}

fn assert_holds(case: &mut Case, s: &State, text: &str) {
    assert!(holds(case, s, text), "{}: {text} should hold", case.id);
}

// ---------------------------------------------------------------------------
// The case format.

#[test]
fn bad_observers_are_errors_at_the_field() {
    let base = value("breakfast/unseen_control");
    let at = "case.json: time_points.e_coffee.observed_by";
    for (list, says) in [
        (json!([]), "must not be empty: H always observes its own action"),
        (json!(["H", "X"]), "unknown agent \"X\""),
        (json!(["H", "H"]), "already"),
        (json!(["R"]), "must include H"),
    ] {
        let mut v = base.clone();
        v["time_points"]["e_coffee"]["observed_by"] = list.clone();
        let e = error_of(&v.to_string());
        assert!(e.location.starts_with(at), "{list}: {e}");
        assert!(message(&e).contains(says), "{list}: {e} should say {says:?}");
    }
    let mut v = base.clone();
    v["time_points"]["e_coffee"]["observed_by"] = json!("H");
    let e = error_of(&v.to_string());
    assert!(e.location.starts_with("case.json"), "{e}");
    assert!(e.to_string().contains("observed_by") || e.to_string().contains("sequence"), "{e}");
}

#[test]
fn bad_history_observers_are_errors_at_the_entry() {
    let base = value("breakfast/unseen_juice");
    let mut v = base.clone();
    v["history"] = json!([{"execute": "e_juice", "observed_by": ["R"]}]);
    assert_error(&v, "case.json: history[0].observed_by", "must include H");
    v["history"] = json!([{"execute": "e_juice", "observed_by": []}]);
    assert_error(&v, "case.json: history[0].observed_by", "must not be empty");
    v["history"] = json!([{"execute": "e_juice", "observed_by": ["H", "Z"]}]);
    assert_error(&v, "case.json: history[0].observed_by[1]", "unknown agent");
    // Communication is public.
    v["history"] = json!([{"intent": {"agent": "H", "constraint": "drink=juice"}, "observed_by": ["H"]}]);
    assert_error(&v, "case.json: history[0].observed_by", "communication is public");
    v["history"] = json!([{"execute": "e_juice", "intent": {"agent": "H", "constraint": "drink=juice"}}]);
    assert_error(&v, "case.json: history[0]", "exactly one of");
    v["history"] = json!([{}]);
    assert_error(&v, "case.json: history[0]", "exactly one of");
}

#[test]
fn naming_every_agent_is_the_public_execution() {
    // A time point observed by everyone, and a history entry observed by everyone,
    // load to exactly the model of the file without the field.
    let mut v = value("breakfast/case3");
    let plain = load_case(&v.to_string(), "case.json", "case").unwrap();
    v["time_points"]["e_juice"]["observed_by"] = json!(["R", "H"]);
    v["history"] = json!([{"execute": "e_juice", "observed_by": ["H", "R"]}]);
    let named = load_case(&v.to_string(), "case.json", "case").unwrap();
    assert_eq!(named.initial.model().kbs(), plain.initial.model().kbs());
    assert_eq!(named.initial.model().order(), plain.initial.model().order());
    assert_eq!(named.initial.designated(), plain.initial.designated());
    let juice = |c: &Case| c.language.vocabulary().time_point_id("e_juice").unwrap();
    assert_eq!(named.language.observers(juice(&named)), None);
    // A history entry's observers replace the time point's for that execution.
    let mut v = value("breakfast/case3");
    v["time_points"]["e_juice"]["observed_by"] = json!(["H"]);
    v["history"] = json!([{"execute": "e_juice", "observed_by": ["H", "R"]}]);
    let seen = load_case(&v.to_string(), "case.json", "case").unwrap();
    assert_eq!(seen.initial.model().order(), plain.initial.model().order());
    assert!(seen.language.observers(juice(&seen)).is_some());
}

// ---------------------------------------------------------------------------
// The worked example: the human took the juice while the robot was away.

#[test]
fn after_an_unseen_take_the_juice_the_robot_believes_nothing_changed() {
    let mut case = registered("breakfast/unseen_juice");
    let s = case.initial.clone();
    // In truth the juice was taken; the robot believes not, and not success.
    assert_holds(&mut case, &s, "entailed(e_juice)");
    assert_holds(&mut case, &s, "B[R] !entailed(e_juice)");
    assert_holds(&mut case, &s, "B[R] !entailed(drink=juice)");
    assert_holds(&mut case, &s, "B[R] !suc & B[R] !entailed(false)");
    assert_holds(&mut case, &s, "B[R] sat(mug & coffee)");
    // The human knows, and believes the robot does not.
    assert_holds(&mut case, &s, "B[H] entailed(e_juice)");
    assert_holds(&mut case, &s, "B[H] B[R] !entailed(e_juice)");
    assert_holds(&mut case, &s, "B[H] !B[R] entailed(e_juice)");
    // The robot can still revise: the unseen execution is less plausible, not impossible.
    assert_holds(&mut case, &s, "B[R | entailed(e_juice)] entailed(drink=juice)");
    // Every agent's own state is its whole class, which holds both.
    let robot = case.initial_state_of(case.language.agent("R").unwrap());
    assert!(robot.designated().len() >= 2, "the robot's state keeps the worlds it cannot tell apart");
}

#[test]
fn an_explanation_by_the_actor_or_an_answer_repairs_the_robots_belief() {
    let mut case = registered("breakfast/unseen_juice");
    let (r, h) = (case.language.agent("R").unwrap(), case.language.agent("H").unwrap());
    let e = case.language.vocabulary().time_point_id("e_juice").unwrap();
    let record = case.language.find(&Expr::Time(e)).unwrap();
    assert_eq!(case.language.constraint(record).kind, ConstraintKind::Execution);
    assert_eq!(case.language.unobserved_record(record), Some(e));
    // The human tells what it did: in(e_juice).
    let tell = actions::explanation(&case.language, h, Formula::In(record)).unwrap();
    let told = case.initial.update(&case.language, &mut case.reasoner, &tell).unwrap();
    assert_holds(&mut case, &told, "B[R] entailed(e_juice) & B[R] entailed(drink=juice)");
    assert_holds(&mut case, &told, "B[H] B[R] entailed(e_juice)");
    assert_holds(&mut case, &told, "B[R] !sat(mug)");
    // The robot cannot tell it: it does not believe it.
    let wrong = actions::explanation(&case.language, r, Formula::In(record)).unwrap();
    let e = case.initial.update(&case.language, &mut case.reasoner, &wrong).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::NotApplicable(_)), "{e}");
    // Or the robot asks and the human answers yes.
    let answer = actions::answer(&case.language, h, &Formula::In(record), 0).unwrap();
    let answered = case.initial.update(&case.language, &mut case.reasoner, &answer).unwrap();
    assert_holds(&mut case, &answered, "B[R] entailed(e_juice)");
}

#[test]
fn the_unseen_execution_is_the_public_one_plus_skip() {
    let mut case = registered("breakfast/unseen_drink_first");
    let e = case.language.vocabulary().time_point_id("e_coffee").unwrap();
    let (r, h) = (case.language.agent("R").unwrap(), case.language.agent("H").unwrap());
    assert_eq!(case.language.observers(e), Some(&[h][..]));
    let preds = case.library.predecessors(e);
    let public = actions::public_execution(&mut case.language, h, e, &preds).unwrap();
    let seen = case.library.execution(&mut case.language, e).unwrap();
    let n = public.events().len();
    assert_eq!(seen.events().len(), n + 1);
    assert_eq!(&seen.events()[..n], public.events());
    let skip = &seen.events()[n];
    assert_eq!((skip.precondition.clone(), skip.postcondition.len()), (Formula::True, 0));
    assert_eq!(seen.designated(), public.designated());
    let order = seen.order();
    for x in 0..n {
        // The human tells skip from every event; the robot cannot and finds skip more plausible.
        assert!(!order.comparable(h.index(), x, n));
        assert!(order.comparable(r.index(), x, n));
        assert!(order.leq(r.index(), n, x) && !order.leq(r.index(), x, n));
    }
    // The actor must observe.
    let err = actions::execution_seen_by(&mut case.language, h, e, &preds, Some(&[r])).unwrap_err();
    assert!(message(&err).contains("must include H"), "{err}");
}

// ---------------------------------------------------------------------------
// Behaviour over seeds.

fn run(id: &str, team: [AgentKind; 2], seed: u64) -> RunRecord {
    let options = RunOptions { iterations: ITERATIONS, seed, ..RunOptions::default() };
    run_team(registered(id), &team, options).unwrap_or_else(|e| panic!("{id} seed {seed}: {}", e.report()))
}

/// The unobserved steps of a run say who saw them (and only those do).
fn assert_observed_by_recorded(r: &RunRecord, unseen: &[&str], observers: &[&str]) {
    for s in &r.steps {
        if unseen.contains(&s.action.as_str()) {
            let o: Vec<&str> = s.observed_by.as_ref().expect("observed_by").iter().map(String::as_str).collect();
            assert_eq!(o, observers, "{}", show(r));
            assert!(s.words.contains("did not see it"), "{}", show(r));
        } else {
            assert!(s.observed_by.is_none(), "{}", show(r));
        }
    }
}

/// A Pike run in which `actor` executes first, unseen by the other, and nothing follows (no communication).
fn assert_acts_unseen_then_silence(r: &RunRecord, actor: &str) {
    let s = steps(r);
    assert_eq!(s.len(), 1, "{}", show(r));
    assert!(s[0].0 == actor && s[0].1.starts_with("execute "), "{}", show(r));
    assert!(r.steps[0].observed_by.is_some(), "{}", show(r));
}

#[test]
fn unseen_juice_epike_human_tells_what_it_did_and_the_team_succeeds() {
    for seed in seeds() {
        let r = run("breakfast/unseen_juice", [E, E], seed);
        assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
        let s = steps(&r);
        let told =
            s.iter().position(|&(a, x)| a == "Human" && (x == "explain in(e_juice)" || x == "intent drink=juice"));
        let glass = s.iter().position(|&x| x == ("Robot", "execute e_glass"));
        assert!(told.is_some() && glass.is_some() && told < glass, "{}", show(&r));
        assert!(!s.contains(&("Robot", "execute e_mug")), "{}", show(&r));
    }
}

#[test]
fn unseen_drink_first_pike_hangs_where_epike_tells_and_succeeds() {
    for seed in seeds() {
        let r = run("breakfast/unseen_drink_first", [E, E], seed);
        assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
        assert!(r.all_believe_success, "{}", show(&r));
        assert!(steps(&r).iter().any(|&(a, x)| a == "Human" && x.starts_with("explain in(e_")), "{}", show(&r));
        assert_observed_by_recorded(&r, &["execute e_coffee", "execute e_juice"], &["Human"]);
        // Pike takes its action as seen by everyone: its human brews, says nothing, and the robot waits.
        let p = run("breakfast/unseen_drink_first", [P, P], seed);
        assert_eq!(p.outcome, Outcome::Hang, "{}", show(&p));
        assert_acts_unseen_then_silence(&p, "Human");
    }
}

#[test]
fn unseen_mug_epike_robot_announces_what_it_did() {
    for seed in seeds() {
        let r = run("breakfast/unseen_mug", [E, E], seed);
        assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
        let s = steps(&r);
        let fetched = s.iter().position(|&(a, x)| a == "Robot" && (x == "execute e_mug" || x == "execute e_glass"));
        let told = s.iter().position(|&(a, x)| a == "Robot" && x.starts_with("explain in(e_"));
        assert!(fetched.is_some() && told > fetched, "{}", show(&r));
        assert_observed_by_recorded(&r, &["execute e_mug", "execute e_glass"], &["Robot"]);
        let p = run("breakfast/unseen_mug", [P, P], seed);
        assert_eq!(p.outcome, Outcome::Hang, "{}", show(&p));
        assert_acts_unseen_then_silence(&p, "Robot");
    }
}

#[test]
fn unseen_control_both_teams_succeed() {
    for seed in seeds() {
        for team in [[E, E], [P, P]] {
            let r = run("breakfast/unseen_control", team, seed);
            assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
            assert_observed_by_recorded(&r, &["execute e_coffee", "execute e_juice"], &["Human"]);
        }
    }
}

#[test]
fn cases_without_observers_have_no_observed_by_in_their_records() {
    let r = run("breakfast/case1", [E, E], 0);
    assert!(r.steps.iter().all(|s| s.observed_by.is_none()));
    let json = serde_json::to_string(&r).unwrap();
    assert!(!json.contains("observed_by"), "{json}");
}

#[test]
fn unseen_juice_a_silent_pike_team_sometimes_fetches_the_mug_and_fails() {
    let mut failures = 0;
    for seed in seeds() {
        let p = run("breakfast/unseen_juice", [P, P], seed);
        // Pike's human never tells; its robot fetches either container.
        assert!(!steps(&p).iter().any(|&(a, _)| a == "Human"), "{}", show(&p));
        let mug = steps(&p).contains(&("Robot", "execute e_mug"));
        assert_eq!(p.outcome == Outcome::Failure, mug, "{}", show(&p));
        failures += usize::from(mug);
    }
    assert!(failures > 0, "a Pike robot that was not told should sometimes fetch the mug");
}
