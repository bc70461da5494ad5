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
use super::truth::{uncut, Poll};
use crate::kb::KbId;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

/// Dense ids of `count` items by their sorted order (equal items, equal
/// ids), the item `i` being the slice `item(i)`, into `ids` (resized to
/// `count`); returns the number of ids. `order` is scratch space.
fn rank_slices_into<'a>(
    count: usize,
    item: impl Fn(usize) -> &'a [u32],
    order: &mut Vec<usize>,
    ids: &mut Vec<u32>,
) -> usize {
    order.clear();
    order.extend(0..count);
    order.sort_unstable_by(|&x, &y| item(x).cmp(item(y)));
    ids.clear();
    ids.resize(count, 0);
    let mut next = 0u32;
    for (i, &x) in order.iter().enumerate() {
        if i > 0 && item(order[i - 1]) != item(x) {
            next += 1;
        }
        ids[x] = next;
    }
    if count == 0 {
        0
    } else {
        next as usize + 1
    }
}

/// [`rank_slices_into`] for the rows of a refinement round: row `w` is
/// `rows[w * width..(w + 1) * width]`, its first value world `w`'s colour,
/// and `by_colour` lists the worlds by colour. Rows sort by colour first,
/// so only the worlds of one colour need sorting among themselves (by the
/// rest of their rows), and a colour of one world needs none: ids are
/// given colour by colour, increasing where neighbours differ. `group` is
/// scratch space. The same ids as `rank_slices_into` (a unit test compares
/// the contractions of both).
fn rank_rows_by_colour(
    width: usize,
    rows: &[u32],
    by_colour: &[u32],
    group: &mut Vec<u32>,
    ids: &mut Vec<u32>,
) -> usize {
    let n = by_colour.len();
    let row = |w: u32| &rows[w as usize * width + 1..(w as usize + 1) * width];
    ids.clear();
    ids.resize(n, 0);
    let mut next = 0u32;
    let mut i = 0;
    while i < n {
        let c = rows[by_colour[i] as usize * width];
        let mut j = i + 1;
        while j < n && rows[by_colour[j] as usize * width] == c {
            j += 1;
        }
        if j == i + 1 {
            ids[by_colour[i] as usize] = next;
        } else {
            group.clear();
            group.extend_from_slice(&by_colour[i..j]);
            group.sort_unstable_by(|&x, &y| row(x).cmp(row(y)));
            for (g, &w) in group.iter().enumerate() {
                if g > 0 && row(group[g - 1]) != row(w) {
                    next += 1;
                }
                ids[w as usize] = next;
            }
        }
        next += 1;
        i = j;
    }
    next as usize
}

/// Make the ranks of one class's (colour, least rank) pairs `pairs` dense:
/// each rank becomes its position among the class's distinct ranks (sorted
/// into `ranks`, a reused buffer).
fn dense_ranks_by_sorting(pairs: &mut [u32], ranks: &mut Vec<u32>) {
    ranks.clear();
    ranks.extend(pairs.iter().skip(1).step_by(2).copied());
    ranks.sort_unstable();
    ranks.dedup();
    for r in pairs.iter_mut().skip(1).step_by(2) {
        *r = ranks.partition_point(|&x| x < *r) as u32;
    }
}

/// The class signatures of one agent under a colouring: for each class, the
/// (colour, dense least rank) pairs of the colours in it, by colour, kept
/// flat as `c0, r0, c1, r1, …` (comparing the flat slices compares the pair
/// lists lexicographically).
struct ClassSignatures {
    /// The pairs of every class, class after class.
    flat: Vec<u32>,
    /// Class `k`'s pairs are `flat[start[k]..start[k + 1]]`.
    start: Vec<usize>,
}

impl ClassSignatures {
    /// No signatures yet (buffers for [`ClassSignatures::fill`]).
    fn empty() -> Self {
        ClassSignatures { flat: Vec::new(), start: Vec::new() }
    }

    /// The signatures of agent `a`'s classes under `colour`, replacing what
    /// was there (its buffers, `scratch` and `ranks` are reused).
    fn fill(
        &mut self,
        order: &Plausibility,
        a: usize,
        colour: &[u32],
        scratch: &mut Vec<(u32, u32, u32)>,
        ranks: &mut Vec<u32>,
    ) {
        let classes = order.class_count(a);
        scratch.clear();
        scratch.extend((0..colour.len()).map(|w| (order.class(a, w), colour[w], order.rank(a, w))));
        scratch.sort_unstable();
        let ClassSignatures { flat, start } = self;
        flat.clear();
        flat.reserve(2 * scratch.len());
        start.clear();
        start.reserve(classes + 1);
        let mut i = 0;
        for k in 0..classes as u32 {
            start.push(flat.len());
            let from = flat.len();
            // The least rank of each colour of class k (the first of its run).
            while i < scratch.len() && scratch[i].0 == k {
                let (_, c, r) = scratch[i];
                if flat.len() == from || flat[flat.len() - 2] != c {
                    flat.push(c);
                    flat.push(r);
                }
                i += 1;
            }
            // Dense ranks within the class: a rank's position among the class's distinct ranks.
            dense_ranks_by_sorting(&mut flat[from..], ranks);
        }
        start.push(flat.len());
    }

    /// [`ClassSignatures::fill`] without sorting: `by_colour` lists the
    /// worlds by colour (stably), and a counting sort by class (classes are
    /// dense from 0) keeps that order within each class, so each class's
    /// worlds come by colour and a colour's least rank is the least of its
    /// run. A class's least ranks are made dense through a bit set when
    /// they are all below 64 (the position of a rank among them is the
    /// number of set bits below it), by sorting otherwise. The same
    /// signatures as `fill` (a unit test compares the two paths).
    #[allow(clippy::too_many_arguments)]
    fn fill_counting(
        &mut self,
        order: &Plausibility,
        a: usize,
        colour: &[u32],
        by_colour: &[u32],
        counts: &mut Vec<u32>,
        placed: &mut Vec<u32>,
        ranks: &mut Vec<u32>,
    ) {
        let (class_of, rank_of) = (order.classes_of(a), order.ranks_of(a));
        let n = class_of.len();
        let classes = order.class_count(a);
        // counts[k]..counts[k + 1]: where class k's worlds go in `placed`.
        counts.clear();
        counts.resize(classes + 1, 0);
        for &k in class_of {
            counts[k as usize + 1] += 1;
        }
        for k in 1..=classes {
            counts[k] += counts[k - 1];
        }
        placed.clear();
        placed.resize(n, 0);
        // Fill from the back of each class so that `counts` ends as the starts.
        for &w in by_colour.iter().rev() {
            let k = class_of[w as usize] as usize + 1;
            counts[k] -= 1;
            placed[counts[k] as usize] = w;
        }
        // Now counts[k + 1] is class k's start; class k ends where k + 1 starts.
        let ClassSignatures { flat, start } = self;
        flat.clear();
        flat.reserve(2 * n);
        start.clear();
        start.reserve(classes + 1);
        for k in 0..classes {
            start.push(flat.len());
            let from = flat.len();
            let (lo, hi) = (counts[k + 1] as usize, if k + 2 <= classes { counts[k + 2] as usize } else { n });
            for &w in &placed[lo..hi] {
                let (c, r) = (colour[w as usize], rank_of[w as usize]);
                if flat.len() == from || flat[flat.len() - 2] != c {
                    flat.push(c);
                    flat.push(r);
                } else {
                    let last = flat.len() - 1;
                    flat[last] = flat[last].min(r);
                }
            }
            let mut mask = 0u64;
            let mut small = true;
            for &r in flat[from..].iter().skip(1).step_by(2) {
                if r < 64 {
                    mask |= 1 << r;
                } else {
                    small = false;
                }
            }
            if small {
                for r in flat[from..].iter_mut().skip(1).step_by(2) {
                    *r = (mask & ((1u64 << *r) - 1)).count_ones();
                }
            } else {
                dense_ranks_by_sorting(&mut flat[from..], ranks);
            }
        }
        start.push(flat.len());
    }

    /// The signature of class `k`.
    fn of(&self, k: u32) -> &[u32] {
        &self.flat[self.start[k as usize]..self.start[k as usize + 1]]
    }

    /// The dense least rank of colour `c` in class `k` (pairs are sorted by
    /// colour), if `c` occurs there.
    fn rank_of(&self, k: u32, c: u32) -> Option<u32> {
        let pairs = self.of(k);
        let (mut lo, mut hi) = (0, pairs.len() / 2);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if pairs[2 * mid] < c {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        (2 * lo < pairs.len() && pairs[2 * lo] == c).then(|| pairs[2 * lo + 1])
    }
}

/// The work buffers of a contraction, kept between contractions (one set per
/// thread) so that one allocates only what the contracted state keeps.
struct Buffers {
    scratch: Vec<(u32, u32, u32)>,
    ranks: Vec<u32>,
    sorter: Vec<usize>,
    ids: Vec<u32>,
    colour: Vec<u32>,
    world_sigs: Vec<u32>,
    keys: Vec<u32>,
    reps: Vec<u32>,
    label: Vec<u32>,
    sigs: ClassSignatures,
    /// Per agent, the signatures of the last round ([`Refine::Counting`]).
    agent_sigs: Vec<ClassSignatures>,
    /// Per agent, the ids of those signatures by sorted order.
    agent_ids: Vec<Vec<u32>>,
    /// The worlds by colour, and scratch for the counting sorts and for
    /// sorting the worlds of one colour.
    by_colour: Vec<u32>,
    counts: Vec<u32>,
    placed: Vec<u32>,
    group: Vec<u32>,
}

impl Default for Buffers {
    fn default() -> Self {
        Buffers {
            scratch: Vec::new(),
            ranks: Vec::new(),
            sorter: Vec::new(),
            ids: Vec::new(),
            colour: Vec::new(),
            world_sigs: Vec::new(),
            keys: Vec::new(),
            reps: Vec::new(),
            label: Vec::new(),
            sigs: ClassSignatures::empty(),
            agent_sigs: Vec::new(),
            agent_ids: Vec::new(),
            by_colour: Vec::new(),
            counts: Vec::new(),
            placed: Vec::new(),
            group: Vec::new(),
        }
    }
}

thread_local! {
    static BUFFERS: std::cell::RefCell<Buffers> = std::cell::RefCell::new(Buffers::default());
}

/// `f` on the work buffers of the last contraction on this thread, borrowed
/// in place (moving them in and out of a `Cell` copied the whole set twice
/// a contraction); on fresh ones when they are in use by a contraction
/// still running, which cannot happen today.
fn with_buffers<T>(f: impl FnOnce(&mut Buffers) -> T) -> T {
    BUFFERS.with(|b| match b.try_borrow_mut() {
        Ok(mut buffers) => f(&mut buffers),
        Err(_) => f(&mut Buffers::default()),
    })
}

impl State {
    /// The bisimulation contraction of this state, in canonical form.
    pub fn contracted(&self) -> State {
        uncut(self.contracted_within(&mut Poll::never()))
    }

    /// [`State::contracted`], asking `poll` once per refinement round (a
    /// round's work counted as the worlds times the agents plus one);
    /// `None` if it said stop.
    pub(crate) fn contracted_within(&self, poll: &mut Poll<'_>) -> Option<State> {
        with_buffers(|buffers| self.contract_with(buffers, poll))
    }

    /// [`State::contracted_within`] on the given work buffers.
    fn contract_with(&self, buffers: &mut Buffers, poll: &mut Poll<'_>) -> Option<State> {
        let model = self.model();
        let mut out = Canonical::default();
        if !contract_parts_with(
            model.kbs(),
            model.order(),
            self.designated(),
            buffers,
            &mut out,
            poll,
            Shortcut::None,
            Refine::Counting,
        ) {
            return None;
        }
        let names: Vec<Rc<str>> = out.first.iter().map(|&w| model.names()[w].clone()).collect();
        let model =
            PlausibilityModel::with_shared_names(out.kbs, names, out.order).expect("contraction keeps a valid model");
        Some(State::new(Rc::new(model), out.designated).expect("contraction keeps designated worlds"))
    }

    /// Do two contracted states have the same structure (names aside)?
    pub fn same_as(&self, other: &State) -> bool {
        self.designated() == other.designated()
            && self.model().kbs() == other.model().kbs()
            && self.model().order() == other.model().order()
    }

    /// A hash of the structure (names aside); canonical for contracted states.
    pub fn canonical_hash(&self) -> u64 {
        canonical_hash_of(self.designated(), self.model().kbs(), self.model().order())
    }
}

/// [`State::canonical_hash`] of the state with these designated worlds,
/// KBs and order.
pub(crate) fn canonical_hash_of(designated: &[usize], kbs: &[KbId], order: &Plausibility) -> u64 {
    let mut h = crate::kb::hash::FastHasher::default();
    h.write_usize(designated.len());
    for &w in designated {
        h.write_usize(w);
    }
    kbs.hash(&mut h);
    order.hash_into(&mut h);
    h.finish()
}

/// The contraction of a state whose worlds all have distinct KBs, so that
/// the first colouring (`colour`, the KBs' sorted order) is already
/// discrete and stable: no world merges with another, and world `w`
/// becomes world `colour[w]`. Its class, for each agent, is the one of `w`
/// numbered by first new world, and its rank that of `w` (ranks are dense
/// in every class of a normalised order, and moving worlds keeps them so)
/// — what refining and building from class signatures gives for a
/// discrete colouring (a unit test compares the two on random states).
fn contract_discrete(
    kbs: &[KbId],
    order: &Plausibility,
    designated: &[usize],
    colour: &[u32],
    label: &mut Vec<u32>,
    out: &mut Canonical,
) {
    let (n, agents) = (kbs.len(), order.agents());
    let Canonical { kbs: new_kbs, order: new_order, designated: new_designated, first } = out;
    first.clear();
    first.resize(n, 0);
    for w in 0..n {
        first[colour[w] as usize] = w;
    }
    new_kbs.clear();
    new_kbs.extend(first.iter().map(|&w| kbs[w]));
    new_order.refill_normalized(agents, n, |class, rank| {
        for (a, (class, rank)) in class.chunks_exact_mut(n.max(1)).zip(rank.chunks_exact_mut(n.max(1))).enumerate() {
            let (old_class, old_rank) = (order.classes_of(a), order.ranks_of(a));
            // Classes are dense from 0, so fewer than n.
            label.clear();
            label.resize(n, u32::MAX);
            let mut next = 0;
            for ((c, r), &w) in class.iter_mut().zip(rank.iter_mut()).zip(first.iter()) {
                let l = &mut label[old_class[w] as usize];
                if *l == u32::MAX {
                    *l = next;
                    next += 1;
                }
                *c = *l;
                *r = old_rank[w];
            }
        }
    });
    new_designated.clear();
    new_designated.extend(designated.iter().map(|&w| colour[w] as usize));
    new_designated.sort_unstable();
}

/// A contracted state in canonical form as plain parts, in buffers kept for
/// reuse (`Workspace`'s updates; `docs/algorithm.md`, "Performance
/// Optimization — the workspace"): the worlds' KBs, the normalised order,
/// the designated worlds (increasing) and, per world, the world of the
/// contracted model it stands for (the first of its colour), whose name it
/// takes.
pub(crate) struct Canonical {
    /// The KB of each world.
    pub(crate) kbs: Vec<KbId>,
    /// The plausibility order, normalised.
    pub(crate) order: Plausibility,
    /// The designated worlds, increasing.
    pub(crate) designated: Vec<usize>,
    /// Per world, the first world of the contracted model with its colour.
    pub(crate) first: Vec<usize>,
}

impl Default for Canonical {
    fn default() -> Self {
        Canonical { kbs: Vec::new(), order: Plausibility::empty(), designated: Vec::new(), first: Vec::new() }
    }
}

/// The bisimulation contraction of the state with these KBs, order and
/// designated worlds, in canonical form, into `out` (its buffers reused),
/// asking `poll` as [`State::contracted_within`] does; false if it said stop.
pub(crate) fn contract_parts(
    kbs: &[KbId],
    order: &Plausibility,
    designated: &[usize],
    out: &mut Canonical,
    poll: &mut Poll<'_>,
) -> bool {
    with_buffers(|buffers| {
        contract_parts_with(kbs, order, designated, buffers, out, poll, Shortcut::Discrete, Refine::Counting)
    })
}

/// Whether a contraction may take the shortcut of [`contract_discrete`]
/// when every world has its own KB (the same result either way).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shortcut {
    /// Take it.
    Discrete,
    /// Refine and build as for any state (the first release's path).
    None,
}

/// How a contraction builds its class signatures and numbers its colours
/// (the same partition and numbering either way).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Refine {
    /// Counting sorts over the dense class and colour numbers, each agent's
    /// signatures of the last round kept for the final step (at the
    /// fixpoint the colouring does not change).
    Counting,
    /// Sorting triples and rows, the signatures built again for the final
    /// step (the first release's path; only the unit test that compares
    /// the two paths takes it).
    #[cfg_attr(not(test), allow(dead_code))]
    Sorting,
}

/// [`contract_parts`] on the given work buffers.
#[allow(clippy::too_many_arguments)]
fn contract_parts_with(
    kbs: &[KbId],
    order: &Plausibility,
    designated: &[usize],
    buffers: &mut Buffers,
    out: &mut Canonical,
    poll: &mut Poll<'_>,
    shortcut: Shortcut,
    refine: Refine,
) -> bool {
    let (n, agents) = (kbs.len(), order.agents());
    let Buffers {
        scratch,
        ranks,
        sorter,
        ids,
        colour,
        world_sigs,
        keys,
        reps,
        label,
        sigs,
        agent_sigs,
        agent_ids,
        by_colour,
        counts,
        placed,
        group,
    } = buffers;
    if refine == Refine::Counting {
        while agent_sigs.len() < agents {
            agent_sigs.push(ClassSignatures::empty());
            agent_ids.push(Vec::new());
        }
    }
    // The first colouring: the KBs, numbered by sorted order.
    keys.clear();
    keys.extend(kbs.iter().map(|k| k.index() as u32));
    let mut count = rank_slices_into(n, |w| std::slice::from_ref(&keys[w]), sorter, colour);
    if count == n && shortcut == Shortcut::Discrete {
        // One refinement round (which cannot split anything) and the final
        // ask, as the general path polls.
        if poll.spend(n * (agents + 1)) || poll.spend(n * (agents + 1)) {
            return false;
        }
        contract_discrete(kbs, order, designated, colour, label, out);
        return true;
    }
    // A world's signature in a round: its colour, then for each agent the
    // id of its class's signature (ids by sorted order, so comparing ids
    // compares the signatures).
    let width = agents + 1;
    world_sigs.clear();
    world_sigs.resize(n * width, 0);
    loop {
        if poll.spend(n * width) {
            return false;
        }
        for w in 0..n {
            world_sigs[w * width] = colour[w];
        }
        let next_count = if refine == Refine::Counting {
            // The worlds by colour (a counting sort; colours are dense below `count`).
            counts.clear();
            counts.resize(count + 1, 0);
            for &c in colour.iter() {
                counts[c as usize + 1] += 1;
            }
            for c in 1..=count {
                counts[c] += counts[c - 1];
            }
            by_colour.clear();
            by_colour.resize(n, 0);
            for (w, &c) in colour.iter().enumerate() {
                let at = &mut counts[c as usize];
                by_colour[*at as usize] = w as u32;
                *at += 1;
            }
            for a in 0..agents {
                let (sigs, ids) = (&mut agent_sigs[a], &mut agent_ids[a]);
                sigs.fill_counting(order, a, colour, by_colour, counts, placed, ranks);
                let classes = sigs.start.len() - 1;
                rank_slices_into(classes, |k| sigs.of(k as u32), sorter, ids);
                for (w, &k) in order.classes_of(a).iter().enumerate() {
                    world_sigs[w * width + 1 + a] = ids[k as usize];
                }
            }
            rank_rows_by_colour(width, world_sigs, by_colour, group, ids)
        } else {
            for a in 0..agents {
                sigs.fill(order, a, colour, scratch, ranks);
                let classes = sigs.start.len() - 1;
                rank_slices_into(classes, |k| sigs.of(k as u32), sorter, ids);
                for w in 0..n {
                    world_sigs[w * width + 1 + a] = ids[order.class(a, w) as usize];
                }
            }
            rank_slices_into(n, |w| &world_sigs[w * width..(w + 1) * width], sorter, ids)
        };
        std::mem::swap(colour, ids);
        if next_count == count {
            break;
        }
        count = next_count;
    }
    if poll.spend(n * width) {
        return false;
    }
    // One world per colour, in colour order: the first member gives KB and name.
    let Canonical { kbs: new_kbs, order: new_order, designated: new_designated, first } = out;
    first.clear();
    first.resize(count, usize::MAX);
    for w in 0..n {
        if first[colour[w] as usize] == usize::MAX {
            first[colour[w] as usize] = w;
        }
    }
    new_kbs.clear();
    new_kbs.extend(first.iter().map(|&w| kbs[w]));
    new_order.refill_normalized(agents, count, |class, rank| {
        for (a, (class, rank)) in
            class.chunks_exact_mut(count.max(1)).zip(rank.chunks_exact_mut(count.max(1))).enumerate()
        {
            // At the fixpoint the last round's colouring is the final one
            // (the same partition, numbered by the old colour first), so
            // its signatures and ids are those of the final colouring.
            let (sigs, ids) = if refine == Refine::Counting {
                (&agent_sigs[a], &agent_ids[a])
            } else {
                sigs.fill(order, a, colour, scratch, ranks);
                let classes = sigs.start.len() - 1;
                rank_slices_into(classes, |k| sigs.of(k as u32), sorter, ids);
                (&*sigs, &*ids)
            };
            reps.clear();
            reps.extend(first.iter().map(|&w| order.class(a, w)));
            // The new world's class is the id of its representative's class
            // signature, renumbered by first world (as `Plausibility::new`
            // would); its rank is the dense rank of its own colour in that
            // signature. At the fixpoint a colour's worlds all lie in classes
            // of one signature, so a new class holds exactly the colours of
            // its signature and its ranks are dense from 0: the order is
            // normalised as it is built.
            let classes = sigs.start.len() - 1;
            label.clear();
            label.resize(classes, u32::MAX);
            let mut next = 0;
            for (c, &k) in class.iter_mut().zip(reps.iter()) {
                let l = &mut label[ids[k as usize] as usize];
                if *l == u32::MAX {
                    *l = next;
                    next += 1;
                }
                *c = *l;
            }
            for (b, r) in rank.iter_mut().enumerate() {
                *r = sigs.rank_of(reps[b], b as u32).unwrap_or(0);
            }
        }
    });
    new_designated.clear();
    new_designated.extend(designated.iter().map(|&w| colour[w] as usize));
    new_designated.sort_unstable();
    new_designated.dedup();
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    /// A random order of `n` worlds for `agents` agents (class and rank of
    /// every world drawn below `classes` and `levels`) and random designated
    /// worlds, each with probability `p` (at least one).
    fn random_order(
        rng: &mut StdRng,
        n: usize,
        agents: usize,
        classes: u32,
        levels: u32,
        p: f64,
    ) -> (Plausibility, Vec<usize>) {
        let class = (0..agents).map(|_| (0..n).map(|_| rng.random_range(0..classes)).collect()).collect();
        let rank = (0..agents).map(|_| (0..n).map(|_| rng.random_range(0..levels)).collect()).collect();
        let order = Plausibility::new(agents, n, class, rank).unwrap();
        let mut designated: Vec<usize> = (0..n).filter(|_| rng.random_bool(p)).collect();
        if designated.is_empty() {
            designated.push(rng.random_range(0..n));
        }
        (order, designated)
    }

    /// On random orders of 1 to 12 worlds, with KBs all distinct or not,
    /// the shortcut for distinct KBs gives exactly the general path's
    /// canonical parts.
    #[test]
    fn the_shortcut_for_distinct_kbs_gives_the_general_contraction() {
        let mut rng = StdRng::seed_from_u64(7);
        let (mut buffers, mut a, mut b) = (Buffers::default(), Canonical::default(), Canonical::default());
        let mut shortcuts = 0;
        for _ in 0..5_000 {
            let n = rng.random_range(1..=12usize);
            let agents = rng.random_range(1..=3usize);
            let distinct = rng.random_bool(0.7);
            let kbs: Vec<KbId> = if distinct {
                let mut ids: Vec<u32> = (0..n as u32).map(|i| 3 * i).collect();
                for i in (1..n).rev() {
                    ids.swap(i, rng.random_range(0..=i));
                }
                ids.into_iter().map(KbId::new).collect()
            } else {
                (0..n).map(|_| KbId::new(rng.random_range(0..3))).collect()
            };
            let classes = rng.random_range(1..=n as u32);
            let (order, designated) = random_order(&mut rng, n, agents, classes, 4, 0.4);
            let mut poll = Poll::never();
            let mut run = |shortcut, out: &mut Canonical| {
                contract_parts_with(&kbs, &order, &designated, &mut buffers, out, &mut poll, shortcut, Refine::Sorting)
            };
            assert!(run(Shortcut::Discrete, &mut a));
            assert!(run(Shortcut::None, &mut b));
            assert_eq!((&a.kbs, &a.order, &a.designated, &a.first), (&b.kbs, &b.order, &b.designated, &b.first));
            shortcuts += usize::from(distinct);
        }
        assert!(shortcuts > 1000);
    }

    /// On random states of 1 to 64 worlds (and some of up to 80, whose
    /// least ranks may reach 64), with few or many KBs and classes, the
    /// counting path gives exactly the sorting path's canonical parts, and
    /// asks the poll alike (a stop after k asks stops both).
    #[test]
    fn counting_refinement_gives_the_sorting_contraction() {
        let mut rng = StdRng::seed_from_u64(13);
        let (mut buffers, mut a, mut b) = (Buffers::default(), Canonical::default(), Canonical::default());
        let mut merged = 0;
        for round in 0..4_000 {
            let n = if round % 20 == 0 { rng.random_range(65..=80usize) } else { rng.random_range(1..=64usize) };
            let agents = rng.random_range(1..=4usize);
            let kinds = rng.random_range(1..=n as u32);
            let kbs: Vec<KbId> = (0..n).map(|_| KbId::new(rng.random_range(0..kinds))).collect();
            let classes = rng.random_range(1..=n as u32);
            let levels = rng.random_range(1..=n as u32);
            let (order, designated) = random_order(&mut rng, n, agents, classes, levels, 0.3);
            for shortcut in [Shortcut::Discrete, Shortcut::None] {
                let mut poll = Poll::never();
                let run = |refine, buffers: &mut Buffers, out: &mut Canonical, poll: &mut Poll<'_>| {
                    contract_parts_with(&kbs, &order, &designated, buffers, out, poll, shortcut, refine)
                };
                assert!(run(Refine::Counting, &mut buffers, &mut a, &mut poll));
                assert!(run(Refine::Sorting, &mut buffers, &mut b, &mut poll));
                assert_eq!(
                    (&a.kbs, &a.order, &a.designated, &a.first),
                    (&b.kbs, &b.order, &b.designated, &b.first),
                    "{n} worlds, {agents} agents"
                );
                merged += usize::from(a.kbs.len() < n);
                // A stop after k asks stops both paths.
                let k = rng.random_range(0..4usize);
                let asks = |refine, buffers: &mut Buffers, out: &mut Canonical| {
                    let mut left = k;
                    let mut stop = move || {
                        if left == 0 {
                            return true;
                        }
                        left -= 1;
                        false
                    };
                    let mut poll = Poll::new(&mut stop);
                    run(refine, buffers, out, &mut poll)
                };
                assert_eq!(asks(Refine::Counting, &mut buffers, &mut a), asks(Refine::Sorting, &mut buffers, &mut b));
            }
        }
        assert!(merged > 1000);
    }
}
