//! The back-up's definition holds on every node of a finished search
//! (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up"): a node's score
//! is the function of its children's current scores that the paper's back-up
//! computes — split: the minimum over its predict children times the
//! action's penalty; root: the best subjective score; decision node: the
//! expected utility `E_a` over its best actions, with `P_a(noop)`; predict:
//! the rollout until every decision child has an action, then
//! `(1 − Π P(noop)) · Σ E / Σ (1 − P(noop))`. The search computes it
//! incrementally (a back-up stops recomputing once nothing changes); this
//! test recomputes it from scratch, with its own code, on every node.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::search::{Act, ActKind, Goal, Mcts, MctsConfig, NodeKind, Tree};
use rand::rngs::StdRng;
use rand::SeedableRng;
mod runs;
use runs::search_root;

const EPS: f64 = 1e-9;

/// `E_a` and `P_a(noop)` of a decision node, from its children's scores.
fn expectation(tree: &Tree, i: usize) -> (f64, f64) {
    let views: Vec<(f64, f64, bool, bool)> = tree
        .actions(i)
        .iter()
        .map(|e| {
            let noop = e.act == Act::Noop;
            let oc = if noop { 0.0 } else { tree.nodes[e.objective].score };
            (tree.nodes[e.subjective].score, oc, noop, e.act.kind() == ActKind::Execution)
        })
        .collect();
    let max = views.iter().map(|v| v.0).fold(0.0, f64::max);
    if max <= EPS {
        return (0.0, 1.0);
    }
    let perfect = views.iter().any(|v| v.3 && v.0 >= 1.0 - EPS);
    let best: Vec<&(f64, f64, bool, bool)> = views.iter().filter(|v| v.0 >= max - EPS && !(perfect && v.2)).collect();
    let total: f64 = best.iter().map(|v| v.0).sum();
    let e = best.iter().map(|v| v.0 / total * v.1).sum();
    let p_noop = best.iter().filter(|v| v.2).map(|v| v.0 / total).sum();
    (e, p_noop)
}

/// The score the back-up's definition gives node `i` (and `P(noop)` for a decision node).
fn defined(tree: &Tree, i: usize) -> (f64, Option<f64>) {
    let n = &tree.nodes[i];
    if n.terminal {
        return (n.score, None);
    }
    match n.kind {
        NodeKind::Split => {
            let min = n.children.iter().map(|c| tree.nodes[c].score).fold(f64::INFINITY, f64::min);
            (if min.is_finite() { min * n.penalty } else { 0.0 }, None)
        }
        NodeKind::RootDecision => {
            (tree.actions(i).iter().map(|e| tree.nodes[e.subjective].score).fold(0.0, f64::max), None)
        }
        NodeKind::Decision => {
            let (e, p) = expectation(tree, i);
            (e, Some(p))
        }
        NodeKind::Predict => {
            let ready = !n.children.is_empty() && n.children.iter().all(|c| tree.nodes[c].actions > 0);
            if !ready {
                return (n.rollout, None);
            }
            let (mut all_wait, mut act_sum, mut e_sum) = (1.0, 0.0, 0.0);
            for c in n.children.iter() {
                let d = &tree.nodes[c];
                all_wait *= d.p_noop;
                act_sum += 1.0 - d.p_noop;
                e_sum += d.score;
            }
            let s = if act_sum <= EPS { 0.0 } else { (1.0 - all_wait) * e_sum / act_sum };
            (s.clamp(0.0, 1.0), None)
        }
    }
}

/// Check every node of a search on `id`; returns how many nodes were checked.
fn check(id: &str, iterations: u32, seed: u64) -> usize {
    let (mut ws, root, ego) = search_root(id);
    let mut config = MctsConfig::epike(Goal::SearchAction, ego);
    config.iterations = iterations;
    let tree = Mcts::new(&mut ws, config, root, StdRng::seed_from_u64(seed)).run(&mut |_| false).tree;
    let mut visited = 0;
    for (i, n) in tree.nodes.iter().enumerate() {
        if n.visits == 0 {
            continue; // created, scored at creation, never backed up through
        }
        visited += 1;
        let (score, p_noop) = defined(&tree, i);
        assert_eq!(
            n.score.to_bits(),
            score.to_bits(),
            "{id} seed {seed}: node {i} ({:?}) score {} but its children give {score}",
            n.kind,
            n.score
        );
        if let Some(p) = p_noop {
            assert_eq!(
                n.p_noop.to_bits(),
                p.to_bits(),
                "{id} seed {seed}: node {i} P(noop) {} but its children give {p}",
                n.p_noop
            );
        }
    }
    visited
}

#[test]
fn every_visited_node_holds_the_score_its_children_define() {
    let mut checked = 0;
    for id in
        ["breakfast/case1", "breakfast/case2_container_first", "breakfast/case1_distrust", "word_puzzle/settled_word"]
    {
        for seed in 0..3 {
            checked += check(id, 600, seed);
        }
    }
    assert!(checked > 1000, "only {checked} nodes were checked");
}
