//! The online agents and the team simulator (paper, "Online Execution
//! Problem" and "Experiment Results"; `docs/algorithm.md`).

mod agent;
mod simulator;
mod words;

pub use agent::{AgentKind, Decision, TeamAgent};
pub use simulator::{
    run_team, Advance, BeliefChange, DecisionRecord, Outcome, RunOptions, RunRecord, Simulation, StepRecord,
    DEFAULT_MAX_STEPS, MAX_PATIENCE, MAX_STEPS,
};
pub use words::{act_words, constraint_words, formula_words};
