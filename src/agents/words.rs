//! Actions and beliefs in the case's words, for transcripts ("Robot: the
//! mug has to go with the coffee.").

use crate::cases::CaseText;
use crate::logic::{ConstraintId, ConstraintKind, Expr, Formula, Language};
use crate::search::Act;

/// How a constraint reads for people: its label, an intent as "the drink is coffee", or the formula.
pub fn constraint_words(language: &Language, text: &CaseText, c: ConstraintId) -> String {
    let info = language.constraint(c);
    if let Some(l) = &info.label {
        return trim_period(l).to_string();
    }
    if let Expr::Assign(v, d) = info.expr {
        return format!("the {} is {}", text.variables[v.0 as usize], text.values[v.0 as usize][d as usize]);
    }
    language.constraint_text(c)
}

fn trim_period(s: &str) -> &str {
    s.trim().trim_end_matches('.')
}

fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

fn upper_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

/// An explainable formula (`¬φ | B_b φ | in(c)`) as a sentence.
pub fn formula_words(language: &Language, text: &CaseText, f: &Formula) -> String {
    match f {
        Formula::In(c) => constraint_words(language, text, *c),
        Formula::Not(inner) => match inner.as_ref() {
            Formula::In(c) if language.constraint(*c).kind == ConstraintKind::Intent => {
                format!("it is not settled that {}", lower_first(&constraint_words(language, text, *c)))
            }
            Formula::In(c) => format!("it is not the case that {}", lower_first(&constraint_words(language, text, *c))),
            other => format!("it is not the case that {}", lower_first(&formula_words(language, text, other))),
        },
        Formula::Believes { agent, condition: None, body } => {
            format!("{} believes that {}", text.agent(*agent), lower_first(&formula_words(language, text, body)))
        }
        other => other.display(language).to_string(),
    }
}

/// What an agent says or does, as a line of the transcript.
pub fn act_words(language: &Language, text: &CaseText, actor: crate::logic::AgentId, act: &Act) -> String {
    let who = text.agent(actor);
    match act {
        Act::Execute(e) => format!("{who}: {}.", upper_first(text.time_point(*e))),
        Act::Intent(c) => {
            let info = language.constraint(*c);
            match info.expr {
                Expr::Assign(v, d) => format!(
                    "{who}: Let's go with {} for the {}.",
                    text.values[v.0 as usize][d as usize], text.variables[v.0 as usize]
                ),
                _ => format!("{who}: I intend that {}.", lower_first(&constraint_words(language, text, *c))),
            }
        }
        Act::Explain(f) => format!("{who}: {}.", upper_first(&formula_words(language, text, f))),
        Act::Ask { to, formula } => format!(
            "{who} (to {}): Is it so that {}?",
            text.agent(*to),
            lower_first(&formula_words(language, text, formula))
        ),
        Act::Answer { answer, .. } => {
            format!("{who}: {}", ["Yes.", "No.", "I don't know."][(*answer as usize).min(2)])
        }
        Act::Noop => format!("{who} waits."),
    }
}
