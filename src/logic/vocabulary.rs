//! The atoms of constraints: finite-domain decision variables and boolean
//! time points (paper, "Task Representation & Encoding": `V` and `E`).

use crate::error::{echo, Error, Result};
use std::collections::HashMap;

/// Most decision variables in one vocabulary.
pub const MAX_VARIABLES: usize = 256;
/// Most values in one variable's domain.
pub const MAX_DOMAIN: usize = 64;
/// Most time points in one vocabulary.
pub const MAX_TIME_POINTS: usize = 512;

/// Index of a decision variable.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(u32);

impl VarId {
    /// The id of a decision variable from its number.
    pub const fn new(number: u32) -> VarId {
        VarId(number)
    }

    /// Its number, as an index into the tables that hold a decision variable.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for VarId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "v{}", self.0)
    }
}

/// Index of a time point.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TimePointId(u32);

impl TimePointId {
    /// The id of a time point from its number.
    pub const fn new(number: u32) -> TimePointId {
        TimePointId(number)
    }

    /// Its number, as an index into the tables that hold a time point.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for TimePointId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "e{}", self.0)
    }
}

/// A decision variable `v` with its finite domain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DecisionVariable {
    /// Name, e.g. `container`.
    pub name: String,
    /// Domain values, e.g. `mug`, `glass`.
    pub values: Vec<String>,
}

/// A time point `e`: the event of taking an action, with its guard.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TimePoint {
    /// Name, e.g. `e_mug`.
    pub name: String,
    /// Guard: a conjunction of assignments (empty = true).
    pub guard: Vec<(VarId, u32)>,
}

/// What a bare identifier names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Symbol {
    /// A decision variable.
    Variable(VarId),
    /// A time point.
    TimePoint(TimePointId),
}

/// Decision variables and time points of one task.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Vocabulary {
    variables: Vec<DecisionVariable>,
    time_points: Vec<TimePoint>,
    symbols: HashMap<String, Symbol>,
    /// value name -> the assignments that carry it (for the `mug` shorthand).
    values: HashMap<String, Vec<(VarId, u32)>>,
}

/// Longest name (variable, value, time point, agent, constraint), in characters.
const MAX_NAME_CHARS: usize = 64;

/// True for names the parsers accept as identifiers: letters, digits and
/// `_`, not starting with a digit, at most 64 characters, not a keyword.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    name.len() <= MAX_NAME_CHARS
        && matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !matches!(name, "true" | "false" | "in" | "entailed" | "sat" | "suc" | "B")
}

impl Symbol {
    /// What the symbol is, for messages: `variable` or `time point`.
    pub(crate) fn kind(self) -> &'static str {
        match self {
            Symbol::Variable(_) => "variable",
            Symbol::TimePoint(_) => "time point",
        }
    }
}

fn check_name(what: &str, name: &str) -> Result<()> {
    if is_identifier(name) {
        Ok(())
    } else {
        Err(Error::invalid(
            "",
            format!(
                "{what} name {:?} is not an identifier (letters, digits and _, not starting with a digit, at most {MAX_NAME_CHARS} characters, not a keyword)",
                echo(name)
            ),
        ))
    }
}

impl Vocabulary {
    /// An empty vocabulary.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a decision variable with its domain.
    pub fn add_variable(&mut self, name: &str, values: &[&str]) -> Result<VarId> {
        check_name("variable", name)?;
        if self.variables.len() >= MAX_VARIABLES {
            return Err(Error::limit("", format!("at most {MAX_VARIABLES} decision variables")));
        }
        if values.is_empty() {
            return Err(Error::invalid("", format!("variable {name} has an empty domain")));
        }
        if values.len() > MAX_DOMAIN {
            return Err(Error::limit("", format!("variable {name}: at most {MAX_DOMAIN} values")));
        }
        if let Some(s) = self.symbol(name) {
            return Err(Error::invalid(
                "",
                format!("duplicate name {name}: variable {name} clashes with {} {name}", s.kind()),
            ));
        }
        let id = VarId(self.variables.len() as u32);
        // At most MAX_DOMAIN values: comparing them pairwise is cheap.
        for (i, v) in values.iter().enumerate() {
            check_name("value", v)?;
            if values[..i].contains(v) {
                return Err(Error::invalid("", format!("variable {name}: duplicate value {v}")));
            }
        }
        for (i, v) in values.iter().enumerate() {
            self.values.entry(v.to_string()).or_default().push((id, i as u32));
        }
        self.symbols.insert(name.to_string(), Symbol::Variable(id));
        self.variables
            .push(DecisionVariable { name: name.to_string(), values: values.iter().map(|s| s.to_string()).collect() });
        Ok(id)
    }

    /// Add a time point with its guard (a conjunction of assignments).
    pub fn add_time_point(&mut self, name: &str, guard: Vec<(VarId, u32)>) -> Result<TimePointId> {
        check_name("time point", name)?;
        if self.time_points.len() >= MAX_TIME_POINTS {
            return Err(Error::limit("", format!("at most {MAX_TIME_POINTS} time points")));
        }
        if let Some(s) = self.symbol(name) {
            return Err(Error::invalid(
                "",
                format!("duplicate name {name}: time point {name} clashes with {} {name}", s.kind()),
            ));
        }
        for &(v, d) in &guard {
            if v.0 as usize >= self.variables.len() || d as usize >= self.variables[v.0 as usize].values.len() {
                return Err(Error::invalid("", format!("time point {name}: guard names an unknown assignment")));
            }
        }
        let id = TimePointId(self.time_points.len() as u32);
        self.symbols.insert(name.to_string(), Symbol::TimePoint(id));
        self.time_points.push(TimePoint { name: name.to_string(), guard });
        Ok(id)
    }

    /// The decision variables in order.
    pub fn variables(&self) -> &[DecisionVariable] {
        &self.variables
    }

    /// The time points in order.
    pub fn time_points(&self) -> &[TimePoint] {
        &self.time_points
    }

    /// One decision variable.
    pub fn variable(&self, v: VarId) -> &DecisionVariable {
        &self.variables[v.0 as usize]
    }

    /// One time point.
    pub fn time_point(&self, e: TimePointId) -> &TimePoint {
        &self.time_points[e.0 as usize]
    }

    /// What a name denotes, if anything.
    pub fn symbol(&self, name: &str) -> Option<Symbol> {
        self.symbols.get(name).copied()
    }

    /// The variable named `name`.
    pub fn variable_id(&self, name: &str) -> Option<VarId> {
        match self.symbol(name) {
            Some(Symbol::Variable(v)) => Some(v),
            _ => None,
        }
    }

    /// The time point named `name`.
    pub fn time_point_id(&self, name: &str) -> Option<TimePointId> {
        match self.symbol(name) {
            Some(Symbol::TimePoint(e)) => Some(e),
            _ => None,
        }
    }

    /// The index of `value` in the domain of `v`.
    pub fn value_index(&self, v: VarId, value: &str) -> Option<u32> {
        self.variable(v).values.iter().position(|x| x == value).map(|i| i as u32)
    }

    /// The assignments whose value is called `value` (for the `mug` shorthand).
    pub fn assignments_with_value(&self, value: &str) -> &[(VarId, u32)] {
        self.values.get(value).map(|v| v.as_slice()).unwrap_or(&[])
    }
}
