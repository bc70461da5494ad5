//! Plausibility models for `L_KB`: worlds carry knowledge bases (paper,
//! "Conditional Doxastic Logic on Knowledge Bases": `M = ⟨W, {≤_a}, KB⟩`).

use super::plausibility::Plausibility;
use crate::error::{Error, Result};
use crate::kb::KbId;
use std::rc::Rc;

/// Most worlds a model may have (also bounds every update's product).
pub const MAX_WORLDS: usize = 4096;

/// Index of a world in a model.
pub type WorldId = usize;

/// `M = ⟨W, {≤_a}, KB⟩`, with a name per world for people.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlausibilityModel {
    kbs: Vec<KbId>,
    names: Vec<Rc<str>>,
    order: Plausibility,
}

impl PlausibilityModel {
    /// A model from its worlds' KBs and names and the plausibility order.
    pub fn new(kbs: Vec<KbId>, names: Vec<String>, order: Plausibility) -> Result<Self> {
        Self::with_shared_names(kbs, names.into_iter().map(Rc::from).collect(), order)
    }

    /// [`PlausibilityModel::new`] with names that other models may share
    /// (updates and contraction keep them without copying).
    pub fn with_shared_names(kbs: Vec<KbId>, names: Vec<Rc<str>>, order: Plausibility) -> Result<Self> {
        if kbs.is_empty() {
            return Err(Error::invalid("worlds", "a model needs at least one world"));
        }
        if kbs.len() > MAX_WORLDS {
            return Err(Error::limit("worlds", format!("at most {MAX_WORLDS} worlds, got {}", kbs.len())));
        }
        if names.len() != kbs.len() || order.len() != kbs.len() {
            return Err(Error::invalid(
                "worlds",
                "names, KBs and the plausibility order disagree on the number of worlds",
            ));
        }
        Ok(PlausibilityModel { kbs, names, order })
    }

    /// Number of worlds.
    pub fn len(&self) -> usize {
        self.kbs.len()
    }

    /// Always false: a model has at least one world.
    pub fn is_empty(&self) -> bool {
        self.kbs.is_empty()
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.order.agents()
    }

    /// The knowledge base of world `w`.
    pub fn kb(&self, w: WorldId) -> KbId {
        self.kbs[w]
    }

    /// All worlds' knowledge bases.
    pub fn kbs(&self) -> &[KbId] {
        &self.kbs
    }

    /// The name of world `w`.
    pub fn name(&self, w: WorldId) -> &str {
        &self.names[w]
    }

    /// All world names.
    pub fn names(&self) -> &[Rc<str>] {
        &self.names
    }

    /// The plausibility order.
    pub fn order(&self) -> &Plausibility {
        &self.order
    }

    /// The world called `name`.
    pub fn world(&self, name: &str) -> Option<WorldId> {
        self.names.iter().position(|n| &**n == name)
    }
}
