//! Sets of worlds (or events) as bit sets: the extension `[φ]_M` of a formula.

/// A set of world indices `0..len` as bits.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct WorldSet {
    bits: Vec<u64>,
    len: usize,
}

impl WorldSet {
    /// The empty set over `len` worlds.
    pub fn empty(len: usize) -> Self {
        WorldSet { bits: vec![0; len.div_ceil(64)], len }
    }

    /// The full set over `len` worlds.
    pub fn full(len: usize) -> Self {
        let mut s = Self::empty(len);
        for i in 0..len {
            s.insert(i);
        }
        s
    }

    /// Number of worlds the set ranges over.
    pub fn universe(&self) -> usize {
        self.len
    }

    /// Add world `i`.
    pub fn insert(&mut self, i: usize) {
        self.bits[i / 64] |= 1 << (i % 64);
    }

    /// Is world `i` in the set?
    pub fn contains(&self, i: usize) -> bool {
        self.bits[i / 64] >> (i % 64) & 1 == 1
    }

    /// The complement.
    pub fn complement(&self) -> Self {
        let mut s = self.clone();
        for (i, b) in s.bits.iter_mut().enumerate() {
            *b = !*b;
            let hi = (i + 1) * 64;
            if hi > self.len {
                let keep = 64 - (hi - self.len);
                *b &= if keep == 0 { 0 } else { u64::MAX >> (64 - keep) };
            }
        }
        s
    }

    /// Intersection.
    pub fn and(&self, other: &Self) -> Self {
        WorldSet { bits: self.bits.iter().zip(&other.bits).map(|(a, b)| a & b).collect(), len: self.len }
    }

    /// Union.
    pub fn or(&self, other: &Self) -> Self {
        WorldSet { bits: self.bits.iter().zip(&other.bits).map(|(a, b)| a | b).collect(), len: self.len }
    }

    /// The members in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len).filter(|&i| self.contains(i))
    }

    /// Is every member of `self` in `other`?
    pub fn is_subset(&self, other: &Self) -> bool {
        self.bits.iter().zip(&other.bits).all(|(a, b)| a & !b == 0)
    }

    /// Number of members.
    pub fn count(&self) -> usize {
        self.bits.iter().map(|b| b.count_ones() as usize).sum()
    }
}
