//! Cases: case files, their registry, the compact belief description,
//! loaded cases, their summary, and the random task generator (`docs/algorithm.md`, "Cases").

mod beliefs;
mod case;
mod case_file;
mod generator;
mod index;
mod summary;

pub use beliefs::{product, BeliefPiece, LocalModel, Opinion};
pub use case::{Case, CaseText, Check, CheckResult};
pub use case_file::{load_case, load_case_file, MAX_CHECKS, MAX_HISTORY};
pub use generator::{
    Knower, RandomTask, CONSTRAINT_TRIES, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, MAX_RANDOM_DOMAIN,
    MAX_RANDOM_VARIABLES, MIN_RANDOM_DOMAIN, MIN_RANDOM_VARIABLES,
};
pub use index::{CaseEntry, CaseIndex, FamilyEntry};
pub use summary::{CaseAgent, CaseCheck, CaseSummary, NamedConstraint};
