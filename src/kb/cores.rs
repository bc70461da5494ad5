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
pub const CORES_PER_QUERY: usize = 32;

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
    /// [`signature`] of the members and of the time points, kept next to
    /// each other so that most cores not inside a KB are passed over
    /// without reading their members.
    sigs: [u64; 2],
}

/// A 64-bit summary of a set of ids: bit `i % 64` for each id `i`. A set
/// whose summary has a bit another's lacks is not inside it (the converse
/// need not hold, so a subset test still follows a summary that passes).
pub(crate) fn signature(ids: impl IntoIterator<Item = usize>) -> u64 {
    ids.into_iter().fold(0, |m, i| m | 1 << (i % 64))
}

impl Core {
    /// A core of these members and time points (both sorted).
    pub fn new(members: Box<[ConstraintId]>, unexecuted: Box<[TimePointId]>, verified: bool) -> Core {
        let sigs = [signature(members.iter().map(|c| c.index())), signature(unexecuted.iter().map(|e| e.index()))];
        Core { members, unexecuted, verified, sigs }
    }

    fn within(&self, other: &Core) -> bool {
        subset(&self.members, &other.members) && subset(&self.unexecuted, &other.unexecuted)
    }

    /// Does the core lie inside the KB `kb` (sorted, [`signature`] `sigs[0]`)
    /// with its time points among `unexecuted` (sorted, `sigs[1]`)?
    fn inside(&self, kb: &[ConstraintId], unexecuted: &[TimePointId], sigs: [u64; 2]) -> bool {
        self.sigs[0] & !sigs[0] == 0
            && self.sigs[1] & !sigs[1] == 0
            && subset(&self.members, kb)
            && subset(&self.unexecuted, unexecuted)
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
    /// only): its position among the query's cores. `sigs` are the
    /// [`signature`]s of `kb` and of `unexecuted`.
    pub fn find(&self, query: Query, kb: &[ConstraintId], unexecuted: &[TimePointId], sigs: [u64; 2]) -> Option<usize> {
        self.by_query.get(&query)?.iter().position(|core| core.inside(kb, unexecuted, sigs))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(xs: &[u32]) -> Box<[ConstraintId]> {
        xs.iter().map(|&x| ConstraintId::new(x)).collect()
    }

    #[test]
    fn a_core_is_found_exactly_when_its_members_and_time_points_lie_inside() {
        // Ids 64 apart share a signature bit: the subset test, not the summary, decides.
        let mut cores = Cores::default();
        let q = Query::Consistent;
        cores.keep(q, Core::new(ids(&[3, 70]), Box::new([]), true));
        cores.keep(q, Core::new(ids(&[5, 134]), Box::new([TimePointId::new(2)]), false));
        let mut seed = 7u64;
        for _ in 0..2000 {
            let mut kb = Vec::new();
            let mut times = Vec::new();
            for i in [3u32, 5, 6, 67, 70, 134, 198] {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                if seed >> 62 != 0 {
                    kb.push(ConstraintId::new(i));
                }
            }
            for e in [2u32, 66] {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                if seed >> 63 != 0 {
                    times.push(TimePointId::new(e));
                }
            }
            let sigs = [signature(kb.iter().map(|c| c.index())), signature(times.iter().map(|e| e.index()))];
            let want = cores.by_query[&q]
                .iter()
                .position(|core| subset(&core.members, &kb) && subset(&core.unexecuted, &times));
            assert_eq!(cores.find(q, &kb, &times, sigs), want, "kb {kb:?}, time points {times:?}");
        }
    }
}
