//! The action-priority update `s ⊗ A` (Baltag & Smets 2008; `docs/algorithm.md`).
//!
//! Worlds are the pairs `(w, σ)` with `(M, w) ⊨ pre(σ)`, each KB changed by
//! `post(σ)`; for agent `a`, `(w,σ) ~_a (w',σ')` iff `w ~_a w'` and
//! `σ ~_a σ'`, and `(w,σ) ≤_a (w',σ')` iff `σ <_a σ'`, or `σ ≃_a σ'` and
//! `w ≤_a w'` — inside a class, the lexicographic order of
//! (event rank, world rank), re-densified. Designated: surviving pairs of
//! designated worlds and designated events. The result is contracted.

use super::action_model::ActionModel;
use crate::error::{Error, ErrorKind, Result};
use crate::kb::Reasoner;
use crate::logic::Language;
use crate::model::{uncut, Plausibility, PlausibilityModel, Poll, State, Truth, WorldSet, MAX_WORLDS};
use std::rc::Rc;

/// An update's product with the pair `(w, σ)` each of its worlds comes from.
type Traced = (State, Vec<(usize, usize)>);

impl State {
    /// `s ⊗ A`, contracted. Fails if no designated pair survives (the action
    /// is not applicable) or the product exceeds [`MAX_WORLDS`].
    pub fn update(&self, language: &Language, reasoner: &mut Reasoner, action: &ActionModel) -> Result<State> {
        self.product(language, reasoner, action).map(|s| s.contracted())
    }

    /// `s ⊗ A` without contraction (for tests of the definition).
    pub fn product(&self, language: &Language, reasoner: &mut Reasoner, action: &ActionModel) -> Result<State> {
        self.product_traced(language, reasoner, action).map(|(s, _)| s)
    }

    /// `s ⊗ A` without contraction, with the pair `(w, σ)` each new world comes from.
    pub fn product_traced(
        &self,
        language: &Language,
        reasoner: &mut Reasoner,
        action: &ActionModel,
    ) -> Result<(State, Vec<(usize, usize)>)> {
        if action.order().agents() != self.model().agents() {
            return Err(Error::invalid("", "the action and the model have different numbers of agents"));
        }
        let mut truth = Truth::new(self.model());
        let pres: Vec<_> =
            action.events().iter().map(|e| truth.extension(language, reasoner, &e.precondition)).collect();
        self.product_given(reasoner, action, &pres)
    }

    /// [`Self::product_traced`] with the extensions of the events' preconditions
    /// on this state's model already computed (`pres[σ] = [pre(σ)]`), e.g. from
    /// a cache of truth.
    pub fn product_given(
        &self,
        reasoner: &mut Reasoner,
        action: &ActionModel,
        pres: &[WorldSet],
    ) -> Result<(State, Vec<(usize, usize)>)> {
        self.product_within(reasoner, action, pres, &mut Poll::never()).map(uncut)
    }

    /// [`Self::product_given`], asking `poll` once per world of the product
    /// as its KBs are edited and once per agent as its order is built; `Ok(None)`
    /// if it said stop (the KBs edited so far stay interned in the reasoner).
    pub(crate) fn product_within(
        &self,
        reasoner: &mut Reasoner,
        action: &ActionModel,
        pres: &[WorldSet],
        poll: &mut Poll<'_>,
    ) -> Result<Option<Traced>> {
        let model = self.model();
        if action.order().agents() != model.agents() {
            return Err(Error::invalid("", "the action and the model have different numbers of agents"));
        }
        if pres.len() != action.events().len() {
            return Err(Error::invalid("", "one precondition extension is needed per event"));
        }
        let mut pairs = Vec::with_capacity(model.len());
        for w in 0..model.len() {
            for (s, pre) in pres.iter().enumerate() {
                if pre.contains(w) {
                    pairs.push((w, s));
                }
            }
            if pairs.len() > MAX_WORLDS {
                return Err(Error::limit("", format!("the update would have more than {MAX_WORLDS} worlds")));
            }
        }
        let designated: Vec<usize> = pairs
            .iter()
            .enumerate()
            .filter(|(_, (w, s))| self.designated().binary_search(w).is_ok() && action.designated().contains(s))
            .map(|(i, _)| i)
            .collect();
        if designated.is_empty() {
            return Err(Error {
                location: String::new(),
                kind: ErrorKind::NotApplicable(
                    "no designated event's precondition holds at a designated world".to_string(),
                ),
            });
        }
        let mut kbs = Vec::with_capacity(pairs.len());
        for &(w, s) in &pairs {
            let post = &action.events()[s].postcondition;
            if poll.spend(1 + post.len()) {
                return Ok(None);
            }
            let mut kb = model.kb(w);
            for lit in post {
                kb = reasoner.edit(kb, lit.constraint, lit.add);
            }
            kbs.push(kb);
        }
        let names = pairs
            .iter()
            .map(|&(w, s)| {
                if action.events().len() == 1 {
                    model.names()[w].clone()
                } else {
                    Rc::from(format!("{}.{}", model.name(w), action.events()[s].name))
                }
            })
            .collect();
        let (wo, eo) = (model.order(), action.order());
        let agents = model.agents();
        let width = eo.len() as u32;
        let mut class = Vec::with_capacity(agents * pairs.len());
        let mut rank = Vec::with_capacity(agents * pairs.len());
        for a in 0..agents {
            if poll.spend(pairs.len()) {
                return Ok(None);
            }
            // Class labels and lexicographic ranks, agent after agent;
            // Plausibility::from_flat renumbers and densifies.
            let (wc, ec, wr, er) = (wo.classes_of(a), eo.classes_of(a), wo.ranks_of(a), eo.ranks_of(a));
            class.extend(pairs.iter().map(|&(w, s)| wc[w] * width + ec[s]));
            rank.extend(pairs.iter().map(|&(w, s)| er[s] * MAX_WORLDS as u32 + wr[w]));
        }
        let order = Plausibility::from_flat(agents, pairs.len(), class, rank);
        let model = PlausibilityModel::with_shared_names(kbs, names, order)?;
        Ok(Some((State::new(Rc::new(model), designated)?, pairs)))
    }
}
