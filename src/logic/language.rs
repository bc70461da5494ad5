//! The language `L_KB(At, Ag)` of one task: its vocabulary (atoms), its
//! agents, and the table of constraints that formulas and knowledge bases
//! refer to (paper, "Conditional Doxastic Logic on Knowledge Bases").
//!
//! Constraints are interned: the same constraint (after
//! [`Expr::normalized`]) always gets the same [`ConstraintId`], so `in(c)`
//! holds by name or by syntactic identity.

use super::constraint::Expr;
use super::vocabulary::{is_identifier, TimePointId, Vocabulary};
use crate::error::{echo, Error, Result};
use std::collections::HashMap;

/// Most agents in one language.
pub const MAX_AGENTS: usize = 8;
/// Most constraints one language may intern (task, intents, encoding, queries).
pub const MAX_CONSTRAINTS: usize = 1 << 20;

/// Index of an agent.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct AgentId(u8);

impl AgentId {
    /// The id of an agent from its number.
    pub const fn new(number: u8) -> AgentId {
        AgentId(number)
    }

    /// Its number, as an index into the tables that hold an agent.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for AgentId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a{}", self.0)
    }
}

/// Index of an interned constraint.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ConstraintId(u32);

impl ConstraintId {
    /// The id of a constraint from its number.
    pub const fn new(number: u32) -> ConstraintId {
        ConstraintId(number)
    }

    /// Its number, as an index into the tables that hold a constraint.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for ConstraintId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "c{}", self.0)
    }
}

/// Where a constraint comes from; decides what may be explained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ConstraintKind {
    /// A constraint of the task (`C`), possibly believed by some agents only.
    Task,
    /// An announced intent or a settled choice.
    Intent,
    /// Plan-library encoding: guards and ordering nogoods.
    Encoding,
    /// A record of an execution (`e ∧ ¬guard(o)…`).
    Execution,
    /// Only used inside queries (`entailed(c)`, `sat(c)`).
    Query,
}

impl ConstraintKind {
    /// Every kind, in the order of the enum.
    pub const ALL: [ConstraintKind; 5] = {
        use ConstraintKind::*;
        [Task, Intent, Encoding, Execution, Query]
    };

    /// The kind's one name on the wire (`task`, `intent`, `encoding`, `execution`, `query`).
    pub fn wire_name(self) -> &'static str {
        use ConstraintKind::*;
        match self {
            Task => "task",
            Intent => "intent",
            Encoding => "encoding",
            Execution => "execution",
            Query => "query",
        }
    }

    /// The kind for people ("task constraint", "plan constraint", …).
    pub fn label(self) -> &'static str {
        use ConstraintKind::*;
        match self {
            Task => "task constraint",
            Intent => "intent",
            Encoding => "plan constraint",
            Execution => "execution record",
            Query => "query constraint",
        }
    }
}

/// One interned constraint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConstraintInfo {
    /// The constraint in normal form.
    pub expr: Expr,
    /// Its name, e.g. `C1`, if it has one.
    pub name: Option<String>,
    /// A sentence for people, e.g. "The mug has to go with the coffee".
    pub label: Option<String>,
    /// Where it comes from.
    pub kind: ConstraintKind,
}

/// Vocabulary, agents and the constraint table of one task.
#[derive(Clone, Debug, Default)]
pub struct Language {
    vocabulary: Vocabulary,
    agents: Vec<String>,
    constraints: Vec<ConstraintInfo>,
    by_expr: HashMap<Expr, ConstraintId>,
    by_name: HashMap<String, ConstraintId>,
    /// Per time point, the agents who see it executed when not everyone does
    /// (`docs/algorithm.md`, "Partially observable execution"); empty: everyone.
    observers: Vec<Option<Vec<AgentId>>>,
    /// Execution records of executions some agent did not see, with their time point.
    unobserved_records: HashMap<ConstraintId, TimePointId>,
}

impl Language {
    /// A language over a vocabulary and named agents.
    pub fn new(vocabulary: Vocabulary, agents: &[&str]) -> Result<Self> {
        if agents.is_empty() || agents.len() > MAX_AGENTS {
            return Err(Error::limit("agents", format!("between 1 and {MAX_AGENTS} agents")));
        }
        // At most MAX_AGENTS agents: comparing them pairwise is cheap.
        for (i, a) in agents.iter().enumerate() {
            if !is_identifier(a) {
                return Err(Error::invalid(
                    format!("agents[{i}]"),
                    format!("agent name {:?} is not an identifier", echo(a)),
                ));
            }
            if agents[..i].contains(a) {
                return Err(Error::invalid(format!("agents[{i}]"), format!("duplicate agent {a}")));
            }
            if let Some(s) = vocabulary.symbol(a) {
                return Err(Error::invalid(
                    format!("agents[{i}]"),
                    format!("duplicate name {a}: agent {a} clashes with {} {a}", s.kind()),
                ));
            }
        }
        Ok(Language { vocabulary, agents: agents.iter().map(|s| s.to_string()).collect(), ..Default::default() })
    }

    /// The vocabulary.
    pub fn vocabulary(&self) -> &Vocabulary {
        &self.vocabulary
    }

    /// Agent names in order.
    pub fn agents(&self) -> &[String] {
        &self.agents
    }

    /// All agent ids.
    pub fn agent_ids(&self) -> impl Iterator<Item = AgentId> + Clone {
        (0..self.agents.len() as u8).map(AgentId)
    }

    /// The agent called `name`.
    pub fn agent(&self, name: &str) -> Option<AgentId> {
        self.agents.iter().position(|a| a == name).map(|i| AgentId(i as u8))
    }

    /// The name of an agent.
    pub fn agent_name(&self, a: AgentId) -> &str {
        &self.agents[a.0 as usize]
    }

    /// Who sees time point `e` executed: `None` when everyone does (the
    /// default, and what the paper assumes), else the observers in agent order.
    pub fn observers(&self, e: TimePointId) -> Option<&[AgentId]> {
        self.observers.get(e.index()).and_then(|o| o.as_deref())
    }

    /// Set who sees time point `e` executed (`docs/algorithm.md`, "Partially
    /// observable execution"). A list naming every agent means everyone
    /// (stored as `None`); an empty list, an unknown agent or an agent named
    /// twice is an error. That the owner is among them is the caller's check.
    pub fn set_observers(&mut self, e: TimePointId, observers: &[AgentId]) -> Result<()> {
        let set = self.observer_set(observers)?;
        if e.index() >= self.vocabulary.time_points().len() {
            return Err(Error::invalid("", format!("no time point {}", e.index())));
        }
        if self.observers.len() <= e.index() {
            self.observers.resize(e.index() + 1, None);
        }
        self.observers[e.index()] = set;
        Ok(())
    }

    /// A set of observers checked and in agent order: `None` when it names every agent.
    pub fn observer_set(&self, observers: &[AgentId]) -> Result<Option<Vec<AgentId>>> {
        if observers.is_empty() {
            return Err(Error::invalid("", "at least one agent observes an execution: the actor"));
        }
        if let Some(a) = observers.iter().find(|a| a.index() >= self.agents.len()) {
            return Err(Error::invalid("", format!("no agent {}", a.index())));
        }
        let mut set = observers.to_vec();
        set.sort_unstable();
        for w in set.windows(2) {
            if w[0] == w[1] {
                return Err(Error::invalid("", format!("agent {} is named twice", self.agent_name(w[0]))));
            }
        }
        Ok((set.len() < self.agents.len()).then_some(set))
    }

    /// Note that `record` is the execution record of an execution of `e`
    /// that some agent did not see (its explanation is then a candidate).
    pub fn note_unobserved_record(&mut self, record: ConstraintId, e: TimePointId) {
        self.unobserved_records.insert(record, e);
    }

    /// The time point of an execution record some agent did not see executed.
    pub fn unobserved_record(&self, record: ConstraintId) -> Option<TimePointId> {
        self.unobserved_records.get(&record).copied()
    }

    /// Does some time point have observers other than everyone?
    pub fn has_unobserved(&self) -> bool {
        self.observers.iter().any(Option::is_some) || !self.unobserved_records.is_empty()
    }

    /// Intern a constraint (normalised); an existing one keeps its kind and name.
    pub fn intern(&mut self, expr: &Expr, kind: ConstraintKind) -> Result<ConstraintId> {
        let expr = expr.normalized();
        if let Some(&id) = self.by_expr.get(&expr) {
            let info = &mut self.constraints[id.0 as usize];
            if info.kind == ConstraintKind::Query && kind != ConstraintKind::Query {
                info.kind = kind;
            }
            return Ok(id);
        }
        if self.constraints.len() >= MAX_CONSTRAINTS {
            return Err(Error::limit("", format!("at most {MAX_CONSTRAINTS} distinct constraints")));
        }
        let id = ConstraintId(self.constraints.len() as u32);
        self.by_expr.insert(expr.clone(), id);
        self.constraints.push(ConstraintInfo { expr, name: None, label: None, kind });
        Ok(id)
    }

    /// Intern a constraint under a name with an optional label for people.
    pub fn add_named(
        &mut self,
        name: &str,
        expr: &Expr,
        label: Option<&str>,
        kind: ConstraintKind,
    ) -> Result<ConstraintId> {
        if !is_identifier(name) {
            return Err(Error::invalid("", format!("constraint name {:?} is not an identifier", echo(name))));
        }
        let clash = if self.by_name.contains_key(name) {
            Some("constraint")
        } else if let Some(s) = self.vocabulary.symbol(name) {
            Some(s.kind())
        } else if self.agent(name).is_some() {
            Some("agent")
        } else if !self.vocabulary.assignments_with_value(name).is_empty() {
            Some("value")
        } else {
            None
        };
        if let Some(other) = clash {
            return Err(Error::invalid(
                "",
                format!("duplicate name {name}: constraint {name} clashes with {other} {name}"),
            ));
        }
        let id = self.intern(expr, kind)?;
        let info = &mut self.constraints[id.0 as usize];
        if let Some(other) = &info.name {
            return Err(Error::invalid("", format!("constraint {name} is the same constraint as {other}")));
        }
        info.name = Some(name.to_string());
        info.label = label.map(str::to_string);
        info.kind = kind;
        self.by_name.insert(name.to_string(), id);
        Ok(id)
    }

    /// Look up an interned constraint without adding it.
    pub fn find(&self, expr: &Expr) -> Option<ConstraintId> {
        self.by_expr.get(&expr.normalized()).copied()
    }

    /// The constraint called `name`.
    pub fn constraint_by_name(&self, name: &str) -> Option<ConstraintId> {
        self.by_name.get(name).copied()
    }

    /// One constraint.
    pub fn constraint(&self, c: ConstraintId) -> &ConstraintInfo {
        &self.constraints[c.0 as usize]
    }

    /// Number of interned constraints.
    pub fn constraint_count(&self) -> usize {
        self.constraints.len()
    }

    /// How a constraint is written in formulas: its name, or its expression.
    pub fn constraint_text(&self, c: ConstraintId) -> String {
        let info = self.constraint(c);
        match &info.name {
            Some(n) => n.clone(),
            None => info.expr.display(&self.vocabulary).to_string(),
        }
    }

    /// For people: the label if there is one, else the constraint as written.
    pub fn constraint_label(&self, c: ConstraintId) -> String {
        let info = self.constraint(c);
        match &info.label {
            Some(l) => l.clone(),
            None => self.constraint_text(c),
        }
    }
}
