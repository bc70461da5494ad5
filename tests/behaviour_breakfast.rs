//! Behaviour of EPike and Pike teams on the Breakfast cases (paper,
//! "Experiment Results"; `domains/README.md`, "The Breakfast cases"), over several seeds each, read from the run record: the steps'
//! machine text (`execute e_mug`, `explain in(C1)`, `intent drink=coffee`,
//! `ask H in(drink=coffee)`) and the decisions' subroutines.
//!
//! Budgets are iteration counts, so every run is reproducible; a failure
//! message carries the case, the seed and the transcript.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::agents::{run_team, AgentKind, KeptTrees, Outcome, RunOptions, RunRecord, Simulation, MAX_STEPS};
use epike::cases::{load_case, Case};
use epike::error::Error;
use epike::search::MAX_ITERATIONS;
use std::path::Path;
mod runs;
use runs::{registered as load, show, steps};

const E: AgentKind = AgentKind::Epike;
const P: AgentKind = AgentKind::Pike;
/// Iterations per decision: the paper's budget for its scalability runs.
const ITERATIONS: u32 = 500;
/// Seeds per behaviour test.
const SEEDS: u64 = 8;

fn options(seed: u64) -> RunOptions {
    RunOptions { iterations: ITERATIONS, seed, ..RunOptions::default() }
}

fn run(id: &str, team: [AgentKind; 2], seed: u64) -> RunRecord {
    run_team(load(id), &team, options(seed)).unwrap_or_else(|e| panic!("{id} seed {seed}: {}", e.report()))
}

/// The container that goes with a drink (C1).
fn matching(drink: &str) -> &'static str {
    match drink {
        "execute e_coffee" => "execute e_mug",
        "execute e_juice" => "execute e_glass",
        other => panic!("not a drink: {other}"),
    }
}

fn is_container(action: &str) -> bool {
    action == "execute e_mug" || action == "execute e_glass"
}

fn is_drink(action: &str) -> bool {
    action == "execute e_coffee" || action == "execute e_juice"
}

/// The robot's container and the human's drink go together.
fn assert_matching(r: &RunRecord) {
    let s = steps(r);
    let drink = s.iter().find(|(a, x)| *a == "Human" && is_drink(x)).unwrap_or_else(|| panic!("no drink\n{}", show(r)));
    let container = s.iter().filter(|(a, x)| *a == "Robot" && is_container(x)).collect::<Vec<_>>();
    assert_eq!(container, [&("Robot", matching(drink.1))], "one matching container\n{}", show(r));
}

#[test]
fn case1_epike_waits_for_the_drink_then_fetches_the_matching_container() {
    for seed in 0..SEEDS {
        let r = run("breakfast/case1", [E, E], seed);
        let d0 = &r.decisions[0];
        assert_eq!((d0.agent.as_str(), d0.subroutine.as_deref()), ("Robot", Some("SearchAction")), "{}", show(&r));
        assert_eq!(d0.action, None, "the robot waits first\n{}", show(&r));
        let s = steps(&r);
        assert!(s[0].0 == "Human" && is_drink(s[0].1), "the first step is the human's drink\n{}", show(&r));
        assert_eq!(s[1], ("Robot", matching(s[0].1)), "then the matching container\n{}", show(&r));
        assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
        assert!(r.all_believe_success, "{}", show(&r));
    }
}

#[test]
fn case1_container_first_epike_explains_or_announces_before_fetching() {
    for seed in 0..SEEDS {
        let r = run("breakfast/case1_container_first", [E, E], seed);
        let s = steps(&r);
        let fetch = s.iter().position(|(a, x)| *a == "Robot" && is_container(x));
        let fetch = fetch.unwrap_or_else(|| panic!("the robot never fetches\n{}", show(&r)));
        let talked =
            s[..fetch].iter().any(|(a, x)| *a == "Robot" && (*x == "explain in(C1)" || x.starts_with("intent ")));
        assert!(talked, "the robot explains C1 or announces an intent first\n{}", show(&r));
        assert!(!s[..fetch].iter().any(|(_, x)| is_drink(x)), "{}", show(&r));
        assert_matching(&r);
        assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
    }
}

#[test]
fn case2_epike_waits_or_asks_and_never_fetches_before_knowing() {
    for id in ["breakfast/case2", "breakfast/case2_container_first"] {
        for seed in 0..SEEDS {
            let r = run(id, [E, E], seed);
            let s = steps(&r);
            let fetch = s.iter().position(|(a, x)| *a == "Robot" && is_container(x));
            let fetch = fetch.unwrap_or_else(|| panic!("the robot never fetches\n{}", show(&r)));
            let knows = s[..fetch].iter().any(|(a, x)| (*a == "Human" && is_drink(x)) || x.starts_with("ask H "));
            assert!(knows, "the robot fetches only after the drink or an answer\n{}", show(&r));
            // The human chose coffee: the mug, never the glass.
            assert_eq!(s[fetch].1, "execute e_mug", "{}", show(&r));
            assert!(!s.iter().any(|(_, x)| *x == "execute e_glass" || *x == "execute e_juice"), "{}", show(&r));
            assert_eq!(r.outcome, Outcome::Success, "{}", show(&r));
        }
    }
}

#[test]
fn case2_container_first_epike_asks_first() {
    for seed in 0..SEEDS {
        let r = run("breakfast/case2_container_first", [E, E], seed);
        let s = steps(&r);
        assert!(s[0].0 == "Robot" && s[0].1.starts_with("ask H in(drink="), "the robot asks first\n{}", show(&r));
        assert!(r.steps[0].words.contains("Human: Yes.") || r.steps[0].words.contains("Human: No."), "{}", show(&r));
        assert_eq!(&s[1..], [("Robot", "execute e_mug"), ("Human", "execute e_coffee")], "{}", show(&r));
    }
}

#[test]
fn case3_epike_explains_the_constraint_and_everyone_believes_the_failure() {
    for seed in 0..SEEDS {
        let r = run("breakfast/case3", [E, E], seed);
        let d0 = &r.decisions[0];
        assert_eq!((d0.agent.as_str(), d0.subroutine.as_deref()), ("Robot", Some("ExplainFailure")), "{}", show(&r));
        assert_eq!(steps(&r), [("Robot", "explain in(C2)")], "the robot explains C2, nothing else\n{}", show(&r));
        assert_eq!(r.outcome, Outcome::Failure, "{}", show(&r));
        assert!(r.all_believe_failure, "{}", show(&r));
        assert!(!r.step_cap_hit, "{}", show(&r));
    }
    // Pike never explains: the human is left believing the task can succeed.
    let r = run("breakfast/case3", [P, P], 0);
    assert!(!steps(&r).iter().any(|(_, x)| x.starts_with("explain")), "{}", show(&r));
    assert_eq!(r.outcome, Outcome::Failure, "{}", show(&r));
    assert!(!r.all_believe_failure, "{}", show(&r));
}

#[test]
fn a_pike_team_fails_on_case1_where_an_epike_team_succeeds() {
    let mut found = Vec::new();
    for seed in 0..20 {
        let pike = run("breakfast/case1", [P, P], seed);
        if pike.outcome == Outcome::Failure {
            let epike = run("breakfast/case1", [E, E], seed);
            assert_eq!(epike.outcome, Outcome::Success, "{}", show(&epike));
            // Pike's robot fetched a container before the drink, and the human, without C1, took the other drink.
            assert!(pike.steps[0].agent == "Robot" && is_container(&pike.steps[0].action), "{}", show(&pike));
            found.push(seed);
        }
    }
    assert!(!found.is_empty(), "no seed in 0..20 where Pike fails on Case 1");
}

#[test]
fn same_seed_gives_the_same_record_and_the_same_tree() {
    for (id, keep) in [("breakfast/case1_container_first", 0), ("breakfast/case2_container_first", 1)] {
        let once = || {
            let opts = RunOptions { keep_tree: KeptTrees::Decision(keep), ..options(11) };
            let mut sim = Simulation::new(load(id), &[E, E], opts).unwrap();
            sim.run(&mut |_| false).unwrap();
            let tree = sim.tree(keep).unwrap_or_else(|| panic!("{id}: decision {keep} kept no tree"));
            let view = serde_json::to_string(&tree.view(&sim.workspace().language, usize::MAX, 0)).unwrap();
            (serde_json::to_string(sim.record()).unwrap(), view, format!("{:?}", tree.nodes), tree.nodes.len())
        };
        let (record, view, nodes, size) = once();
        assert!(size > 10, "{id}: the kept tree is a real search");
        let again = once();
        assert_eq!(record, again.0, "{id}: the record differs");
        assert_eq!(view, again.1, "{id}: the tree view differs");
        assert_eq!(nodes, again.2, "{id}: the tree nodes differ");
    }
    // Whole records, both teams.
    for id in ["breakfast/case1", "breakfast/case3"] {
        for team in [[E, E], [P, P], [E, P]] {
            let a = serde_json::to_string(&run(id, team, 5)).unwrap();
            let b = serde_json::to_string(&run(id, team, 5)).unwrap();
            assert_eq!(a, b, "{id} {team:?}");
        }
    }
}

fn expect_error(result: epike::error::Result<RunRecord>, location: &str) -> Error {
    match result {
        Ok(r) => panic!("expected an error at {location}\n{}", show(&r)),
        Err(e) => {
            assert_eq!(e.location, location, "{e}");
            e
        }
    }
}

#[test]
fn bad_options_are_errors_not_panics() {
    let id = "breakfast/case1";
    expect_error(run_team(load(id), &[E], options(0)), "team");
    expect_error(run_team(load(id), &[E, E, P], options(0)), "team");
    expect_error(run_team(load(id), &[], options(0)), "team");
    for iterations in [0, MAX_ITERATIONS + 1] {
        expect_error(run_team(load(id), &[E, E], RunOptions { iterations, ..options(0) }), "iterations");
    }
    for max_steps in [0, MAX_STEPS + 1] {
        expect_error(run_team(load(id), &[E, E], RunOptions { max_steps, ..options(0) }), "max_steps");
    }
    // Extreme seeds are fine.
    for seed in [u64::MAX, 1 << 63] {
        assert!(run_team(load(id), &[E, E], RunOptions { iterations: 50, ..options(seed) }).is_ok());
    }
}

#[test]
fn a_step_cap_of_one_ends_the_run_with_step_cap_hit() {
    for team in [[E, E], [P, P]] {
        let r = run_team(load("breakfast/case1_container_first"), &team, RunOptions { max_steps: 1, ..options(3) })
            .unwrap();
        assert_eq!(r.steps.len(), 1, "{}", show(&r));
        assert!(r.step_cap_hit, "{}", show(&r));
        assert_eq!(r.outcome, Outcome::Hang, "one step cannot finish the task\n{}", show(&r));
        assert!(r.transcript.last().unwrap().contains("step cap"), "{}", show(&r));
    }
    // A run that ends by itself does not report the cap.
    let r = run("breakfast/case1_container_first", [E, E], 3);
    assert!(!r.step_cap_hit && r.steps.len() < r.options.max_steps as usize, "{}", show(&r));
}

/// Case 1 with a constraint no plan satisfies (the mug and the glass at once),
/// common knowledge or known to the robot only. (Edited as text: the order of
/// agents must stay R, H.)
fn infeasible(private: bool) -> Case {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/breakfast/case1.json"));
    let c0 = if private {
        r#"{"private": {"constraint": "C0", "holds": true, "knowers": ["R"], "others_believe": "absent"}},"#
    } else {
        r#"{"shared": {"constraint": "C0", "holds": true}},"#
    };
    let text = text
        .unwrap()
        .replacen(
            "\"constraints\": {",
            r#""constraints": {"C0": {"constraint": "mug & glass", "label": "Both containers at once."},"#,
            1,
        )
        .replacen("\"beliefs\": [", &format!("\"beliefs\": [{c0}"), 1);
    let case = load_case(&text, "infeasible.json", "infeasible").unwrap();
    assert_eq!(case.language.agents(), ["R", "H"]);
    case
}

#[test]
fn a_case_without_a_feasible_plan_ends_without_panic_or_endless_loop() {
    for private in [false, true] {
        for team in [[E, E], [P, P], [P, E]] {
            for seed in 0..3 {
                let r = run_team(infeasible(private), &team, RunOptions { iterations: 200, ..options(seed) })
                    .unwrap_or_else(|e| panic!("private {private}, team {team:?}, seed {seed}: {}", e.report()));
                // The truth's KB is inconsistent from the start: whatever the team does, it fails.
                assert_eq!(r.outcome, Outcome::Failure, "{}", show(&r));
                assert!(!r.step_cap_hit && r.steps.len() <= 2, "{}", show(&r));
                if team == [E, E] {
                    assert!(r.all_believe_failure, "EPike makes the failure known\n{}", show(&r));
                    let explained = r.steps.iter().any(|s| s.action == "explain in(C0)");
                    assert_eq!(explained, private, "{}", show(&r));
                }
            }
        }
    }
}

/// Reported (not fixed in src/): an EPike robot with a Pike human. The Pike
/// human ignores the robot's explanation and takes a drink that, in the
/// robot's model, the human cannot believe feasible; the robot's update
/// then has no applicable event and the whole run ends in an error instead
/// of an outcome (e.g. case1_container_first, seed 0: "agent 0: action not
/// applicable: no designated event's precondition holds at a designated world").
#[test]
fn mixed_team_runs_end_with_an_outcome() {
    for seed in 0..20 {
        let r = run_team(load("breakfast/case1_container_first"), &[E, P], options(seed));
        let r = r.unwrap_or_else(|e| panic!("case1_container_first, epike,pike, seed {seed}: {}", e.report()));
        assert!(!r.step_cap_hit, "{}", show(&r));
    }
    for seed in 0..3 {
        let r = run_team(infeasible(true), &[E, P], RunOptions { iterations: 200, ..options(seed) });
        let r = r.unwrap_or_else(|e| panic!("infeasible, epike,pike, seed {seed}: {}", e.report()));
        assert_eq!(r.outcome, Outcome::Failure, "{}", show(&r));
    }
}
