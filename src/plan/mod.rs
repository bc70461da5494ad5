//! Plan libraries, their knowledge-base encoding, and feasible subplans
//! (paper, "Task Representation & Encoding").

mod cycles;
mod library;
mod subplans;

pub use cycles::{elementary_cycles, MAX_CYCLES, MAX_CYCLE_SEARCH_STEPS};
pub use library::{OrderingConstraint, PlanLibrary};
pub use subplans::{feasible_subplans, MAX_SUBPLANS};
