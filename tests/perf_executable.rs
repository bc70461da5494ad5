//! The two ways of finding the time points an agent may execute give the
//! same time points (`docs/algorithm.md`, "Performance Optimization — the
//! workspace"): [`ExecutablePath::Batched`] — one pass over the state, each
//! distinct KB asked directly, cached answers first, a time point dropped at
//! its first "no" — and [`ExecutablePath::PerTimePoint`] — the formulas
//! `entailed(e)` and `B_a sat(e)` evaluated per time point — on every state
//! a breadth-first walk of executions, questions' answers aside, reaches
//! from the search roots of hand-written cases and random tasks, for every
//! agent, whichever path asks first; and both agree with
//! [`Workspace::executable`].

use epike::cases::{Case, RandomTask};
use epike::logic::{AgentId, ConstraintId, ConstraintKind, Expr, TimePointId};
use epike::search::{Act, ExecutablePath, StateId, Workspace};
use std::collections::HashSet;

mod runs;
use runs::{registered, search_root_of};

/// Every time point `a` owns, with its query constraint `e`.
fn points_of(ws: &mut Workspace, a: AgentId) -> Vec<(TimePointId, ConstraintId)> {
    let n = ws.language.vocabulary().time_points().len();
    let mut out = Vec::new();
    for i in 0..n {
        let e = TimePointId::new(i as u32);
        if ws.library.owner(e) == a {
            let c = ws.language.intern(&Expr::Time(e), ConstraintKind::Query).unwrap();
            out.push((e, c));
        }
    }
    out
}

/// Walks up to `limit` states from the case's search root, executing what
/// the batched path allows (and noop), and compares the paths at each;
/// returns how many states had some executable time point, and how many
/// time points were excluded by some path.
fn paths_agree(what: &str, case: Case, limit: usize) -> (usize, usize) {
    let (mut ws, root, _) = search_root_of(case);
    let agents: Vec<AgentId> = ws.language.agent_ids().collect();
    let mut seen: HashSet<StateId> = HashSet::from([root]);
    let mut queue = vec![root];
    let (mut with_some, mut excluded) = (0, 0);
    let mut k = 0;
    while k < queue.len() && k < limit {
        let s = queue[k];
        k += 1;
        let mut any = false;
        for (j, &a) in agents.iter().enumerate() {
            let points = points_of(&mut ws, a);
            let order = if (k + j) % 2 == 0 {
                [ExecutablePath::Batched, ExecutablePath::PerTimePoint]
            } else {
                [ExecutablePath::PerTimePoint, ExecutablePath::Batched]
            };
            let first = ws.executable_among(s, a, &points, order[0]);
            let second = ws.executable_among(s, a, &points, order[1]);
            assert_eq!(first, second, "{what}: state {s:?}, agent {a:?}: {:?} and {:?} disagree", order[0], order[1]);
            let wired: Vec<TimePointId> = ws.executable(s, a).to_vec();
            assert_eq!(first, wired, "{what}: state {s:?}, agent {a:?}: Workspace::executable differs");
            excluded += points.len() - first.len();
            any |= !first.is_empty();
            for act in first.iter().map(|&e| Act::Execute(e)).chain([Act::Noop]) {
                if let Ok(t) = ws.apply(s, a, &act) {
                    if seen.insert(t.state) {
                        queue.push(t.state);
                    }
                }
            }
        }
        with_some += usize::from(any);
    }
    (with_some, excluded)
}

#[test]
fn both_paths_find_the_same_time_points_on_hand_written_cases() {
    let (mut with_some, mut excluded) = (0, 0);
    for id in
        ["breakfast/case1", "breakfast/case1_distrust", "breakfast/case3", "sar/three_rooms", "word_puzzle/hat_or_cap"]
    {
        let (w, x) = paths_agree(id, registered(id), 60);
        with_some += w;
        excluded += x;
    }
    // The walks must exercise both answers: some time point executable, some not.
    assert!(with_some > 0 && excluded > 0, "the walks met no choice ({with_some} states, {excluded} excluded)");
}

#[test]
fn both_paths_find_the_same_time_points_on_random_tasks() {
    for id in ["random/v8-d3-o14-c8-diff1-s1", "random/v8-d2-o14-c8-diff2-s0", "random/v6-d2-o10-c6-diff3-s1"] {
        let case = RandomTask::from_id(id).and_then(|t| t.load()).unwrap_or_else(|e| panic!("{id}: {}", e.report()));
        let (with_some, excluded) = paths_agree(id, case, 150);
        assert!(
            with_some > 0 && excluded > 0,
            "{id}: the walk met no choice ({with_some} states, {excluded} excluded)"
        );
    }
}
