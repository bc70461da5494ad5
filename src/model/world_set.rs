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
        if let (Bits::Inline(a), Bits::Inline(b)) = (&self.bits, &other.bits) {
            // The words past the length are zero in both.
            return self.len == other.len && a == b;
        }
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

/// Every world of a model of at most 64 worlds as the bits of one word
/// (the first word of [`WorldSet::full`]).
#[inline]
pub(crate) fn full_word(len: usize) -> u64 {
    debug_assert!(len <= 64, "{len} worlds in one word");
    if len == 0 {
        0
    } else {
        last_mask(len)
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
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        i < self.len && self.raw()[i / 64] >> (i % 64) & 1 == 1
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
    #[inline]
    pub fn minus_with(&mut self, other: &Self) {
        if let Some((a, b)) = self.inline_pair(other) {
            a[0] &= !b[0];
            a[1] &= !b[1];
            return;
        }
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a &= !b;
        }
    }

    /// Is the set empty?
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.raw().iter().all(|&w| w == 0)
    }

    /// Intersection.
    pub fn and(&self, other: &Self) -> Self {
        let mut s = self.clone();
        s.and_with(other);
        s
    }

    /// Intersect with `other` in place.
    #[inline]
    pub fn and_with(&mut self, other: &Self) {
        if let Some((a, b)) = self.inline_pair(other) {
            a[0] &= b[0];
            a[1] &= b[1];
            return;
        }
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
    #[inline]
    pub fn or_with(&mut self, other: &Self) {
        if let Some((a, b)) = self.inline_pair(other) {
            a[0] |= b[0];
            a[1] |= b[1];
            return;
        }
        for (a, b) in self.words_mut().iter_mut().zip(other.words()) {
            *a |= b;
        }
    }

    /// The members in increasing order.
    #[inline]
    pub fn iter(&self) -> Members<'_> {
        let words = self.raw();
        Members { word: words.first().copied().unwrap_or(0), base: 0, rest: words.get(1..).unwrap_or(&[]) }
    }

    /// Is every member of `self` in `other`?
    #[inline]
    pub fn is_subset(&self, other: &Self) -> bool {
        if let (Bits::Inline(a), Bits::Inline(b)) = (&self.bits, &other.bits) {
            if self.len == other.len {
                return (a[0] & !b[0]) | (a[1] & !b[1]) == 0;
            }
        }
        self.words().iter().zip(other.words()).all(|(a, b)| a & !b == 0)
    }

    /// Is every world in the set? (No count of the members: a comparison
    /// of each word with a full one.)
    #[inline]
    pub fn is_full(&self) -> bool {
        let len = self.len;
        if let Bits::Inline(a) = &self.bits {
            // The words past the length are zero.
            return match len {
                0 => true,
                1..=64 => a[0] == last_mask(len),
                _ => a[0] == u64::MAX && a[1] == last_mask(len),
            };
        }
        let words = self.words();
        match words.split_last() {
            None => true,
            Some((&last, rest)) => last == last_mask(len) && rest.iter().all(|&w| w == u64::MAX),
        }
    }

    /// Number of members.
    pub fn count(&self) -> usize {
        self.raw().iter().map(|b| b.count_ones() as usize).sum()
    }

    /// The members as the bits of one number (world `i` is bit `i`), for a
    /// set over at most 128 worlds.
    #[inline]
    pub(crate) fn small(&self) -> Option<u128> {
        match &self.bits {
            Bits::Inline(a) => Some(u128::from(a[0]) | u128::from(a[1]) << 64),
            Bits::Heap(_) => None,
        }
    }

    /// The set over `len` worlds (at most 128) whose members are the bits of
    /// `bits` ([`WorldSet::small`]); bits at or past `len` must be clear.
    #[inline]
    pub(crate) fn from_small(len: usize, bits: u128) -> Self {
        debug_assert!(len <= 64 * INLINE_WORDS && (len == 128 || bits >> len == 0), "bits past the set's worlds");
        WorldSet { bits: Bits::Inline([bits as u64, (bits >> 64) as u64]), len }
    }

    /// The first word of the set's bits (world `i < 64` is bit `i`; zero
    /// for a set over no worlds), for a caller that works on one word for
    /// sets over at most 64 worlds.
    #[inline]
    pub(crate) fn first_word(&self) -> u64 {
        match &self.bits {
            Bits::Inline(a) => a[0],
            Bits::Heap(v) => v.first().copied().unwrap_or(0),
        }
    }

    /// Add the worlds of `bits` (world `i` is bit `i`) to a set over at most
    /// 64 worlds; bits at or past the set's length must be clear.
    #[inline]
    pub(crate) fn or_first_word(&mut self, bits: u64) {
        debug_assert!(self.len <= 64 && (self.len == 64 || bits >> self.len == 0), "bits past the set's worlds");
        if let Bits::Inline(a) = &mut self.bits {
            a[0] |= bits;
        }
    }

    /// Every word, for an inline set the words past its length included
    /// (which are always zero: no operation sets a bit at or past `len`).
    #[inline]
    fn raw(&self) -> &[u64] {
        match &self.bits {
            Bits::Inline(a) => a,
            Bits::Heap(v) => v,
        }
    }

    /// Both sets' inline words when both are inline over the same number
    /// of worlds: an operation may then combine all the words at once,
    /// which gives what combining the words in use gives, as the words past
    /// the length are zero in both.
    #[inline]
    fn inline_pair<'s>(
        &'s mut self,
        other: &'s Self,
    ) -> Option<(&'s mut [u64; INLINE_WORDS], &'s [u64; INLINE_WORDS])> {
        match (&mut self.bits, &other.bits) {
            (Bits::Inline(a), Bits::Inline(b)) if self.len == other.len => Some((a, b)),
            _ => None,
        }
    }
}

/// The members of a [`WorldSet`] in increasing order.
pub struct Members<'a> {
    /// The bits of the current word not yet returned.
    word: u64,
    /// The index of the current word's bit 0.
    base: usize,
    /// The words after the current one.
    rest: &'a [u64],
}

impl Iterator for Members<'_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        while self.word == 0 {
            let (&next, rest) = self.rest.split_first()?;
            self.word = next;
            self.rest = rest;
            self.base += 64;
        }
        let bit = self.word.trailing_zeros() as usize;
        self.word &= self.word - 1;
        Some(self.base + bit)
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
            assert!(WorldSet::full(len).is_full(), "len {len}");
            assert_eq!(WorldSet::empty(len).is_full(), len == 0, "len {len}");
            assert_eq!(s.is_full(), want.len() == len, "len {len}");
        }
    }

    /// A set over `len` worlds from a seeded pseudo-random pattern, with
    /// its members as booleans.
    fn patterned(len: usize, seed: usize) -> (WorldSet, Vec<bool>) {
        let members: Vec<bool> = (0..len).map(|i| (i * (seed * 2 + 3) + seed) % 7 < 3).collect();
        let mut s = WorldSet::empty(len);
        for (i, _) in members.iter().enumerate().filter(|(_, &m)| m) {
            s.insert(i);
        }
        (s, members)
    }

    #[test]
    fn operations_agree_with_vectors_of_booleans_inline_and_on_the_heap() {
        for len in [0, 1, 2, 63, 64, 65, 100, 127, 128, 129, 200, 300] {
            for (i, j) in [(0, 1), (2, 5), (3, 3), (4, 0)] {
                let ((a, va), (b, vb)) = (patterned(len, i), patterned(len, j));
                let of = |v: Vec<bool>| -> Vec<usize> { (0..len).filter(|&k| v[k]).collect() };
                let zip = |f: fn(bool, bool) -> bool| -> Vec<bool> { (0..len).map(|k| f(va[k], vb[k])).collect() };
                let mut x = a.clone();
                x.and_with(&b);
                assert_eq!(x.iter().collect::<Vec<_>>(), of(zip(|p, q| p && q)), "and, len {len}");
                let mut x = a.clone();
                x.or_with(&b);
                assert_eq!(x.iter().collect::<Vec<_>>(), of(zip(|p, q| p || q)), "or, len {len}");
                let mut x = a.clone();
                x.minus_with(&b);
                assert_eq!(x.iter().collect::<Vec<_>>(), of(zip(|p, q| p && !q)), "minus, len {len}");
                assert_eq!(x.is_empty(), (0..len).all(|k| !va[k] || vb[k]), "empty, len {len}");
                assert_eq!(a.is_subset(&b), (0..len).all(|k| !va[k] || vb[k]), "subset, len {len}");
                assert_eq!(a == b, va == vb, "equal, len {len}");
                assert_eq!(a.is_full(), va.iter().all(|&m| m), "full, len {len}");
                assert_eq!(a.complement().is_full(), va.iter().all(|&m| !m), "full complement, len {len}");
                assert_eq!(a.count(), va.iter().filter(|&&m| m).count(), "count, len {len}");
                let members: Vec<usize> = (0..len + 2).filter(|&k| a.contains(k)).collect();
                assert_eq!(members, of(va.clone()), "contains, len {len}");
            }
        }
    }
}
