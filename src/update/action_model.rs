//! Plausibility action models for `L_KB` (paper, "Plausibility Action Model
//! for Knowledge Bases"): events with per-agent plausibility, a precondition
//! and a postcondition of `in(c)` / `¬in(c)` literals.

use crate::error::{Error, Result};
use crate::logic::{AgentId, ConstraintId, Formula};
use crate::model::Plausibility;

/// Most events one action model may have.
pub const MAX_EVENTS: usize = 256;

/// One postcondition literal: `in(c)` adds `c`, `¬in(c)` removes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PostLiteral {
    /// The constraint.
    pub constraint: ConstraintId,
    /// True for `in(c)` (add), false for `¬in(c)` (remove).
    pub add: bool,
}

/// An event `σ` with `pre(σ)` and `post(σ)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Event {
    /// Name for people, e.g. `yes`.
    pub name: String,
    /// The precondition.
    pub precondition: Formula,
    /// The postcondition: a conjunction of literals (empty = `⊤`).
    pub postcondition: Vec<PostLiteral>,
}

/// What kind of action a model represents (for transcripts and search).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ActionKind {
    /// Agent executes a time point.
    Execution {
        /// Who acts.
        agent: AgentId,
        /// The time point.
        time_point: crate::logic::TimePointId,
    },
    /// Agent announces the intent `c`.
    Intent {
        /// Who announces.
        agent: AgentId,
        /// The intent.
        constraint: ConstraintId,
    },
    /// Agent explains its belief `φ`.
    Explanation {
        /// Who explains.
        agent: AgentId,
        /// What is explained.
        formula: Formula,
    },
    /// Agent `from` asks agent `to` about `φ`.
    Question {
        /// Who asks.
        from: AgentId,
        /// Who is asked.
        to: AgentId,
        /// What about.
        formula: Formula,
    },
    /// Agent waits.
    Noop {
        /// Who waits.
        agent: AgentId,
    },
    /// An action model given event by event.
    Custom,
}

/// `A = ⟨Σ, {≤_a}, pre, post⟩` with designated events `Σ_d`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActionModel {
    kind: ActionKind,
    events: Vec<Event>,
    order: Plausibility,
    designated: Vec<usize>,
}

impl ActionModel {
    /// An action model; needs at least one event and one designated event.
    pub fn new(kind: ActionKind, events: Vec<Event>, order: Plausibility, designated: Vec<usize>) -> Result<Self> {
        if events.is_empty() {
            return Err(Error::invalid("events", "an action needs at least one event"));
        }
        if events.len() > MAX_EVENTS {
            return Err(Error::limit("events", format!("at most {MAX_EVENTS} events")));
        }
        if order.len() != events.len() {
            return Err(Error::invalid("plausibility", "the plausibility order does not cover every event"));
        }
        let mut designated = designated;
        designated.sort_unstable();
        designated.dedup();
        if designated.is_empty() {
            return Err(Error::invalid("designated", "an action needs at least one designated event"));
        }
        if designated.iter().any(|&e| e >= events.len()) {
            return Err(Error::invalid("designated", "a designated event does not exist"));
        }
        Ok(ActionModel { kind, events, order, designated })
    }

    /// A single event, designated, the same for every agent (a public action).
    pub fn public(kind: ActionKind, agents: usize, event: Event) -> Self {
        ActionModel { kind, events: vec![event], order: Plausibility::uniform(agents, 1), designated: vec![0] }
    }

    /// What kind of action this is.
    pub fn kind(&self) -> &ActionKind {
        &self.kind
    }

    /// The events.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The plausibility order on events.
    pub fn order(&self) -> &Plausibility {
        &self.order
    }

    /// The designated events `Σ_d`.
    pub fn designated(&self) -> &[usize] {
        &self.designated
    }
}
