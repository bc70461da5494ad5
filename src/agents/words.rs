//! Actions, beliefs, formulas, decisions and states in the case's words
//! (`docs/algorithm.md`, "The run session"): for transcripts ("Robot: the mug
//! has to go with the coffee."), for the page's plain-English reading of any
//! formula of `L_KB` (paper, "Conditional Doxastic Logic on Knowledge
//! Bases"; `docs/formats.md`, "Formulas"), for the decisions of Algorithm 1
//! (paper, "Epistemic Pike": the subroutine, the action and why), and for
//! pictures of a run's states (each world's constraints and name as people
//! read them). Every wording rule of the project lives here.
//!
//! One wording for the record and the page: a step's `words` are
//! [`act_sentence`], a belief change's `now_believes` is
//! [`formula_sentence`], a question reads as [`question_sentence`].

use super::agent::AgentKind;
use super::simulator::{DecisionRecord, StepRecord};
use crate::cases::CaseText;
use crate::kb::Reasoner;
use crate::logic::{
    parse_constraint, parse_formula, AgentId, ConstraintId, ConstraintKind, Expr, Formula, Language, TimePointId,
};
use crate::model::State;
use crate::search::{Act, StopReason};
use crate::view::{executed_before, nothing_happened_line, Executed, NamedEvent, WorldName};
use serde::Serialize;
use std::collections::HashMap;

/// How a constraint reads for people: its label, an intent as "the drink is coffee", or the formula.
pub fn constraint_words(language: &Language, text: &CaseText, c: ConstraintId) -> String {
    let info = language.constraint(c);
    if let Some(l) = &info.label {
        return trim_period(l).to_string();
    }
    if let Expr::Assign(v, d) = info.expr {
        return format!("the {} is {}", text.variables[v.index()], text.values[v.index()][d as usize]);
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
        if let Some(label) = time(&info.expr).and_then(|t| text.time_points.get(t.index())) {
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
    /// Time point phrases ("pick up the mug"), by time point index.
    pub time_points: Vec<String>,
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
            time_points: text.time_points.clone(),
        }
    }

    /// Words from the language's own names, for a model file (no case text).
    pub fn plain(language: &Language) -> StateWords {
        let t = plain_text(language);
        StateWords {
            constraints: HashMap::new(),
            agents: t.agents,
            variables: t.variables,
            values: t.values,
            time_points: t.time_points,
        }
    }

    /// These words as a case's text (names the language has but these lack are the language's).
    pub fn text(&self, language: &Language) -> CaseText {
        let mut t = plain_text(language);
        let take = |into: &mut Vec<String>, from: &[String]| {
            for (i, x) in from.iter().enumerate().take(into.len()) {
                into[i] = x.clone();
            }
        };
        take(&mut t.agents, &self.agents);
        take(&mut t.variables, &self.variables);
        take(&mut t.time_points, &self.time_points);
        for (v, vals) in self.values.iter().enumerate().take(t.values.len()) {
            take(&mut t.values[v], vals);
        }
        t
    }

    /// A formula as a sentence in these words ([`formula_sentence`]).
    pub fn sentence(&self, language: &Language, f: &Formula) -> String {
        formula_sentence(language, &self.text(language), f)
    }

    /// A formula as a question in these words ([`question_sentence`]).
    pub fn question(&self, language: &Language, f: &Formula) -> String {
        question_sentence(language, &self.text(language), f)
    }

    /// A world's name for people ([`world_label`]; `executed`: its execution records, `[]` if unknown).
    pub fn world_label(&self, language: &Language, name: &str, executed: &[Executed]) -> String {
        world_label(language, &self.text(language), name, executed)
    }

    /// The line of a "nothing happened" world in these words, the time points in the case's words.
    pub fn nothing_happened(&self, language: &Language, time_points: &[String]) -> String {
        nothing_happened_words(language, &self.text(language), time_points)
    }
}

/// A case text made of the language's own names (agents `R`, variables, values, time points).
pub fn plain_text(language: &Language) -> CaseText {
    let v = language.vocabulary();
    CaseText {
        agents: language.agents().to_vec(),
        variables: v.variables().iter().map(|x| x.name.clone()).collect(),
        values: v.variables().iter().map(|x| x.values.clone()).collect(),
        time_points: v.time_points().iter().map(|x| x.name.clone()).collect(),
    }
}

impl StateWords {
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

// ------------------------------------------------------------ plain English --

fn var_label(text: &CaseText, v: usize) -> &str {
    text.variables.get(v).map_or("?", String::as_str)
}

fn value_label(text: &CaseText, v: usize, d: usize) -> &str {
    text.values.get(v).and_then(|x| x.get(d)).map_or("?", String::as_str)
}

fn agent_label(text: &CaseText, a: AgentId) -> &str {
    text.agents.get(a.index()).map_or("?", String::as_str)
}

fn time_label<'a>(language: &'a Language, text: &'a CaseText, e: TimePointId) -> &'a str {
    text.time_points.get(e.index()).map_or_else(|| language.vocabulary().time_point(e).name.as_str(), String::as_str)
}

/// A constraint's expression in words: "the container is the mug and the drink is coffee".
pub fn expr_sentence(language: &Language, text: &CaseText, e: &Expr) -> String {
    let part = |x: &Expr| match x {
        Expr::And(_) | Expr::Or(_) | Expr::Implies(..) | Expr::Iff(..) => {
            format!("({})", expr_sentence(language, text, x))
        }
        _ => expr_sentence(language, text, x),
    };
    match e {
        Expr::True => "anything".to_string(),
        Expr::False => "nothing".to_string(),
        Expr::Assign(v, d) => {
            format!("the {} is {}", var_label(text, v.index()), value_label(text, v.index(), *d as usize))
        }
        Expr::Time(t) => format!("‘{}’ is done", time_label(language, text, *t)),
        Expr::Not(x) => match x.as_ref() {
            Expr::Assign(v, d) => {
                format!("the {} is not {}", var_label(text, v.index()), value_label(text, v.index(), *d as usize))
            }
            Expr::Time(t) => format!("‘{}’ is not done", time_label(language, text, *t)),
            other => format!("not {}", part(other)),
        },
        Expr::And(xs) => join(&xs.iter().map(part).collect::<Vec<_>>(), "and"),
        Expr::Or(xs) => join(&xs.iter().map(part).collect::<Vec<_>>(), "or"),
        Expr::Implies(a, b) => format!("if {}, then {}", part(a), part(b)),
        Expr::Iff(a, b) => format!("{} exactly when {}", part(a), part(b)),
    }
}

/// "a", "a and b", "a, b and c".
fn join(parts: &[String], word: &str) -> String {
    match parts {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} {word} {last}", init.join(", ")),
    }
}

/// What `in(c)` says: an intent as "the drink is coffee", a task constraint as its label.
fn in_sentence(language: &Language, text: &CaseText, c: ConstraintId) -> String {
    let info = language.constraint(c);
    if let Expr::Assign(v, d) = info.expr {
        return format!("the {} is {}", var_label(text, v.index()), value_label(text, v.index(), d as usize));
    }
    if let Some(l) = &info.label {
        return lower_first(trim_period(l));
    }
    match info.kind {
        ConstraintKind::Task | ConstraintKind::Intent | ConstraintKind::Execution => {
            expr_sentence(language, text, &info.expr)
        }
        _ => format!("the knowledge base holds “{}”", expr_sentence(language, text, &info.expr)),
    }
}

/// What `!in(c)` says: "coffee has not been chosen for the drink", "“…” is not a rule of the task".
fn not_in_sentence(language: &Language, text: &CaseText, c: ConstraintId) -> String {
    let info = language.constraint(c);
    match (&info.expr, info.kind) {
        (Expr::Assign(v, d), ConstraintKind::Intent | ConstraintKind::Query) => format!(
            "{} has not been chosen for the {}",
            value_label(text, v.index(), *d as usize),
            var_label(text, v.index())
        ),
        (_, ConstraintKind::Task) => format!("“{}” is not a rule of the task", in_sentence(language, text, c)),
        (_, ConstraintKind::Intent) => format!("nobody has settled that {}", in_sentence(language, text, c)),
        _ => format!("the knowledge base does not hold “{}”", expr_sentence(language, text, &info.expr)),
    }
}

/// A part of a compound formula, bracketed in words when it is compound itself.
fn part_sentence(language: &Language, text: &CaseText, f: &Formula, inside_and: bool) -> String {
    let s = formula_sentence(language, text, f);
    match f {
        Formula::Or(_) if inside_and => format!("either {s}"),
        Formula::And(_) if !inside_and => format!("both {s}"),
        Formula::And(_) | Formula::Or(_) | Formula::Implies(..) | Formula::Iff(..) => format!("({s})"),
        _ => s,
    }
}

/// Any formula of `L_KB` (whatever the parser accepts) as a sentence:
/// "Robot believes that Human believes that the drink is coffee".
pub fn formula_sentence(language: &Language, text: &CaseText, f: &Formula) -> String {
    let c_words = |c: &ConstraintId| expr_sentence(language, text, &language.constraint(*c).expr);
    match f {
        Formula::True => "anything holds".to_string(),
        Formula::False => "a contradiction holds".to_string(),
        Formula::In(c) => in_sentence(language, text, *c),
        Formula::Entailed(c) => format!("it follows that {}", c_words(c)),
        Formula::Sat(c) => format!("it is possible that {}", c_words(c)),
        Formula::Suc => "the task has succeeded".to_string(),
        Formula::Not(inner) => negated_sentence(language, text, inner),
        Formula::And(xs) => join(&xs.iter().map(|x| part_sentence(language, text, x, true)).collect::<Vec<_>>(), "and"),
        Formula::Or(xs) => join(&xs.iter().map(|x| part_sentence(language, text, x, false)).collect::<Vec<_>>(), "or"),
        Formula::Implies(a, b) => {
            format!("if {}, then {}", part_sentence(language, text, a, true), part_sentence(language, text, b, true))
        }
        Formula::Iff(a, b) => format!(
            "{} exactly when {}",
            part_sentence(language, text, a, true),
            part_sentence(language, text, b, true)
        ),
        Formula::Believes { agent, condition: None, body } => {
            format!("{} believes that {}", agent_label(text, *agent), formula_sentence(language, text, body))
        }
        Formula::Believes { agent, condition: Some(c), body } => format!(
            "{}, supposing that {}, believes that {}",
            agent_label(text, *agent),
            formula_sentence(language, text, c),
            formula_sentence(language, text, body)
        ),
    }
}

/// `!φ` as a sentence: the negation said where it belongs.
fn negated_sentence(language: &Language, text: &CaseText, f: &Formula) -> String {
    let c_words = |c: &ConstraintId| expr_sentence(language, text, &language.constraint(*c).expr);
    match f {
        Formula::True => "a contradiction holds".to_string(),
        Formula::False => "anything holds".to_string(),
        Formula::In(c) => not_in_sentence(language, text, *c),
        Formula::Entailed(c) => format!("it does not follow that {}", c_words(c)),
        Formula::Sat(c) => format!("it is impossible that {}", c_words(c)),
        Formula::Suc => "the task has not succeeded".to_string(),
        Formula::Not(x) => formula_sentence(language, text, x),
        Formula::And(xs) => format!(
            "not all of these hold: {}",
            xs.iter().map(|x| formula_sentence(language, text, x)).collect::<Vec<_>>().join("; ")
        ),
        Formula::Or(xs) if xs.len() == 2 => format!(
            "neither {} nor {}",
            part_sentence(language, text, &xs[0], true),
            part_sentence(language, text, &xs[1], true)
        ),
        Formula::Or(xs) => format!(
            "none of these holds: {}",
            xs.iter().map(|x| formula_sentence(language, text, x)).collect::<Vec<_>>().join("; ")
        ),
        Formula::Implies(a, b) => {
            format!("{}, but {}", part_sentence(language, text, a, true), negated_sentence(language, text, b))
        }
        Formula::Iff(a, b) => format!(
            "it is not so that {} exactly when {}",
            part_sentence(language, text, a, true),
            part_sentence(language, text, b, true)
        ),
        Formula::Believes { agent, condition: None, body } => {
            format!("{} does not believe that {}", agent_label(text, *agent), formula_sentence(language, text, body))
        }
        Formula::Believes { agent, condition: Some(c), body } => format!(
            "{}, supposing that {}, does not believe that {}",
            agent_label(text, *agent),
            formula_sentence(language, text, c),
            formula_sentence(language, text, body)
        ),
    }
}

/// A formula asked as a question: "Is the drink coffee?", "Does Human believe that …?".
pub fn question_sentence(language: &Language, text: &CaseText, f: &Formula) -> String {
    match f {
        Formula::In(c) => match language.constraint(*c).expr {
            Expr::Assign(v, d) => {
                format!("Is the {} {}?", var_label(text, v.index()), value_label(text, v.index(), d as usize))
            }
            _ if language.constraint(*c).kind == ConstraintKind::Task => {
                format!("Is it a rule of the task that {}?", in_sentence(language, text, *c))
            }
            _ => format!("Is it so that {}?", in_sentence(language, text, *c)),
        },
        Formula::Suc => "Has the task succeeded?".to_string(),
        Formula::Believes { agent, condition: None, body } => {
            format!("Does {} believe that {}?", agent_label(text, *agent), formula_sentence(language, text, body))
        }
        other => format!("Is it true that {}?", formula_sentence(language, text, other)),
    }
}

/// The words after an execution that some agents did not see: "(Robot did
/// not see it.)" (`docs/algorithm.md`, "Partially observable execution
/// (beyond the paper)").
pub fn unseen_sentence(text: &CaseText, unseen: &[AgentId]) -> String {
    let names: Vec<String> = unseen.iter().map(|&a| agent_label(text, a).to_string()).collect();
    format!("({} did not see it.)", join(&names, "and"))
}

/// What an agent says or does, as a line of the page's transcript (plain English).
pub fn act_sentence(language: &Language, text: &CaseText, actor: AgentId, act: &Act) -> String {
    let who = agent_label(text, actor);
    match act {
        Act::Execute(e) => format!("{who}: {}.", upper_first(time_label(language, text, *e))),
        Act::Intent(c) => match language.constraint(*c).expr {
            Expr::Assign(v, d) => format!(
                "{who}: Let's go with {} for the {}.",
                value_label(text, v.index(), d as usize),
                var_label(text, v.index())
            ),
            _ => format!("{who}: I intend that {}.", in_sentence(language, text, *c)),
        },
        Act::Explain(f) => format!("{who}: {}.", upper_first(&formula_sentence(language, text, f))),
        Act::Ask { to, formula } => {
            format!("{who} (to {}): {}", agent_label(text, *to), question_sentence(language, text, formula))
        }
        Act::Answer { answer, .. } => format!("{who}: {}", ANSWERS[(*answer as usize).min(2)]),
        Act::Noop => format!("{who} waits."),
    }
}

const ANSWERS: [&str; 3] = ["Yes.", "No.", "I don't know."];

/// What an action does, as a verb phrase for decision cards: "pick up the mug", "wait".
pub fn act_phrase(language: &Language, text: &CaseText, act: &Act) -> String {
    match act {
        Act::Execute(e) => time_label(language, text, *e).to_string(),
        Act::Intent(c) => match language.constraint(*c).expr {
            Expr::Assign(v, d) => {
                format!("propose {} for the {}", value_label(text, v.index(), d as usize), var_label(text, v.index()))
            }
            _ => format!("say it intends that {}", in_sentence(language, text, *c)),
        },
        Act::Explain(f) => format!("tell that {}", formula_sentence(language, text, f)),
        Act::Ask { to, formula } => {
            format!("ask {}: “{}”", agent_label(text, *to), question_sentence(language, text, formula))
        }
        Act::Answer { answer, .. } => format!("answer “{}”", trim_period(ANSWERS[(*answer as usize).min(2)])),
        Act::Noop => "wait".to_string(),
    }
}

/// The action a record's machine text names ([`Act::text`]: `execute e_mug`,
/// `ask H in(C1)`, `noop`, …), if it names one of `language`'s.
pub fn act_from_text(language: &Language, machine: &str) -> Option<Act> {
    let (verb, rest) = machine.split_once(' ').unwrap_or((machine, ""));
    let formula = |src: &str| -> Option<Formula> {
        let mut scratch = language.clone();
        let f = parse_formula(src, &mut scratch).ok()?;
        // A constraint the language did not have is no action of this run.
        (scratch.constraint_count() == language.constraint_count()).then_some(f)
    };
    match verb {
        "noop" if rest.is_empty() => Some(Act::Noop),
        "execute" => language.vocabulary().time_point_id(rest).map(Act::Execute),
        "intent" => {
            let named = (0..language.constraint_count() as u32)
                .map(ConstraintId::new)
                .find(|&c| language.constraint(c).name.as_deref() == Some(rest));
            let c = match named {
                Some(c) => c,
                None => {
                    let expr = parse_constraint(rest, language.vocabulary()).ok()?;
                    let mut scratch = language.clone();
                    let c = scratch.intern(&expr, ConstraintKind::Query).ok()?;
                    (scratch.constraint_count() == language.constraint_count()).then_some(c)?
                }
            };
            Some(Act::Intent(c))
        }
        "explain" => formula(rest).map(Act::Explain),
        "ask" => {
            let (to, f) = rest.split_once(' ')?;
            Some(Act::Ask { to: language.agent(to)?, formula: formula(f)? })
        }
        "answer" => {
            let (f, word) = rest.rsplit_once(' ')?;
            let answer = ["yes", "no", "unsure"].iter().position(|w| *w == word)? as u8;
            Some(Act::Answer { formula: formula(f)?, answer })
        }
        _ => None,
    }
}

/// A step of a run in plain English, for the page (beside the record's own words).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct StepWords {
    /// The step's line: "Robot (to Human): Is the drink coffee? Human: Yes.".
    pub line: String,
    /// Each belief change of the step as a sentence, in the record's order:
    /// "Human now believes that the drink is coffee.".
    pub changes: Vec<String>,
}

/// A recorded step as the page says it: its line, and each belief change as a sentence.
pub fn step_words(s: &StepRecord) -> StepWords {
    let changes = s
        .changes
        .iter()
        .map(|c| {
            let verb = if c.gained { "now believes" } else { "no longer believes" };
            format!("{} {verb} that {}.", c.agent, c.now_believes)
        })
        .collect();
    StepWords { line: s.words.clone(), changes }
}

/// A decision of Algorithm 1 (paper, "Epistemic Pike") in words, for the page.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct DecisionWords {
    /// The decision as a line of the transcript: "Robot waits — …" or "Robot chooses to pick up the mug.".
    pub line: String,
    /// The chosen action as a phrase ("pick up the mug", "wait").
    pub choice: String,
    /// The subroutine and what it does: "SearchAction: looking for the best next action"; none when nothing was searched.
    pub subroutine: Option<String>,
    /// Why, in sentences: what was searched, how it stopped, what scored best.
    pub reason: String,
    /// The root's actions in words, in the record's order.
    pub root: Vec<String>,
}

/// How long a search ran and why it stopped, as a phrase ("for all 300 iterations").
fn stop_sentence(stop: Option<StopReason>, iterations: u32) -> String {
    let it = if iterations == 1 { "iteration" } else { "iterations" };
    match stop {
        Some(StopReason::Iterations) | None => format!("for all {iterations} {it}"),
        Some(StopReason::Deadline) => format!("for {iterations} {it}, until the time limit stopped it"),
        Some(StopReason::NodeLimit) => format!("for {iterations} {it}, until the tree reached its node limit"),
        Some(StopReason::StorageLimit) => format!("for {iterations} {it}, until the storage limit stopped it"),
        Some(StopReason::Exhausted) => format!("for {iterations} {it}, until every path was explored"),
    }
}

/// The subroutine of a record (`SearchAction`, …) with what it does.
fn subroutine_sentence(name: &str) -> String {
    let does = crate::search::Goal::ALL.iter().find(|g| g.wire_name() == name).map(|g| g.label());
    match does {
        Some(d) => format!("{name}: {d}"),
        None => name.to_string(),
    }
}

/// A recorded decision in words: `kind` is the deciding agent's (EPike, Pike or a person).
pub fn decision_words(language: &Language, text: &CaseText, d: &DecisionRecord, kind: AgentKind) -> DecisionWords {
    let phrase = |machine: &str| {
        act_from_text(language, machine).map_or_else(|| machine.to_string(), |a| act_phrase(language, text, &a))
    };
    let choice = d.action.as_deref().map_or_else(|| "wait".to_string(), phrase);
    let root: Vec<String> = d.root.iter().map(|r| phrase(&r.action)).collect();
    let who = &d.agent;
    let Some(sub) = &d.subroutine else {
        let reason = format!(
            "{who} has nothing to decide: it believes the task is over (it succeeded or failed) and that everybody \
             believes so too, so Algorithm 1 calls no subroutine and {who} waits."
        );
        return DecisionWords {
            line: format!("{who} waits — nothing is left to decide: the task is over and everybody knows it."),
            choice,
            subroutine: None,
            reason,
            root,
        };
    };
    let subroutine = Some(subroutine_sentence(sub));
    let label = crate::search::Goal::ALL.iter().find(|g| g.wire_name() == sub).map_or(sub.as_str(), |g| g.label());
    if d.iterations == 0 && d.root.is_empty() {
        let reason = match kind {
            AgentKind::Human => format!("{who} is played by a person, who decides on the page."),
            AgentKind::Pike => {
                format!("{who} runs Pike, which never explains or asks, so it does not go on {label}; it waits.")
            }
            AgentKind::Epike => {
                format!("{who} searched {}: too little to choose, so it waits.", stop_sentence(d.stop, 0))
            }
        };
        let line = format!("{who} waits — {}", lower_first(&reason));
        return DecisionWords { line, choice, subroutine, reason, root };
    }
    let chosen = d.action.as_deref().unwrap_or("noop");
    let score_of = |machine: &str| d.root.iter().find(|r| r.action == machine);
    let mut others: Vec<(usize, &crate::search::RootAction)> =
        d.root.iter().enumerate().filter(|(_, r)| r.action != chosen).collect();
    others.sort_by(|a, b| b.1.score.total_cmp(&a.1.score).then(b.1.visits.cmp(&a.1.visits)));
    let mut reason = format!("{who} ran {sub} (Algorithm 1: {label}) {}.", stop_sentence(d.stop, d.iterations));
    if let Some(r) = score_of(chosen) {
        let what = if d.action.is_none() { "Waiting".to_string() } else { upper_first(&choice) };
        reason.push_str(&format!(" {what} scored {:.2} over {} visits", r.score, r.visits));
        match others.first() {
            Some((i, o)) => reason.push_str(&format!("; the best other choice, {}, scored {:.2}.", root[*i], o.score)),
            None => reason.push('.'),
        }
    }
    if d.impatient {
        reason.push_str(&format!(" {who} had run out of patience, so it took its best action other than waiting."));
    }
    let line = if d.action.is_none() {
        match (score_of("noop"), others.first()) {
            (Some(w), Some((i, o))) => {
                format!("{who} waits — {sub} found waiting best ({:.2}; {} {:.2}).", w.score, root[*i], o.score)
            }
            _ => format!("{who} waits — {sub} found nothing better to do."),
        }
    } else {
        format!("{who} chooses to {choice} ({sub}).")
    };
    DecisionWords { line, choice, subroutine, reason, root }
}

/// A world's name for people: the internal name built by updates
/// ([`WorldName`]) as "w1, ‘take the orange juice from the fridge’ done
/// before ‘pick up the mug’" (`w1.exec.before_e_mug`: an execution that came
/// before ‘pick up the mug’, the executed time point named when `executed`,
/// the world's execution records, tell it; else "a step done before …"),
/// "w1, if nothing happened" (`w1.skip`: an execution some agent did not see
/// did not take place there); the parts that tell nothing (an execution
/// without alternatives, an intent, an explanation, a wait) are left out, an
/// answer is said.
pub fn world_label(language: &Language, text: &CaseText, name: &str, executed: &[Executed]) -> String {
    let parsed = WorldName::parse(name);
    let phrase = |tp: &str| {
        let p = language.vocabulary().time_point_id(tp).map_or(tp, |e| time_label(language, text, e));
        format!("‘{p}’")
    };
    let said: Vec<String> = parsed
        .events
        .iter()
        .filter_map(|e| match e {
            NamedEvent::Execution { before } if before.is_empty() => None,
            NamedEvent::Execution { before } => {
                let after: Vec<String> = before.iter().map(|b| phrase(b)).collect();
                let what = executed_before(language, before, executed)
                    .map_or_else(|| "a step".to_string(), |e| format!("‘{}’", time_label(language, text, e)));
                Some(format!("{what} done before {}", join(&after, "and")))
            }
            NamedEvent::Skip => Some("if nothing happened".to_string()),
            NamedEvent::Answer("unsure") => Some("answered “I don't know”".to_string()),
            NamedEvent::Answer(a) => Some(format!("answered {a}")),
            NamedEvent::Silent => None,
            NamedEvent::Other(p) => Some(p.to_string()),
        })
        .collect();
    if said.is_empty() {
        parsed.base.to_string()
    } else {
        format!("{}, {}", parsed.base, said.join("; "))
    }
}

/// The line of a world where unseen executions did not take place
/// ([`crate::view::WorldNode::nothing_happened`]), the time points (names
/// in formulas) in the case's words.
pub fn nothing_happened_words(language: &Language, text: &CaseText, time_points: &[String]) -> String {
    let phrases: Vec<String> = time_points
        .iter()
        .map(|tp| {
            language.vocabulary().time_point_id(tp).map_or(tp.as_str(), |e| time_label(language, text, e)).to_string()
        })
        .collect();
    nothing_happened_line(&phrases)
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
        let c = case.language.intern(&Expr::Time(TimePointId::new(0)), ConstraintKind::Execution).unwrap();
        assert_eq!(people_words(&case.language, &case.text, c), format!("done: {label}"));
    }

    #[test]
    fn unseen_sentence_names_who_did_not_see_it() {
        let case = load_case(CASE1, "case1.json", "breakfast/case1").unwrap();
        let (r, h) = (AgentId::new(0), AgentId::new(1));
        assert_eq!(unseen_sentence(&case.text, &[r]), "(Robot did not see it.)");
        assert_eq!(unseen_sentence(&case.text, &[r, h]), "(Robot and Human did not see it.)");
    }
}
