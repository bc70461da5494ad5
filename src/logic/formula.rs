//! Formulas of conditional doxastic logic on knowledge bases, `L_KB(At, Ag)`
//! (paper, "Conditional Doxastic Logic on Knowledge Bases"):
//! `in(c)`, `entailed(c)`, `sat(c)`, `suc`, `!`, `&`, `|`, `->`, `<->`,
//! `B[a] φ` and the conditional `B[a | ψ] φ`.

use super::language::{AgentId, ConstraintId, Language};
use std::fmt;

/// Deepest nesting a formula may have.
pub const MAX_FORMULA_DEPTH: usize = 64;

/// A formula of `L_KB`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Formula {
    /// `true`
    True,
    /// `false`
    False,
    /// `in(c)`: `c` is an explicit member of the knowledge base.
    In(ConstraintId),
    /// `entailed(c)`: `KB ⊨ c`.
    Entailed(ConstraintId),
    /// `sat(c)`: `¬entailed(¬c)`.
    Sat(ConstraintId),
    /// `suc`: execution has succeeded (`KB ⊨ suc_(V,E)`).
    Suc,
    /// `!φ`
    Not(Box<Formula>),
    /// `φ1 & φ2 & …`
    And(Vec<Formula>),
    /// `φ1 | φ2 | …`
    Or(Vec<Formula>),
    /// `φ -> ψ`
    Implies(Box<Formula>, Box<Formula>),
    /// `φ <-> ψ`
    Iff(Box<Formula>, Box<Formula>),
    /// `B[a] φ` (condition `None`) or `B[a | ψ] φ`.
    Believes {
        /// The believing agent.
        agent: AgentId,
        /// The condition `ψ` (`None` means `true`).
        condition: Option<Box<Formula>>,
        /// The believed formula `φ`.
        body: Box<Formula>,
    },
}

impl Formula {
    /// `!self` (also available as the `!` operator).
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Formula {
        Formula::Not(Box::new(self))
    }

    /// `B[a] self`
    pub fn believed_by(self, agent: AgentId) -> Formula {
        Formula::Believes { agent, condition: None, body: Box::new(self) }
    }

    /// `self & other`
    pub fn and(self, other: Formula) -> Formula {
        Formula::And(vec![self, other])
    }

    /// Conjunction of the parts (`true` when empty).
    pub fn all(mut parts: Vec<Formula>) -> Formula {
        match parts.len() {
            0 => Formula::True,
            1 => parts.pop().unwrap_or(Formula::True),
            _ => Formula::And(parts),
        }
    }

    /// Nesting depth (an atom has depth 1).
    pub fn depth(&self) -> usize {
        match self {
            Formula::True | Formula::False | Formula::In(_) | Formula::Entailed(_) | Formula::Sat(_) | Formula::Suc => {
                1
            }
            Formula::Not(f) => 1 + f.depth(),
            Formula::And(fs) | Formula::Or(fs) => 1 + fs.iter().map(Formula::depth).max().unwrap_or(0),
            Formula::Implies(a, b) | Formula::Iff(a, b) => 1 + a.depth().max(b.depth()),
            Formula::Believes { condition, body, .. } => {
                1 + body.depth().max(condition.as_ref().map_or(0, |c| c.depth()))
            }
        }
    }

    /// True if the formula is in the paper's explainable fragment
    /// `φ ::= ¬φ | B_a φ | in(c)` (explanations and questions).
    pub fn is_explainable(&self) -> bool {
        match self {
            Formula::In(_) => true,
            Formula::Not(f) => f.is_explainable(),
            Formula::Believes { condition: None, body, .. } => body.is_explainable(),
            _ => false,
        }
    }

    /// Printable with the language's names; parsing the text gives `self` back.
    pub fn display<'a>(&'a self, language: &'a Language) -> FormulaDisplay<'a> {
        FormulaDisplay { formula: self, language }
    }

    fn precedence(&self) -> u8 {
        match self {
            Formula::Iff(..) => 1,
            Formula::Implies(..) => 2,
            Formula::Or(_) => 3,
            Formula::And(_) => 4,
            Formula::Not(_) | Formula::Believes { .. } => 5,
            _ => 6,
        }
    }
}

/// [`Formula`] printed with names.
pub struct FormulaDisplay<'a> {
    formula: &'a Formula,
    language: &'a Language,
}

impl FormulaDisplay<'_> {
    fn child(&self, f: &mut fmt::Formatter<'_>, c: &Formula, min: u8) -> fmt::Result {
        if c.precedence() < min {
            write!(f, "({})", c.display(self.language))
        } else {
            write!(f, "{}", c.display(self.language))
        }
    }
}

impl fmt::Display for FormulaDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lang = self.language;
        match self.formula {
            Formula::True => write!(f, "true"),
            Formula::False => write!(f, "false"),
            Formula::Suc => write!(f, "suc"),
            Formula::In(c) => write!(f, "in({})", lang.constraint_text(*c)),
            Formula::Entailed(c) => write!(f, "entailed({})", lang.constraint_text(*c)),
            Formula::Sat(c) => write!(f, "sat({})", lang.constraint_text(*c)),
            Formula::Not(x) => {
                write!(f, "!")?;
                self.child(f, x, 5)
            }
            Formula::Believes { agent, condition, body } => {
                match condition {
                    None => write!(f, "B[{}] ", lang.agent_name(*agent))?,
                    Some(c) => write!(f, "B[{} | {}] ", lang.agent_name(*agent), c.display(lang))?,
                }
                self.child(f, body, 5)
            }
            Formula::And(xs) | Formula::Or(xs) => {
                let (op, p) = if matches!(self.formula, Formula::And(_)) { (" & ", 4) } else { (" | ", 3) };
                for (i, x) in xs.iter().enumerate() {
                    if i > 0 {
                        write!(f, "{op}")?;
                    }
                    self.child(f, x, p + 1)?;
                }
                Ok(())
            }
            Formula::Implies(a, b) => {
                self.child(f, a, 3)?;
                write!(f, " -> ")?;
                self.child(f, b, 2)
            }
            Formula::Iff(a, b) => {
                self.child(f, a, 2)?;
                write!(f, " <-> ")?;
                self.child(f, b, 2)
            }
        }
    }
}

impl std::ops::Not for Formula {
    type Output = Formula;
    fn not(self) -> Formula {
        Formula::Not(Box::new(self))
    }
}
