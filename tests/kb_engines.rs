//! Every KB query engine gives the same answers (`docs/algorithm.md`, "The KB
//! query engine"): whole runs of EPike and Pike teams — every decision with
//! its root scores and visits, every step, the outcome — are identical
//! whichever engine the reasoner uses, on hand-written cases of every family
//! and on random tasks; and the engines differ in what they promise about the
//! solver (the exact engine never calls it, the witness engine far less often
//! than one call per query).

use epike::agents::{run_team, AgentKind, RunOptions, RunRecord};
use epike::cases::{Case, RandomTask};
use epike::kb::{Engine, ReasonerStats, EXACT_MAX_ASSIGNMENTS};

const E: AgentKind = AgentKind::Epike;
const P: AgentKind = AgentKind::Pike;

mod runs;
use runs::registered;

fn random(id: &str) -> Case {
    RandomTask::from_id(id).and_then(|t| t.load()).unwrap_or_else(|e| panic!("{id}: {}", e.report()))
}

/// A whole run with the reasoner switched to `engine` right after loading.
fn run_with(mut case: Case, engine: Engine, team: [AgentKind; 2], seed: u64, iterations: u32) -> RunRecord {
    case.reasoner.set_engine(&case.language, engine).unwrap();
    assert_eq!(case.reasoner.engine(), engine);
    let options = RunOptions { iterations, seed, max_steps: 12, ..RunOptions::default() };
    run_team(case, &team, options).unwrap()
}

/// The runs of `load()` with each engine agree, for each team and seed.
fn runs_agree(what: &str, load: &dyn Fn() -> Case, engines: &[Engine], seeds: u64, iterations: u32) {
    for team in [[E, E], [P, P], [E, P]] {
        for seed in 0..seeds {
            let reference = run_with(load(), engines[0], team, seed, iterations);
            assert!(!reference.decisions.is_empty(), "{what}: no decision was made");
            for &engine in &engines[1..] {
                let other = run_with(load(), engine, team, seed, iterations);
                assert_eq!(
                    reference, other,
                    "{what}, team {team:?}, seed {seed}: the {} and {} engines disagree",
                    engines[0], engine
                );
            }
        }
    }
}

#[test]
fn engines_agree_on_whole_runs_of_the_hand_written_cases() {
    for id in [
        "breakfast/case1",
        "breakfast/case1_distrust",
        "breakfast/case2_container_first",
        "breakfast/case3",
        "word_puzzle/hat_or_cap",
        "sar/three_rooms",
        "sar/triage_tags_distrust",
    ] {
        let load = || registered(id);
        let small = epike::kb::Reasoner::with_engine(&load().language, Engine::Exact).is_ok();
        let engines: &[Engine] =
            if small { &[Engine::Sat, Engine::Witness, Engine::Exact] } else { &[Engine::Sat, Engine::Witness] };
        runs_agree(id, &load, engines, 3, 200);
    }
}

#[test]
fn engines_agree_on_whole_runs_of_random_tasks() {
    // The V = 8 task takes most of the time: it runs in the slow tier.
    let v8 = cfg!(feature = "slow-tests").then_some("random/v8-d3-o14-c8-diff3-s0");
    for id in ["random/v4-d2-o3-c4-diff2-s1", "random/v6-d3-o8-c6-diff3-s0"].into_iter().chain(v8) {
        runs_agree(id, &|| random(id), &[Engine::Sat, Engine::Witness], 2, 100);
    }
}

/// The solver work of one EPike decision-making run with `engine`.
fn solver_work(case: Case, engine: Engine) -> ReasonerStats {
    let mut case = case;
    case.reasoner.set_engine(&case.language, engine).unwrap();
    let team = [E, E];
    let options = RunOptions { iterations: 200, seed: 0, max_steps: 12, ..RunOptions::default() };
    let mut sim = epike::agents::Simulation::new(case, &team, options).unwrap();
    let before = sim.workspace().reasoner.stats();
    let ego = sim.ego();
    let _ = sim.decide_alone(ego, 200, 0).unwrap();
    let after = sim.workspace().reasoner.stats();
    ReasonerStats {
        queries: after.queries - before.queries,
        cache_hits: after.cache_hits - before.cache_hits,
        sat_calls: after.sat_calls - before.sat_calls,
        witness_answers: after.witness_answers - before.witness_answers,
        core_answers: after.core_answers - before.core_answers,
        syntactic_answers: after.syntactic_answers - before.syntactic_answers,
        exact_answers: after.exact_answers - before.exact_answers,
        ..after
    }
}

#[test]
fn the_exact_engine_never_calls_the_solver_and_auto_picks_it_for_small_tasks() {
    let case = registered("breakfast/case1");
    assert!(epike::cases::RandomTask::from_id("random/v8-d3-o14-c8-diff3-s0").is_ok());
    let work = solver_work(case, Engine::Exact);
    assert_eq!(work.sat_calls, 0);
    // Every cache miss is answered by the tables, except the queries on an
    // inconsistent KB, which need no table (it entails everything).
    let misses = work.queries - work.cache_hits;
    assert!(work.exact_answers > 0 && work.exact_answers <= misses, "{work:?}");
    let small = registered("breakfast/case1");
    assert_eq!(small.reasoner.engine(), Engine::Exact, "auto chooses the exact engine for Breakfast");
    let large = random("random/v8-d3-o14-c8-diff3-s0");
    assert_eq!(large.reasoner.engine(), Engine::Witness, "auto chooses the witness engine past the limit");
    let refused = epike::kb::Reasoner::with_engine(&large.language, Engine::Exact).err().map(|e| e.report());
    let message = refused.expect("the exact engine is refused for a large task");
    assert!(message.contains(&EXACT_MAX_ASSIGNMENTS.to_string()), "{message}");
}

#[test]
fn the_witness_engine_answers_most_misses_without_the_solver() {
    let id = "random/v8-d3-o14-c8-diff3-s0";
    let sat = solver_work(random(id), Engine::Sat);
    let witness = solver_work(random(id), Engine::Witness);
    let misses = witness.queries - witness.cache_hits;
    let settled = witness.witness_answers + witness.core_answers + witness.syntactic_answers;
    assert!(settled * 2 > misses, "fewer than half the misses settled without the solver: {witness:?}");
    assert!(
        witness.sat_calls * 10 < sat.sat_calls,
        "not 10× fewer SAT calls: {} vs {}",
        witness.sat_calls,
        sat.sat_calls
    );
}
