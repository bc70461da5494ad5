//! A loaded case: the task's language and plan library, the initial global
//! pointed model `(M, w*)`, people's words for it, and its checks
//! (`docs/algorithm.md`, "Cases"; paper, "Online Execution Problem": the input of each agent).

use crate::kb::Reasoner;
use crate::logic::{AgentId, Formula, Language, TimePointId};
use crate::model::State;
use crate::plan::PlanLibrary;
use crate::update::ActionModel;

/// People's words for the parts of a case.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CaseText {
    /// Agent names ("Robot"), by agent index.
    pub agents: Vec<String>,
    /// Variable names for people, by variable index.
    pub variables: Vec<String>,
    /// Value names ("the mug"), by variable and value index.
    pub values: Vec<Vec<String>>,
    /// Time point phrases ("pick up the mug"), by time point index.
    pub time_points: Vec<String>,
}

impl CaseText {
    /// The name of an agent for people.
    pub fn agent(&self, a: AgentId) -> &str {
        &self.agents[a.index()]
    }

    /// The phrase of a time point.
    pub fn time_point(&self, e: TimePointId) -> &str {
        &self.time_points[e.index()]
    }
}

/// A formula with its expected truth in the initial state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Check {
    /// The formula as written.
    pub text: String,
    /// The parsed formula.
    pub formula: Formula,
    /// Its expected truth at `(M, w*)`.
    pub expect: bool,
    /// Why, for people.
    pub why: Option<String>,
}

/// The outcome of one check.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct CheckResult {
    /// The formula as written.
    pub formula: String,
    /// Expected truth.
    pub expect: bool,
    /// Actual truth at `(M, w*)`.
    pub actual: bool,
}

/// A loaded case.
pub struct Case {
    /// Identifier (the file stem, or the registry id).
    pub id: String,
    /// Title for people.
    pub name: String,
    /// Family id (`breakfast`, `word_puzzle`, `sar`, `random`).
    pub family: String,
    /// Description paragraphs for people.
    pub description: Vec<String>,
    /// The behaviour EPike should show, for people and tests.
    pub expected_behaviour: Option<String>,
    /// People's words.
    pub text: CaseText,
    /// The ego agent (asked first after every action).
    pub ego: AgentId,
    /// The language of the task.
    pub language: Language,
    /// The task's reasoner (one solver and cache for every agent).
    pub reasoner: Reasoner,
    /// The plan library.
    pub library: PlanLibrary,
    /// The initial global pointed model `(M, {w*})`, compiled, history applied.
    pub initial: State,
    /// The actions taken before the case starts.
    pub history: Vec<ActionModel>,
    /// Formulas with their expected truth at `(M, w*)`.
    pub checks: Vec<Check>,
}

impl Case {
    /// Evaluate every check at `(M, w*)`.
    pub fn run_checks(&mut self) -> Vec<CheckResult> {
        let checks = self.checks.clone();
        checks
            .iter()
            .map(|c| CheckResult {
                formula: c.text.clone(),
                expect: c.expect,
                actual: self.initial.satisfies(&self.language, &mut self.reasoner, &c.formula),
            })
            .collect()
    }

    /// Agent `a`'s initial state `(M, cc_a(w*))`.
    pub fn initial_state_of(&self, a: AgentId) -> State {
        self.initial.local(a)
    }
}
