//! Cases: case files, their registry, the compact belief description, and
//! loaded cases (DESIGN.md §3).

mod beliefs;
mod case;
mod case_file;
mod index;

pub use beliefs::{product, BeliefPiece, LocalModel, Opinion};
pub use case::{Case, CaseText, Check, CheckResult};
pub use case_file::{load_case, load_case_file, MAX_CHECKS, MAX_HISTORY};
pub use index::{CaseEntry, CaseIndex, FamilyEntry};
