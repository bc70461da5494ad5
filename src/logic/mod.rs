//! Constraints and `L_KB` formulas: vocabulary, abstract syntax, the
//! constraint table, parsing and printing (paper, "Background" and
//! "Conditional Doxastic Logic on Knowledge Bases").

mod constraint;
mod formula;
mod formula_table;
mod language;
mod parser;
mod vocabulary;

pub use constraint::{Expr, ExprDisplay};
pub use formula::{Formula, FormulaDisplay, MAX_FORMULA_DEPTH};
pub use formula_table::{FormulaId, FormulaNode, FormulaTable, Operands};
pub use language::{AgentId, ConstraintId, ConstraintInfo, ConstraintKind, Language, MAX_AGENTS, MAX_CONSTRAINTS};
pub use parser::{parse_constraint, parse_formula, parse_formula_at, MAX_TEXT_LEN};
pub use vocabulary::{
    is_identifier, DecisionVariable, Symbol, TimePoint, TimePointId, VarId, Vocabulary, MAX_DOMAIN, MAX_TIME_POINTS,
    MAX_VARIABLES,
};
