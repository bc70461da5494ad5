//! Patience, an extension beyond the paper (`docs/algorithm.md`, "Patience"):
//! the wait-trap cases hang with the paper's agents and succeed with
//! patience; without waiting rounds a run is unchanged; bad values are refused.

#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::agents::{run_team, AgentKind, Outcome, RunOptions, RunRecord};
mod runs;
use runs::registered as load;

fn run(id: &str, seed: u64, iterations: u32, patience: Option<u32>) -> RunRecord {
    let options = RunOptions { iterations, seed, patience, ..RunOptions::default() };
    run_team(load(id), &[AgentKind::Epike, AgentKind::Epike], options).unwrap()
}

#[test]
fn patience_springs_the_wait_traps() {
    for id in ["breakfast/wait_trap", "breakfast/wait_trap_after_mug"] {
        for seed in 0..3 {
            for iterations in [30, 300] {
                let plain = run(id, seed, iterations, None);
                assert_eq!(plain.outcome, Outcome::Hang, "{id} seed {seed} {iterations}: {:?}", plain.transcript);
                assert!(plain.decisions.iter().all(|d| !d.impatient));
                let patient = run(id, seed, iterations, Some(2));
                assert_eq!(patient.outcome, Outcome::Success, "{id} seed {seed}: {:?}", patient.transcript);
                // Someone ran out of patience, after two rounds of everybody waiting.
                let first = patient.decisions.iter().position(|d| d.impatient).expect("an impatient decision");
                assert!(first >= 4, "{first}");
                assert!(patient.transcript.iter().any(|l| l.contains("asked again, 2 of 2")));
            }
        }
    }
}

#[test]
fn patience_changes_nothing_when_someone_always_acts() {
    // In Breakfast Case 1 the human acts whenever the robot waits: no round without
    // an action, so the steps and decisions are those of the paper's agents.
    for seed in 0..3 {
        let plain = run("breakfast/case1", seed, 300, None);
        let patient = run("breakfast/case1", seed, 300, Some(1));
        assert_eq!(plain.steps, patient.steps);
        assert_eq!(plain.decisions, patient.decisions);
        assert_eq!(plain.outcome, patient.outcome);
    }
}

#[test]
fn patience_is_off_by_default_and_not_in_the_record() {
    let r = run("breakfast/case1", 0, 100, None);
    let json = serde_json::to_string(&r).unwrap();
    assert!(!json.contains("patience") && !json.contains("impatient"), "{json}");
    let r = run("breakfast/wait_trap", 0, 100, Some(3));
    let json = serde_json::to_string(&r).unwrap();
    assert!(json.contains("\"patience\":3") && json.contains("\"impatient\":true"));
}

#[test]
fn patience_out_of_range_is_refused_naming_it() {
    for p in [0, epike::agents::MAX_PATIENCE + 1] {
        let options = RunOptions { patience: Some(p), ..RunOptions::default() };
        let e = match epike::agents::Simulation::new(load("breakfast/case1"), &[AgentKind::Epike; 2], options) {
            Ok(_) => panic!("patience {p} was accepted"),
            Err(e) => e,
        };
        assert_eq!(e.location, "patience", "{e}");
    }
}
