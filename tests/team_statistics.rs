//! EPike against Pike over many seeds (paper, "Experiment Results": EPike
//! succeeds more often than Pike and fails less often): on every registered
//! case of the Breakfast, Word Puzzle and Search-and-Rescue families
//! (`domains/README.md`; `docs/algorithm.md`, "Cases") in which everybody
//! sees every action, an EPike team
//! succeeds at least and fails at most as often as a Pike team, and does
//! strictly better wherever the agents' beliefs differ.
//!
//! These are the statistical runs of the test suite — hundreds of whole team
//! runs — and form its slow tier: this target is built and run only with
//! `--features slow-tests` (`README.md`, "Tests"). Budgets are iteration
//! counts, so every run is reproducible; a failure message carries the
//! tallies of every case.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::agents::{AgentKind, Outcome};
use epike::cases::{load_case_file, CaseIndex};
use std::path::Path;
mod runs;
use runs::run_with;

const E: AgentKind = AgentKind::Epike;
const P: AgentKind = AgentKind::Pike;
/// Iterations per decision: the paper's budget for its scalability runs.
const ITERATIONS: u32 = 500;

/// Runs ending in success, failure and hang.
#[derive(Default, Debug, Clone, Copy, PartialEq, Eq)]
struct Tally {
    success: u32,
    failure: u32,
    hang: u32,
}

/// The registered cases of `families` in which every agent sees every
/// action (the paper's setting), in registry order. The cases with
/// unobserved executions go beyond the paper; their EPike-vs-Pike behaviour
/// is tested in `tests/partial_observation.rs`.
fn cases_of(families: &[&str]) -> Vec<String> {
    let domains = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains");
    let index = CaseIndex::read(&domains.join("index.json")).unwrap();
    index
        .cases
        .iter()
        .filter(|c| families.contains(&c.family.as_str()))
        .filter(|c| !load_case_file(&domains.join(&c.file)).unwrap().language.has_unobserved())
        .map(|c| c.id.clone())
        .collect()
}

/// The tallies of an EPike team and of a Pike team on `id`, seeds `0..seeds`.
fn tallies(id: &str, seeds: u64, iterations: u32) -> [Tally; 2] {
    let mut tallies = [Tally::default(); 2];
    for (k, team) in [[E, E], [P, P]].into_iter().enumerate() {
        for seed in 0..seeds {
            let t = &mut tallies[k];
            match run_with(id, team, seed, iterations).outcome {
                Outcome::Success => t.success += 1,
                Outcome::Failure => t.failure += 1,
                Outcome::Hang => t.hang += 1,
            }
        }
    }
    tallies
}

#[test]
fn over_20_seeds_epike_succeeds_at_least_and_fails_at_most_as_often_as_pike_on_breakfast() {
    let mut table = Vec::new();
    let mut violations = Vec::new();
    for id in cases_of(&["breakfast"]) {
        let [e, p] = tallies(&id, 20, ITERATIONS);
        table.push(format!("{id:45} EPike {e:?}  Pike {p:?}"));
        if e.success < p.success || e.failure > p.failure {
            violations.push(id);
        }
    }
    assert!(table.len() >= 8);
    println!("{}", table.join("\n"));
    assert!(violations.is_empty(), "EPike worse than Pike on {violations:?}:\n{}", table.join("\n"));
}

#[test]
fn over_10_seeds_epike_succeeds_at_least_and_fails_at_most_as_often_as_pike_on_word_puzzle_and_sar() {
    let cases = cases_of(&["word_puzzle", "sar"]);
    assert!(cases.len() >= 15, "{cases:?}");
    let mut not_beaten = Vec::new();
    let mut violations = Vec::new();
    for id in &cases {
        // The rescuer's reasoning there runs two levels deep: 500 iterations are not always enough to see it.
        let iterations = if id == "sar/blocked_corridor_distrust" { 1000 } else { ITERATIONS };
        let [e, p] = tallies(id, 10, iterations);
        if e.success < p.success || e.failure > p.failure {
            violations.push(format!("{id}: EPike {e:?}, Pike {p:?}"));
        }
        if e.success <= p.success {
            not_beaten.push(id.as_str());
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
    // Pike does worse on every case but the two common-knowledge controls.
    assert_eq!(not_beaten, ["word_puzzle/common_knowledge", "sar/common_knowledge"], "EPike does not beat Pike there");
}
