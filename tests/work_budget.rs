//! A work budget that holds everywhere (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up": Deadline and
//! "Limits"): the caller's `stop` is asked inside a single update and a
//! single candidate list, an operation it stops is abandoned with nothing
//! wrong remembered (the search after it is the search of a fresh
//! workspace), and a workspace that stores as much as it may stops the
//! search with `StorageLimit` while the run goes on.
//!
//! Stops are counters, never clocks: every assertion is about what was
//! computed, not how long it took.
#![cfg(not(target_arch = "wasm32"))] // large models: native only

use epike::agents::{AgentKind, KeptTrees, RunOptions, RunRecord, Simulation};
use epike::cases::{load_case, Case, CaseIndex};
use epike::logic::{AgentId, ConstraintId, Formula};
use epike::model::WorldSet;
use epike::search::{
    Act, ActionTypes, Goal, Mcts, MctsConfig, SearchResult, StateId, StopReason, Workspace, DEFAULT_MAX_STORED,
};
use rand::rngs::StdRng;
use rand::SeedableRng;
use serde_json::json;

mod runs;

/// Constraints over the Breakfast task's container and drink, pairwise different.
const CONSTRAINTS: [&str; 12] = [
    "(mug & coffee) | (glass & juice)",
    "mug | juice",
    "glass | coffee",
    "mug -> coffee",
    "glass -> juice",
    "coffee -> mug",
    "juice -> glass",
    "mug | coffee",
    "glass | juice",
    "!(mug & juice)",
    "!(glass & coffee)",
    "mug <-> coffee",
];

/// The Breakfast task where the robot privately knows, of each of `n`
/// constraints, whether it is part of the task, and the human does not: a
/// model of `2^n` worlds.
fn private_case(n: usize) -> Case {
    let constraints: serde_json::Map<String, serde_json::Value> =
        (0..n).map(|i| (format!("P{i}"), json!({"constraint": CONSTRAINTS[i], "label": format!("p{i}")}))).collect();
    let beliefs: Vec<serde_json::Value> = (0..n)
        .map(|i| {
            json!({"private": {"constraint": format!("P{i}"), "holds": i % 2 == 0, "knowers": ["R"],
                               "others_believe": "absent"}})
        })
        .collect();
    let doc = json!({
        "name": format!("Breakfast with {n} private constraints"),
        "family": "breakfast",
        "description": ["The robot knows which of the constraints the task has; the human does not."],
        "expected_behaviour": "Any: the case exercises the search's budget.",
        "agents": {"R": "Robot", "H": "Human"},
        "ego": "R",
        "variables": {
            "container": {"label": "container", "values": {"mug": "the mug", "glass": "the glass"}},
            "drink": {"label": "drink", "values": {"coffee": "coffee", "juice": "orange juice"}}
        },
        "time_points": {
            "e_mug": {"owner": "R", "guard": "container=mug", "label": "pick up the mug"},
            "e_glass": {"owner": "R", "guard": "container=glass", "label": "pick up the glass"},
            "e_coffee": {"owner": "H", "guard": "drink=coffee", "label": "brew the coffee"},
            "e_juice": {"owner": "H", "guard": "drink=juice", "label": "take the orange juice from the fridge"}
        },
        "orderings": [],
        "constraints": constraints,
        "beliefs": beliefs,
        "checks": []
    });
    load_case(&doc.to_string(), "private.json", &format!("private{n}")).unwrap_or_else(|e| panic!("{}", e.report()))
}

/// A workspace on [`private_case`] and the root of the ego's search, as a
/// team agent builds it.
fn setup(n: usize) -> (Workspace, StateId, AgentId) {
    runs::search_root_of(private_case(n))
}

fn config(ego: AgentId, iterations: u32) -> MctsConfig {
    let mut c = MctsConfig::epike(Goal::SearchAction, ego);
    c.iterations = iterations;
    c
}

fn search(
    ws: &mut Workspace,
    root: StateId,
    ego: AgentId,
    iterations: u32,
    stop: &mut dyn FnMut(u32) -> bool,
) -> SearchResult {
    Mcts::new(ws, config(ego, iterations), root, StdRng::seed_from_u64(11)).run(stop)
}

/// What a search reports: its choice, its root actions (scores as bits, with
/// visits), its iterations, and its tree without state handles.
type Outcome = (Option<String>, Vec<(String, u64, u32)>, u32, String);

/// The [`Outcome`] of a search.
fn outcome(ws: &Workspace, r: &SearchResult) -> Outcome {
    let root = r.root_actions.iter().map(|(a, s, v)| (a.text(&ws.language), s.to_bits(), *v)).collect();
    let mut tree = String::new();
    let text = format!("{:?}", r.tree.nodes);
    let mut rest = text.as_str();
    while let Some(i) = rest.find("StateId(") {
        tree.push_str(&rest[..i + 8]);
        rest = &rest[i + 8..];
        rest = &rest[rest.find(')').unwrap_or(0)..];
    }
    tree.push_str(rest);
    (r.choice.as_ref().map(|a| a.text(&ws.language)), root, r.iterations, tree)
}

/// The formulas a search asks about the constraints of the loaded case (the
/// first `constraints` of every workspace on it): `entailed(c)`, `sat(c)`,
/// `in(c)` and `¬in(c)`, each believed by every agent, and what every agent
/// believes the other believes, `suc` and `entailed(⊥)`.
fn probes(ws: &Workspace, constraints: usize) -> Vec<Formula> {
    let agents: Vec<AgentId> = ws.language.agent_ids().collect();
    let mut out = vec![Formula::Suc, ws.failure().clone()];
    for c in (0..constraints as u32).map(ConstraintId::new) {
        for f in [Formula::Entailed(c), Formula::Sat(c), Formula::In(c), Formula::In(c).not()] {
            for &a in &agents {
                out.push(f.clone().believed_by(a));
                for &b in agents.iter().filter(|&&b| b != a) {
                    out.push(f.clone().believed_by(b).believed_by(a));
                }
            }
            out.push(f);
        }
    }
    out
}

/// The extensions of the probes at a state of a workspace on
/// `private_case(n)`, evaluated last (after whatever it remembered).
fn truth(ws: &mut Workspace, n: usize, s: StateId) -> Vec<WorldSet> {
    let constraints = private_case(n).language.constraint_count();
    probes(ws, constraints).iter().map(|f| ws.extension(s, f)).collect()
}

/// Every agent the ego may ask.
fn others(ws: &Workspace, ego: AgentId) -> Vec<AgentId> {
    ws.language.agent_ids().filter(|&b| b != ego).collect()
}

#[test]
fn the_stop_is_asked_inside_one_update_and_a_stopped_update_leaves_nothing_behind() {
    let case = 10;
    let (mut fresh, root, ego) = setup(case);
    assert!(fresh.state(root).model().len() >= 1024, "a large model: {} worlds", fresh.state(root).model().len());
    // An explanation the robot considers (found on another workspace, so that
    // this one's caches are cold).
    let explained = {
        let (mut ws, _, _) = setup(case);
        let asked_of = others(&ws, ego);
        let candidates = ws.candidates(root, ego, ActionTypes::ALL, &asked_of);
        candidates.iter().find_map(|a| if let Act::Explain(f) = a { Some(f.clone()) } else { None })
    };
    let explained = explained.expect("the robot has something to explain");
    let act = Act::Explain(explained.clone());
    let mut polls = 0;
    let done = fresh.apply_within(root, ego, &act, &mut || {
        polls += 1;
        false
    });
    let done = done.expect("a stop that never fires stops nothing").expect("the robot can explain");
    assert!(polls > 1, "one update asked {polls} times");
    let (mut plain_ws, _, _) = setup(case);
    let plain = plain_ws.apply(root, ego, &act).unwrap();
    assert_eq!(fresh.state(done.state), plain_ws.state(plain.state), "the polled update is the plain one");
    assert_eq!(plain.implicit_revision, done.implicit_revision);
    let (want_root, want_after) = (truth(&mut plain_ws, case, root), truth(&mut plain_ws, case, plain.state));
    // Stopped at each of its questions in turn: abandoned, not cached, and the
    // update asked again is the fresh one.
    for fire in 1..=polls {
        let (mut ws, _, _) = setup(case);
        let mut asked = 0;
        let cut = ws.apply_within(root, ego, &act, &mut || {
            asked += 1;
            asked >= fire
        });
        assert!(cut.is_none(), "stopped at question {fire} of {polls}");
        assert_eq!(asked, fire, "nothing is asked once it said stop");
        assert_eq!(ws.stats().updates, 0, "an abandoned update is not an update");
        let again = ws.apply(root, ego, &act).unwrap();
        assert_eq!(ws.stats().transition_hits, 0, "fire {fire}: the abandoned update was cached");
        assert_eq!(ws.state(again.state), fresh.state(done.state), "fire {fire}");
        assert_eq!(again.implicit_revision, done.implicit_revision, "fire {fire}");
        // Its truth too: the extensions the update needs are those of a fresh workspace.
        assert!(truth(&mut ws, case, root) == want_root, "fire {fire}: wrong truth remembered at the root");
        assert!(
            truth(&mut ws, case, again.state) == want_after,
            "fire {fire}: wrong truth remembered after the update"
        );
    }
}

/// The questions at which to stop an operation that asks `polls` times:
/// every one in the slow tier; in the quick tier the first 8, the last 8 and
/// about 32 evenly spaced between them.
fn stop_positions(polls: usize) -> Vec<usize> {
    if cfg!(feature = "slow-tests") || polls <= 48 {
        return (1..=polls).collect();
    }
    let step = polls.div_ceil(32);
    let mut at: Vec<usize> = (1..=8).chain((9..polls - 8).step_by(step)).chain(polls - 7..=polls).collect();
    at.dedup();
    at
}

#[test]
fn a_stopped_candidate_list_is_not_remembered() {
    let case = 10;
    let (mut fresh, root, ego) = setup(case);
    let asked_of = others(&fresh, ego);
    let mut polls = 0;
    let want = fresh
        .candidates_within(root, ego, ActionTypes::ALL, &asked_of, &mut || {
            polls += 1;
            false
        })
        .unwrap();
    assert!(polls > 1, "one candidate list asked {polls} times");
    assert!(want.iter().any(|a| matches!(a, Act::Explain(_))), "the robot has explanations to consider");
    let want_truth = {
        let (mut ws, _, _) = setup(case);
        truth(&mut ws, case, root)
    };
    for fire in stop_positions(polls) {
        let (mut ws, _, _) = setup(case);
        let mut asked = 0;
        let cut = ws.candidates_within(root, ego, ActionTypes::ALL, &asked_of, &mut || {
            asked += 1;
            asked >= fire
        });
        assert!(cut.is_none(), "stopped at question {fire} of {polls}");
        assert!(truth(&mut ws, case, root) == want_truth, "fire {fire}: wrong truth remembered");
        assert_eq!(ws.candidates(root, ego, ActionTypes::ALL, &asked_of), want, "fire {fire}");
    }
}

#[test]
fn a_search_stopped_after_k_questions_leaves_a_workspace_that_searches_as_a_fresh_one() {
    let case = 10;
    let iterations = 12;
    let (mut ws, root, ego) = setup(case);
    let mut calls = 0u32;
    let full = search(&mut ws, root, ego, iterations, &mut |_| {
        calls += 1;
        false
    });
    assert_eq!((full.iterations, full.stop), (iterations, StopReason::Iterations));
    let want = outcome(&ws, &full);
    assert!(!want.1.is_empty(), "the search has root actions");
    let want_truth = truth(&mut ws, case, root);
    // More questions than the iterations' own checks: the stop is asked inside them.
    assert!(calls > 4 * iterations, "{calls} questions in {iterations} iterations");
    for k in (2..calls).step_by((calls as usize / 60).max(1)) {
        let (mut ws, _, _) = setup(case);
        let mut n = 0u32;
        let r = search(&mut ws, root, ego, iterations, &mut |_| {
            n += 1;
            n >= k
        });
        assert_eq!(r.stop, StopReason::Deadline, "k = {k}");
        assert!(r.iterations < iterations, "k = {k}: {} iterations", r.iterations);
        assert_eq!(r.tree.nodes[0].visits, r.iterations, "k = {k}: an interrupted iteration backs nothing up");
        // What it searched is the first iterations of the search: the
        // interrupted one counted as nothing (not as an action that fails).
        let (mut short_ws, _, _) = setup(case);
        let short = search(&mut short_ws, root, ego, r.iterations, &mut |_| false);
        assert_eq!(outcome(&ws, &r).1, outcome(&short_ws, &short).1, "k = {k}");
        assert!(truth(&mut ws, case, root) == want_truth, "k = {k}: wrong truth remembered");
        // The same search again, never stopped: what the first left behind is
        // what a fresh workspace computes.
        let again = search(&mut ws, root, ego, iterations, &mut |_| false);
        assert!(outcome(&ws, &again) == want, "k = {k}: the stopped search left something wrong behind");
    }
}

#[test]
fn a_full_workspace_stops_the_search_which_decides_with_what_it_searched() {
    let case = 8;
    let iterations = 40;
    // How much a whole search stores.
    let (mut ws, root, ego) = setup(case);
    assert_eq!(ws.max_stored, DEFAULT_MAX_STORED);
    let start = ws.stored();
    let full = search(&mut ws, root, ego, iterations, &mut |_| false);
    assert_eq!(full.stop, StopReason::Iterations);
    let grown = ws.stored() - start;
    assert!(grown > 0, "a search stores states, models and truth");
    // Half of that allowed: the search stops at the limit.
    let (mut ws, _, _) = setup(case);
    ws.max_stored = start + grown / 2;
    let r = search(&mut ws, root, ego, iterations, &mut |_| false);
    assert_eq!(r.stop, StopReason::StorageLimit);
    assert!(r.iterations > 0 && r.iterations < iterations, "{} iterations", r.iterations);
    assert!(ws.stored() >= ws.max_stored, "it stopped because the workspace was full");
    assert_eq!(r.tree.nodes[0].visits, r.iterations);
    // What it searched is what the same search with that many iterations searched.
    let (mut short_ws, _, _) = setup(case);
    let short = search(&mut short_ws, root, ego, r.iterations, &mut |_| false);
    let scores = |ws: &Workspace, r: &SearchResult| outcome(ws, r).1;
    assert_eq!(scores(&ws, &r), scores(&short_ws, &short));
    // A full workspace: the next search stops at once and waits.
    let next = search(&mut ws, root, ego, iterations, &mut |_| false);
    assert_eq!((next.stop, next.iterations, next.choice), (StopReason::StorageLimit, 0, None));
}

/// A run of EPike agents on [`private_case`] with `limit` estimated bytes, or the default.
fn run(case: usize, limit: Option<usize>) -> (RunRecord, usize) {
    let options = RunOptions { iterations: 30, seed: 3, max_steps: 12, keep_tree: KeptTrees::None, patience: None };
    let mut sim = Simulation::new(private_case(case), &[AgentKind::Epike, AgentKind::Epike], options).unwrap();
    let start = sim.workspace().stored();
    if let Some(l) = limit {
        sim.workspace_mut().max_stored = start + l;
    }
    sim.run(&mut |_| false).expect("the run completes");
    (sim.record().clone(), sim.workspace().stored().saturating_sub(start))
}

#[test]
fn a_run_whose_workspace_fills_up_is_compacted_and_goes_on_to_its_end() {
    let case = 8;
    let (whole, grown) = run(case, None);
    assert!(whole.decisions.iter().all(|d| d.stop != Some(StopReason::StorageLimit)));
    let searched: Vec<usize> = (0..whole.decisions.len()).filter(|&i| whole.decisions[i].stop.is_some()).collect();
    assert!(searched.len() >= 2, "a run with several searches: {searched:?}");
    let (limited, _) = run(case, Some(grown / 3));
    let first = limited.decisions.iter().position(|d| d.stop == Some(StopReason::StorageLimit));
    let first = first.expect("some search met the limit");
    // Up to the limit the run is the same run; then the workspace is compacted
    // before the next decision, which finds room again, and the run ends as
    // runs end (its outcome recorded).
    assert_eq!(limited.decisions[..first], whole.decisions[..first]);
    assert!(limited.steps.len() <= 12 && !limited.transcript.is_empty());
    let later = limited.decisions[first + 1..].iter().filter(|d| d.stop.is_some());
    assert!(later.clone().count() > 0, "a search after the limit");
    assert!(later.clone().all(|d| d.iterations > 0), "every later search found room: {:?}", limited.decisions);
    let json = serde_json::to_value(&limited).unwrap();
    assert_eq!(json["decisions"][first]["stop"], "storage_limit");
}

/// The record of a run of `team` on `case`, compacting the workspace before every step or never.
fn stepped(case: Case, team: &[AgentKind], seed: u64, compact: bool) -> RunRecord {
    let options = RunOptions { iterations: 200, seed, max_steps: 12, ..RunOptions::default() };
    let mut sim = Simulation::new(case, team, options).unwrap();
    loop {
        if compact {
            assert!(sim.compact(), "no trace is kept, so the workspace compacts");
            // Only the states of the steps so far are left.
            let held = sim.history().len() * (sim.agents().len() + 1);
            assert!(sim.workspace().stats().states <= held, "{} states left", sim.workspace().stats().states);
        }
        if !sim.step(&mut |_| false).expect("the run goes on") {
            break;
        }
    }
    sim.record().clone()
}

#[test]
fn compacting_before_every_step_changes_no_record() {
    let index_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/index.json");
    let mut compared = 0;
    for entry in &CaseIndex::read(&index_path).unwrap().cases {
        let id = &entry.id;
        let load = || runs::registered(id);
        let n = load().language.agents().len();
        for kind in [AgentKind::Epike, AgentKind::Pike] {
            let team = vec![kind; n];
            for seed in 0..2 {
                let plain = stepped(load(), &team, seed, false);
                let compacted = stepped(load(), &team, seed, true);
                assert_eq!(plain, compacted, "{id} {kind:?} seed {seed}");
                compared += 1;
            }
        }
    }
    for n in [4, 6] {
        for seed in 0..2 {
            let team = [AgentKind::Epike, AgentKind::Epike];
            let plain = stepped(private_case(n), &team, seed, false);
            assert_eq!(plain, stepped(private_case(n), &team, seed, true), "{n} private constraints, seed {seed}");
            compared += 1;
        }
    }
    assert!(compared >= 40, "every registry case compared: {compared}");
}

#[test]
fn a_run_that_keeps_every_tree_lets_them_go_when_they_fill_the_storage() {
    let options = RunOptions { iterations: 30, seed: 3, max_steps: 12, ..RunOptions::default() };
    let team = [AgentKind::Epike, AgentKind::Epike];
    let plain = Simulation::new(private_case(8), &team, options).unwrap();
    let start = plain.workspace().stored();
    let mut sim = Simulation::new(private_case(8), &team, options).unwrap();
    sim.keep_trees(KeptTrees::All);
    // Room for a tenth of what the first decision's tree holds, beyond twice the start.
    sim.workspace_mut().max_stored = 2 * (start + 30_000);
    sim.run(&mut |_| false).expect("the run completes");
    assert!(sim.trees_let_go());
    assert!((0..sim.record().decisions.len()).all(|i| sim.tree(i).is_none()));
    assert!(!sim.record().transcript.is_empty());
}
