//! Unsatisfiable cores: when the solver refutes a knowledge base under a
//! query's extra literals, the constraints (and, for `suc`, the time points
//! whose `¬guard` it used) are kept, and every larger knowledge base gets
//! the same answer without a call (`docs/algorithm.md`, "The KB query
//! engine"). Search paths mostly add constraints (executions, intents), so a
//! core found for a state settles the query for its successors.

use super::hash::FastMap;
use super::reasoner::Query;
use crate::logic::{ConstraintId, TimePointId};

/// Most cores kept for one query.
pub const CORES_PER_QUERY: usize = 8;

/// One refutation: these members, and (for `suc`) these time points not executed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Core {
    /// KB members used, sorted.
    pub members: Box<[ConstraintId]>,
    /// Time points whose `¬guard(e)` was used, sorted (`suc` only).
    pub unexecuted: Box<[TimePointId]>,
}

impl Core {
    fn within(&self, other: &Core) -> bool {
        subset(&self.members, &other.members) && subset(&self.unexecuted, &other.unexecuted)
    }
}

/// The kept cores, per query (`Query::Consistent` for cores without the extra literals).
#[derive(Default)]
pub(crate) struct Cores {
    by_query: FastMap<Query, Vec<Core>>,
}

/// Is every member of `small` in `big` (both sorted)?
fn subset<T: Ord>(small: &[T], big: &[T]) -> bool {
    if small.len() > big.len() {
        return false;
    }
    let mut j = 0;
    for c in small {
        while j < big.len() && big[j] < *c {
            j += 1;
        }
        if j == big.len() || big[j] != *c {
            return false;
        }
        j += 1;
    }
    true
}

impl Cores {
    /// Does a kept core of `query` lie inside the knowledge base `kb` (sorted),
    /// with its time points among `unexecuted` (sorted; `suc` only)?
    pub fn settles(&self, query: Query, kb: &[ConstraintId], unexecuted: &[TimePointId]) -> bool {
        self.by_query.get(&query).is_some_and(|cores| {
            cores.iter().any(|core| subset(&core.members, kb) && subset(&core.unexecuted, unexecuted))
        })
    }

    /// Keep `core` for `query`; the oldest goes when there are too many.
    pub fn keep(&mut self, query: Query, core: Core) {
        let list = self.by_query.entry(query).or_default();
        if list.iter().any(|k| k.within(&core)) {
            return;
        }
        list.retain(|k| !core.within(k));
        if list.len() >= CORES_PER_QUERY {
            list.remove(0);
        }
        list.push(core);
    }
}
