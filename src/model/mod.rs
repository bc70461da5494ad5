//! Plausibility models whose worlds are knowledge bases, states, truth, and
//! bisimulation contraction (paper, "Background" and "Conditional Doxastic
//! Logic on Knowledge Bases"; `docs/algorithm.md`).

mod contraction;
mod plausibility;
mod plausibility_model;
mod state;
mod truth;
mod world_set;

pub(crate) use contraction::{canonical_hash_of, contract_parts, Canonical};
pub use plausibility::Plausibility;
pub use plausibility_model::{PlausibilityModel, WorldId, MAX_WORLDS};
pub use state::State;
pub use truth::{extension_by_id, holds_on_by_id, ExtensionMemo, Partial, Truth, TruthPath};
pub(crate) use truth::{uncut, Eval, Poll};
pub(crate) use world_set::full_word;
pub use world_set::{Members, WorldSet};
