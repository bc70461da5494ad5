//! The model file: decision variables, time points, agents, named
//! constraints, a plausibility model whose worlds are knowledge bases, the
//! designated worlds, and formulas to check — the state `(M, W_d)` of the
//! paper's "Background" and "Conditional Doxastic Logic on Knowledge Bases"
//! as a JSON document (format: `docs/formats.md`).
//!
//! Every error names the file and the JSON path (`worlds[1].kb[0]`), and a
//! formula or constraint that does not parse also carries the character
//! position ([`Error::report`] adds the caret line).

use super::json::{at_file, at_most, from_json, listing, read_text, Named, ObjectOnly};
use super::levels::{plausibility, NamedLevels};
use super::names::Names;
use crate::error::{close_names, echo, Error, Result};
use crate::kb::Reasoner;
use crate::logic::{
    is_identifier, parse_constraint, parse_formula_at, ConstraintId, ConstraintKind, Expr, Formula, Language, VarId,
    Vocabulary, MAX_AGENTS, MAX_DOMAIN, MAX_TIME_POINTS, MAX_VARIABLES,
};
use crate::model::{PlausibilityModel, State, MAX_WORLDS};
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use std::rc::Rc;

/// Most formulas one model file may list.
pub const MAX_MODEL_FORMULAS: usize = 4096;
/// Most named constraints one model or case file may declare.
pub const MAX_NAMED_CONSTRAINTS: usize = 1024;

/// The JSON document of a model file, as written (names, not ids).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModelDocument {
    /// For people: what the model shows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Decision variable → its domain, in order.
    #[serde(default)]
    pub variables: Named<Vec<String>>,
    /// Time point → its guard (a conjunction of assignments, or `true`).
    #[serde(default)]
    pub time_points: Named<String>,
    /// The agents.
    pub agents: Vec<String>,
    /// Constraint name → the constraint, with a label for people.
    #[serde(default)]
    pub constraints: Named<ConstraintEntry>,
    /// The worlds with their knowledge bases.
    pub worlds: Vec<WorldEntry>,
    /// Agent → classes → rank levels → world names.
    pub plausibility: NamedLevels,
    /// The designated worlds `W_d`.
    pub designated: Vec<String>,
    /// Formulas to evaluate, with optional expected truth at the state.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub formulas: Vec<FormulaEntry>,
}

/// Where a constraint comes from, as written in files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum KindName {
    /// [`ConstraintKind::Task`]
    Task,
    /// [`ConstraintKind::Intent`]
    Intent,
    /// [`ConstraintKind::Encoding`]
    Encoding,
    /// [`ConstraintKind::Execution`]
    Execution,
}

impl KindName {
    /// The library's kind.
    pub fn kind(self) -> ConstraintKind {
        match self {
            KindName::Task => ConstraintKind::Task,
            KindName::Intent => ConstraintKind::Intent,
            KindName::Encoding => ConstraintKind::Encoding,
            KindName::Execution => ConstraintKind::Execution,
        }
    }

    /// The name of a library kind (a query constraint in a KB is written as an intent).
    pub fn of(kind: ConstraintKind) -> KindName {
        match kind {
            ConstraintKind::Task => KindName::Task,
            ConstraintKind::Intent | ConstraintKind::Query => KindName::Intent,
            ConstraintKind::Encoding => KindName::Encoding,
            ConstraintKind::Execution => KindName::Execution,
        }
    }
}

/// A named constraint.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintEntry {
    /// The constraint text, e.g. `(mug & coffee) | (glass & juice)`.
    pub constraint: String,
    /// A sentence for people.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// Where it comes from (default `task`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<KindName>,
}

/// A world: its name and its knowledge base.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorldEntry {
    /// The world's name, unique in the file.
    pub name: String,
    /// The constraints of its knowledge base.
    pub kb: Vec<KbEntry>,
}

/// A member of a knowledge base: a constraint name or text (an unnamed text
/// is an intent), or `{"constraint": text, "kind": …}` for another kind.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum KbEntry {
    /// A constraint name, or an unnamed constraint (kind intent).
    Text(String),
    /// An unnamed constraint of the given kind.
    WithKind(KindedConstraint),
}

/// An unnamed constraint with its kind.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct KindedConstraint {
    /// The constraint text.
    pub constraint: String,
    /// Where it comes from.
    pub kind: KindName,
}

impl<'de> Deserialize<'de> for KbEntry {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct EntryVisitor;
        impl<'de> Visitor<'de> for EntryVisitor {
            type Value = KbEntry;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(r#"a constraint name or text, or {"constraint": text, "kind": kind}"#)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<KbEntry, E> {
                Ok(KbEntry::Text(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<KbEntry, A::Error> {
                KindedConstraint::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(KbEntry::WithKind)
            }
        }
        deserializer.deserialize_any(EntryVisitor)
    }
}

impl Serialize for KbEntry {
    fn serialize<S: Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            KbEntry::Text(t) => serializer.serialize_str(t),
            KbEntry::WithKind(k) => k.serialize(serializer),
        }
    }
}

/// A formula to evaluate.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FormulaEntry {
    /// The formula text.
    pub formula: String,
    /// Its expected truth at the state (all designated worlds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expect: Option<bool>,
    /// For people: what it says.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// A formula of a model file, parsed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelFormula {
    /// The text as written in the file.
    pub text: String,
    /// The parsed formula.
    pub formula: Formula,
    /// Its expected truth at the state, if given.
    pub expect: Option<bool>,
    /// What it says, for people, if given.
    pub description: Option<String>,
}

/// A loaded model file: the language, a reasoner over it, the state and the formulas.
pub struct LoadedModel {
    /// The file's description, if any.
    pub description: Option<String>,
    /// Vocabulary, agents and constraint table.
    pub language: Language,
    /// The knowledge-base reasoner for this language.
    pub reasoner: Reasoner,
    /// The state `(M, W_d)`.
    pub state: State,
    /// The formulas listed in the file, in order.
    pub formulas: Vec<ModelFormula>,
}

impl LoadedModel {
    /// The current state written as a model file (see [`super::write_model`]).
    pub fn to_json(&self) -> String {
        super::write_model(&self.language, &self.reasoner, &self.state, self.description.as_deref(), &self.formulas)
    }
}

/// Load a model file from its text; `file` names it in errors.
pub fn load_model(text: &str, file: &str) -> Result<LoadedModel> {
    let ObjectOnly(doc) = from_json::<ObjectOnly<ModelDocument>>(text, file)?;
    build(doc).map_err(|e| at_file(e, file))
}

/// Read and load a model file.
pub fn load_model_file(path: &Path) -> Result<LoadedModel> {
    let text = read_text(path)?;
    load_model(&text, &path.display().to_string())
}

/// The assignments of a guard, which must be a conjunction of `v = d` (or `true`).
pub(crate) fn guard_assignments(
    expr: &Expr,
    vocabulary: &Vocabulary,
    out: &mut Vec<(VarId, u32)>,
) -> std::result::Result<(), String> {
    match expr {
        Expr::True => Ok(()),
        Expr::Assign(v, d) => {
            if out.iter().any(|(w, _)| w == v) {
                return Err(format!("the guard assigns {} twice", vocabulary.variable(*v).name));
            }
            out.push((*v, *d));
            Ok(())
        }
        Expr::And(parts) => parts.iter().try_for_each(|p| guard_assignments(p, vocabulary, out)),
        _ => Err("a guard is a conjunction of var=value assignments (or true)".to_string()),
    }
}

/// Every count limit of a model file, checked before anything else is read:
/// the work after them is linear in what they bound.
fn check_limits(doc: &ModelDocument) -> Result<()> {
    at_most(doc.variables.len(), MAX_VARIABLES, "decision variables", "variables")?;
    for (name, values) in &doc.variables.0 {
        at_most(values.len(), MAX_DOMAIN, "values", &format!("variables.{}", echo(name)))?;
    }
    at_most(doc.time_points.len(), MAX_TIME_POINTS, "time points", "time_points")?;
    at_most(doc.agents.len(), MAX_AGENTS, "agents", "agents")?;
    at_most(doc.constraints.len(), MAX_NAMED_CONSTRAINTS, "named constraints", "constraints")?;
    at_most(doc.worlds.len(), MAX_WORLDS, "worlds", "worlds")?;
    at_most(doc.plausibility.len(), MAX_AGENTS, "agents", "plausibility")?;
    at_most(doc.designated.len(), MAX_WORLDS, "designated worlds", "designated")?;
    at_most(doc.formulas.len(), MAX_MODEL_FORMULAS, "formulas", "formulas")
}

/// Variables, values, time points, constraints and agents: identifiers, and
/// one name means one thing (`docs/formats.md`, "Fields": Names).
fn check_names(doc: &ModelDocument) -> Result<()> {
    let mut names = Names::default();
    for (name, values) in &doc.variables.0 {
        let here = format!("variables.{name}");
        names.declare("variable", name, &here)?;
        names.values(values.iter().enumerate().map(|(i, v)| (v.as_str(), format!("{here}[{i}]"))))?;
    }
    names.declare_keys("time point", "time_points", doc.time_points.0.iter().map(|(n, _)| n))?;
    names.declare_keys("constraint", "constraints", doc.constraints.0.iter().map(|(n, _)| n))?;
    for (i, name) in doc.agents.iter().enumerate() {
        names.declare("agent", name, &format!("agents[{i}]"))?;
    }
    Ok(())
}

fn vocabulary(doc: &ModelDocument) -> Result<Vocabulary> {
    let mut voc = Vocabulary::new();
    for (name, values) in &doc.variables.0 {
        let here = format!("variables.{name}");
        let values: Vec<&str> = values.iter().map(String::as_str).collect();
        voc.add_variable(name, &values).map_err(|e| e.within(&here))?;
    }
    for (name, guard) in &doc.time_points.0 {
        let here = format!("time_points.{name}");
        let expr = parse_constraint(guard, &voc).map_err(|e| Error::parse(&here, e))?;
        let mut assignments = Vec::new();
        guard_assignments(&expr, &voc, &mut assignments).map_err(|m| Error::invalid(&here, m))?;
        voc.add_time_point(name, assignments).map_err(|e| e.within(&here))?;
    }
    Ok(voc)
}

/// The constraints of a knowledge base as written at `here` (`….kb`), each once.
pub(crate) fn kb_members(kb: &[KbEntry], language: &mut Language, here: &str) -> Result<Vec<ConstraintId>> {
    let mut members = Vec::with_capacity(kb.len());
    let mut first: HashMap<ConstraintId, usize> = HashMap::with_capacity(kb.len());
    for (k, entry) in kb.iter().enumerate() {
        let at = format!("{here}.kb[{k}]");
        let c = kb_member(entry, language, &at)?;
        if let Some(j) = first.insert(c, k) {
            return Err(Error::invalid(at, format!("the same constraint as {here}.kb[{j}]")));
        }
        members.push(c);
    }
    Ok(members)
}

/// The constraint a KB entry names or writes.
pub(crate) fn kb_member(entry: &KbEntry, language: &mut Language, here: &str) -> Result<ConstraintId> {
    let (text, kind) = match entry {
        KbEntry::Text(t) => (t, ConstraintKind::Intent),
        KbEntry::WithKind(k) => (&k.constraint, k.kind.kind()),
    };
    if let Some(id) = language.constraint_by_name(text) {
        return match entry {
            KbEntry::Text(_) => Ok(id),
            KbEntry::WithKind(_) => Err(Error::invalid(
                here,
                format!("{text} is a named constraint: write \"{text}\" (its kind is given in constraints)"),
            )),
        };
    }
    let voc = language.vocabulary();
    if is_identifier(text) && voc.symbol(text).is_none() && voc.assignments_with_value(text).is_empty() {
        let names: Vec<&str> = (0..language.constraint_count() as u32)
            .filter_map(|c| language.constraint(ConstraintId::new(c)).name.as_deref())
            .collect();
        let close = close_names(text, names.iter().copied());
        let known = if names.is_empty() {
            "none are named".to_string()
        } else if !close.is_empty() {
            format!("did you mean {}?", close.join(", "))
        } else {
            format!("constraints: {}", listing(&names, 12))
        };
        return Err(Error::invalid(here, format!("unknown constraint name {:?} ({known})", echo(text))));
    }
    let expr = parse_constraint(text, voc).map_err(|e| Error::parse(here, e))?;
    language.intern(&expr, kind).map_err(|e| e.within(here))
}

fn build(doc: ModelDocument) -> Result<LoadedModel> {
    check_limits(&doc)?;
    check_names(&doc)?;
    let voc = vocabulary(&doc)?;
    let agents: Vec<&str> = doc.agents.iter().map(String::as_str).collect();
    let mut language = Language::new(voc, &agents)?;

    for (name, entry) in &doc.constraints.0 {
        let here = format!("constraints.{name}");
        let expr = parse_constraint(&entry.constraint, language.vocabulary())
            .map_err(|e| Error::parse(format!("{here}.constraint"), e))?;
        let kind = entry.kind.map_or(ConstraintKind::Task, KindName::kind);
        language.add_named(name, &expr, entry.label.as_deref(), kind).map_err(|e| e.within(&here))?;
    }

    if doc.worlds.is_empty() {
        return Err(Error::invalid("worlds", "a model needs at least one world"));
    }
    let mut reasoner = Reasoner::new(&language);
    let mut names: Vec<String> = Vec::with_capacity(doc.worlds.len());
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(doc.worlds.len());
    let mut kbs = Vec::with_capacity(doc.worlds.len());
    for (i, world) in doc.worlds.iter().enumerate() {
        let here = format!("worlds[{i}]");
        if world.name.trim().is_empty() {
            return Err(Error::invalid(format!("{here}.name"), "a world needs a name"));
        }
        if let Some(j) = index.insert(&world.name, i) {
            return Err(Error::invalid(
                format!("{here}.name"),
                format!("world {} is already worlds[{j}]: world names are unique", echo(&world.name)),
            ));
        }
        let members = kb_members(&world.kb, &mut language, &here)?;
        names.push(world.name.clone());
        kbs.push(reasoner.kb(members));
    }

    let order = plausibility(&doc.plausibility, &names, &language, "plausibility", "world")?;

    if doc.designated.is_empty() {
        return Err(Error::invalid("designated", "a state needs at least one designated world"));
    }
    let mut designated = Vec::with_capacity(doc.designated.len());
    let mut is_designated = vec![false; names.len()];
    for (i, name) in doc.designated.iter().enumerate() {
        let at = format!("designated[{i}]");
        let w = *index.get(name.as_str()).ok_or_else(|| {
            Error::invalid(&at, format!("unknown world {:?} (worlds: {})", echo(name), listing(&names, 12)))
        })?;
        if std::mem::replace(&mut is_designated[w], true) {
            return Err(Error::invalid(at, format!("world {} is designated twice", echo(name))));
        }
        designated.push(w);
    }
    let model = PlausibilityModel::new(kbs, names, order)?;
    let state = State::new(Rc::new(model), designated)?;

    let mut formulas = Vec::with_capacity(doc.formulas.len());
    for (i, entry) in doc.formulas.into_iter().enumerate() {
        let formula = parse_formula_at(&entry.formula, &mut language, &format!("formulas[{i}].formula"))?;
        formulas.push(ModelFormula {
            text: entry.formula,
            formula,
            expect: entry.expect,
            description: entry.description,
        });
    }
    Ok(LoadedModel { description: doc.description, language, reasoner, state, formulas })
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE1: &str = include_str!("../../domains/models/breakfast_case1.json");

    #[test]
    fn model_file_case1_loads_with_its_formulas() {
        let m = load_model(CASE1, "case1.json").unwrap();
        assert_eq!(m.language.agents(), ["R", "H"]);
        assert_eq!(m.state.model().names().iter().map(|n| &**n).collect::<Vec<&str>>(), ["w1", "w2"]);
        assert_eq!(m.state.designated(), [0]);
        assert_eq!(m.formulas.len(), 4);
        assert!(m.formulas.iter().all(|f| f.expect == Some(true)));
    }

    #[test]
    fn model_file_keeps_the_order_of_variables_as_written() {
        let text = CASE1.replace(
            r#""container": ["mug", "glass"],
    "drink": ["coffee", "juice"]"#,
            r#""drink": ["coffee", "juice"],
    "container": ["mug", "glass"]"#,
        );
        assert_ne!(text, CASE1);
        let m = load_model(&text, "x.json").unwrap();
        let names: Vec<&str> = m.language.vocabulary().variables().iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["drink", "container"]);
    }

    #[test]
    fn model_file_guard_must_be_a_conjunction_of_assignments() {
        let voc = {
            let mut v = Vocabulary::new();
            v.add_variable("x", &["a", "b"]).unwrap();
            v.add_variable("y", &["c", "d"]).unwrap();
            v
        };
        let guard = |t: &str| {
            let mut out = Vec::new();
            guard_assignments(&parse_constraint(t, &voc).unwrap(), &voc, &mut out).map(|_| out)
        };
        assert_eq!(guard("x=a & y=d"), Ok(vec![(VarId::new(0), 0), (VarId::new(1), 1)]));
        assert_eq!(guard("true"), Ok(vec![]));
        assert!(guard("x=a | y=d").is_err());
        assert!(guard("!x=a").is_err());
        assert!(guard("x=a & x=b").unwrap_err().contains("twice"));
    }
}
