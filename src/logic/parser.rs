//! Parsers for constraints and `L_KB` formulas, with character positions in
//! every error. The typeable syntax (see `docs/formats.md`):
//!
//! ```text
//! formula := iff
//! iff     := implies ( "<->" implies )?          (no chains without parentheses)
//! implies := or ( "->" implies )?                (right-associative)
//! or      := and ( "|" and )*
//! and     := unary ( "&" unary )*
//! unary   := "!" unary | "B" "[" agent ( "|" formula )? "]" unary | atom
//! atom    := "true" | "false" | "suc" | "(" formula ")"
//!          | "in" "(" arg ")" | "entailed" "(" arg ")" | "sat" "(" arg ")"
//! arg     := constraint-name | constraint
//! ```
//!
//! Constraints use the same operators over the atoms `var=value`, a time point
//! `e`, a bare value `mug` when exactly one variable has it, `true`, `false`.

use super::constraint::Expr;
use super::formula::{Formula, MAX_FORMULA_DEPTH};
use super::language::{ConstraintId, ConstraintKind, Language};
use super::vocabulary::{Symbol, Vocabulary};
use crate::error::{close_names, echo, Error, ErrorKind, ParseError};

/// Longest formula or constraint text accepted, in characters.
pub const MAX_TEXT_LEN: usize = 20_000;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Eq,
    Not,
    And,
    Or,
    Implies,
    Iff,
    LParen,
    RParen,
    LBracket,
    RBracket,
    End,
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Ident(s) => format!("'{}'", echo(s)),
        Tok::Eq => "'='".into(),
        Tok::Not => "'!'".into(),
        Tok::And => "'&'".into(),
        Tok::Or => "'|'".into(),
        Tok::Implies => "'->'".into(),
        Tok::Iff => "'<->'".into(),
        Tok::LParen => "'('".into(),
        Tok::RParen => "')'".into(),
        Tok::LBracket => "'['".into(),
        Tok::RBracket => "']'".into(),
        Tok::End => "the end of the text".into(),
    }
}

struct Parser<'a> {
    src: &'a str,
    toks: Vec<(Tok, usize)>,
    pos: usize,
    /// The syntax-tree level of what is parsed next, as far as known from
    /// above (the root is level 1; `!`, `B[…]`, `->` and `<->` add one).
    level: usize,
    /// How many parentheses and brackets are open.
    brackets: usize,
}

fn lex(src: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
    let err = |position: usize, message: String| ParseError { source: src.to_string(), position, message };
    let chars: Vec<char> = src.chars().collect();
    if chars.len() > MAX_TEXT_LEN {
        return Err(err(MAX_TEXT_LEN, format!("text longer than {MAX_TEXT_LEN} characters")));
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        let tok = match c {
            c if c.is_whitespace() => {
                i += 1;
                continue;
            }
            '=' => Tok::Eq,
            '!' | '¬' => Tok::Not,
            '&' | '∧' => Tok::And,
            '|' | '∨' => Tok::Or,
            '(' => Tok::LParen,
            ')' => Tok::RParen,
            '[' => Tok::LBracket,
            ']' => Tok::RBracket,
            '-' if chars.get(i + 1) == Some(&'>') => {
                i += 1;
                Tok::Implies
            }
            '<' if chars.get(i + 1) == Some(&'-') && chars.get(i + 2) == Some(&'>') => {
                i += 2;
                Tok::Iff
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                while i + 1 < chars.len() && (chars[i + 1].is_ascii_alphanumeric() || chars[i + 1] == '_') {
                    i += 1;
                }
                Tok::Ident(chars[start..=i].iter().collect())
            }
            c => return Err(err(i, format!("unexpected character {c:?}"))),
        };
        out.push((tok, start));
        i += 1;
    }
    out.push((Tok::End, chars.len()));
    Ok(out)
}

impl<'a> Parser<'a> {
    fn new(src: &'a str) -> Result<Self, ParseError> {
        Ok(Parser { src, toks: lex(src)?, pos: 0, level: 1, brackets: 0 })
    }

    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }

    fn peek2(&self) -> &Tok {
        &self.toks[(self.pos + 1).min(self.toks.len() - 1)].0
    }

    fn at(&self) -> usize {
        self.toks[self.pos].1
    }

    fn bump(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn error_at(&self, position: usize, message: impl Into<String>) -> ParseError {
        ParseError { source: self.src.to_string(), position, message: message.into() }
    }

    fn unexpected(&self, wanted: &str) -> ParseError {
        self.error_at(self.at(), format!("expected {wanted}, found {}", describe(self.peek())))
    }

    fn expect(&mut self, t: Tok, wanted: &str) -> Result<(), ParseError> {
        if *self.peek() == t {
            self.bump();
            Ok(())
        } else {
            Err(self.unexpected(wanted))
        }
    }

    /// One syntax-tree level down (the operand of `!`, `B[…]`, `->`, `<->`).
    /// Together with [`Parser::open`] this bounds the parser's recursion; the
    /// depth of the whole tree is checked on the result (`&` and `|` are only
    /// known to add a level once their first operand is parsed).
    fn deeper(&mut self) -> Result<(), ParseError> {
        self.level += 1;
        if self.level > MAX_FORMULA_DEPTH {
            Err(self.error_at(self.at(), format!("nested deeper than {MAX_FORMULA_DEPTH} levels")))
        } else {
            Ok(())
        }
    }

    /// Back up one syntax-tree level.
    fn shallower(&mut self) {
        self.level -= 1;
    }

    /// Consume the opening parenthesis or bracket `t`: brackets nest at most
    /// as deep as the syntax tree may.
    fn open(&mut self, t: Tok, wanted: &str) -> Result<(), ParseError> {
        let at = self.at();
        self.expect(t, wanted)?;
        self.brackets += 1;
        if self.brackets > MAX_FORMULA_DEPTH {
            return Err(self.error_at(at, format!("parentheses nested deeper than {MAX_FORMULA_DEPTH} levels")));
        }
        Ok(())
    }

    /// Consume the closing parenthesis or bracket `t`.
    fn close(&mut self, t: Tok, wanted: &str) -> Result<(), ParseError> {
        self.expect(t, wanted)?;
        self.brackets -= 1;
        Ok(())
    }

    fn finish(&self) -> Result<(), ParseError> {
        if *self.peek() == Tok::End {
            Ok(())
        } else {
            Err(self.unexpected("an operator or the end of the text"))
        }
    }
}

/// A grammar over some atoms, shared by constraints and formulas.
trait Grammar {
    type Node;
    fn atom(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError>;
    fn unary(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError>;
    fn and(ns: Vec<Self::Node>) -> Self::Node;
    fn or(ns: Vec<Self::Node>) -> Self::Node;
    fn implies(a: Self::Node, b: Self::Node) -> Self::Node;
    fn iff(a: Self::Node, b: Self::Node) -> Self::Node;

    fn top(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError> {
        let a = self.implication(p)?;
        if *p.peek() == Tok::Iff {
            p.bump();
            p.deeper()?;
            let b = self.implication(p)?;
            p.shallower();
            if *p.peek() == Tok::Iff {
                return Err(p.error_at(p.at(), "a chain of '<->' needs parentheses"));
            }
            Ok(Self::iff(a, b))
        } else {
            Ok(a)
        }
    }

    fn implication(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError> {
        let a = self.disjunction(p)?;
        if *p.peek() == Tok::Implies {
            p.bump();
            p.deeper()?;
            let b = self.implication(p)?;
            p.shallower();
            Ok(Self::implies(a, b))
        } else {
            Ok(a)
        }
    }

    fn disjunction(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError> {
        let mut parts = vec![self.conjunction(p)?];
        while *p.peek() == Tok::Or {
            p.bump();
            parts.push(self.conjunction(p)?);
        }
        Ok(if parts.len() == 1 { parts.pop().ok_or_else(|| p.unexpected("a formula"))? } else { Self::or(parts) })
    }

    fn conjunction(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError> {
        let mut parts = vec![self.unary(p)?];
        while *p.peek() == Tok::And {
            p.bump();
            parts.push(self.unary(p)?);
        }
        Ok(if parts.len() == 1 { parts.pop().ok_or_else(|| p.unexpected("a formula"))? } else { Self::and(parts) })
    }

    fn parenthesised(&mut self, p: &mut Parser) -> Result<Self::Node, ParseError> {
        p.open(Tok::LParen, "'('")?;
        let n = self.top(p)?;
        p.close(Tok::RParen, "')'")?;
        Ok(n)
    }
}

/// Constraints over a vocabulary; inside a formula, also the language (for
/// the constraint names an unknown name is compared with).
struct ConstraintGrammar<'v> {
    vocabulary: &'v Vocabulary,
    language: Option<&'v Language>,
}

/// Named constraints listed in a message about an unknown name.
const LISTED_NAMES: usize = 8;

/// Why `name` means nothing here, with the names it may have been meant to be.
fn unknown_name(name: &str, vocabulary: &Vocabulary, language: Option<&Language>) -> String {
    let constraints: Vec<&str> = match language {
        Some(l) => (0..l.constraint_count() as u32)
            .filter_map(|c| l.constraint(ConstraintId::new(c)).name.as_deref())
            .collect(),
        None => Vec::new(),
    };
    let values = vocabulary.variables().iter().flat_map(|v| v.values.iter().map(String::as_str));
    let known = constraints
        .iter()
        .copied()
        .chain(vocabulary.time_points().iter().map(|e| e.name.as_str()))
        .chain(vocabulary.variables().iter().map(|v| v.name.as_str()))
        .chain(values);
    let close = close_names(name, known);
    let what = if language.is_some() {
        "not a constraint, time point, variable or value"
    } else {
        "not a time point, variable or value"
    };
    let hint = if !close.is_empty() {
        format!(" (did you mean {}?)", close.join(", "))
    } else if language.is_some() && constraints.is_empty() {
        " (no constraint has a name)".to_string()
    } else if language.is_some() {
        let more = if constraints.len() > LISTED_NAMES { ", …" } else { "" };
        format!(" (constraints: {}{more})", constraints[..constraints.len().min(LISTED_NAMES)].join(", "))
    } else {
        String::new()
    };
    format!("unknown name '{}': {what}{hint}", echo(name))
}

impl Grammar for ConstraintGrammar<'_> {
    type Node = Expr;

    fn unary(&mut self, p: &mut Parser) -> Result<Expr, ParseError> {
        if *p.peek() == Tok::Not {
            p.bump();
            p.deeper()?;
            let e = self.unary(p)?;
            p.shallower();
            Ok(e.not())
        } else {
            self.atom(p)
        }
    }

    fn atom(&mut self, p: &mut Parser) -> Result<Expr, ParseError> {
        let start = p.at();
        match p.peek().clone() {
            Tok::LParen => self.parenthesised(p),
            Tok::Ident(name) => {
                p.bump();
                if name == "true" {
                    return Ok(Expr::True);
                }
                if name == "false" {
                    return Ok(Expr::False);
                }
                let voc = self.vocabulary;
                if *p.peek() == Tok::Eq {
                    p.bump();
                    let vpos = p.at();
                    let value = match p.bump() {
                        Tok::Ident(v) => v,
                        _ => return Err(p.error_at(vpos, "expected a value after '='")),
                    };
                    let var = voc
                        .variable_id(&name)
                        .ok_or_else(|| p.error_at(start, format!("unknown decision variable '{}'", echo(&name))))?;
                    let d = voc.value_index(var, &value).ok_or_else(|| {
                        p.error_at(
                            vpos,
                            format!(
                                "'{}' is not a value of {name} (values: {})",
                                echo(&value),
                                voc.variable(var).values.join(", ")
                            ),
                        )
                    })?;
                    return Ok(Expr::Assign(var, d));
                }
                match voc.symbol(&name) {
                    Some(Symbol::TimePoint(e)) => Ok(Expr::Time(e)),
                    Some(Symbol::Variable(_)) => {
                        Err(p.error_at(p.at(), format!("expected '=' and a value after the variable '{name}'")))
                    }
                    None => match voc.assignments_with_value(&name) {
                        [(v, d)] => Ok(Expr::Assign(*v, *d)),
                        [] => Err(p.error_at(start, unknown_name(&name, voc, self.language))),
                        many => Err(p.error_at(
                            start,
                            format!(
                                "'{name}' is a value of several variables ({}); write var={name}",
                                many.iter().map(|(v, _)| voc.variable(*v).name.as_str()).collect::<Vec<_>>().join(", ")
                            ),
                        )),
                    },
                }
            }
            _ => Err(p.unexpected("a constraint")),
        }
    }

    fn and(ns: Vec<Expr>) -> Expr {
        Expr::And(ns)
    }
    fn or(ns: Vec<Expr>) -> Expr {
        Expr::Or(ns)
    }
    fn implies(a: Expr, b: Expr) -> Expr {
        Expr::Implies(Box::new(a), Box::new(b))
    }
    fn iff(a: Expr, b: Expr) -> Expr {
        Expr::Iff(Box::new(a), Box::new(b))
    }
}

/// Formulas over a language; interns the constraints they mention.
struct FormulaGrammar<'l> {
    language: &'l mut Language,
}

impl FormulaGrammar<'_> {
    /// `name` or a constraint inside `in(…)`, `entailed(…)`, `sat(…)`.
    fn argument(&mut self, p: &mut Parser) -> Result<ConstraintId, ParseError> {
        p.expect(Tok::LParen, "'('")?;
        let start = p.at();
        let id = match p.peek().clone() {
            Tok::Ident(name) if self.language.constraint_by_name(&name).is_some() => {
                p.bump();
                if *p.peek() != Tok::RParen {
                    return Err(p.unexpected(&format!("')' after the constraint name {name}")));
                }
                self.language.constraint_by_name(&name).ok_or_else(|| p.unexpected("a constraint"))?
            }
            _ => {
                // The constraint is measured on its own, as a constraint.
                let (level, brackets) = (p.level, p.brackets);
                (p.level, p.brackets) = (1, 0);
                let language = &*self.language;
                let expr = ConstraintGrammar { vocabulary: language.vocabulary(), language: Some(language) }.top(p)?;
                (p.level, p.brackets) = (level, brackets);
                if expr.depth() > MAX_FORMULA_DEPTH {
                    return Err(p.error_at(start, format!("constraint nested deeper than {MAX_FORMULA_DEPTH} levels")));
                }
                self.language.intern(&expr, ConstraintKind::Query).map_err(|e| p.error_at(start, e.to_string()))?
            }
        };
        p.expect(Tok::RParen, "')'")?;
        Ok(id)
    }
}

impl Grammar for FormulaGrammar<'_> {
    type Node = Formula;

    fn unary(&mut self, p: &mut Parser) -> Result<Formula, ParseError> {
        match (p.peek().clone(), p.peek2().clone()) {
            (Tok::Not, _) => {
                p.bump();
                p.deeper()?;
                let f = self.unary(p)?;
                p.shallower();
                Ok(f.not())
            }
            (Tok::Ident(b), Tok::LBracket) if b == "B" => {
                p.bump();
                p.open(Tok::LBracket, "'['")?;
                let apos = p.at();
                let agent = match p.bump() {
                    Tok::Ident(a) => self.language.agent(&a).ok_or_else(|| {
                        p.error_at(
                            apos,
                            format!("unknown agent '{}' (agents: {})", echo(&a), self.language.agents().join(", ")),
                        )
                    })?,
                    _ => return Err(p.error_at(apos, "expected an agent name after 'B['")),
                };
                let condition = if *p.peek() == Tok::Or {
                    p.bump();
                    p.deeper()?;
                    let c = self.top(p)?;
                    p.shallower();
                    Some(Box::new(c))
                } else {
                    None
                };
                p.close(Tok::RBracket, "']' or '|' and a condition")?;
                p.deeper()?;
                let body = self.unary(p)?;
                p.shallower();
                Ok(Formula::Believes { agent, condition, body: Box::new(body) })
            }
            _ => self.atom(p),
        }
    }

    fn atom(&mut self, p: &mut Parser) -> Result<Formula, ParseError> {
        match p.peek().clone() {
            Tok::LParen => self.parenthesised(p),
            Tok::Ident(name) => match name.as_str() {
                "true" => {
                    p.bump();
                    Ok(Formula::True)
                }
                "false" => {
                    p.bump();
                    Ok(Formula::False)
                }
                "suc" => {
                    p.bump();
                    Ok(Formula::Suc)
                }
                "in" | "entailed" | "sat" => {
                    p.bump();
                    let c = self.argument(p)?;
                    Ok(match name.as_str() {
                        "in" => Formula::In(c),
                        "entailed" => Formula::Entailed(c),
                        _ => Formula::Sat(c),
                    })
                }
                _ => Err(p.error_at(
                    p.at(),
                    format!(
                        "unknown word '{}': a formula is built from in(…), entailed(…), sat(…), suc, B[agent] …",
                        echo(&name)
                    ),
                )),
            },
            _ => Err(p.unexpected("a formula")),
        }
    }

    fn and(ns: Vec<Formula>) -> Formula {
        Formula::And(ns)
    }
    fn or(ns: Vec<Formula>) -> Formula {
        Formula::Or(ns)
    }
    fn implies(a: Formula, b: Formula) -> Formula {
        Formula::Implies(Box::new(a), Box::new(b))
    }
    fn iff(a: Formula, b: Formula) -> Formula {
        Formula::Iff(Box::new(a), Box::new(b))
    }
}

/// Parse a constraint over a vocabulary.
pub fn parse_constraint(src: &str, vocabulary: &Vocabulary) -> Result<Expr, ParseError> {
    let mut p = Parser::new(src)?;
    let e = ConstraintGrammar { vocabulary, language: None }.top(&mut p)?;
    p.finish()?;
    if e.depth() > MAX_FORMULA_DEPTH {
        return Err(p.error_at(0, format!("constraint nested deeper than {MAX_FORMULA_DEPTH} levels")));
    }
    Ok(e)
}

/// Parse a formula of `L_KB`; the constraints it mentions are interned.
pub fn parse_formula(src: &str, language: &mut Language) -> Result<Formula, ParseError> {
    let mut p = Parser::new(src)?;
    let f = FormulaGrammar { language }.top(&mut p)?;
    p.finish()?;
    if f.depth() > MAX_FORMULA_DEPTH {
        return Err(p.error_at(0, format!("formula nested deeper than {MAX_FORMULA_DEPTH} levels")));
    }
    Ok(f)
}

/// Parse a formula, turning a parse error into an [`Error`] at `location`.
pub fn parse_formula_at(src: &str, language: &mut Language, location: &str) -> crate::error::Result<Formula> {
    parse_formula(src, language).map_err(|e| Error { location: location.to_string(), kind: ErrorKind::Parse(e) })
}
