//! Truth of `L_KB` formulas (paper, "Background" and "Conditional Doxastic
//! Logic on Knowledge Bases"): `in(c)`, `entailed(c)`, `sat(c)`, `suc` at a
//! world's KB, and `(M,w) ⊨ B_a^ψ φ` iff `min_a([ψ] ∩ cc_a(w)) ⊆ [φ]`.
//!
//! Truth is computed as extensions `[φ]_M`, on demand: a formula is evaluated
//! at the worlds a question needs (the designated worlds for `s ⊨ φ`, every
//! world for `[φ]_M`), a conjunct only where the conjuncts before it hold, a
//! belief's body only at the believer's most plausible worlds of the classes
//! asked about. Formulas are interned in a [`FormulaTable`] and evaluated by
//! id; what is known of each subformula's extension is memoised per (model,
//! formula id), and every KB question goes through the reasoner's cache
//! (`docs/algorithm.md`, "Performance Optimization — the workspace"). A [`Poll`] lets a caller's stop
//! request reach inside one evaluation (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up": Deadline).

use super::plausibility_model::PlausibilityModel;
use super::state::State;
use super::world_set::WorldSet;
use crate::kb::hash::FastMap;
use crate::kb::{Query, Reasoner};
use crate::logic::{Formula, FormulaId, FormulaNode, FormulaTable, Language};

/// What is known of one formula's extension on one model: the worlds where
/// it was evaluated (`known`), and among them those where it holds (`value`,
/// always inside `known`). Truth is evaluated on demand (`docs/algorithm.md`,
/// "Performance Optimization — the workspace"): `s ⊨ φ` needs `φ` only at the designated worlds, a
/// conjunction evaluates a conjunct only where the ones before it hold, and
/// `B_a φ` evaluates `φ` only at `a`'s most plausible worlds of the classes asked about.
#[derive(Clone, Debug)]
pub struct Partial {
    known: WorldSet,
    value: WorldSet,
}

impl Partial {
    /// Is the extension known at every world?
    pub fn complete(&self) -> bool {
        self.known.is_full()
    }

    /// The worlds where the formula is known to hold.
    pub fn value(&self) -> &WorldSet {
        &self.value
    }

    /// Is the formula known at world `w`?
    pub fn covers_world(&self, w: usize) -> bool {
        self.known.contains(w)
    }

    /// The worlds where the formula is known (first word) and those where
    /// it holds (first word), for a model of at most 64 worlds.
    #[inline]
    pub(crate) fn words(&self) -> (u64, u64) {
        (self.known.first_word(), self.value.first_word())
    }
}

/// Cheap steps (one world's KB question, one world of a product, …) between
/// two questions a [`Poll`] asks its caller.
pub(crate) const POLL_EVERY: usize = 64;

/// A caller's stop request as a long computation asks it (`docs/algorithm.md`,
/// "Search Tree, Tree Policy, Back Up": Deadline): the computation counts its work in cheap steps and asks once
/// every [`POLL_EVERY`] of them; once the answer is stop it stays stop, and
/// the computation is abandoned, remembering only what it finished.
pub(crate) struct Poll<'a> {
    ask: Option<&'a mut dyn FnMut() -> bool>,
    /// Steps left before the next question.
    left: usize,
    stopped: bool,
}

impl<'a> Poll<'a> {
    /// A poll that asks `ask`.
    pub(crate) fn new(ask: &'a mut dyn FnMut() -> bool) -> Self {
        Poll { ask: Some(ask), left: POLL_EVERY, stopped: false }
    }

    /// A poll that never asks and never stops.
    pub(crate) fn never() -> Poll<'static> {
        Poll { ask: None, left: usize::MAX, stopped: false }
    }

    /// `work` cheap steps are about to be done: should they be abandoned?
    #[inline]
    pub(crate) fn spend(&mut self, work: usize) -> bool {
        if work < self.left {
            self.left -= work;
            false
        } else {
            self.ask_now()
        }
    }

    /// The steps are spent (none are left once the caller said stop): ask.
    #[cold]
    fn ask_now(&mut self) -> bool {
        match self.ask.as_mut() {
            None => self.left = usize::MAX,
            Some(ask) => {
                if !self.stopped {
                    self.stopped = ask();
                }
                self.left = if self.stopped { 0 } else { POLL_EVERY };
            }
        }
        self.stopped
    }
}

/// The answer of a computation given [`Poll::never`], which cannot be cut short.
pub(crate) fn uncut<T>(answer: Option<T>) -> T {
    answer.expect("a poll that never asks never stops a computation")
}

/// Formulas a model's table of extensions first has room for.
const FORMULAS_PER_MODEL: usize = 28;

/// Formula ids below this are found in a model's table through a list
/// indexed by id (4 bytes an id up to the largest one the model met); the
/// rarer larger ones through a hash map, so that a model's index stays small
/// however many formulas the table interns.
const DENSE_IDS: usize = 2048;

/// What is known of the formulas on one model slot: the entries in the order
/// first recorded, and where each formula's entry is.
#[derive(Default)]
struct ModelMemo {
    /// `at[id]`: 1 + the position in `entries` of formula `id`, 0 for none
    /// (ids below [`DENSE_IDS`]).
    at: Vec<u32>,
    /// The positions of the formulas with larger ids.
    far: FastMap<FormulaId, u32>,
    entries: Vec<Partial>,
}

impl ModelMemo {
    /// The position of `id`'s entry, if any.
    #[inline]
    fn position(&self, id: FormulaId) -> Option<usize> {
        let i = id.index();
        if i < DENSE_IDS {
            match self.at.get(i) {
                Some(&k) if k != 0 => Some(k as usize - 1),
                _ => None,
            }
        } else {
            self.far.get(&id).map(|&k| k as usize)
        }
    }

    /// A new entry for `id` (which has none), at the returned position.
    fn push(&mut self, id: FormulaId, entry: Partial) -> usize {
        if self.entries.capacity() == 0 {
            // A model's table is rarely small: start it at a size that saves
            // the first few doublings (each a copy and an allocation).
            self.entries.reserve(FORMULAS_PER_MODEL);
        }
        let k = self.entries.len();
        self.entries.push(entry);
        let i = id.index();
        if i < DENSE_IDS {
            if self.at.len() <= i {
                self.at.resize(i + 1, 0);
            }
            self.at[i] = k as u32 + 1;
        } else {
            self.far.insert(id, k as u32);
        }
        k
    }
}

/// Extensions remembered per (model slot, interned formula): the memo that
/// [`extension_by_id`] and [`holds_on_by_id`] fill, one per set of models
/// sharing a [`FormulaTable`]. One small table per model slot, so that a
/// model's extensions sit together (a single table over every model and
/// formula misses the processor's caches); inside it a formula is found by
/// its id without hashing (`docs/algorithm.md`, "Performance Optimization —
/// the workspace").
#[derive(Default)]
pub struct ExtensionMemo {
    per_model: Vec<ModelMemo>,
    /// An estimate of the bytes of the entries ([`ExtensionMemo::stored`]).
    stored: usize,
}

impl ExtensionMemo {
    /// What is known of `(slot, formula)`.
    #[inline]
    pub fn get(&self, key: &(u32, FormulaId)) -> Option<&Partial> {
        self.position(key).map(|k| &self.per_model[key.0 as usize].entries[k])
    }

    /// Where `(slot, formula)`'s entry is in its model's table, if it has one
    /// (positions never move: entries are only added).
    #[inline]
    fn position(&self, key: &(u32, FormulaId)) -> Option<usize> {
        self.per_model.get(key.0 as usize)?.position(key.1)
    }

    /// The complete extension of `(slot, formula)`, if known at every world.
    pub fn complete(&self, key: &(u32, FormulaId)) -> Option<&WorldSet> {
        self.get(key).filter(|p| p.complete()).map(|p| &p.value)
    }

    /// Where the complete extension of `(slot, formula)` is, if known at
    /// every world: read it with [`ExtensionMemo::value_at`].
    #[inline]
    pub(crate) fn complete_position(&self, key: &(u32, FormulaId)) -> Option<usize> {
        self.position(key).filter(|&k| self.per_model[key.0 as usize].entries[k].complete())
    }

    /// The worlds where the formula at position `k` of `slot`'s table
    /// (from [`ExtensionMemo::complete_position`]) is known to hold.
    #[inline]
    pub(crate) fn value_at(&self, slot: u32, k: usize) -> &WorldSet {
        &self.per_model[slot as usize].entries[k].value
    }

    /// An estimate of the bytes the entries take: per entry, its two sets of
    /// worlds (2 bits a world) and about 96 bytes of table and handles.
    pub fn stored(&self) -> usize {
        self.stored
    }

    /// Record the value of `(slot, formula)` on the worlds `at` (`holds ⊆ at`);
    /// returns what is now known of it.
    #[cfg(test)]
    fn record(&mut self, key: (u32, FormulaId), n: usize, at: &WorldSet, holds: &WorldSet) -> &Partial {
        let found = self.position(&key);
        self.record_at(key, found, n, at, holds)
    }

    /// [`ExtensionMemo::record`] given where the entry is (`found`, from
    /// [`ExtensionMemo::position`]; `None` if it has none yet), so that
    /// [`Eval::on`] looks a formula up once.
    fn record_at<S: Worlds>(
        &mut self,
        key: (u32, FormulaId),
        found: Option<usize>,
        n: usize,
        at: &S,
        holds: &S,
    ) -> &Partial {
        let i = key.0 as usize;
        if i >= self.per_model.len() {
            self.per_model.resize_with(i + 1, ModelMemo::default);
        }
        let m = &mut self.per_model[i];
        match found {
            Some(k) => {
                let p = &mut m.entries[k];
                S::record(p, at, holds);
                p
            }
            None => {
                self.stored += 96 + n.div_ceil(4);
                let k = m.push(key.1, S::fresh(n, at, holds));
                &m.entries[k]
            }
        }
    }
}

/// How an evaluation holds its sets of worlds (`docs/algorithm.md`,
/// "Performance Optimization — the workspace"): the same computation on
/// either, which a test compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TruthPath {
    /// [`WorldSet`]s on every model.
    Sets,
    /// One machine word a set on a model of at most 64 worlds ([`WorldSet`]s
    /// on larger ones): no copies of 32-byte sets, no tests of their
    /// representation in every step.
    Words,
}

/// The sets of worlds (or classes) an evaluation works on: [`WorldSet`]s,
/// or the bits of one `u64` on a model of at most 64 worlds
/// ([`TruthPath`]). The memo keeps [`WorldSet`]s either way.
trait Worlds: Clone {
    /// The members in increasing order.
    type Members<'s>: Iterator<Item = usize>
    where
        Self: 's;
    /// The empty set over `n` worlds.
    fn none(n: usize) -> Self;
    /// Add world `w`.
    fn insert(&mut self, w: usize);
    /// Is world `w` a member?
    fn contains(&self, w: usize) -> bool;
    /// Is the set empty?
    fn is_empty(&self) -> bool;
    /// Intersect with `other`.
    fn and_with(&mut self, other: &Self);
    /// Remove the members of `other`.
    fn minus_with(&mut self, other: &Self);
    /// Unite with `other`.
    fn or_with(&mut self, other: &Self);
    /// The members in increasing order.
    fn members(&self) -> Self::Members<'_>;
    /// The members as bits, for a set over at most 128 worlds.
    fn small(&self) -> Option<u128>;
    /// The set over `n` worlds (at most 128) of the bits `bits`.
    fn from_small(n: usize, bits: u128) -> Self;
    /// Is every member among the worlds where `p` is known?
    fn within_known(&self, p: &Partial) -> bool;
    /// Keep the members where `p` is known to hold.
    fn and_value(&mut self, p: &Partial);
    /// Remove the members where `p` is known.
    fn minus_known(&mut self, p: &Partial);
    /// `p` is now known at `at`, and holds at `holds` (`holds ⊆ at`).
    fn record(p: &mut Partial, at: &Self, holds: &Self);
    /// The worlds where `p` is known to hold.
    fn value_of(p: &Partial) -> Self;
    /// A new entry over `n` worlds known at `at` and holding at `holds`.
    fn fresh(n: usize, at: &Self, holds: &Self) -> Partial;
}

impl Worlds for WorldSet {
    type Members<'s> = super::world_set::Members<'s>;
    #[inline]
    fn none(n: usize) -> Self {
        WorldSet::empty(n)
    }
    #[inline]
    fn insert(&mut self, w: usize) {
        WorldSet::insert(self, w)
    }
    #[inline]
    fn contains(&self, w: usize) -> bool {
        WorldSet::contains(self, w)
    }
    #[inline]
    fn is_empty(&self) -> bool {
        WorldSet::is_empty(self)
    }
    #[inline]
    fn and_with(&mut self, other: &Self) {
        WorldSet::and_with(self, other)
    }
    #[inline]
    fn minus_with(&mut self, other: &Self) {
        WorldSet::minus_with(self, other)
    }
    #[inline]
    fn or_with(&mut self, other: &Self) {
        WorldSet::or_with(self, other)
    }
    #[inline]
    fn members(&self) -> Self::Members<'_> {
        self.iter()
    }
    #[inline]
    fn small(&self) -> Option<u128> {
        WorldSet::small(self)
    }
    #[inline]
    fn from_small(n: usize, bits: u128) -> Self {
        WorldSet::from_small(n, bits)
    }
    #[inline]
    fn within_known(&self, p: &Partial) -> bool {
        self.is_subset(&p.known)
    }
    #[inline]
    fn and_value(&mut self, p: &Partial) {
        WorldSet::and_with(self, &p.value)
    }
    #[inline]
    fn minus_known(&mut self, p: &Partial) {
        WorldSet::minus_with(self, &p.known)
    }
    #[inline]
    fn record(p: &mut Partial, at: &Self, holds: &Self) {
        p.known.or_with(at);
        p.value.or_with(holds);
    }
    #[inline]
    fn value_of(p: &Partial) -> Self {
        p.value.clone()
    }
    #[inline]
    fn fresh(n: usize, at: &Self, holds: &Self) -> Partial {
        debug_assert!(at.universe() == n && holds.universe() == n, "sets over the model's worlds");
        Partial { known: at.clone(), value: holds.clone() }
    }
}

/// The members of one word of bits in increasing order.
struct WordMembers(u64);

impl Iterator for WordMembers {
    type Item = usize;
    #[inline]
    fn next(&mut self) -> Option<usize> {
        if self.0 == 0 {
            return None;
        }
        let w = self.0.trailing_zeros() as usize;
        self.0 &= self.0 - 1;
        Some(w)
    }
}

/// A set over at most 64 worlds (world `i` is bit `i`); the memo's sets of
/// such a model are inline, their first word all of their bits.
impl Worlds for u64 {
    type Members<'s> = WordMembers;
    #[inline]
    fn none(n: usize) -> Self {
        debug_assert!(n <= 64, "{n} worlds in one word");
        0
    }
    #[inline]
    fn insert(&mut self, w: usize) {
        *self |= 1 << w;
    }
    #[inline]
    fn contains(&self, w: usize) -> bool {
        w < 64 && *self >> w & 1 == 1
    }
    #[inline]
    fn is_empty(&self) -> bool {
        *self == 0
    }
    #[inline]
    fn and_with(&mut self, other: &Self) {
        *self &= other;
    }
    #[inline]
    fn minus_with(&mut self, other: &Self) {
        *self &= !other;
    }
    #[inline]
    fn or_with(&mut self, other: &Self) {
        *self |= other;
    }
    #[inline]
    fn members(&self) -> WordMembers {
        WordMembers(*self)
    }
    #[inline]
    fn small(&self) -> Option<u128> {
        Some(u128::from(*self))
    }
    #[inline]
    fn from_small(n: usize, bits: u128) -> Self {
        debug_assert!(n <= 64 && bits >> 64 == 0, "{n} worlds in one word");
        bits as u64
    }
    #[inline]
    fn within_known(&self, p: &Partial) -> bool {
        self & !p.known.first_word() == 0
    }
    #[inline]
    fn and_value(&mut self, p: &Partial) {
        *self &= p.value.first_word();
    }
    #[inline]
    fn minus_known(&mut self, p: &Partial) {
        *self &= !p.known.first_word();
    }
    #[inline]
    fn record(p: &mut Partial, at: &Self, holds: &Self) {
        p.known.or_first_word(*at);
        p.value.or_first_word(*holds);
    }
    #[inline]
    fn value_of(p: &Partial) -> Self {
        p.value.first_word()
    }
    #[inline]
    fn fresh(n: usize, at: &Self, holds: &Self) -> Partial {
        Partial { known: WorldSet::from_small(n, u128::from(*at)), value: WorldSet::from_small(n, u128::from(*holds)) }
    }
}

/// Evaluates formulas on one model; remembers the extensions it computed.
pub struct Truth<'m> {
    model: &'m PlausibilityModel,
    table: FormulaTable,
    memo: ExtensionMemo,
    path: TruthPath,
}

impl<'m> Truth<'m> {
    /// An evaluator for `model`.
    pub fn new(model: &'m PlausibilityModel) -> Self {
        Self::on_path(model, TruthPath::Words)
    }

    /// An evaluator for `model` holding its sets of worlds as `path` says.
    pub fn on_path(model: &'m PlausibilityModel, path: TruthPath) -> Self {
        Truth { model, table: FormulaTable::new(), memo: ExtensionMemo::default(), path }
    }

    /// `[φ]_M`: the worlds where `φ` holds.
    pub fn extension(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> WorldSet {
        self.extension_ref(language, reasoner, f).clone()
    }

    /// `[φ]_M`, borrowed from the evaluator's memo.
    pub fn extension_ref(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> &WorldSet {
        let id = self.table.intern(f);
        let eval = Eval { model: self.model, slot: 0, table: &self.table, language };
        eval.extension(self.path, reasoner, &mut self.memo, id)
    }

    /// `(M, w) ⊨ φ`.
    pub fn holds_at(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula, w: usize) -> bool {
        self.extension_ref(language, reasoner, f).contains(w)
    }
}

/// `[φ]_M` for the interned formula `id` on `model`, memoised in `memo` under
/// `(slot, id)` together with what was evaluated of its subformulas. `slot`
/// names the model: one memo may serve many models, each under its own slot.
pub fn extension_by_id<'c>(
    model: &PlausibilityModel,
    slot: u32,
    table: &FormulaTable,
    language: &Language,
    reasoner: &mut Reasoner,
    memo: &'c mut ExtensionMemo,
    id: FormulaId,
) -> &'c WorldSet {
    Eval { model, slot, table, language }.extension(TruthPath::Words, reasoner, memo, id)
}

/// The worlds of `need` where the interned formula `id` holds on `model`,
/// evaluating only what those worlds require (memoised as for [`extension_by_id`]).
#[allow(clippy::too_many_arguments)]
pub fn holds_on_by_id(
    model: &PlausibilityModel,
    slot: u32,
    table: &FormulaTable,
    language: &Language,
    reasoner: &mut Reasoner,
    memo: &mut ExtensionMemo,
    id: FormulaId,
    need: &WorldSet,
) -> WorldSet {
    uncut(Eval { model, slot, table, language }.holds(TruthPath::Words, reasoner, memo, id, need, &mut Poll::never()))
}

/// What one evaluation needs besides the reasoner and the memo: the model,
/// its slot in the memo, the formula table and the language.
pub(crate) struct Eval<'a> {
    model: &'a PlausibilityModel,
    slot: u32,
    table: &'a FormulaTable,
    language: &'a Language,
}

/// Classes of an agent whose per-class scratch lives on the stack.
const STACK_CLASSES: usize = 128;

impl<'a> Eval<'a> {
    /// An evaluation on `model`, remembered under `slot` in the memo it is given.
    pub(crate) fn new(
        model: &'a PlausibilityModel,
        slot: u32,
        table: &'a FormulaTable,
        language: &'a Language,
    ) -> Self {
        Eval { model, slot, table, language }
    }

    /// The worlds of `need` where the interned formula `id` holds, asking
    /// `poll` as it goes (one step per world's KB questions, one per world
    /// for each belief evaluated): `None` when it said stop, having
    /// remembered only the (sub)formulas it evaluated on every world it was
    /// asked about.
    pub(crate) fn holds_within(
        &self,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        id: FormulaId,
        need: &WorldSet,
        poll: &mut Poll<'_>,
    ) -> Option<WorldSet> {
        self.holds(TruthPath::Words, reasoner, memo, id, need, poll)
    }

    /// [`Eval::holds_within`] on a model of at most 64 worlds with the
    /// worlds of `need` as the bits of one word ([`TruthPath::Words`]): the
    /// bits of the worlds of `need` where `id` holds.
    #[inline]
    pub(crate) fn holds_word_within(
        &self,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        id: FormulaId,
        need: u64,
        poll: &mut Poll<'_>,
    ) -> Option<u64> {
        let n = self.model.len();
        debug_assert!(n <= 64 && (n == 64 || need >> n == 0), "a word over the worlds");
        self.on::<u64>(reasoner, memo, id, &need, poll)
    }

    /// `[id]_M`, borrowed from `memo`, its sets of worlds held as `path` says.
    fn extension<'c>(
        &self,
        path: TruthPath,
        reasoner: &mut Reasoner,
        memo: &'c mut ExtensionMemo,
        id: FormulaId,
    ) -> &'c WorldSet {
        let all = WorldSet::full(self.model.len());
        uncut(self.holds(path, reasoner, memo, id, &all, &mut Poll::never()));
        memo.complete(&(self.slot, id)).expect("an extension evaluated at every world")
    }

    /// The worlds of `need` (a set over the model's worlds) where `id`
    /// holds, its sets of worlds held as `path` says; `None` if `poll` stopped it.
    #[inline]
    fn holds(
        &self,
        path: TruthPath,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        id: FormulaId,
        need: &WorldSet,
        poll: &mut Poll<'_>,
    ) -> Option<WorldSet> {
        let n = self.model.len();
        debug_assert_eq!(need.universe(), n, "a set over another model's worlds");
        if path == TruthPath::Words && n <= 64 {
            let holds = self.on::<u64>(reasoner, memo, id, &need.first_word(), poll)?;
            Some(WorldSet::from_small(n, u128::from(holds)))
        } else {
            self.on(reasoner, memo, id, need, poll)
        }
    }

    /// The worlds of `need` where `id` holds (evaluated where not yet known);
    /// `None` if `poll` stopped it, with nothing of `id` recorded.
    fn on<S: Worlds>(
        &self,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        id: FormulaId,
        need: &S,
        poll: &mut Poll<'_>,
    ) -> Option<S> {
        let key = (self.slot, id);
        let mut missing = need.clone();
        let found = memo.position(&key);
        if let Some(k) = found {
            let p = &memo.per_model[self.slot as usize].entries[k];
            if need.within_known(p) {
                missing.and_value(p);
                return Some(missing);
            }
            missing.minus_known(p);
        }
        if missing.is_empty() {
            // Nothing asked (and nothing known): the empty set.
            return Some(S::none(self.model.len()));
        }
        let holds = self.compute_on(reasoner, memo, id, &missing, poll)?;
        let mut out = S::value_of(memo.record_at(key, found, self.model.len(), &missing, &holds));
        out.and_with(need);
        Some(out)
    }

    /// The worlds of `at` whose KB passes `test`, one poll step per world.
    fn kb_atom<S: Worlds>(
        &self,
        reasoner: &mut Reasoner,
        at: &S,
        poll: &mut Poll<'_>,
        test: impl Fn(&mut Reasoner, crate::kb::KbId) -> bool,
    ) -> Option<S> {
        let mut s = S::none(self.model.len());
        for w in at.members() {
            if poll.spend(1) {
                return None;
            }
            if test(reasoner, self.model.kb(w)) {
                s.insert(w);
            }
        }
        Some(s)
    }

    /// The worlds of `at` (none of them known yet) where `id` holds; `None`
    /// if `poll` stopped it.
    #[inline(never)]
    fn compute_on<S: Worlds>(
        &self,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        id: FormulaId,
        at: &S,
        poll: &mut Poll<'_>,
    ) -> Option<S> {
        let n = self.model.len();
        let language = self.language;
        Some(match self.table.node(id) {
            FormulaNode::True => at.clone(),
            FormulaNode::False => S::none(n),
            FormulaNode::In(c) => self.kb_atom(reasoner, at, poll, |r, kb| r.contains(kb, c))?,
            FormulaNode::Entailed(c) => {
                self.kb_atom(reasoner, at, poll, |r, kb| r.ask(language, kb, Query::Entails(c)))?
            }
            FormulaNode::Sat(c) => {
                self.kb_atom(reasoner, at, poll, |r, kb| r.ask(language, kb, Query::Satisfiable(c)))?
            }
            FormulaNode::Suc => self.kb_atom(reasoner, at, poll, |r, kb| r.ask(language, kb, Query::Success))?,
            FormulaNode::Not(g) => {
                let mut s = at.clone();
                s.minus_with(&self.on(reasoner, memo, g, at, poll)?);
                s
            }
            FormulaNode::And(ops) => {
                // A conjunct is evaluated only where the ones before it hold.
                let mut s = at.clone();
                for &g in self.table.operands(ops) {
                    if s.is_empty() {
                        break;
                    }
                    s = self.on(reasoner, memo, g, &s, poll)?;
                }
                s
            }
            FormulaNode::Or(ops) => {
                // A disjunct is evaluated only where the ones before it fail.
                let mut rest = at.clone();
                let mut s = S::none(n);
                for &g in self.table.operands(ops) {
                    if rest.is_empty() {
                        break;
                    }
                    let t = self.on(reasoner, memo, g, &rest, poll)?;
                    rest.minus_with(&t);
                    s.or_with(&t);
                }
                s
            }
            FormulaNode::Implies(a, b) => {
                let premise = self.on(reasoner, memo, a, at, poll)?;
                let mut s = at.clone();
                s.minus_with(&premise);
                s.or_with(&self.on(reasoner, memo, b, &premise, poll)?);
                s
            }
            FormulaNode::Iff(a, b) => {
                let a = self.on(reasoner, memo, a, at, poll)?;
                let b = self.on(reasoner, memo, b, at, poll)?;
                let mut neither = at.clone();
                neither.minus_with(&a);
                neither.minus_with(&b);
                let mut s = a;
                s.and_with(&b);
                s.or_with(&neither);
                s
            }
            FormulaNode::Believes { agent, condition, body } => {
                self.believes_on(reasoner, memo, agent.index(), condition, body, at, poll)?
            }
        })
    }

    /// The worlds of `at` where `B_a^ψ φ` holds: per class of `a` met by
    /// `at`, `ψ` on the class, then `φ` on its least-ranked `ψ`-worlds.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn believes_on<S: Worlds>(
        &self,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        a: usize,
        condition: Option<FormulaId>,
        body: FormulaId,
        at: &S,
        poll: &mut Poll<'_>,
    ) -> Option<S> {
        let n = self.model.len();
        // A few passes over the worlds: one poll step per world.
        if poll.spend(n) {
            return None;
        }
        let order = self.model.order();
        let (class, rank) = (order.classes_of(a), order.ranks_of(a));
        if let (None, Some(at_bits)) = (condition, at.small()) {
            return self.believes_small(reasoner, memo, (class, rank), body, at_bits, poll);
        }
        // Classes are numbered densely from 0 by first world
        // (`Plausibility`), so there are at most as many as worlds: sets and
        // tables of classes are sized by the worlds, which spares counting
        // the classes (a pass over the worlds) at every belief.
        let classes = n;
        let mut asked = S::none(classes);
        for w in at.members() {
            asked.insert(class[w] as usize);
        }
        let most = match condition {
            // Ranks are dense from 0 in every class (`Plausibility`), so
            // without a condition the least-ranked worlds of a class are
            // its rank-0 worlds: one pass, no scope and no minimum per class.
            // The same worlds as the general case below with `ψ = ⊤`
            // (`B[a | true] φ`), which the tests compare.
            None => {
                let mut most = S::none(n);
                for w in 0..n {
                    if rank[w] == 0 && asked.contains(class[w] as usize) {
                        most.insert(w);
                    }
                }
                most
            }
            Some(c) => {
                let mut scope = S::none(n);
                for (w, &k) in class.iter().enumerate() {
                    if asked.contains(k as usize) {
                        scope.insert(w);
                    }
                }
                let cond = self.on(reasoner, memo, c, &scope, poll)?;
                let mut stack = [u32::MAX; STACK_CLASSES];
                let mut heap = Vec::new();
                let best: &mut [u32] = if classes <= STACK_CLASSES {
                    &mut stack[..classes]
                } else {
                    heap.resize(classes, u32::MAX);
                    &mut heap
                };
                for w in cond.members() {
                    let k = class[w] as usize;
                    best[k] = best[k].min(rank[w]);
                }
                let mut most = S::none(n);
                for w in cond.members() {
                    if rank[w] == best[class[w] as usize] {
                        most.insert(w);
                    }
                }
                most
            }
        };
        let holds = self.on(reasoner, memo, body, &most, poll)?;
        let mut bad = S::none(classes);
        for w in most.members() {
            if !holds.contains(w) {
                bad.insert(class[w] as usize);
            }
        }
        let mut s = S::none(n);
        for w in at.members() {
            if !bad.contains(class[w] as usize) {
                s.insert(w);
            }
        }
        Some(s)
    }
}

impl Eval<'_> {
    /// [`Eval::believes_on`] without a condition on a model of at most 128
    /// worlds (`at` as bits): the same worlds, the sets of worlds and of
    /// classes held in one number each (classes are numbered densely from
    /// 0, so there are at most as many as worlds), the most plausible
    /// worlds of a class its rank-0 worlds.
    fn believes_small<S: Worlds>(
        &self,
        reasoner: &mut Reasoner,
        memo: &mut ExtensionMemo,
        (class, rank): (&[u32], &[u32]),
        body: FormulaId,
        at: u128,
        poll: &mut Poll<'_>,
    ) -> Option<S> {
        let n = self.model.len();
        let s = if n <= 64 {
            // One machine word a set: the same computation on `u64`.
            let most = rank0_of_asked(class, rank, n, at as u64);
            let holds = self.on(reasoner, memo, body, &S::from_small(n, u128::from(most)), poll)?;
            let holds = holds.small().expect("a set over the model's worlds is small") as u64;
            u128::from(keeping_belief(class, at as u64, most & !holds))
        } else {
            let most = rank0_of_asked(class, rank, n, at);
            let holds = self.on(reasoner, memo, body, &S::from_small(n, most), poll)?;
            let holds = holds.small().expect("a set over the model's worlds is small");
            keeping_belief(class, at, most & !holds)
        };
        Some(S::from_small(n, s))
    }
}

/// A set of at most 128 worlds (or classes) as the bits of one number.
trait SmallSet:
    Copy
    + PartialEq
    + std::ops::BitOr<Output = Self>
    + std::ops::BitAnd<Output = Self>
    + std::ops::Shl<u32, Output = Self>
    + std::ops::Shr<u32, Output = Self>
    + From<bool>
{
    /// The lowest member, `None` for the empty set.
    fn lowest(self) -> Option<u32>;
    /// The set without its lowest member.
    fn without_lowest(self) -> Self;
}

macro_rules! small_set {
    ($t:ty) => {
        impl SmallSet for $t {
            #[inline]
            fn lowest(self) -> Option<u32> {
                (self != 0).then(|| self.trailing_zeros())
            }
            #[inline]
            fn without_lowest(self) -> Self {
                self & self.wrapping_sub(1)
            }
        }
    };
}
small_set!(u64);
small_set!(u128);

/// The members of `m` in increasing order.
#[inline]
fn small_members<M: SmallSet>(mut m: M) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        let w = m.lowest()?;
        m = m.without_lowest();
        Some(w as usize)
    })
}

/// The rank-0 worlds (of `n`) of the classes that meet `at`.
#[inline]
fn rank0_of_asked<M: SmallSet>(class: &[u32], rank: &[u32], n: usize, at: M) -> M {
    let one = M::from(true);
    let asked = small_members(at).fold(M::from(false), |k, w| k | one << class[w]);
    let mut most = M::from(false);
    for w in 0..n {
        if rank[w] == 0 && asked >> class[w] & one == one {
            most = most | one << w as u32;
        }
    }
    most
}

/// The worlds of `at` whose class has none of the worlds `bad`.
#[inline]
fn keeping_belief<M: SmallSet>(class: &[u32], at: M, bad: M) -> M {
    let one = M::from(true);
    let bad = small_members(bad).fold(M::from(false), |k, w| k | one << class[w]);
    small_members(at).filter(|&w| bad >> class[w] & one != one).fold(M::from(false), |k, w| k | one << w as u32)
}

impl State {
    /// `s ⊨ φ`: `φ` holds at every designated world.
    pub fn satisfies(&self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> bool {
        let mut truth = Truth::new(self.model());
        let ext = truth.extension_ref(language, reasoner, f);
        self.designated().iter().all(|&w| ext.contains(w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// The small-set steps of a belief without a condition, on `u64` and
    /// on `u128`, against plain loops over the worlds, on pseudo-random
    /// orders (classes numbered by first world, ranks dense from 0 in every class).
    #[test]
    fn small_set_belief_steps_agree_with_plain_loops_on_both_widths() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = |m: u64| {
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (x >> 33) % m
        };
        for trial in 0..300 {
            let n = [1, 2, 3, 7, 31, 63, 64, 65, 100, 127, 128][trial % 11];
            // Classes by first world, ranks dense from 0 in every class.
            let mut class = Vec::with_capacity(n);
            let mut classes = 0u32;
            for _ in 0..n {
                let k = if classes == 0 || next(3) == 0 { classes } else { next(classes as u64) as u32 };
                classes = classes.max(k + 1);
                class.push(k);
            }
            let mut rank = vec![0u32; n];
            for k in 0..classes {
                let members: Vec<usize> = (0..n).filter(|&w| class[w] == k).collect();
                let levels = 1 + next(3) as u32;
                for (i, &w) in members.iter().enumerate() {
                    rank[w] = if i == 0 { 0 } else { next(u64::from(levels)) as u32 };
                }
                let mut used: Vec<u32> = members.iter().map(|&w| rank[w]).collect();
                used.sort_unstable();
                used.dedup();
                for &w in &members {
                    rank[w] = used.iter().position(|&r| r == rank[w]).unwrap() as u32;
                }
            }
            let random_set =
                |next: &mut dyn FnMut(u64) -> u64| (0..n).fold(0u128, |s, w| s | u128::from(next(2) == 1) << w);
            let (at, bad) = (random_set(&mut next), random_set(&mut next));
            let asked: Vec<bool> = (0..classes).map(|k| (0..n).any(|w| at >> w & 1 == 1 && class[w] == k)).collect();
            let want_most = (0..n).filter(|&w| rank[w] == 0 && asked[class[w] as usize]).fold(0u128, |s, w| s | 1 << w);
            let bad_classes: Vec<bool> =
                (0..classes).map(|k| (0..n).any(|w| bad >> w & 1 == 1 && class[w] == k)).collect();
            let want_kept =
                (0..n).filter(|&w| at >> w & 1 == 1 && !bad_classes[class[w] as usize]).fold(0u128, |s, w| s | 1 << w);
            assert_eq!(rank0_of_asked(&class, &rank, n, at), want_most, "n {n}");
            assert_eq!(keeping_belief(&class, at, bad), want_kept, "n {n}");
            if n <= 64 {
                assert_eq!(u128::from(rank0_of_asked(&class, &rank, n, at as u64)), want_most, "n {n}");
                assert_eq!(u128::from(keeping_belief(&class, at as u64, bad as u64)), want_kept, "n {n}");
            }
        }
    }

    #[test]
    fn the_memo_keeps_what_a_map_of_every_recording_keeps_for_small_and_large_ids() {
        let n = 5;
        let mut memo = ExtensionMemo::default();
        let mut want: HashMap<(u32, u32), (Vec<bool>, Vec<bool>)> = HashMap::new();
        let mut entries = 0;
        // Ids below and above the dense range, slots out of order, a formula recorded twice.
        let ids = [3, DENSE_IDS as u32 + 7, 0, 40, DENSE_IDS as u32 - 1, 3, DENSE_IDS as u32 + 7, 900];
        for (step, &id) in ids.iter().enumerate() {
            for slot in [2u32, 0, 5] {
                let (mut at, mut holds) = (WorldSet::empty(n), WorldSet::empty(n));
                for w in 0..n {
                    if (w + step + slot as usize) % 3 != 0 {
                        at.insert(w);
                        if (w * 7 + id as usize + step) % 2 == 0 {
                            holds.insert(w);
                        }
                    }
                }
                let e = want.entry((slot, id)).or_insert_with(|| {
                    entries += 1;
                    (vec![false; n], vec![false; n])
                });
                for w in 0..n {
                    e.0[w] |= at.contains(w);
                    e.1[w] |= holds.contains(w);
                }
                let p = memo.record((slot, FormulaId::new(id)), n, &at, &holds);
                assert_eq!((0..n).map(|w| p.covers_world(w)).collect::<Vec<_>>(), e.0);
            }
        }
        for slot in 0..7u32 {
            for id in [0, 1, 3, 40, 900, DENSE_IDS as u32 - 1, DENSE_IDS as u32, DENSE_IDS as u32 + 7] {
                let got = memo.get(&(slot, FormulaId::new(id))).map(|p| {
                    let known: Vec<bool> = (0..n).map(|w| p.covers_world(w)).collect();
                    let value: Vec<bool> = (0..n).map(|w| p.value().contains(w)).collect();
                    (known, value)
                });
                assert_eq!(got.as_ref(), want.get(&(slot, id)), "slot {slot}, formula {id}");
            }
        }
        assert_eq!(memo.stored(), entries * (96 + n.div_ceil(4)));
    }
}
