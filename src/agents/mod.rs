//! The online agents and the team simulator (paper, "Online Execution
//! Problem" and "Experiment Results"; `docs/algorithm.md`).

mod agent;
mod first_decision;
mod kept_trees;
mod limits;
mod open_model;
mod open_run;
mod reply;
mod request;
mod run_view;
mod session;
mod simulator;
mod words;

pub use agent::{AgentKind, Decision, TeamAgent};
pub use first_decision::{DecideRequest, FirstDecision};
pub use kept_trees::KeptTrees;
pub use limits::{Labels, Limits, RandomLimits, RunDefaults, RunLimits};
pub use open_model::{ModelSummary, OpenModel};
pub use open_run::{OpenRun, RunData, RunStateData};
pub use reply::{file_and_id, ErrorData, Handled, Reply};
pub use request::{GeneratedCase, RandomTaskParams, RandomTaskRequest, RunRequest, SeedValue};
pub use run_view::{
    RunChange, RunCursor, RunStateView, StateRequest, StateSpec, TreeInfo, TreeNodeInfo, MAX_TREE_VIEW_NODES,
};
pub use session::{ActionChoice, Person, Progress, RunEvent, RunSession, Status, MAX_KEPT_TREE_NODES, MAX_RUN_EVENTS};
pub use simulator::{
    run_team, Advance, BeliefChange, DecisionRecord, Outcome, RunOptions, RunRecord, Simulation, StepRecord,
    StepStates, DEFAULT_MAX_STEPS, MAX_PATIENCE, MAX_STEPS,
};
pub use words::{
    act_phrase, act_sentence, constraint_words, decision_words, formula_sentence, people_words, question_sentence,
    step_words, world_label, world_words, DecisionWords, StateWords, StepWords,
};
