//! The tree policy is UCB1 (`docs/algorithm.md`, "Search Tree, Tree Policy,
//! Back Up"), checked from outside the search: a search of `k + 1`
//! iterations repeats the `k` of a search with the same seed and adds one
//! descent, whose path is the nodes that gained a visit. Each step of that
//! path between nodes the `k`-iteration tree already has must be the choice
//! UCB1 makes on that tree, computed here from the tree's scores and visits
//! alone:
//! - at a root or decision node, the action with the highest
//!   `score(subjective) + c·sqrt(ln N / n)`, `n` the visits of both views
//!   (once when they are one node), the first of equals, then its less
//!   visited view (the subjective one on a tie);
//! - at a split, the predict child with the highest UCB1 of its negated
//!   score (the worst case first); at a predict node, the decision child
//!   with the highest UCB1 of its score.
//!
//! An unvisited child's UCB1 is +∞.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::search::{ln, Goal, Mcts, MctsConfig, NodeId, NodeKind, SearchResult, StateId, Tree, Workspace};
use rand::rngs::StdRng;
use rand::SeedableRng;
mod runs;
use runs::search_root as setup;

/// UCB1 of a child with `visits` visits under a parent with `parent` visits.
fn ucb1(c: f64, exploit: f64, visits: u32, parent: u32) -> f64 {
    if visits == 0 {
        return f64::INFINITY;
    }
    exploit + c * (ln(parent.max(1) as f64) / visits as f64).sqrt()
}

/// The position of the first largest value.
fn first_max(values: impl Iterator<Item = f64>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, v) in values.enumerate() {
        if best.is_none_or(|(_, b)| v > b) {
            best = Some((i, v));
        }
    }
    best.map(|(i, _)| i)
}

/// The child UCB1 chooses at `id` in `tree` (exploration `c`), if it has any.
fn choice(tree: &Tree, id: NodeId, c: f64) -> Option<NodeId> {
    let nodes = &tree.nodes;
    let n = &nodes[id];
    match n.kind {
        NodeKind::RootDecision | NodeKind::Decision => {
            let actions = tree.actions(id);
            let visits = |s: NodeId, o: NodeId| nodes[s].visits + if o == s { 0 } else { nodes[o].visits };
            let at = first_max(
                actions.iter().map(|a| ucb1(c, nodes[a.subjective].score, visits(a.subjective, a.objective), n.visits)),
            )?;
            let (s, o) = (actions[at].subjective, actions[at].objective);
            Some(if nodes[o].visits < nodes[s].visits { o } else { s })
        }
        NodeKind::Split | NodeKind::Predict => {
            let sign = if n.kind == NodeKind::Split { -1.0 } else { 1.0 };
            let children: Vec<NodeId> = n.children.range().collect();
            let at = first_max(children.iter().map(|&k| ucb1(c, sign * nodes[k].score, nodes[k].visits, n.visits)))?;
            Some(children[at])
        }
    }
}

/// The nodes a node's descent may go to next: its actions' views, or its children.
fn next_nodes(tree: &Tree, id: NodeId) -> Vec<NodeId> {
    match tree.nodes[id].kind {
        NodeKind::RootDecision | NodeKind::Decision => {
            tree.actions(id).iter().flat_map(|a| [a.subjective, a.objective]).collect()
        }
        NodeKind::Split | NodeKind::Predict => tree.nodes[id].children.range().collect(),
    }
}

fn search(ws: &mut Workspace, root: StateId, config: &MctsConfig, iterations: u32, seed: u64) -> SearchResult {
    let mut config = config.clone();
    config.iterations = iterations;
    Mcts::new(ws, config, root, StdRng::seed_from_u64(seed)).run(&mut |_| false)
}

/// Check the descent of iteration `k + 1` against UCB1 on the tree of `k`
/// iterations; how many choices it checked.
fn check_iteration(ws: &mut Workspace, root: StateId, config: &MctsConfig, k: u32, seed: u64, case: &str) -> usize {
    let before = search(ws, root, config, k, seed);
    let after = search(ws, root, config, k + 1, seed);
    if before.iterations != k || after.iterations != k + 1 {
        return 0; // the search ended early: no iteration k + 1 to check
    }
    let (old, new) = (&before.tree.nodes, &after.tree.nodes);
    let gained = |i: NodeId| i < old.len() && new[i].visits == old[i].visits + 1;
    assert!(gained(0), "{case} seed {seed}: iteration {} visits the root", k + 1);
    let mut checked = 0;
    let mut at = 0;
    loop {
        let mut next: Vec<NodeId> = next_nodes(&before.tree, at).into_iter().filter(|&i| gained(i)).collect();
        next.dedup();
        match next.as_slice() {
            [] => break,
            [b] => {
                let expected = choice(&before.tree, at, config.exploration);
                assert_eq!(
                    Some(*b),
                    expected,
                    "{case} seed {seed}: iteration {} goes from node {at} ({:?}) to {b}, where UCB1 chooses {expected:?}",
                    k + 1,
                    old[at].kind
                );
                checked += 1;
                at = *b;
            }
            more => panic!("{case} seed {seed}: iteration {} goes from node {at} into {more:?}", k + 1),
        }
    }
    checked
}

/// Iterations `k` checked on every case: the first ones, where the tree grows
/// at every step, and later ones, where most descents only revisit it.
const ITERATIONS: [u32; 14] = [1, 2, 3, 4, 5, 6, 8, 11, 16, 23, 40, 77, 150, 301];

fn check_case(case: &str) {
    let (mut ws, root, ego) = setup(case);
    let mut checked = 0;
    for config in [MctsConfig::epike(Goal::SearchAction, ego), MctsConfig::pike(Goal::SearchAction, ego)] {
        for seed in 0..2 {
            for k in ITERATIONS {
                checked += check_iteration(&mut ws, root, &config, k, seed, case);
            }
        }
    }
    // A check that compared nothing would pass whatever the policy did.
    assert!(checked >= 50, "{case}: only {checked} choices checked");
}

#[test]
fn breakfast_descents_are_ucb1_on_the_tree_so_far() {
    for case in ["breakfast/case1", "breakfast/case2_container_first", "breakfast/case3", "breakfast/wait_trap"] {
        check_case(case);
    }
}

#[test]
fn word_puzzle_descents_are_ucb1_on_the_tree_so_far() {
    for case in ["word_puzzle/clue_wait", "word_puzzle/hat_or_cap"] {
        check_case(case);
    }
}

#[test]
fn search_and_rescue_descents_are_ucb1_on_the_tree_so_far() {
    for case in ["sar/blocked_corridor", "sar/which_room"] {
        check_case(case);
    }
}
