//! Constraint knowledge bases on one incremental SAT solver (`docs/algorithm.md`;
//! paper, "Conditional Doxastic Logic on Knowledge Bases" and "Performance
//! Optimization"), with query engines that rarely need the solver
//! (`docs/algorithm.md`, "The KB query engine").

mod cores;
mod encoding;
mod engine;
mod exact;
pub(crate) mod hash;
mod reasoner;
mod witnesses;

pub use engine::{Engine, EXACT_MAX_ASSIGNMENTS};
pub use reasoner::{Clock, KbId, Query, Reasoner, ReasonerStats, TraceEntry, TracedQuery, MAX_KBS};
pub use witnesses::SLOTS as WITNESS_SLOTS;
