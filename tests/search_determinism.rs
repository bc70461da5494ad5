//! The MCTS is a function of its state, configuration and seed (`docs/algorithm.md`,
//! "Search Tree, Tree Policy, Back Up": a seed makes every run reproducible): the same search twice — in a
//! fresh workspace, or in one whose caches are already warm — gives the same
//! root actions, scores (bit for bit), visits, choice and tree.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::search::{Goal, Mcts, MctsConfig, StateId, StopReason, Workspace};
use rand::rngs::StdRng;
use rand::SeedableRng;
mod runs;
use runs::search_root as setup;

/// Everything a search reports, with scores as bits.
#[derive(Debug, PartialEq, Eq)]
struct Outcome {
    choice: Option<String>,
    root: Vec<(String, u64, u32)>,
    iterations: u32,
    stop: StopReason,
    tree: String,
}

fn search(ws: &mut Workspace, root: StateId, config: MctsConfig, seed: u64) -> Outcome {
    let result = Mcts::new(ws, config, root, StdRng::seed_from_u64(seed)).run(&mut |_| false);
    Outcome {
        choice: result.choice.as_ref().map(|a| a.text(&ws.language)),
        root: result.root_actions.iter().map(|(a, s, v)| (a.text(&ws.language), s.to_bits(), *v)).collect(),
        iterations: result.iterations,
        stop: result.stop,
        tree: format!("{:?}", result.tree.nodes),
    }
}

fn configs(goal: Goal, ego: epike::logic::AgentId, iterations: u32) -> [MctsConfig; 2] {
    let mut e = MctsConfig::epike(goal, ego);
    e.iterations = iterations;
    let mut p = MctsConfig::pike(goal, ego);
    p.iterations = iterations;
    [e, p]
}

/// The tree without its state handles (they number states in the order a workspace met them).
fn without_state_ids(tree: &str) -> String {
    // A state handle prints as `s` and its number (`state: s12`).
    const FIELD: &str = "state: s";
    let mut out = String::new();
    let mut rest = tree;
    while let Some(i) = rest.find(FIELD) {
        out.push_str(&rest[..i + FIELD.len()]);
        rest = rest[i + FIELD.len()..].trim_start_matches(|c: char| c.is_ascii_digit());
    }
    out.push_str(rest);
    out
}

#[test]
fn the_same_search_twice_gives_the_same_root_and_tree() {
    for (id, goal) in [
        ("breakfast/case1", Goal::SearchAction),
        ("breakfast/case1_container_first", Goal::SearchAction),
        ("breakfast/case2_container_first", Goal::SearchAction),
        ("breakfast/case3", Goal::ExplainFailure),
    ] {
        for seed in [0, 7, u64::MAX] {
            let (mut used, used_root, ego) = setup(id);
            for config in configs(goal, ego, 400) {
                let (mut ws, root, _) = setup(id);
                assert_eq!(root, used_root);
                let first = search(&mut ws, root, config.clone(), seed);
                assert!(!first.root.is_empty(), "{id}: the root has actions");
                assert!(first.root.iter().map(|r| r.2).sum::<u32>() > 0, "{id}: the root's actions are visited");
                // A fresh workspace: everything equal, state handles included.
                let (mut ws2, root2, _) = setup(id);
                let fresh = search(&mut ws2, root2, config.clone(), seed);
                assert!(first == fresh, "{id} seed {seed}: a fresh workspace changed the search");
                // The same workspace again, its caches now warm.
                let warm = search(&mut ws, root, config.clone(), seed);
                assert!(first == warm, "{id} seed {seed}: a warm workspace changed the search");
                // A workspace that served other searches first (EPike's, then Pike's): the
                // same search, though its states may have other handles.
                let other = search(&mut used, used_root, config, seed);
                assert_eq!((&first.root, &first.choice), (&other.root, &other.choice), "{id} seed {seed}");
                assert!(first.tree.contains("state: s"), "{id}: the tree names its states");
                assert!(without_state_ids(&first.tree) == without_state_ids(&other.tree), "{id} seed {seed}");
            }
        }
    }
}

#[test]
fn the_search_runs_its_budget_and_explores_every_root_action() {
    // What the determinism above is about: a real search, not an empty one.
    let (mut ws, root, ego) = setup("breakfast/case1_container_first");
    let [config, _] = configs(Goal::SearchAction, ego, 400);
    let out = search(&mut ws, root, config, 3);
    assert_eq!((out.iterations, out.stop), (400, StopReason::Iterations));
    let actions: Vec<&str> = out.root.iter().map(|r| r.0.as_str()).collect();
    for a in ["execute e_mug", "execute e_glass", "noop", "explain in(C1)"] {
        assert!(actions.contains(&a), "{a} is a root action: {actions:?}");
    }
    // Every iteration but the ones that expand a root action goes through one of them.
    assert_eq!(out.root.iter().map(|r| r.2).sum::<u32>() as usize + out.root.len(), 400);
}
