//! Action models, the action-priority update and the paper's actions
//! (paper, "Dynamic Model of Evolution"; `docs/algorithm.md`).

mod action_model;
pub mod actions;
mod product;

pub(crate) use product::{product_world_name, ProductParts};

pub use action_model::{ActionKind, ActionModel, Event, PostLiteral, MAX_EVENTS};
pub use actions::{Predecessor, MAX_PREDECESSORS};
