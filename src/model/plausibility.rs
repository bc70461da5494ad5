//! Plausibility orders as classes and ranks (`docs/algorithm.md`): for each agent,
//! the worlds (or events) fall into classes `cc_a`, and inside a class a rank
//! (0 = most plausible). `w ≤_a v` iff same class and `rank(w) ≤ rank(v)`.
//! This makes every order reflexive, transitive, locally connected and
//! well-founded by construction (paper, "Background").

use crate::error::{Error, Result};

/// Per agent, the class and rank of every element (world or event).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Plausibility {
    /// `class[a][w]`: index of the class of `w` for agent `a` (dense, numbered by first element).
    class: Vec<Vec<u32>>,
    /// `rank[a][w]`: rank of `w` inside its class (dense from 0 in every class).
    rank: Vec<Vec<u32>>,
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
        let mut p = Plausibility { class, rank };
        p.normalize();
        Ok(p)
    }

    /// Every element its own class for every agent (everything told apart).
    pub fn discrete(agents: usize, elements: usize) -> Self {
        let ids: Vec<u32> = (0..elements as u32).collect();
        Plausibility { class: vec![ids; agents], rank: vec![vec![0; elements]; agents] }
    }

    /// One class, all equally plausible, for every agent.
    pub fn uniform(agents: usize, elements: usize) -> Self {
        Plausibility { class: vec![vec![0; elements]; agents], rank: vec![vec![0; elements]; agents] }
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
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        let mut class_start: Vec<usize> = Vec::new();
        for a in 0..self.class.len() {
            let n = self.class[a].len();
            renumber_by_first(&mut self.class[a]);
            // The distinct (class, rank) pairs, sorted: a rank's dense value is
            // its position among the pairs of its class.
            pairs.clear();
            pairs.extend((0..n).map(|w| (self.class[a][w], self.rank[a][w])));
            pairs.sort_unstable();
            pairs.dedup();
            class_start.clear();
            for (i, &(k, _)) in pairs.iter().enumerate() {
                if class_start.len() <= k as usize {
                    class_start.resize(k as usize + 1, i);
                }
            }
            for w in 0..n {
                let key = (self.class[a][w], self.rank[a][w]);
                let at = pairs.partition_point(|&p| p < key);
                self.rank[a][w] = (at - class_start[key.0 as usize]) as u32;
            }
        }
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.class.len()
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.class.first().map_or(0, |c| c.len())
    }

    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The class of `w` for agent `a`.
    pub fn class(&self, a: usize, w: usize) -> u32 {
        self.class[a][w]
    }

    /// The rank of `w` in its class for agent `a`.
    pub fn rank(&self, a: usize, w: usize) -> u32 {
        self.rank[a][w]
    }

    /// Number of classes of agent `a`.
    pub fn class_count(&self, a: usize) -> usize {
        self.class[a].iter().max().map_or(0, |&m| m as usize + 1)
    }

    /// `w ~_a v` (same class; the transitive closure is the class itself).
    pub fn comparable(&self, a: usize, w: usize, v: usize) -> bool {
        self.class[a][w] == self.class[a][v]
    }

    /// `w ≤_a v`.
    pub fn leq(&self, a: usize, w: usize, v: usize) -> bool {
        self.comparable(a, w, v) && self.rank[a][w] <= self.rank[a][v]
    }

    /// `cc_a(w)`.
    pub fn cc(&self, a: usize, w: usize) -> impl Iterator<Item = usize> + '_ {
        let k = self.class[a][w];
        (0..self.len()).filter(move |&v| self.class[a][v] == k)
    }

    /// `min_a(S)`: the members of `S` that no member of `S` in their class beats.
    pub fn min(&self, a: usize, set: impl IntoIterator<Item = usize>) -> Vec<usize> {
        let members: Vec<usize> = set.into_iter().collect();
        let mut best = vec![u32::MAX; self.class_count(a)];
        for &w in &members {
            let k = self.class[a][w] as usize;
            best[k] = best[k].min(self.rank[a][w]);
        }
        let mut out: Vec<usize> =
            members.into_iter().filter(|&w| best[self.class[a][w] as usize] == self.rank[a][w]).collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The raw class table of agent `a`.
    pub fn classes_of(&self, a: usize) -> &[u32] {
        &self.class[a]
    }

    /// The raw rank table of agent `a`.
    pub fn ranks_of(&self, a: usize) -> &[u32] {
        &self.rank[a]
    }

    /// Keep only the elements in `keep` (in this order), with classes and ranks re-densified.
    pub fn restrict(&self, keep: &[usize]) -> Self {
        let class = self.class.iter().map(|c| keep.iter().map(|&w| c[w]).collect()).collect();
        let rank = self.rank.iter().map(|r| keep.iter().map(|&w| r[w]).collect()).collect();
        let mut p = Plausibility { class, rank };
        p.normalize();
        p
    }
}

/// Relabel `labels` densely from 0 in order of first occurrence.
fn renumber_by_first(labels: &mut [u32]) {
    let n = labels.len();
    let max = labels.iter().copied().max().unwrap_or(0) as usize;
    if max < 4 * n.max(1) {
        let mut map = vec![u32::MAX; max + 1];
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
