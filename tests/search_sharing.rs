//! The search wastes no visits and keeps its deadline (`docs/algorithm.md`,
//! "Search Tree, Tree Policy, Back Up"): an action of a decision node whose
//! subjective state is the objective state has one split node for both
//! views, and two otherwise; a search whose stop fires runs no further
//! iteration, and its tree stays whole; with `skip_settled` the tree policy
//! never descends into a node that can change nothing.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::search::{Goal, Mcts, MctsConfig, NodeKind, SearchResult, StateId, StopReason, Tree, View, Workspace};
use rand::rngs::StdRng;
use rand::SeedableRng;
mod runs;
use runs::search_root as setup;

fn config(ego: epike::logic::AgentId, iterations: u32) -> MctsConfig {
    let mut c = MctsConfig::epike(Goal::SearchAction, ego);
    c.iterations = iterations;
    c
}

/// The acting agent's most plausible worlds at a decision node's state, as a state.
fn subjective_state(ws: &mut Workspace, state: StateId, agent: usize) -> StateId {
    let st = ws.state(state);
    let order = st.model().order();
    let mine = order.min(agent, order.cc(agent, st.designated()[0]));
    ws.repoint(state, mine)
}

/// Every edge of every decision node: (edge shared?, views coincide?).
fn edges(ws: &mut Workspace, tree: &Tree) -> Vec<(bool, bool)> {
    let mut out = Vec::new();
    for (i, n) in tree.nodes.iter().enumerate() {
        if n.kind != NodeKind::Decision {
            continue;
        }
        let agent = n.agent.unwrap().index();
        let same = subjective_state(ws, n.state, agent) == n.state;
        for e in &tree.actions(i) {
            let shared = e.subjective == e.objective;
            let (s, o) = (&tree.nodes[e.subjective], &tree.nodes[e.objective]);
            if shared {
                assert_eq!(s.view, Some(View::Both));
            } else {
                assert_eq!((s.view, o.view), (Some(View::Subjective), Some(View::Objective)));
            }
            out.push((shared, same));
        }
    }
    out
}

#[test]
fn one_split_node_when_the_views_are_the_same_state_and_two_otherwise() {
    let mut both = 0;
    let mut two = 0;
    for id in ["breakfast/case2_container_first", "breakfast/case1"] {
        let (mut ws, root, ego) = setup(id);
        let result = Mcts::new(&mut ws, config(ego, 400), root, StdRng::seed_from_u64(1)).run(&mut |_| false);
        for (shared, same) in edges(&mut ws, &result.tree) {
            assert_eq!(shared, same, "{id}: one split node exactly when the two views are the same state");
            if shared {
                both += 1;
            } else {
                two += 1;
            }
        }
        // A shared split is one child of its decision node, drawn once.
        for (i, n) in result.tree.nodes.iter().enumerate() {
            let children = result.tree.children_of(i);
            let distinct: std::collections::BTreeSet<_> = children.iter().collect();
            assert_eq!(distinct.len(), children.len(), "{id}: node {i} lists a child twice");
            let splits =
                result.tree.actions(i).iter().map(|e| if e.subjective == e.objective { 1 } else { 2 }).sum::<usize>();
            assert_eq!(children.len(), n.children.len() + splits);
        }
    }
    assert!(both > 0, "some edge below the root has the same state in both views");
    assert!(two > 0, "some edge below the root has two different views");
}

/// A search whose stop answers true from its `fire`-th call on (the initial
/// `stop(0)` is call 1), with the arguments it was given.
fn stopped_search(fire: usize, iterations: u32) -> (SearchResult, Vec<u32>, Workspace) {
    let (mut ws, root, ego) = setup("breakfast/case1_container_first");
    let mut calls = Vec::new();
    let result = Mcts::new(&mut ws, config(ego, iterations), root, StdRng::seed_from_u64(5)).run(&mut |i| {
        calls.push(i);
        calls.len() >= fire
    });
    (result, calls, ws)
}

/// The tree is whole: every edge and child exists, below its parent; every
/// expanded action of a node points at split nodes built for it; the root's
/// visits account for every iteration run.
fn assert_whole(r: &SearchResult) {
    let t = &r.tree;
    for (i, n) in t.nodes.iter().enumerate() {
        for c in t.children_of(i) {
            assert!(c < t.nodes.len() && t.nodes[c].parent == Some(i), "child {c} of {i}");
        }
        // Each candidate of a node is in one slot: expanded or pending, not both.
        let mut slots: Vec<u32> = t.action_slots(i).iter().chain(t.pending_slots(i)).map(|e| e.candidate).collect();
        let listed = slots.len();
        slots.sort_unstable();
        slots.dedup();
        assert_eq!(slots.len(), listed, "node {i} lists a candidate in two slots");
        assert_eq!((t.actions(i).len(), t.pending(i).len()), (n.actions as usize, n.pending as usize));
        for e in &t.actions(i) {
            for s in [e.subjective, e.objective] {
                assert_eq!((t.nodes[s].kind, t.nodes[s].act.as_ref()), (NodeKind::Split, Some(&e.act)));
            }
        }
        if n.kind == NodeKind::Split && !n.terminal {
            assert!(!n.children.is_empty(), "a split that is not terminal has its predict children");
        }
        if let Some(p) = n.parent {
            assert!(t.children_of(p).contains(&i), "node {i} hangs below {p}, which does not list it");
        }
    }
    let root = &t.nodes[0];
    assert_eq!(root.visits, r.iterations, "every iteration run is backed up once, no more");
    assert_eq!(r.root_actions.iter().map(|a| a.2).sum::<u32>() as usize + r.root_actions.len(), r.iterations as usize);
    if let Some(choice) = &r.choice {
        assert!(r.root_actions.iter().any(|a| &a.0 == choice), "the choice is a root action");
    }
}

#[test]
fn a_stop_at_iteration_k_runs_no_more_than_k_iterations() {
    for k in [1, 2, 5, 17, 40] {
        let (mut ws, root, ego) = setup("breakfast/case1_container_first");
        let r = Mcts::new(&mut ws, config(ego, 1000), root, StdRng::seed_from_u64(2)).run(&mut |i| i >= k);
        assert_eq!(r.stop, StopReason::Deadline, "k = {k}");
        assert!(r.iterations <= k, "k = {k}: {} iterations", r.iterations);
        assert_whole(&r);
        assert!(r.choice.is_some() || k < 5, "k = {k}: after a few iterations the search has something to do");
    }
}

#[test]
fn a_stop_inside_an_iteration_ends_the_search_there_and_leaves_the_tree_whole() {
    // The first call after stop(0) is inside the first iteration (before its expansion).
    let (r, calls, _) = stopped_search(2, 1000);
    assert_eq!((r.iterations, r.stop, calls.len()), (0, StopReason::Deadline, 2));
    assert_eq!(calls[1], 1, "inside the first iteration stop is told 1, never 0 again");
    assert!(r.choice.is_none() && r.root_actions.is_empty());
    // A search that never stops asks more often than once per iteration.
    let (full, calls, _) = stopped_search(usize::MAX, 60);
    assert_eq!(full.iterations, 60);
    assert!(calls.len() > 2 * 60, "asked {} times in 60 iterations", calls.len());
    assert!(calls[1..].iter().all(|&i| (1..=60).contains(&i)));
    // A stop at every call in between: no more iterations than stop had seen
    // completed, the tree whole, the same search for the same answers.
    for fire in (3..calls.len()).step_by(7) {
        let (r, seen, ws) = stopped_search(fire, 60);
        assert_eq!(r.stop, StopReason::Deadline);
        assert!(r.iterations <= *seen.last().unwrap(), "fire {fire}: {} iterations", r.iterations);
        assert_whole(&r);
        for n in r.tree.nodes.iter().filter(|n| n.kind == NodeKind::Split && !n.terminal) {
            assert_eq!(n.children.len(), ws.state(n.state).designated().len(), "fire {fire}: a split built in part");
        }
        let (again, _, _) = stopped_search(fire, 60);
        assert_eq!(format!("{:?}", r.tree.nodes), format!("{:?}", again.tree.nodes), "fire {fire}");
        assert_eq!(r.choice, again.choice);
    }
}

#[test]
fn with_skip_settled_no_visit_goes_into_a_node_that_can_change_nothing() {
    let (mut ws, root, ego) = setup("breakfast/case2_container_first");
    let plain = Mcts::new(&mut ws, config(ego, 1500), root, StdRng::seed_from_u64(3)).run(&mut |_| false);
    let visited_terminals =
        |t: &Tree| t.nodes.iter().filter(|n| n.kind == NodeKind::Predict && n.terminal && n.visits > 0).count();
    assert!(visited_terminals(&plain.tree) > 0, "the paper's UCB1 descends into terminal predict nodes");
    let mut c = config(ego, 1500);
    c.skip_settled = true;
    let r = Mcts::new(&mut ws, c, root, StdRng::seed_from_u64(3)).run(&mut |_| false);
    assert_eq!(visited_terminals(&r.tree), 0);
    for (i, n) in r.tree.nodes.iter().enumerate() {
        if n.kind == NodeKind::Decision && n.ready && n.pending == 0 && n.actions == 1 {
            // A decision node that can only wait is visited once, to expand its noop.
            assert!(n.visits <= 1 || r.tree.actions(i)[0].act != epike::search::Act::Noop, "{n:?}");
        }
    }
    assert!(r.choice.is_some());
    assert_whole(&r);
}

#[test]
fn the_pictures_draw_a_shared_split_once_as_an_edge_that_is_both() {
    let (mut ws, root, ego) = setup("breakfast/case2_container_first");
    let r = Mcts::new(&mut ws, config(ego, 300), root, StdRng::seed_from_u64(4)).run(&mut |_| false);
    let nodes = r.tree.view(&ws.language, 100_000, 1);
    let both: Vec<_> = nodes.iter().filter(|n| n.view == Some(View::Both)).collect();
    assert!(!both.is_empty(), "the picture has edges that are both");
    for n in &both {
        let parents = nodes.iter().filter(|p| p.children.contains(&n.id)).count();
        assert_eq!(parents, 1, "node {} is drawn once", n.id);
        assert_eq!(n.perspective.last(), n.agent.as_ref(), "an edge that is both is the acting agent's view");
    }
    let dot = epike::search::tree_dot(&nodes);
    assert_eq!(dot.matches("color=\"black:white:black\"").count(), both.len(), "{dot}");
    let json = serde_json::to_value(both[0]).unwrap();
    assert_eq!(json["view"], serde_json::json!("both"));
}
