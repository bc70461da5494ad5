//! Bisimulation contraction and the canonical form of states (`docs/algorithm.md`,
//! "Dynamic Model of Evolution — updates").
//!
//! Truth at a world depends only on its KB and, for each agent, on which
//! bisimulation classes occur in its plausibility class and at which least
//! rank. Partition refinement computes these colours; worlds of one colour
//! are merged. Colours are numbered by sorting their signatures, so the
//! contracted state is canonical: two states that are bisimilar (with their
//! designated sets) contract to identical states, whatever the order of
//! their worlds.

use super::plausibility::Plausibility;
use super::plausibility_model::PlausibilityModel;
use super::state::State;
use crate::kb::KbId;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

/// The class description of one element for one agent: (colour, dense least rank) pairs.
type ClassSignature = Vec<(u32, u32)>;

/// For each agent, the signature of each of its classes under `colour`
/// (look a world's up by its class: `sigs[a][order.class(a, w)]`).
fn class_signatures(order: &Plausibility, colour: &[u32]) -> Vec<Vec<ClassSignature>> {
    let n = colour.len();
    (0..order.agents())
        .map(|a| {
            // Per class: (colour, least rank) for each colour in it, by colour.
            let mut per_class: Vec<Vec<(u32, u32)>> = vec![Vec::new(); order.class_count(a)];
            for w in 0..n {
                per_class[order.class(a, w) as usize].push((colour[w], order.rank(a, w)));
            }
            per_class
                .into_iter()
                .map(|mut pairs| {
                    pairs.sort_unstable();
                    pairs.dedup_by_key(|p| p.0); // keeps the least rank of each colour
                    let mut ranks: Vec<u32> = pairs.iter().map(|p| p.1).collect();
                    ranks.sort_unstable();
                    ranks.dedup();
                    pairs.iter().map(|&(c, r)| (c, ranks.partition_point(|&x| x < r) as u32)).collect()
                })
                .collect()
        })
        .collect()
}

/// Number signatures by their sorted order.
fn renumber<T: Ord + Clone>(sigs: &[T]) -> (Vec<u32>, usize) {
    let mut sorted: Vec<T> = sigs.to_vec();
    sorted.sort();
    sorted.dedup();
    let ids = sigs.iter().map(|s| sorted.binary_search(s).map_or(0, |i| i as u32)).collect();
    (ids, sorted.len())
}

impl State {
    /// The bisimulation contraction of this state, in canonical form.
    pub fn contracted(&self) -> State {
        let model = self.model();
        let order = model.order();
        let n = model.len();
        let (mut colour, mut count) = renumber(model.kbs());
        loop {
            let classes = class_signatures(order, &colour);
            let sigs: Vec<(u32, Vec<&ClassSignature>)> = (0..n)
                .map(|w| (colour[w], classes.iter().enumerate().map(|(a, c)| &c[order.class(a, w) as usize]).collect()))
                .collect();
            let (next, next_count) = renumber(&sigs);
            colour = next;
            if next_count == count {
                break;
            }
            count = next_count;
        }
        // One world per colour, in colour order: the first member gives KB and name.
        let mut first = vec![usize::MAX; count];
        for w in 0..n {
            if first[colour[w] as usize] == usize::MAX {
                first[colour[w] as usize] = w;
            }
        }
        let kbs: Vec<KbId> = first.iter().map(|&w| model.kb(w)).collect();
        let names: Vec<String> = first.iter().map(|&w| model.name(w).to_string()).collect();
        let classes = class_signatures(order, &colour);
        let mut class = Vec::new();
        let mut rank = Vec::new();
        for (a, sig_a) in classes.iter().enumerate() {
            let reps: Vec<&ClassSignature> = first.iter().map(|&w| &sig_a[order.class(a, w) as usize]).collect();
            let (ids, _) = renumber(&reps);
            class.push(ids);
            rank.push(
                (0..count)
                    .map(|b| reps[b].iter().find(|(c, _)| *c == b as u32).map_or(0, |&(_, r)| r))
                    .collect::<Vec<u32>>(),
            );
        }
        let order = Plausibility::new(model.agents(), count, class, rank)
            .expect("contraction keeps the shape of the plausibility order");
        let model = PlausibilityModel::new(kbs, names, order).expect("contraction keeps a valid model");
        let designated = self.designated().iter().map(|&w| colour[w] as usize).collect();
        State::new(Rc::new(model), designated).expect("contraction keeps designated worlds")
    }

    /// Do two contracted states have the same structure (names aside)?
    pub fn same_as(&self, other: &State) -> bool {
        self.designated() == other.designated()
            && self.model().kbs() == other.model().kbs()
            && self.model().order() == other.model().order()
    }

    /// A hash of the structure (names aside); canonical for contracted states.
    pub fn canonical_hash(&self) -> u64 {
        let mut h = crate::kb::hash::FastHasher::default();
        self.designated().hash(&mut h);
        self.model().kbs().hash(&mut h);
        self.model().order().hash(&mut h);
        h.finish()
    }
}
