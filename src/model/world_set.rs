//! Sets of worlds (or events) as bit sets: the extension `[φ]_M` of a formula.
//!
//! Up to 128 worlds the bits live inline, so that copying an
//! extension out of a cache or combining two of them allocates nothing
//! (`docs/algorithm.md`, "Performance Optimization — the workspace").

/// Words of bits a set holds without a heap allocation (128 worlds).
const INLINE_WORDS: usize = 2;

#[derive(Clone, Debug)]
enum Bits {
    Inline([u64; INLINE_WORDS]),
    Heap(Box<[u64]>),
}

/// A set of world indices `0..len` as bits.
#[derive(Clone, Debug)]
pub struct WorldSet {
    bits: Bits,
    len: usize,
}

impl PartialEq for WorldSet {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.words() == other.words()
    }
}

impl Eq for WorldSet {}

impl std::hash::Hash for WorldSet {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.words().hash(state);
        self.len.hash(state);
    }
}

/// Mask of the valid bits of the last word of a set over `len` worlds.
fn last_mask(len: usize) -> u64 {
    match len % 64 {
        0 => u64::MAX,
        r => u64::MAX >> (64 - r),
    }
}

impl WorldSet {
    /// The empty set over `len` worlds.
    pub fn empty(len: usize) -> Self {
        let words = len.div_ceil(64);
        let bits =
            if words <= INLINE_WORDS { Bits::Inline([0; INLINE_WORDS]) } else { Bits::Heap(vec![0; words].into()) };
        WorldSet { bits, len }
    }

    /// The full set over `len` worlds.
    pub fn full(len: usize) -> Self {
        let mut s = Self::empty(len);
        let words = s.words_mut();
        for w in words.iter_mut() {
            *w = u64::MAX;
        }
        if let Some(last) = words.last_mut() {
            *last &= last_mask(len);
        }
        s
    }

    fn words(&self) -> &[u64] {
        match &self.bits {
            Bits::Inline(a) => &a[..self.len.div_ceil(64)],
            Bits::Heap(v) => v,
        }
    }

    fn words_mut(&mut self) -> &mut [u64] {
        let n = self.len.div_ceil(64);
        match &mut self.bits {
            Bits::Inline(a) => &mut a[..n],
            Bits::Heap(v) => v,
        }
    }

    /// Number of worlds the set ranges over.
    pub fn universe(&self) -> usize {
        self.len
    }

    /// Add world `i`.
    pub fn insert(&mut self, i: usize) {
        debug_assert!(i < self.len, "world {i} outside a set over {} worlds", self.len);
        self.words_mut()[i / 64] |= 1 << (i % 64);
    }

    /// Is world `i` in the set?
    pub fn contains(&self, i: usize) -> bool {
        i < self.len && self.words()[i / 64] >> (i % 64) & 1 == 1
    }

    /// The complement.
    pub fn complement(&self) -> Self {
        let mut s = self.clone();
        s.complement_in_place();
        s
    }

    /// Replace the set by its complement.
    pub fn complement_in_place(&mut self) {
        let len = self.len;
        let words = self.words_mut();
        for b in words.iter_mut() {
            *b = !*b;
        }
        if let Some(last) = words.last_mut() {
            *last &= last_mask(len);
        }
    }

    /// Remove the worlds of `other` (in place).
    pub fn minus_with(&mut self, other: &Self) {
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a &= !b;
        }
    }

    /// Is the set empty?
    pub fn is_empty(&self) -> bool {
        self.words().iter().all(|&w| w == 0)
    }

    /// Intersection.
    pub fn and(&self, other: &Self) -> Self {
        let mut s = self.clone();
        s.and_with(other);
        s
    }

    /// Intersect with `other` in place.
    pub fn and_with(&mut self, other: &Self) {
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a &= b;
        }
    }

    /// Union.
    pub fn or(&self, other: &Self) -> Self {
        let mut s = self.clone();
        s.or_with(other);
        s
    }

    /// Unite with `other` in place.
    pub fn or_with(&mut self, other: &Self) {
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a |= b;
        }
    }

    /// The members in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words().iter().enumerate().flat_map(|(i, &word)| {
            let mut w = word;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let bit = w.trailing_zeros() as usize;
                w &= w - 1;
                Some(i * 64 + bit)
            })
        })
    }

    /// Is every member of `self` in `other`?
    pub fn is_subset(&self, other: &Self) -> bool {
        self.words().iter().zip(other.words()).all(|(a, b)| a & !b == 0)
    }

    /// Number of members.
    pub fn count(&self) -> usize {
        self.words().iter().map(|b| b.count_ones() as usize).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_and_heap_sets_agree_with_a_vector_of_booleans() {
        for len in [0, 1, 63, 64, 65, 127, 128, 129, 200] {
            let members: Vec<bool> = (0..len).map(|i| (i * 7 + 3) % 5 < 2).collect();
            let mut s = WorldSet::empty(len);
            for (i, &m) in members.iter().enumerate() {
                if m {
                    s.insert(i);
                }
            }
            let want: Vec<usize> = (0..len).filter(|&i| members[i]).collect();
            assert_eq!(s.iter().collect::<Vec<_>>(), want, "len {len}");
            assert_eq!(s.count(), want.len());
            let c = s.complement();
            assert_eq!(c.count(), len - want.len(), "len {len}");
            assert_eq!(c.complement(), s);
            assert_eq!(s.or(&c), WorldSet::full(len));
            assert_eq!(s.and(&c), WorldSet::empty(len));
            assert!(s.is_subset(&WorldSet::full(len)));
            assert_eq!(WorldSet::full(len).count(), len);
            assert!(!s.contains(len));
        }
    }
}
