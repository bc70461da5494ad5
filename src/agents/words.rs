//! Actions, beliefs and states in the case's words, for transcripts ("Robot:
//! the mug has to go with the coffee.") and for pictures of a run's states
//! (each world's constraints as people read them).

use crate::cases::CaseText;
use crate::kb::Reasoner;
use crate::logic::{ConstraintId, ConstraintKind, Expr, Formula, Language, TimePointId};
use crate::model::State;
use crate::search::Act;
use std::collections::HashMap;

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

/// How a constraint of a run's state reads for people: an execution record
/// as "done: pick up the mug", a plan-library constraint as its formula,
/// anything else as [`constraint_words`].
pub fn people_words(language: &Language, text: &CaseText, c: ConstraintId) -> String {
    let info = language.constraint(c);
    if info.kind == ConstraintKind::Execution {
        fn time(e: &Expr) -> Option<TimePointId> {
            match e {
                Expr::Time(t) => Some(*t),
                Expr::And(parts) => parts.iter().find_map(time),
                _ => None,
            }
        }
        if let Some(label) = time(&info.expr).and_then(|t| text.time_points.get(t.0 as usize)) {
            return format!("done: {label}");
        }
    }
    if info.kind == ConstraintKind::Encoding {
        return info.expr.display(language.vocabulary()).to_string();
    }
    constraint_words(language, text, c)
}

/// People's words for a state of a run: what its pictures and lists say
/// instead of formulas.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StateWords {
    /// Constraint as written (`drink=coffee`) → words ("the drink is coffee").
    pub constraints: HashMap<String, String>,
    /// Agent names for people, by agent index.
    pub agents: Vec<String>,
    /// Variable labels, by variable index.
    pub variables: Vec<String>,
    /// Value names, by variable and value index.
    pub values: Vec<Vec<String>>,
}

impl StateWords {
    /// The words of every constraint in `state`'s knowledge bases ([`people_words`]).
    pub fn of(language: &Language, reasoner: &Reasoner, text: &CaseText, state: &State) -> StateWords {
        let mut constraints = HashMap::new();
        for &kb in state.model().kbs() {
            for &c in reasoner.constraints(kb) {
                let written = language.constraint(c).expr.display(language.vocabulary()).to_string();
                constraints.entry(written).or_insert_with(|| people_words(language, text, c));
            }
        }
        StateWords {
            constraints,
            agents: text.agents.clone(),
            variables: text.variables.clone(),
            values: text.values.clone(),
        }
    }

    /// The words for a constraint as written, if it has any.
    pub fn constraint(&self, written: &str) -> Option<&str> {
        self.constraints.get(written).map(String::as_str)
    }

    /// Variable `v`'s label, else `fallback`.
    pub fn variable<'a>(&'a self, v: usize, fallback: &'a str) -> &'a str {
        self.variables.get(v).map_or(fallback, String::as_str)
    }

    /// Value `d` of variable `v` for people, if known.
    pub fn value(&self, v: usize, d: usize) -> Option<&str> {
        self.values.get(v).and_then(|vs| vs.get(d)).map(String::as_str)
    }
}

/// The words of each world's constraints in a picture (a constraint's label,
/// else its words in `words`, else the formula text), in the picture's order.
pub fn world_words(graph: &crate::view::ModelGraph, words: Option<&StateWords>) -> Vec<Vec<String>> {
    graph
        .worlds
        .iter()
        .map(|w| {
            w.constraints
                .iter()
                .map(|c| match (&c.label, words.and_then(|x| x.constraint(&c.text))) {
                    (Some(l), _) => l.clone(),
                    (None, Some(said)) => said.to_string(),
                    (None, None) => c.text.clone(),
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::load_case;
    use crate::view::ModelGraph;

    const CASE1: &str = include_str!("../../domains/breakfast/case1.json");

    #[test]
    fn state_words_of_breakfast_case1_say_c1_and_intents_in_the_cases_words() {
        let mut case = load_case(CASE1, "case1.json", "breakfast/case1").unwrap();
        let words = StateWords::of(&case.language, &case.reasoner, &case.text, &case.initial);
        assert_eq!(words.agents, ["Robot", "Human"]);
        let graph = ModelGraph::new(&case.language, &mut case.reasoner, &case.initial);
        let per_world = world_words(&graph, Some(&words));
        assert_eq!(per_world.len(), graph.worlds.len());
        for (w, said) in graph.worlds.iter().zip(&per_world) {
            assert_eq!(w.constraints.len(), said.len());
        }
        // Every constraint of the true world reads as words, not as an empty line.
        assert!(per_world.iter().flatten().all(|l| !l.is_empty()));
        // Without words, a constraint without a label is its formula.
        let bare = world_words(&graph, None);
        for (w, said) in graph.worlds.iter().zip(&bare) {
            for (c, l) in w.constraints.iter().zip(said) {
                assert_eq!(l, c.label.as_ref().unwrap_or(&c.text));
            }
        }
    }

    #[test]
    fn people_words_of_an_execution_record_say_done() {
        let mut case = load_case(CASE1, "case1.json", "breakfast/case1").unwrap();
        let label = case.text.time_points[0].clone();
        let c = case.language.intern(&Expr::Time(TimePointId(0)), ConstraintKind::Execution).unwrap();
        assert_eq!(people_words(&case.language, &case.text, c), format!("done: {label}"));
    }
}
