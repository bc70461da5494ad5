//! Plausibility orders as classes and ranks (`docs/algorithm.md`): for each agent,
//! the worlds (or events) fall into classes `cc_a`, and inside a class a rank
//! (0 = most plausible). `w ≤_a v` iff same class and `rank(w) ≤ rank(v)`.
//! This makes every order reflexive, transitive, locally connected and
//! well-founded by construction (paper, "Background").

use crate::error::{Error, Result};

/// Per agent, the class and rank of every element (world or event), kept
/// flat in one table: every agent's classes, agent after agent, then every
/// agent's ranks, so that an order is one allocation however many agents
/// there are.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Plausibility {
    /// Agents.
    agents: usize,
    /// Elements (0 when there are no agents).
    elements: usize,
    /// `table[a * elements + w]`: index of the class of `w` for agent `a`
    /// (dense, numbered by first element); `table[(agents + a) * elements +
    /// w]`: the rank of `w` inside its class (dense from 0 in every class).
    table: Vec<u32>,
}

impl Plausibility {
    /// From raw classes and ranks (any labels); renumbers classes and makes ranks dense.
    /// Fails if the shapes do not match the number of agents and elements.
    pub fn new(agents: usize, elements: usize, class: Vec<Vec<u32>>, rank: Vec<Vec<u32>>) -> Result<Self> {
        if class.len() != agents || rank.len() != agents {
            return Err(Error::invalid("", format!("expected classes and ranks for {agents} agents")));
        }
        for a in 0..agents {
            if class[a].len() != elements || rank[a].len() != elements {
                return Err(Error::invalid(
                    "",
                    format!("agent {a}: expected a class and a rank for {elements} elements"),
                ));
            }
        }
        Ok(Plausibility::from_flat(agents, elements, class.concat(), rank.concat()))
    }

    /// From raw classes and ranks given flat, agent after agent (`agents ×
    /// elements` each; any labels): renumbers classes and makes ranks dense.
    pub(crate) fn from_flat(agents: usize, elements: usize, class: Vec<u32>, rank: Vec<u32>) -> Self {
        debug_assert!(class.len() == agents * elements && rank.len() == agents * elements);
        let mut p = Plausibility::empty();
        p.refill_flat(agents, elements, |c, r| {
            c.copy_from_slice(&class);
            r.copy_from_slice(&rank);
        });
        p
    }

    /// The order of no agent over no element: a buffer for
    /// [`Plausibility::refill_flat`] and [`Plausibility::refill_normalized`].
    pub(crate) fn empty() -> Self {
        Plausibility { agents: 0, elements: 0, table: Vec::new() }
    }

    /// [`Plausibility::from_flat`] in place: the classes and ranks `fill`
    /// writes into the (zeroed) class and rank tables, flat agent after agent
    /// (`agents × elements` each; any labels), then renumbered and
    /// densified. The table keeps its allocation.
    pub(crate) fn refill_flat(&mut self, agents: usize, elements: usize, fill: impl FnOnce(&mut [u32], &mut [u32])) {
        self.refill(agents, elements, fill);
        self.normalize();
    }

    /// From classes already numbered by first element and ranks already
    /// dense from 0 in every class (what [`Plausibility::new`] would make of
    /// them), written flat by `fill` into the emptied tables and taken as
    /// they are; checked in debug builds.
    pub(crate) fn refill_normalized(
        &mut self,
        agents: usize,
        elements: usize,
        fill: impl FnOnce(&mut [u32], &mut [u32]),
    ) {
        self.refill(agents, elements, fill);
        debug_assert!(
            {
                let mut q = self.clone();
                q.normalize();
                q == *self
            },
            "an order given as normalised is normalised"
        );
    }

    /// The shape set, the table zeroed at its size, and the classes and
    /// ranks written by `fill`.
    fn refill(&mut self, agents: usize, elements: usize, fill: impl FnOnce(&mut [u32], &mut [u32])) {
        self.agents = agents;
        self.elements = if agents == 0 { 0 } else { elements };
        let half = agents * self.elements;
        self.table.clear();
        self.table.resize(2 * half, 0);
        let (class, rank) = self.table.split_at_mut(half);
        fill(class, rank);
    }

    /// The class table and the rank table, to write.
    fn tables_mut(&mut self) -> (&mut [u32], &mut [u32]) {
        let half = self.agents * self.elements;
        self.table.split_at_mut(half)
    }

    /// Every element its own class for every agent (everything told apart).
    pub fn discrete(agents: usize, elements: usize) -> Self {
        let elements = if agents == 0 { 0 } else { elements };
        let mut table: Vec<u32> = (0..agents).flat_map(|_| 0..elements as u32).collect();
        table.resize(2 * agents * elements, 0);
        Plausibility { agents, elements, table }
    }

    /// One class, all equally plausible, for every agent.
    pub fn uniform(agents: usize, elements: usize) -> Self {
        let elements = if agents == 0 { 0 } else { elements };
        Plausibility { agents, elements, table: vec![0; 2 * agents * elements] }
    }

    /// From levels: `levels[a]` lists classes, each a list of rank levels, each
    /// a list of element indices; every element must appear exactly once per agent.
    pub fn from_levels(elements: usize, levels: &[Vec<Vec<Vec<usize>>>]) -> Result<Self> {
        let mut class = Vec::new();
        let mut rank = Vec::new();
        for (a, classes) in levels.iter().enumerate() {
            let mut c = vec![u32::MAX; elements];
            let mut r = vec![0; elements];
            for (k, levels) in classes.iter().enumerate() {
                if levels.is_empty() {
                    return Err(Error::invalid(format!("[{a}][{k}]"), "a class needs at least one rank level"));
                }
                for (l, members) in levels.iter().enumerate() {
                    if members.is_empty() {
                        return Err(Error::invalid(format!("[{a}][{k}][{l}]"), "a rank level cannot be empty"));
                    }
                    for &w in members {
                        if w >= elements {
                            return Err(Error::invalid(format!("[{a}][{k}][{l}]"), format!("no element {w}")));
                        }
                        if c[w] != u32::MAX {
                            return Err(Error::invalid(
                                format!("[{a}][{k}][{l}]"),
                                format!("element {w} appears twice"),
                            ));
                        }
                        c[w] = k as u32;
                        r[w] = l as u32;
                    }
                }
            }
            if let Some(w) = c.iter().position(|&x| x == u32::MAX) {
                return Err(Error::invalid(format!("[{a}]"), format!("element {w} is in no class")));
            }
            class.push(c);
            rank.push(r);
        }
        Plausibility::new(levels.len(), elements, class, rank)
    }

    /// Renumber classes by first element and make ranks dense within each class.
    fn normalize(&mut self) {
        if self.elements <= SMALL_ORDER {
            let n = self.elements;
            let (class, rank) = self.tables_mut();
            for a in 0..class.len() / n.max(1) {
                normalize_small(&mut class[a * n..(a + 1) * n], &mut rank[a * n..(a + 1) * n]);
            }
            return;
        }
        // The work buffers of the last normalisation on this thread: a
        // product or contraction normalises thousands of orders, and three
        // allocations each were a tenth of the malloc calls of a decision.
        let mut buffers = NORMALIZE_BUFFERS.with(|b| b.take());
        self.normalize_with(&mut buffers);
        NORMALIZE_BUFFERS.with(|b| b.replace(buffers));
    }

    /// [`Plausibility::normalize`] on the given work buffers, for any
    /// number of elements.
    fn normalize_with(&mut self, buffers: &mut NormalizeBuffers) {
        let (n, agents) = (self.elements, self.agents);
        let (class, rank) = self.tables_mut();
        for a in 0..agents {
            normalize_sorted(&mut class[a * n..(a + 1) * n], &mut rank[a * n..(a + 1) * n], buffers);
        }
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.agents
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.elements
    }

    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The class of `w` for agent `a`.
    pub fn class(&self, a: usize, w: usize) -> u32 {
        self.classes_of(a)[w]
    }

    /// The rank of `w` in its class for agent `a`.
    pub fn rank(&self, a: usize, w: usize) -> u32 {
        self.ranks_of(a)[w]
    }

    /// Number of classes of agent `a`.
    pub fn class_count(&self, a: usize) -> usize {
        self.classes_of(a).iter().max().map_or(0, |&m| m as usize + 1)
    }

    /// `w ~_a v` (same class; the transitive closure is the class itself).
    pub fn comparable(&self, a: usize, w: usize, v: usize) -> bool {
        let class = self.classes_of(a);
        class[w] == class[v]
    }

    /// `w ≤_a v`.
    pub fn leq(&self, a: usize, w: usize, v: usize) -> bool {
        self.comparable(a, w, v) && self.rank(a, w) <= self.rank(a, v)
    }

    /// `cc_a(w)`.
    pub fn cc(&self, a: usize, w: usize) -> impl Iterator<Item = usize> + '_ {
        let class = self.classes_of(a);
        let k = class[w];
        (0..self.len()).filter(move |&v| class[v] == k)
    }

    /// `min_a(S)`: the members of `S` that no member of `S` in their class beats.
    pub fn min(&self, a: usize, set: impl IntoIterator<Item = usize>) -> Vec<usize> {
        let (class, rank) = (self.classes_of(a), self.ranks_of(a));
        let members: Vec<usize> = set.into_iter().collect();
        let mut best = vec![u32::MAX; self.class_count(a)];
        for &w in &members {
            let k = class[w] as usize;
            best[k] = best[k].min(rank[w]);
        }
        let mut out: Vec<usize> = members.into_iter().filter(|&w| best[class[w] as usize] == rank[w]).collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The raw class table of agent `a`.
    pub fn classes_of(&self, a: usize) -> &[u32] {
        let n = self.elements;
        &self.table[a * n..(a + 1) * n]
    }

    /// The raw rank table of agent `a`.
    pub fn ranks_of(&self, a: usize) -> &[u32] {
        let n = self.elements;
        let at = (self.agents + a) * n;
        &self.table[at..at + n]
    }

    /// Feed the order to `h` word by word (two classes or ranks a word):
    /// what the canonical hashes of states and models use, as cheap as the
    /// derived `Hash` is not (it hands the tables over as bytes, copied
    /// eight at a time into a word). Equal orders feed equal words.
    pub(crate) fn hash_into(&self, h: &mut impl std::hash::Hasher) {
        h.write_usize(self.agents);
        h.write_usize(self.elements);
        let half = self.agents * self.elements;
        for table in [&self.table[..half], &self.table[half..]] {
            let pairs = table.chunks_exact(2);
            if let [last] = pairs.remainder() {
                h.write_u32(*last);
            }
            for p in pairs {
                h.write_u64(u64::from(p[0]) | u64::from(p[1]) << 32);
            }
        }
    }

    /// Keep only the elements in `keep` (in this order), with classes and ranks re-densified.
    pub fn restrict(&self, keep: &[usize]) -> Self {
        let class = (0..self.agents).flat_map(|a| keep.iter().map(move |&w| self.classes_of(a)[w])).collect();
        let rank = (0..self.agents).flat_map(|a| keep.iter().map(move |&w| self.ranks_of(a)[w])).collect();
        Plausibility::from_flat(self.agents, keep.len(), class, rank)
    }
}

/// Orders of at most this many elements are normalised by
/// [`normalize_small`] (no buffers, no sorting), larger ones by
/// [`normalize_sorted`]; both give the same classes and ranks.
const SMALL_ORDER: usize = 8;

/// One agent's classes renumbered by first element and ranks made dense
/// within each class, by sorting the distinct (class, rank) pairs: a rank's
/// dense value is its position among the pairs of its class.
fn normalize_sorted(class: &mut [u32], rank: &mut [u32], buffers: &mut NormalizeBuffers) {
    let n = class.len();
    let NormalizeBuffers { pairs, class_start, map } = buffers;
    renumber_by_first(class, map);
    pairs.clear();
    pairs.reserve(n);
    pairs.extend((0..n).map(|w| (class[w], rank[w])));
    pairs.sort_unstable();
    pairs.dedup();
    class_start.clear();
    class_start.reserve(n);
    for (i, &(k, _)) in pairs.iter().enumerate() {
        if class_start.len() <= k as usize {
            class_start.resize(k as usize + 1, i);
        }
    }
    for w in 0..n {
        let key = (class[w], rank[w]);
        let at = pairs.partition_point(|&p| p < key);
        rank[w] = (at - class_start[key.0 as usize]) as u32;
    }
}

/// [`normalize_sorted`] for at most [`SMALL_ORDER`] elements, by direct
/// comparison: a class's new number is the number of distinct classes first
/// met before it, a rank's dense value the number of distinct smaller ranks
/// in its class.
fn normalize_small(class: &mut [u32], rank: &mut [u32]) {
    let n = class.len();
    debug_assert!(n <= SMALL_ORDER && rank.len() == n);
    let mut c = [0u32; SMALL_ORDER];
    let mut r = [0u32; SMALL_ORDER];
    c[..n].copy_from_slice(class);
    r[..n].copy_from_slice(rank);
    // Bit v: element v is the first of its (class, rank) pair.
    let mut first_pair = 0u32;
    for v in 0..n {
        if !(0..v).any(|u| c[u] == c[v] && r[u] == r[v]) {
            first_pair |= 1 << v;
        }
    }
    let mut next = 0;
    for w in 0..n {
        class[w] = match (0..w).find(|&u| c[u] == c[w]) {
            Some(u) => class[u],
            None => {
                next += 1;
                next - 1
            }
        };
        rank[w] = (0..n).filter(|&v| first_pair >> v & 1 == 1 && c[v] == c[w] && r[v] < r[w]).count() as u32;
    }
}

/// The work buffers of [`Plausibility::normalize`], kept per thread.
#[derive(Default)]
struct NormalizeBuffers {
    pairs: Vec<(u32, u32)>,
    class_start: Vec<usize>,
    map: Vec<u32>,
}

thread_local! {
    static NORMALIZE_BUFFERS: std::cell::Cell<NormalizeBuffers> = std::cell::Cell::new(NormalizeBuffers::default());
}

/// Relabel `labels` densely from 0 in order of first occurrence (`map`: a
/// work buffer, any content).
fn renumber_by_first(labels: &mut [u32], map: &mut Vec<u32>) {
    let n = labels.len();
    let max = labels.iter().copied().max().unwrap_or(0) as usize;
    if max < 4 * n.max(1) {
        map.clear();
        map.resize(max + 1, u32::MAX);
        let mut next = 0;
        for l in labels.iter_mut() {
            let k = &mut map[*l as usize];
            if *k == u32::MAX {
                *k = next;
                next += 1;
            }
            *l = *k;
        }
    } else {
        let mut map = std::collections::HashMap::new();
        for l in labels.iter_mut() {
            let next = map.len() as u32;
            *l = *map.entry(*l).or_insert(next);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_orders_renumber_classes_and_densify_ranks_per_agent() {
        // Three agents, five elements: labels out of order, ranks with gaps.
        let class = vec![vec![7, 7, 2, 2, 9], vec![0, 1, 0, 1, 0], vec![4, 4, 4, 4, 4]];
        let rank = vec![vec![5, 3, 8, 8, 0], vec![2, 0, 9, 9, 1], vec![0, 6, 6, 3, 0]];
        let p = Plausibility::new(3, 5, class.clone(), rank.clone()).unwrap();
        assert_eq!((p.agents(), p.len()), (3, 5));
        assert_eq!(p.classes_of(0), [0, 0, 1, 1, 2]);
        assert_eq!(p.ranks_of(0), [1, 0, 0, 0, 0]);
        assert_eq!(p.classes_of(1), [0, 1, 0, 1, 0]);
        assert_eq!(p.ranks_of(1), [1, 0, 2, 1, 0]);
        assert_eq!(p.classes_of(2), [0; 5]);
        assert_eq!(p.ranks_of(2), [0, 2, 2, 1, 0]);
        assert_eq!(p.class_count(0), 3);
        assert!(p.leq(1, 4, 0) && !p.leq(1, 0, 4) && !p.comparable(0, 0, 2));
        assert_eq!(p.min(1, 0..5), [1, 4]);
        assert_eq!(Plausibility::from_flat(3, 5, class.concat(), rank.concat()), p);
        let r = p.restrict(&[4, 1]);
        assert_eq!((r.classes_of(0), r.ranks_of(0)), (&[0, 1][..], &[0, 0][..]));
        assert_eq!((r.classes_of(2), r.ranks_of(2)), (&[0, 0][..], &[0, 1][..]));
        // A shape that does not match is an error, not a panic.
        assert!(Plausibility::new(3, 4, class, rank).is_err());
        assert_eq!(Plausibility::discrete(0, 4).len(), 0);
        assert_eq!(Plausibility::uniform(2, 3).ranks_of(1), [0, 0, 0]);
    }

    #[test]
    fn small_orders_normalise_as_the_sorting_path_does() {
        use rand::rngs::StdRng;
        use rand::{RngExt, SeedableRng};
        let mut rng = StdRng::seed_from_u64(11);
        let mut buffers = NormalizeBuffers::default();
        for _ in 0..20_000 {
            let n = rng.random_range(0..=SMALL_ORDER);
            let (labels, ranks) = (rng.random_range(1..12u32), rng.random_range(1..6u32));
            // Some labels far apart, as a product's class labels are.
            let spread = if rng.random_bool(0.3) { 4096 } else { 1 };
            let class: Vec<u32> = (0..n).map(|_| rng.random_range(0..labels) * spread).collect();
            let rank: Vec<u32> = (0..n).map(|_| rng.random_range(0..ranks) * spread).collect();
            let (mut c1, mut r1) = (class.clone(), rank.clone());
            normalize_small(&mut c1, &mut r1);
            let (mut c2, mut r2) = (class.clone(), rank.clone());
            normalize_sorted(&mut c2, &mut r2, &mut buffers);
            assert_eq!((&c1, &r1), (&c2, &r2), "classes {class:?} ranks {rank:?}");
        }
    }
}
