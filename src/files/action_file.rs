//! The action file: the paper's actions by name (execution, intent
//! announcement, explanation, question, the answer to a question, noop) and
//! general plausibility action models given event by event, one action or a
//! sequence applied in order (paper, "Dynamic Model of Evolution"; format:
//! `docs/formats.md`).

use super::json::{at_file, at_most, from_json, listing, read_text};
use super::levels::{plausibility, NamedLevels};
use crate::error::{echo, Error, ErrorKind, Result};
use crate::kb::Reasoner;
use crate::logic::{
    parse_constraint, parse_formula_at, AgentId, ConstraintId, ConstraintKind, Expr, Formula, Language,
};
use crate::model::{Plausibility, State};
use crate::update::actions::{self, Predecessor, MAX_PREDECESSORS};
use crate::update::{ActionKind, ActionModel, Event, PostLiteral, MAX_EVENTS};
use serde::de::{MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// Most actions one action file may list.
pub const MAX_ACTIONS: usize = 1024;
/// Most literals in one event's postcondition.
pub const MAX_POSTCONDITION: usize = 64;

/// One action as written: an object with exactly one key, the kind of action.
#[derive(Debug)]
enum ActionEntry {
    Explanation(ExplanationEntry),
    Intent(IntentEntry),
    Question(QuestionEntry),
    Answer(AnswerEntry),
    Execution(ExecutionEntry),
    Noop(NoopEntry),
    ActionModel(ActionModelEntry),
}

/// The keys that name a kind of action.
const ACTION_KEYS: &[&str] = &["explanation", "intent", "question", "answer", "execution", "noop", "action_model"];

impl ActionEntry {
    /// Read the one `kind: {…}` entry of an action object.
    fn from_map<'de, A: MapAccess<'de>>(mut map: A) -> std::result::Result<Self, A::Error> {
        use serde::de::Error as _;
        let Some(key) = map.next_key::<String>()? else {
            return Err(A::Error::custom(format!(
                "an action object needs one key, the kind of action: {}",
                ACTION_KEYS.join(", ")
            )));
        };
        let entry = match key.as_str() {
            "explanation" => ActionEntry::Explanation(map.next_value()?),
            "intent" => ActionEntry::Intent(map.next_value()?),
            "question" => ActionEntry::Question(map.next_value()?),
            "answer" => ActionEntry::Answer(map.next_value()?),
            "execution" => ActionEntry::Execution(map.next_value()?),
            "noop" => ActionEntry::Noop(map.next_value()?),
            "action_model" => ActionEntry::ActionModel(map.next_value()?),
            other => return Err(A::Error::unknown_variant(other, ACTION_KEYS)),
        };
        if let Some(extra) = map.next_key::<String>()? {
            return Err(A::Error::custom(format!(
                "an action object has exactly one key, the kind of action (found {key:?} and {extra:?}); list several actions in an array"
            )));
        }
        Ok(entry)
    }

    fn key(&self) -> &'static str {
        match self {
            ActionEntry::Explanation(_) => "explanation",
            ActionEntry::Intent(_) => "intent",
            ActionEntry::Question(_) => "question",
            ActionEntry::Answer(_) => "answer",
            ActionEntry::Execution(_) => "execution",
            ActionEntry::Noop(_) => "noop",
            ActionEntry::ActionModel(_) => "action_model",
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExplanationEntry {
    agent: String,
    formula: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntentEntry {
    agent: String,
    constraint: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct QuestionEntry {
    from: String,
    to: String,
    formula: String,
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum Reply {
    Yes,
    No,
    Unsure,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnswerEntry {
    agent: String,
    formula: String,
    reply: Reply,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PredecessorEntry {
    time_point: String,
    guard: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExecutionEntry {
    agent: String,
    time_point: String,
    #[serde(default)]
    predecessors: Vec<PredecessorEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoopEntry {
    agent: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EventEntry {
    name: String,
    #[serde(default)]
    precondition: Option<String>,
    #[serde(default)]
    postcondition: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActionModelEntry {
    events: Vec<EventEntry>,
    #[serde(default)]
    plausibility: Option<NamedLevels>,
    #[serde(default)]
    designated: Option<Vec<String>>,
}

impl<'de> Deserialize<'de> for ActionEntry {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct EntryVisitor;
        impl<'de> Visitor<'de> for EntryVisitor {
            type Value = ActionEntry;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an action object such as {\"noop\": {\"agent\": \"H\"}}")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<ActionEntry, A::Error> {
                ActionEntry::from_map(map)
            }
        }
        deserializer.deserialize_map(EntryVisitor)
    }
}

/// The whole file: one action object, or an array of them.
struct ActionDocument(Vec<ActionEntry>, bool);

impl<'de> Deserialize<'de> for ActionDocument {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct DocVisitor;
        impl<'de> Visitor<'de> for DocVisitor {
            type Value = ActionDocument;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an action object such as {\"noop\": {\"agent\": \"H\"}}, or an array of them")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<ActionDocument, A::Error> {
                Ok(ActionDocument(vec![ActionEntry::from_map(map)?], false))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<ActionDocument, A::Error> {
                let mut out = Vec::new();
                while let Some(a) = seq.next_element::<ActionEntry>()? {
                    if out.len() == MAX_ACTIONS {
                        return Err(serde::de::Error::custom(format!("more than {MAX_ACTIONS} actions")));
                    }
                    out.push(a);
                }
                Ok(ActionDocument(out, true))
            }
        }
        deserializer.deserialize_any(DocVisitor)
    }
}

/// An action loaded from a file, ready to apply.
#[derive(Clone, Debug)]
pub struct LoadedAction {
    /// The action model.
    pub model: ActionModel,
    /// What it is, for people, e.g. `R explains in(C1)`.
    pub summary: String,
    /// Its JSON path in the file, e.g. `[1].intent` (or `intent` for a single action).
    pub location: String,
}

/// Load an action file from its text over `language` (new constraints are interned).
pub fn load_actions(text: &str, file: &str, language: &mut Language) -> Result<Vec<LoadedAction>> {
    let ActionDocument(entries, is_array) = from_json(text, file)?;
    if entries.is_empty() {
        return Err(Error::invalid(file, "the file lists no action"));
    }
    let mut out = Vec::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let location = if is_array { format!("[{i}].{}", entry.key()) } else { entry.key().to_string() };
        let (model, summary) = build(entry, language).map_err(|e| at_file(e.within(&location), file))?;
        out.push(LoadedAction { model, summary, location });
    }
    Ok(out)
}

/// Read and load an action file.
pub fn load_actions_file(path: &Path, language: &mut Language) -> Result<Vec<LoadedAction>> {
    let text = read_text(path)?;
    load_actions(&text, &path.display().to_string(), language)
}

/// Apply the actions in order; an action that is not applicable is reported at its location.
pub fn apply_actions(
    state: &State,
    language: &Language,
    reasoner: &mut Reasoner,
    actions: &[LoadedAction],
) -> Result<State> {
    let mut s = state.clone();
    for a in actions {
        s = s.update(language, reasoner, &a.model).map_err(|mut e| {
            if let ErrorKind::NotApplicable(m) = &mut e.kind {
                *m = format!("{} — {m}", a.summary);
            }
            e.within(&a.location)
        })?;
    }
    Ok(s)
}

fn agent(language: &Language, name: &str, location: &str) -> Result<AgentId> {
    language.agent(name).ok_or_else(|| {
        Error::invalid(location, format!("unknown agent {:?} (agents: {})", echo(name), language.agents().join(", ")))
    })
}

fn build(entry: &ActionEntry, language: &mut Language) -> Result<(ActionModel, String)> {
    match entry {
        ActionEntry::Explanation(x) => {
            let a = agent(language, &x.agent, "agent")?;
            let f = parse_formula_at(&x.formula, language, "formula")?;
            let summary = format!("{} explains {}", x.agent, f.display(language));
            Ok((actions::explanation(language, a, f)?, summary))
        }
        ActionEntry::Intent(x) => {
            let a = agent(language, &x.agent, "agent")?;
            let c =
                parse_constraint(&x.constraint, language.vocabulary()).map_err(|e| Error::parse("constraint", e))?;
            let summary = format!("{} announces the intent {}", x.agent, c.display(language.vocabulary()));
            Ok((actions::intent(language, a, &c).map_err(|e| e.within("constraint"))?, summary))
        }
        ActionEntry::Question(x) => {
            let from = agent(language, &x.from, "from")?;
            let to = agent(language, &x.to, "to")?;
            let f = parse_formula_at(&x.formula, language, "formula")?;
            let summary = format!("{} asks {} about {}", x.from, x.to, f.display(language));
            Ok((actions::question(language, from, to, f)?, summary))
        }
        ActionEntry::Answer(x) => {
            let a = agent(language, &x.agent, "agent")?;
            let f = parse_formula_at(&x.formula, language, "formula")?;
            let (index, word) = match x.reply {
                Reply::Yes => (0, "yes"),
                Reply::No => (1, "no"),
                Reply::Unsure => (2, "unsure"),
            };
            let summary = format!("{} answers {word} about {}", x.agent, f.display(language));
            Ok((actions::answer(language, a, &f, index)?, summary))
        }
        ActionEntry::Execution(x) => {
            let a = agent(language, &x.agent, "agent")?;
            let voc = language.vocabulary();
            let unknown = |name: &str, at: &str| {
                let known: Vec<&str> = voc.time_points().iter().map(|e| e.name.as_str()).collect();
                Error::invalid(
                    at,
                    format!("unknown time point {:?} (time points: {})", echo(name), listing(&known, 12)),
                )
            };
            let e = voc.time_point_id(&x.time_point).ok_or_else(|| unknown(&x.time_point, "time_point"))?;
            if x.predecessors.len() > MAX_PREDECESSORS {
                return Err(Error::limit(
                    "predecessors",
                    format!("{} predecessors (at most {MAX_PREDECESSORS})", x.predecessors.len()),
                ));
            }
            let mut predecessors = Vec::with_capacity(x.predecessors.len());
            for (j, p) in x.predecessors.iter().enumerate() {
                let at = format!("predecessors[{j}]");
                let time_point = voc
                    .time_point_id(&p.time_point)
                    .ok_or_else(|| unknown(&p.time_point, &format!("{at}.time_point")))?;
                let guard = parse_constraint(&p.guard, voc).map_err(|e| Error::parse(format!("{at}.guard"), e))?;
                predecessors.push(Predecessor { time_point, guard });
            }
            let summary = format!("{} executes {}", x.agent, x.time_point);
            Ok((actions::execution(language, a, e, &predecessors)?, summary))
        }
        ActionEntry::Noop(x) => {
            let a = agent(language, &x.agent, "agent")?;
            Ok((actions::noop(language, a), format!("{} waits", x.agent)))
        }
        ActionEntry::ActionModel(x) => action_model(x, language),
    }
}

/// A postcondition literal: `in(c)` (add `c`) or `!in(c)` (remove it).
fn literal(text: &str, language: &mut Language, location: &str) -> Result<PostLiteral> {
    let f = parse_formula_at(text, language, location)?;
    let (c, add) = match f {
        Formula::In(c) => (c, true),
        Formula::Not(inner) => match *inner {
            Formula::In(c) => (c, false),
            _ => return Err(Error::invalid(location, "a postcondition literal is in(c) or !in(c)")),
        },
        _ => return Err(Error::invalid(location, "a postcondition literal is in(c) or !in(c)")),
    };
    if add && language.constraint(c).kind == ConstraintKind::Query {
        // An unnamed constraint that enters a KB is an intent, as in model files.
        let expr: Expr = language.constraint(c).expr.clone();
        language.intern(&expr, ConstraintKind::Intent).map_err(|e| e.within(location))?;
    }
    Ok(PostLiteral { constraint: c, add })
}

/// A postcondition as written at `here`: a conjunction of literals, each
/// about a different constraint, so that their order does not matter
/// (`docs/formats.md`, "Action files": general action models).
fn postcondition(texts: &[String], language: &mut Language, here: &str) -> Result<Vec<PostLiteral>> {
    let mut out: Vec<PostLiteral> = Vec::with_capacity(texts.len());
    let mut first: HashMap<ConstraintId, usize> = HashMap::with_capacity(texts.len());
    for (k, t) in texts.iter().enumerate() {
        let at = format!("{here}[{k}]");
        let lit = literal(t, language, &at)?;
        if let Some(j) = first.insert(lit.constraint, k) {
            let how = if out[j].add == lit.add { "repeats" } else { "contradicts" };
            return Err(Error::invalid(
                at,
                format!(
                    "{} {how} {} (postcondition[{j}]): a postcondition is a conjunction of literals about different constraints, each added or removed",
                    echo(t),
                    echo(&texts[j])
                ),
            ));
        }
        out.push(lit);
    }
    Ok(out)
}

fn action_model(x: &ActionModelEntry, language: &mut Language) -> Result<(ActionModel, String)> {
    if x.events.is_empty() {
        return Err(Error::invalid("events", "an action needs at least one event"));
    }
    if x.events.len() > MAX_EVENTS {
        return Err(Error::limit("events", format!("{} events (at most {MAX_EVENTS})", x.events.len())));
    }
    for (i, e) in x.events.iter().enumerate() {
        at_most(e.postcondition.len(), MAX_POSTCONDITION, "literals", &format!("events[{i}].postcondition"))?;
    }
    let mut names: Vec<String> = Vec::with_capacity(x.events.len());
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(x.events.len());
    let mut events = Vec::with_capacity(x.events.len());
    for (i, e) in x.events.iter().enumerate() {
        let here = format!("events[{i}]");
        if e.name.trim().is_empty() {
            return Err(Error::invalid(format!("{here}.name"), "an event needs a name"));
        }
        if let Some(j) = index.insert(&e.name, i) {
            return Err(Error::invalid(
                format!("{here}.name"),
                format!("event {} is already events[{j}]: event names are unique", echo(&e.name)),
            ));
        }
        let precondition = match &e.precondition {
            Some(t) => parse_formula_at(t, language, &format!("{here}.precondition"))?,
            None => Formula::True,
        };
        let postcondition = postcondition(&e.postcondition, language, &format!("{here}.postcondition"))?;
        names.push(e.name.clone());
        events.push(Event { name: e.name.clone(), precondition, postcondition });
    }
    let order = match &x.plausibility {
        Some(levels) => plausibility(levels, &names, language, "plausibility", "event")?,
        None if names.len() == 1 => Plausibility::uniform(language.agents().len(), 1),
        None => {
            return Err(Error::invalid(
                "plausibility",
                "an action with several events needs a plausibility order over them for every agent",
            ))
        }
    };
    let designated = match &x.designated {
        None => (0..names.len()).collect(),
        Some(list) => {
            if list.is_empty() {
                return Err(Error::invalid("designated", "an action needs at least one designated event"));
            }
            let mut out = Vec::with_capacity(list.len());
            let mut is_designated = vec![false; names.len()];
            for (i, name) in list.iter().enumerate() {
                let at = format!("designated[{i}]");
                let e = *index.get(name.as_str()).ok_or_else(|| {
                    Error::invalid(&at, format!("unknown event {:?} (events: {})", echo(name), listing(&names, 12)))
                })?;
                if std::mem::replace(&mut is_designated[e], true) {
                    return Err(Error::invalid(at, format!("event {} is designated twice", echo(name))));
                }
                out.push(e);
            }
            out
        }
    };
    let summary = format!("action model with events {}", listing(&names, 12));
    Ok((ActionModel::new(ActionKind::Custom, events, order, designated)?, summary))
}
