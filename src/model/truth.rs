//! Truth of `L_KB` formulas (paper, "Background" and "Conditional Doxastic
//! Logic on Knowledge Bases"): `in(c)`, `entailed(c)`, `sat(c)`, `suc` at a
//! world's KB, and `(M,w) ⊨ B_a^ψ φ` iff `min_a([ψ] ∩ cc_a(w)) ⊆ [φ]`.
//!
//! Truth is computed as extensions `[φ]_M` over all worlds at once; each
//! subformula's extension is memoised per model, and every KB question goes
//! through the reasoner's cache.

use super::plausibility_model::PlausibilityModel;
use super::state::State;
use super::world_set::WorldSet;
use crate::kb::{Query, Reasoner};
use crate::logic::{Formula, Language};
use std::collections::HashMap;

/// Evaluates formulas on one model; remembers the extensions it computed.
pub struct Truth<'m> {
    model: &'m PlausibilityModel,
    memo: HashMap<Formula, WorldSet>,
}

impl<'m> Truth<'m> {
    /// An evaluator for `model`.
    pub fn new(model: &'m PlausibilityModel) -> Self {
        Truth { model, memo: HashMap::new() }
    }

    /// `[φ]_M`: the worlds where `φ` holds.
    pub fn extension(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> WorldSet {
        if let Some(s) = self.memo.get(f) {
            return s.clone();
        }
        let s = self.compute(language, reasoner, f);
        self.memo.insert(f.clone(), s.clone());
        s
    }

    /// `(M, w) ⊨ φ`.
    pub fn holds_at(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula, w: usize) -> bool {
        self.extension(language, reasoner, f).contains(w)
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

    fn compute(&mut self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> WorldSet {
        let n = self.model.len();
        match f {
            Formula::True => WorldSet::full(n),
            Formula::False => WorldSet::empty(n),
            Formula::In(c) => self.kb_atom(reasoner, |r, kb| r.contains(kb, *c)),
            Formula::Entailed(c) => self.kb_atom(reasoner, |r, kb| r.ask(language, kb, Query::Entails(*c))),
            Formula::Sat(c) => self.kb_atom(reasoner, |r, kb| r.ask(language, kb, Query::Satisfiable(*c))),
            Formula::Suc => self.kb_atom(reasoner, |r, kb| r.ask(language, kb, Query::Success)),
            Formula::Not(g) => self.extension(language, reasoner, g).complement(),
            Formula::And(gs) => {
                let mut s = WorldSet::full(n);
                for g in gs {
                    s = s.and(&self.extension(language, reasoner, g));
                }
                s
            }
            Formula::Or(gs) => {
                let mut s = WorldSet::empty(n);
                for g in gs {
                    s = s.or(&self.extension(language, reasoner, g));
                }
                s
            }
            Formula::Implies(a, b) => {
                let a = self.extension(language, reasoner, a);
                a.complement().or(&self.extension(language, reasoner, b))
            }
            Formula::Iff(a, b) => {
                let a = self.extension(language, reasoner, a);
                let b = self.extension(language, reasoner, b);
                a.and(&b).or(&a.complement().and(&b.complement()))
            }
            Formula::Believes { agent, condition, body } => {
                let cond = match condition {
                    Some(c) => self.extension(language, reasoner, c),
                    None => WorldSet::full(n),
                };
                let body = self.extension(language, reasoner, body);
                let order = self.model.order();
                let a = agent.0 as usize;
                // Per class: the least rank among [ψ]-worlds, then whether all of those are φ-worlds.
                let classes = order.class_count(a);
                let mut best = vec![u32::MAX; classes];
                for w in cond.iter() {
                    let k = order.class(a, w) as usize;
                    best[k] = best[k].min(order.rank(a, w));
                }
                let mut ok = vec![true; classes];
                for w in cond.iter() {
                    let k = order.class(a, w) as usize;
                    if order.rank(a, w) == best[k] && !body.contains(w) {
                        ok[k] = false;
                    }
                }
                let mut s = WorldSet::empty(n);
                for w in 0..n {
                    if ok[order.class(a, w) as usize] {
                        s.insert(w);
                    }
                }
                s
            }
        }
    }
}

impl State {
    /// `s ⊨ φ`: `φ` holds at every designated world.
    pub fn satisfies(&self, language: &Language, reasoner: &mut Reasoner, f: &Formula) -> bool {
        let ext = Truth::new(self.model()).extension(language, reasoner, f);
        self.designated().iter().all(|&w| ext.contains(w))
    }
}
