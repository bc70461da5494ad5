//! States `s = (M, W_d)`: a model with designated worlds; perspectives and
//! global states (paper, "Background": multi-pointed models, `min_a(cc_a(w))`).

use super::plausibility_model::{PlausibilityModel, WorldId};
use crate::error::{Error, Result};
use crate::kb::KbId;
use crate::logic::AgentId;
use std::rc::Rc;

/// A (multi-)pointed plausibility model `(M, W_d)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct State {
    model: Rc<PlausibilityModel>,
    designated: Vec<WorldId>,
}

impl State {
    /// A state; the designated worlds must be non-empty and exist.
    pub fn new(model: Rc<PlausibilityModel>, mut designated: Vec<WorldId>) -> Result<Self> {
        designated.sort_unstable();
        designated.dedup();
        if designated.is_empty() {
            return Err(Error::invalid("designated", "a state needs at least one designated world"));
        }
        if let Some(&w) = designated.iter().find(|&&w| w >= model.len()) {
            return Err(Error::invalid("designated", format!("no world {w}")));
        }
        Ok(State { model, designated })
    }

    /// The model.
    pub fn model(&self) -> &PlausibilityModel {
        &self.model
    }

    /// The shared model handle.
    pub fn model_rc(&self) -> &Rc<PlausibilityModel> {
        &self.model
    }

    /// The designated worlds `W_d`, sorted.
    pub fn designated(&self) -> &[WorldId] {
        &self.designated
    }

    /// Is the state global (`|W_d| = 1`)?
    pub fn is_global(&self) -> bool {
        self.designated.len() == 1
    }

    fn with(&self, designated: Vec<WorldId>) -> State {
        let mut designated = designated;
        designated.sort_unstable();
        designated.dedup();
        State { model: self.model.clone(), designated }
    }

    /// `(M, min_a(W_d))`: what agent `a` believes of this state (the root of a search).
    pub fn believed_by(&self, a: AgentId) -> State {
        self.with(self.model.order().min(a.index(), self.designated.iter().copied()))
    }

    /// `(M, min_a(cc_a(W_d)))`: agent `a`'s most plausible worlds from every designated world.
    pub fn perspective(&self, a: AgentId) -> State {
        let order = self.model.order();
        let a = a.index();
        let mut out = Vec::new();
        for &w in &self.designated {
            out.extend(order.min(a, order.cc(a, w)));
        }
        self.with(out)
    }

    /// `(M, cc_a(W_d))`: every world agent `a` finds plausible (an agent's own state).
    pub fn local(&self, a: AgentId) -> State {
        let order = self.model.order();
        let mut out = Vec::new();
        for &w in &self.designated {
            out.extend(order.cc(a.index(), w));
        }
        self.with(out)
    }

    /// The global states `(M, w)`, one per designated world.
    pub fn split(&self) -> Vec<State> {
        self.designated.iter().map(|&w| self.with(vec![w])).collect()
    }

    /// The same state with every world's KB changed by `f` (then contracted).
    pub fn map_kbs(&self, mut f: impl FnMut(KbId) -> KbId) -> State {
        let m = &self.model;
        let kbs = m.kbs().iter().map(|&kb| f(kb)).collect();
        let model = PlausibilityModel::with_shared_names(kbs, m.names().to_vec(), m.order().clone())
            .expect("changing KBs keeps the shape of a valid model");
        State { model: Rc::new(model), designated: self.designated.clone() }.contracted()
    }

    /// The same model pointed at other worlds.
    pub fn pointed_at(&self, designated: Vec<WorldId>) -> Result<State> {
        State::new(self.model.clone(), designated)
    }
}
