//! Constraints `C(At)`: propositional formulas over assignments `v = d` and
//! time points `e` (paper, "Conditional Doxastic Logic on Knowledge Bases").

use super::vocabulary::{TimePointId, VarId, Vocabulary};
use std::fmt;

/// A constraint: a propositional formula over `v = d` and `e`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Expr {
    /// `true`
    True,
    /// `false`
    False,
    /// `v = d` (value index into the domain)
    Assign(VarId, u32),
    /// `e`: time point executed
    Time(TimePointId),
    /// `!c`
    Not(Box<Expr>),
    /// `c1 & c2 & …`
    And(Vec<Expr>),
    /// `c1 | c2 | …`
    Or(Vec<Expr>),
    /// `c1 -> c2`
    Implies(Box<Expr>, Box<Expr>),
    /// `c1 <-> c2`
    Iff(Box<Expr>, Box<Expr>),
}

impl Expr {
    /// `!self` (also available as the `!` operator).
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Expr {
        Expr::Not(Box::new(self))
    }

    /// Conjunction of the parts (`true` when empty, the part itself when one).
    pub fn and(mut parts: Vec<Expr>) -> Expr {
        match parts.len() {
            0 => Expr::True,
            1 => parts.pop().unwrap_or(Expr::True),
            _ => Expr::And(parts),
        }
    }

    /// Disjunction of the parts (`false` when empty, the part itself when one).
    pub fn or(mut parts: Vec<Expr>) -> Expr {
        match parts.len() {
            0 => Expr::False,
            1 => parts.pop().unwrap_or(Expr::False),
            _ => Expr::Or(parts),
        }
    }

    /// The conjunction of assignments of a guard.
    pub fn guard(assignments: &[(VarId, u32)]) -> Expr {
        Expr::and(assignments.iter().map(|&(v, d)| Expr::Assign(v, d)).collect())
    }

    /// Nesting depth (an atom has depth 1).
    pub fn depth(&self) -> usize {
        match self {
            Expr::True | Expr::False | Expr::Assign(..) | Expr::Time(_) => 1,
            Expr::Not(c) => 1 + c.depth(),
            Expr::And(cs) | Expr::Or(cs) => 1 + cs.iter().map(Expr::depth).max().unwrap_or(0),
            Expr::Implies(a, b) | Expr::Iff(a, b) => 1 + a.depth().max(b.depth()),
        }
    }

    /// The normal form used for syntactic identity (`in(c)`): nested `&`/`|`
    /// flattened, their operands sorted and deduplicated, `!!c` = `c`.
    pub fn normalized(&self) -> Expr {
        match self {
            Expr::Not(c) => match c.normalized() {
                Expr::Not(inner) => *inner,
                n => n.not(),
            },
            Expr::And(cs) => Self::flatten(cs, true),
            Expr::Or(cs) => Self::flatten(cs, false),
            Expr::Implies(a, b) => Expr::Implies(Box::new(a.normalized()), Box::new(b.normalized())),
            Expr::Iff(a, b) => {
                let (mut a, mut b) = (a.normalized(), b.normalized());
                if b < a {
                    std::mem::swap(&mut a, &mut b);
                }
                Expr::Iff(Box::new(a), Box::new(b))
            }
            atom => atom.clone(),
        }
    }

    fn flatten(cs: &[Expr], conj: bool) -> Expr {
        let mut out = Vec::new();
        for c in cs {
            match c.normalized() {
                Expr::And(inner) if conj => out.extend(inner),
                Expr::Or(inner) if !conj => out.extend(inner),
                n => out.push(n),
            }
        }
        out.sort();
        out.dedup();
        if conj {
            Expr::and(out)
        } else {
            Expr::or(out)
        }
    }

    /// Truth under a total assignment (`values[v]` = value index, `times[e]`).
    pub fn eval(&self, values: &[u32], times: &[bool]) -> bool {
        match self {
            Expr::True => true,
            Expr::False => false,
            Expr::Assign(v, d) => values[v.index()] == *d,
            Expr::Time(e) => times[e.index()],
            Expr::Not(c) => !c.eval(values, times),
            Expr::And(cs) => cs.iter().all(|c| c.eval(values, times)),
            Expr::Or(cs) => cs.iter().any(|c| c.eval(values, times)),
            Expr::Implies(a, b) => !a.eval(values, times) || b.eval(values, times),
            Expr::Iff(a, b) => a.eval(values, times) == b.eval(values, times),
        }
    }

    /// Printable with the vocabulary's names; parsing the text gives `self` back.
    pub fn display<'a>(&'a self, vocabulary: &'a Vocabulary) -> ExprDisplay<'a> {
        ExprDisplay { expr: self, vocabulary }
    }

    /// Binding strength for printing: higher binds tighter.
    fn precedence(&self) -> u8 {
        match self {
            Expr::Iff(..) => 1,
            Expr::Implies(..) => 2,
            Expr::Or(_) => 3,
            Expr::And(_) => 4,
            Expr::Not(_) => 5,
            _ => 6,
        }
    }
}

/// [`Expr`] printed with names.
pub struct ExprDisplay<'a> {
    expr: &'a Expr,
    vocabulary: &'a Vocabulary,
}

impl ExprDisplay<'_> {
    fn child(&self, f: &mut fmt::Formatter<'_>, c: &Expr, min: u8) -> fmt::Result {
        if c.precedence() < min {
            write!(f, "({})", c.display(self.vocabulary))
        } else {
            write!(f, "{}", c.display(self.vocabulary))
        }
    }
}

impl fmt::Display for ExprDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let voc = self.vocabulary;
        match self.expr {
            Expr::True => write!(f, "true"),
            Expr::False => write!(f, "false"),
            Expr::Assign(v, d) => {
                let var = voc.variable(*v);
                write!(f, "{}={}", var.name, var.values[*d as usize])
            }
            Expr::Time(e) => write!(f, "{}", voc.time_point(*e).name),
            Expr::Not(c) => {
                write!(f, "!")?;
                self.child(f, c, 5)
            }
            Expr::And(cs) | Expr::Or(cs) => {
                let (op, p) = if matches!(self.expr, Expr::And(_)) { (" & ", 4) } else { (" | ", 3) };
                for (i, c) in cs.iter().enumerate() {
                    if i > 0 {
                        write!(f, "{op}")?;
                    }
                    // A nested operator of the same kind keeps its parentheses.
                    self.child(f, c, p + 1)?;
                }
                Ok(())
            }
            Expr::Implies(a, b) => {
                self.child(f, a, 3)?;
                write!(f, " -> ")?;
                self.child(f, b, 2)
            }
            Expr::Iff(a, b) => {
                self.child(f, a, 2)?;
                write!(f, " <-> ")?;
                self.child(f, b, 2)
            }
        }
    }
}

impl std::ops::Not for Expr {
    type Output = Expr;
    fn not(self) -> Expr {
        Expr::Not(Box::new(self))
    }
}
