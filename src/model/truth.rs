//! Truth of `L_KB` formulas (paper, "Background" and "Conditional Doxastic
//! Logic on Knowledge Bases"): `in(c)`, `entailed(c)`, `sat(c)`, `suc` at a
//! world's KB, and `(M,w) ⊨ B_a^ψ φ` iff `min_a([ψ] ∩ cc_a(w)) ⊆ [φ]`.
//!
//! Truth is computed as extensions `[φ]_M` over all worlds at once. Formulas
//! are interned in a [`FormulaTable`] and evaluated by id: each subformula's
//! extension is memoised per (model, formula id), and every KB question goes
//! through the reasoner's cache (`docs/algorithm.md`, "The workspace").

use super::plausibility_model::PlausibilityModel;
use super::state::State;
use super::world_set::WorldSet;
use crate::kb::hash::FastMap;
use crate::kb::{Query, Reasoner};
use crate::logic::{Formula, FormulaId, FormulaNode, FormulaTable, Language};

/// Extensions remembered per (model slot, interned formula): the memo that
/// [`extension_by_id`] fills, one per set of models sharing a [`FormulaTable`].
/// One small table per model slot, so that a model's extensions sit together
/// (a single table over every model and formula misses the processor's caches).
#[derive(Default)]
pub struct ExtensionMemo {
    per_model: Vec<FastMap<FormulaId, WorldSet>>,
}

impl ExtensionMemo {
    /// Is the extension of `(slot, formula)` remembered?
    pub fn contains_key(&self, key: &(u32, FormulaId)) -> bool {
        self.get(key).is_some()
    }

    /// The remembered extension of `(slot, formula)`.
    pub fn get(&self, key: &(u32, FormulaId)) -> Option<&WorldSet> {
        self.per_model.get(key.0 as usize).and_then(|m| m.get(&key.1))
    }

    /// Remember the extension of `(slot, formula)`.
    pub fn insert(&mut self, key: (u32, FormulaId), set: WorldSet) {
        let i = key.0 as usize;
        if i >= self.per_model.len() {
            self.per_model.resize_with(i + 1, FastMap::default);
        }
        self.per_model[i].insert(key.1, set);
    }
}

impl std::ops::Index<&(u32, FormulaId)> for ExtensionMemo {
    type Output = WorldSet;
    fn index(&self, key: &(u32, FormulaId)) -> &WorldSet {
        self.get(key).expect("an extension that was remembered")
    }
}

/// Evaluates formulas on one model; remembers the extensions it computed.
pub struct Truth<'m> {
    model: &'m PlausibilityModel,
    table: FormulaTable,
    memo: ExtensionMemo,
}

impl<'m> Truth<'m> {
    /// An evaluator for `model`.
    pub fn new(model: &'m PlausibilityModel) -> Self {
        Truth { model, table: FormulaTable::new(), memo: ExtensionMemo::default() }
    }

    /// `[φ]_M`: the worlds where `φ` holds.
    pub fn extension(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> WorldSet {
        self.extension_ref(language, reasoner, f).clone()
    }

    /// `[φ]_M`, borrowed from the evaluator's memo.
    pub fn extension_ref(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> &WorldSet {
        let id = self.table.intern(f);
        extension_by_id(self.model, 0, &self.table, language, reasoner, &mut self.memo, id)
    }

    /// `(M, w) ⊨ φ`.
    pub fn holds_at(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula, w: usize) -> bool {
        self.extension_ref(language, reasoner, f).contains(w)
    }
}

/// `[φ]_M` for the interned formula `id` on `model`, memoised in `memo` under
/// `(slot, id)` together with the extensions of its subformulas. `slot` names
/// the model: one memo may serve many models, each under its own slot.
pub fn extension_by_id<'c>(
    model: &PlausibilityModel,
    slot: u32,
    table: &FormulaTable,
    language: &Language,
    reasoner: &mut Reasoner,
    memo: &'c mut ExtensionMemo,
    id: FormulaId,
) -> &'c WorldSet {
    let eval = Eval { model, slot, table, language };
    eval.get(reasoner, memo, id)
}

/// What one evaluation needs besides the reasoner and the memo.
struct Eval<'a> {
    model: &'a PlausibilityModel,
    slot: u32,
    table: &'a FormulaTable,
    language: &'a Language,
}

/// Classes of an agent whose per-class scratch lives on the stack.
const STACK_CLASSES: usize = 128;

impl Eval<'_> {
    fn get<'c>(&self, reasoner: &mut Reasoner, memo: &'c mut ExtensionMemo, id: FormulaId) -> &'c WorldSet {
        let key = (self.slot, id);
        if !memo.contains_key(&key) {
            let s = self.compute(reasoner, memo, id);
            memo.insert(key, s);
        }
        &memo[&key]
    }

    fn kb_atom(&self, reasoner: &mut Reasoner, test: impl Fn(&mut Reasoner, crate::kb::KbId) -> bool) -> WorldSet {
        let mut s = WorldSet::empty(self.model.len());
        for w in 0..self.model.len() {
            if test(reasoner, self.model.kb(w)) {
                s.insert(w);
            }
        }
        s
    }

    fn compute(&self, reasoner: &mut Reasoner, memo: &mut ExtensionMemo, id: FormulaId) -> WorldSet {
        let n = self.model.len();
        let language = self.language;
        match self.table.node(id) {
            FormulaNode::True => WorldSet::full(n),
            FormulaNode::False => WorldSet::empty(n),
            FormulaNode::In(c) => self.kb_atom(reasoner, |r, kb| r.contains(kb, c)),
            FormulaNode::Entailed(c) => self.kb_atom(reasoner, |r, kb| r.ask(language, kb, Query::Entails(c))),
            FormulaNode::Sat(c) => self.kb_atom(reasoner, |r, kb| r.ask(language, kb, Query::Satisfiable(c))),
            FormulaNode::Suc => self.kb_atom(reasoner, |r, kb| r.ask(language, kb, Query::Success)),
            FormulaNode::Not(g) => self.get(reasoner, memo, g).complement(),
            FormulaNode::And(ops) => {
                let mut s = WorldSet::full(n);
                for &g in self.table.operands(ops) {
                    s.and_with(self.get(reasoner, memo, g));
                }
                s
            }
            FormulaNode::Or(ops) => {
                let mut s = WorldSet::empty(n);
                for &g in self.table.operands(ops) {
                    s.or_with(self.get(reasoner, memo, g));
                }
                s
            }
            FormulaNode::Implies(a, b) => {
                let mut s = self.get(reasoner, memo, a).complement();
                s.or_with(self.get(reasoner, memo, b));
                s
            }
            FormulaNode::Iff(a, b) => {
                let a = self.get(reasoner, memo, a).clone();
                let b = self.get(reasoner, memo, b);
                a.and(b).or(&a.complement().and(&b.complement()))
            }
            FormulaNode::Believes { agent, condition, body } => {
                let cond = match condition {
                    Some(c) => self.get(reasoner, memo, c).clone(),
                    None => WorldSet::full(n),
                };
                let body = self.get(reasoner, memo, body);
                believes(self.model, agent.0 as usize, &cond, body)
            }
        }
    }
}

/// `[B_a^ψ φ]` from `[ψ]` and `[φ]`: per class of `a`, the least rank among
/// `[ψ]`-worlds, then whether all of those are `[φ]`-worlds.
fn believes(model: &PlausibilityModel, a: usize, cond: &WorldSet, body: &WorldSet) -> WorldSet {
    let order = model.order();
    let (class, rank) = (order.classes_of(a), order.ranks_of(a));
    let classes = order.class_count(a);
    let mut stack = [u32::MAX; STACK_CLASSES];
    let mut heap = Vec::new();
    let best: &mut [u32] = if classes <= STACK_CLASSES {
        &mut stack[..classes]
    } else {
        heap.resize(classes, u32::MAX);
        &mut heap
    };
    for w in cond.iter() {
        let k = class[w] as usize;
        best[k] = best[k].min(rank[w]);
    }
    let mut bad = WorldSet::empty(classes);
    for w in cond.iter() {
        let k = class[w] as usize;
        if rank[w] == best[k] && !body.contains(w) {
            bad.insert(k);
        }
    }
    let mut s = WorldSet::empty(model.len());
    for (w, &k) in class.iter().enumerate() {
        if !bad.contains(k as usize) {
            s.insert(w);
        }
    }
    s
}

impl State {
    /// `s ⊨ φ`: `φ` holds at every designated world.
    pub fn satisfies(&self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> bool {
        let mut truth = Truth::new(self.model());
        let ext = truth.extension_ref(language, reasoner, f);
        self.designated().iter().all(|&w| ext.contains(w))
    }
}
