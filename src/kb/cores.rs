//! Unsatisfiable cores: when the solver refutes a knowledge base under a
//! query's extra literals, the constraints (and, for `suc`, the time points
//! whose `¬guard` it used) are kept, and every larger knowledge base gets
//! the same answer without a call once the core is verified (one call, the
//! first time it answers; `docs/algorithm.md`, "The KB query engine"). Search paths mostly add constraints (executions, intents), so a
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
    /// Known to be a refutation: the solver refuted exactly these
    /// assumptions (all of a call's, or one more call under these alone).
    pub verified: bool,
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
    /// The first kept core of `query` that lies inside the knowledge base
    /// `kb` (sorted), with its time points among `unexecuted` (sorted; `suc`
    /// only): its position among the query's cores.
    pub fn find(&self, query: Query, kb: &[ConstraintId], unexecuted: &[TimePointId]) -> Option<usize> {
        self.by_query
            .get(&query)?
            .iter()
            .position(|core| subset(&core.members, kb) && subset(&core.unexecuted, unexecuted))
    }

    /// The core of `query` at position `i` (from [`Cores::find`]).
    pub fn get(&self, query: Query, i: usize) -> &Core {
        &self.by_query[&query][i]
    }

    /// Mark the core of `query` at position `i` a refutation.
    pub fn mark_verified(&mut self, query: Query, i: usize) {
        if let Some(core) = self.by_query.get_mut(&query).and_then(|cores| cores.get_mut(i)) {
            core.verified = true;
        }
    }

    /// Drop the core of `query` at position `i` (found not to be a refutation).
    pub fn remove(&mut self, query: Query, i: usize) {
        if let Some(cores) = self.by_query.get_mut(&query) {
            if i < cores.len() {
                cores.remove(i);
            }
        }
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
