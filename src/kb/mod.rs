//! Constraint knowledge bases on one incremental SAT solver (DESIGN.md §2;
//! paper, "Conditional Doxastic Logic on Knowledge Bases" and "Performance
//! Optimization").

mod encoding;
pub(crate) mod hash;
mod reasoner;

pub use reasoner::{KbId, Query, Reasoner, ReasonerStats, TraceEntry, TracedQuery, MAX_KBS};
