//! The two ways of finding the intent constraints an agent may announce give
//! the same constraints (`docs/algorithm.md`, "Performance Optimization — the
//! workspace"): [`IntentPath::Probed`] — a value is settled only if the KB of
//! one of the agent's most plausible worlds entails it, and only then is the
//! belief `B_a ⋀_j B_j entailed(v = d)` evaluated — and
//! [`IntentPath::Evaluated`] — the belief evaluated for every value — on
//! every state a breadth-first walk of executions and intent announcements
//! reaches from the search roots of hand-written cases and random tasks, for
//! every agent, whichever path asks first.

use epike::cases::{Case, RandomTask};
use epike::logic::AgentId;
use epike::search::{Act, IntentPath, StateId, Workspace};
use std::collections::HashSet;

mod runs;
use runs::{registered, search_root_of};

/// Every value of every variable that has an intent constraint: what an
/// agent could announce if nothing were settled.
fn all_intents(ws: &Workspace) -> usize {
    ws.language.vocabulary().variables().iter().map(|v| v.values.len()).sum()
}

/// Walks up to `limit` states from the case's search root, executing what
/// each agent may execute and announcing its first intent, and compares the
/// paths at each; returns how many (state, agent) pairs had some value
/// settled, and how many had some value to announce.
fn paths_agree(what: &str, case: Case, limit: usize) -> (usize, usize) {
    let (mut ws, root, _) = search_root_of(case);
    let agents: Vec<AgentId> = ws.language.agent_ids().collect();
    let every = all_intents(&ws);
    let mut seen: HashSet<StateId> = HashSet::from([root]);
    let mut queue = vec![root];
    let (mut with_settled, mut with_some) = (0, 0);
    let mut k = 0;
    while k < queue.len() && k < limit {
        let s = queue[k];
        k += 1;
        for (j, &a) in agents.iter().enumerate() {
            let order = if (k + j) % 2 == 0 {
                [IntentPath::Probed, IntentPath::Evaluated]
            } else {
                [IntentPath::Evaluated, IntentPath::Probed]
            };
            let first = ws.announceable_intents(s, a, order[0]);
            let second = ws.announceable_intents(s, a, order[1]);
            assert_eq!(first, second, "{what}: state {s:?}, agent {a:?}: {:?} and {:?} disagree", order[0], order[1]);
            with_settled += usize::from(first.len() < every);
            with_some += usize::from(!first.is_empty());
            let executable: Vec<Act> = ws.executable(s, a).iter().map(|&e| Act::Execute(e)).collect();
            for act in executable.into_iter().chain(first.first().map(|&c| Act::Intent(c))) {
                if let Ok(t) = ws.apply(s, a, &act) {
                    if seen.insert(t.state) {
                        queue.push(t.state);
                    }
                }
            }
        }
    }
    (with_settled, with_some)
}

#[test]
fn both_paths_find_the_same_intents_on_hand_written_cases() {
    let (mut with_settled, mut with_some) = (0, 0);
    for id in ["breakfast/case1", "breakfast/case3", "sar/three_rooms", "word_puzzle/hat_or_cap"] {
        let (s, w) = paths_agree(id, registered(id), 40);
        with_settled += s;
        with_some += w;
    }
    // The walks must exercise both answers: some value settled, some not.
    assert!(with_settled > 0 && with_some > 0, "the walks met no choice ({with_settled} settled, {with_some} open)");
}

#[test]
fn both_paths_find_the_same_intents_on_random_tasks() {
    for id in ["random/v8-d3-o14-c8-diff1-s1", "random/v8-d2-o14-c8-diff2-s0", "random/v6-d2-o10-c6-diff3-s1"] {
        let case = RandomTask::from_id(id).and_then(|t| t.load()).unwrap_or_else(|e| panic!("{id}: {}", e.report()));
        let (with_settled, with_some) = paths_agree(id, case, 80);
        assert!(
            with_settled > 0 && with_some > 0,
            "{id}: the walk met no choice ({with_settled} settled, {with_some} open)"
        );
    }
}
