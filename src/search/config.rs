//! How one MCTS is configured (paper, "Overall Algorithm": "Our MCTS
//! algorithm can be configured on (1) the termination conditions, including
//! the horizon k, (2) which types of actions to consider for both the ego
//! agent and the other agents, and (3) the penalties for communication").

use super::act::Penalties;
use super::candidates::ActionTypes;
use crate::error::{Error, Result};
use crate::logic::AgentId;

/// Default number of MCTS iterations per decision.
pub const DEFAULT_ITERATIONS: u32 = 1000;
/// Most iterations one decision may be given.
pub const MAX_ITERATIONS: u32 = 1_000_000;
/// Default limit on the nodes of one search tree.
pub const DEFAULT_MAX_NODES: usize = 200_000;
/// Default limit on what a run's workspace may store, in estimated bytes
/// ([`Workspace::stored`](super::Workspace::stored)): a search stops when
/// the workspace holds this much (`docs/algorithm.md`, "Limits").
pub const DEFAULT_MAX_STORED: usize = 384 << 20;

/// Which subroutine of Algorithm 1 the search serves; decides the termination test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Goal {
    /// `SearchAction`: failure 0, success 1, horizon reached 1.
    SearchAction,
    /// `ExplainFailure`: done (1) when every agent believes execution failed.
    ExplainFailure,
    /// `AskIfFailure`: done (1) when the ego is sure whether execution failed.
    AskIfFailure,
    /// `ExplainSuccess`: done (1) when every agent believes execution succeeded.
    ExplainSuccess,
}

impl Goal {
    /// Every goal, in the order of the enum.
    pub const ALL: [Goal; 4] = [Goal::SearchAction, Goal::ExplainFailure, Goal::AskIfFailure, Goal::ExplainSuccess];

    /// The goal's one name on the wire and in run records (`SearchAction`, …: the subroutine's name).
    pub fn wire_name(self) -> &'static str {
        match self {
            Goal::SearchAction => "SearchAction",
            Goal::ExplainFailure => "ExplainFailure",
            Goal::AskIfFailure => "AskIfFailure",
            Goal::ExplainSuccess => "ExplainSuccess",
        }
    }

    /// What the subroutine does, for people ("looking for the best next action").
    pub fn label(self) -> &'static str {
        match self {
            Goal::SearchAction => "looking for the best next action",
            Goal::ExplainFailure => "explaining that the task failed",
            Goal::AskIfFailure => "asking whether the task failed",
            Goal::ExplainSuccess => "telling that the task succeeded",
        }
    }
}

/// The configuration of one search.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MctsConfig {
    /// The subroutine.
    pub goal: Goal,
    /// The ego agent.
    pub ego: AgentId,
    /// What the ego may do.
    pub ego_actions: ActionTypes,
    /// What the other agents may do.
    pub other_actions: ActionTypes,
    /// Penalties of communication.
    pub penalties: Penalties,
    /// UCB1 exploration constant.
    pub exploration: f64,
    /// Horizon `k`: execution actions simulated before a path counts as not failed.
    pub horizon: u32,
    /// Most actions on one search path (only executions count toward the horizon).
    pub max_depth: u32,
    /// Iterations (simulations).
    pub iterations: u32,
    /// Most nodes in the tree; the search stops when it is reached.
    pub max_nodes: usize,
    /// Let the tree policy pass over settled nodes, whose subtrees can no
    /// longer change any score (`docs/algorithm.md`, "Visits that change
    /// nothing"). Off by default: the paper's UCB1 over every child.
    pub skip_settled: bool,
    /// Offer noop at the root. On by default; off for an agent that has run
    /// out of patience (`RunOptions::patience`), whose search then scores its
    /// other actions even when waiting would have kept them unexpanded.
    #[serde(skip)]
    pub root_noop: bool,
    /// Search as if every execution were seen by everyone (Pike, which
    /// assumes common knowledge; `docs/algorithm.md`, "Partially observable
    /// execution (beyond the paper)"). Off for EPike: an execution some
    /// agent does not observe is the private action model.
    #[serde(skip)]
    pub public_executions: bool,
}

impl MctsConfig {
    /// The paper's configuration of a subroutine for EPike.
    pub fn epike(goal: Goal, ego: AgentId) -> Self {
        let (ego_actions, other_actions, exploration) = match goal {
            Goal::SearchAction => (
                ActionTypes::ALL,
                ActionTypes { execution: true, noop: true, explanation: true, question: false, intent: false },
                4.0,
            ),
            Goal::ExplainFailure | Goal::ExplainSuccess => (
                ActionTypes { execution: false, noop: true, explanation: true, question: true, intent: false },
                ActionTypes::NONE,
                std::f64::consts::SQRT_2,
            ),
            Goal::AskIfFailure => (
                ActionTypes { execution: false, noop: true, explanation: false, question: true, intent: false },
                ActionTypes::NONE,
                std::f64::consts::SQRT_2,
            ),
        };
        MctsConfig {
            goal,
            ego,
            ego_actions,
            other_actions,
            penalties: Penalties::default(),
            exploration,
            horizon: 3,
            max_depth: 12,
            iterations: DEFAULT_ITERATIONS,
            max_nodes: DEFAULT_MAX_NODES,
            skip_settled: false,
            root_noop: true,
            public_executions: false,
        }
    }

    /// Pike's configuration: execution and noop only, for everyone, and every
    /// execution seen by everyone.
    pub fn pike(goal: Goal, ego: AgentId) -> Self {
        MctsConfig {
            ego_actions: ActionTypes::PHYSICAL,
            other_actions: ActionTypes::PHYSICAL,
            public_executions: true,
            ..Self::epike(goal, ego)
        }
    }

    /// The actions agent `a` may take.
    pub fn actions_of(&self, a: AgentId) -> ActionTypes {
        if a == self.ego {
            self.ego_actions
        } else {
            self.other_actions
        }
    }

    /// Check the numbers are in range.
    pub fn validate(&self) -> Result<()> {
        if self.iterations == 0 || self.iterations > MAX_ITERATIONS {
            return Err(Error::invalid("iterations", format!("between 1 and {MAX_ITERATIONS}")));
        }
        if !(self.exploration.is_finite() && self.exploration >= 0.0) {
            return Err(Error::invalid("exploration", "a finite number ≥ 0"));
        }
        if self.horizon == 0 || self.horizon > 64 || self.max_depth == 0 || self.max_depth > 256 {
            return Err(Error::invalid("horizon", "horizon in 1..=64 and depth in 1..=256"));
        }
        if self.max_nodes < 16 {
            return Err(Error::invalid("max_nodes", "at least 16"));
        }
        Ok(())
    }
}

/// A natural logarithm from IEEE arithmetic only (`+ − × ÷`), so that UCB1
/// scores are bit-identical natively and in wasm whatever the platform's libm.
pub fn ln(x: f64) -> f64 {
    if x <= 0.0 || !x.is_finite() {
        return 0.0;
    }
    // x = m · 2^k with m in [1, 2); ln x = k ln 2 + 2 atanh((m−1)/(m+1)).
    let bits = x.to_bits();
    let k = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let mut term = t;
    let mut sum = 0.0;
    let mut n = 1.0;
    while n < 60.0 {
        sum += term / n;
        term *= t2;
        n += 2.0;
    }
    k as f64 * std::f64::consts::LN_2 + 2.0 * sum
}

thread_local! {
    /// `ln(max(1, n))` for the visit counts `n` seen so far by the searches
    /// on this thread, so that the series of [`ln`] runs once per count.
    static LN_VISITS: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
}

/// The table of `ln(max(1, n))` for `n < table.len()`: taken by a search
/// (see [`LnTable::cover`]) and handed back when it ends.
pub(crate) struct LnTable(Vec<f64>);

impl LnTable {
    /// The thread's table (empty if another search holds it).
    pub(crate) fn take() -> Self {
        LnTable(LN_VISITS.with(|t| t.take()))
    }

    /// Grow the table to cover every count up to `visits`.
    pub(crate) fn cover(&mut self, visits: u32) {
        while self.0.len() <= visits as usize {
            let n = self.0.len() as u32;
            self.0.push(ln(n.max(1) as f64));
        }
    }

    /// `ln(max(1, visits))`, bit-identical to [`ln`].
    pub(crate) fn of(&self, visits: u32) -> f64 {
        self.0.get(visits as usize).copied().unwrap_or_else(|| ln(visits.max(1) as f64))
    }
}

impl Drop for LnTable {
    fn drop(&mut self) {
        let table = std::mem::take(&mut self.0);
        LN_VISITS.with(|t| {
            let held = t.take();
            t.set(if held.len() > table.len() { held } else { table });
        });
    }
}
