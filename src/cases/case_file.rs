//! The case file: a plan library with people's words for it, named
//! constraints, the initial global pointed model `(M, w*)` (explicit, or as a
//! compact belief description), a description for people, and checks
//! (`docs/algorithm.md`, "Cases"; format: `domains/README.md`, schema: `domains/case.schema.json`).

use super::beliefs::{product, BeliefPiece, Opinion};
use super::case::{Case, CaseText, Check};
use crate::error::{Error, Result};
use crate::files::json::{at_file, from_json, read_text, Named};
use crate::files::levels::{plausibility, NamedLevels};
use crate::files::model_file::{guard_assignments, kb_member, KbEntry};
use crate::kb::Reasoner;
use crate::logic::{
    parse_constraint, parse_formula_at, AgentId, ConstraintKind, Expr, Language, TimePointId, VarId, Vocabulary,
};
use crate::model::{PlausibilityModel, State};
use crate::plan::{OrderingConstraint, PlanLibrary};
use crate::update::{actions, ActionModel};
use serde::Deserialize;
use std::path::Path;
use std::rc::Rc;

/// Most checks one case may list.
pub const MAX_CHECKS: usize = 1024;
/// Most actions in a case's history.
pub const MAX_HISTORY: usize = 256;

/// A case file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseDocument {
    /// JSON Schema reference (ignored).
    #[serde(default, rename = "$schema")]
    _schema: Option<String>,
    name: String,
    family: String,
    description: Vec<String>,
    #[serde(default)]
    expected_behaviour: Option<String>,
    /// Agent id → name for people, in order.
    agents: Named<String>,
    ego: String,
    variables: Named<VariableEntry>,
    time_points: Named<TimePointEntry>,
    #[serde(default)]
    orderings: Vec<OrderingEntry>,
    #[serde(default)]
    constraints: Named<ConstraintEntry>,
    #[serde(default)]
    beliefs: Option<Vec<BeliefEntry>>,
    #[serde(default)]
    model: Option<ModelEntry>,
    #[serde(default)]
    history: Vec<HistoryEntry>,
    #[serde(default)]
    checks: Vec<CheckEntry>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariableEntry {
    #[serde(default)]
    label: Option<String>,
    /// Value → its name for people.
    values: Named<String>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TimePointEntry {
    owner: String,
    guard: String,
    label: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OrderingEntry {
    before: String,
    after: String,
    guard: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstraintEntry {
    constraint: String,
    label: String,
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum OpinionName {
    Present,
    Absent,
    Unsure,
}

impl OpinionName {
    fn opinion(self) -> Opinion {
        match self {
            OpinionName::Present => Opinion::Present,
            OpinionName::Absent => Opinion::Absent,
            OpinionName::Unsure => Opinion::Unsure,
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum BeliefEntry {
    Shared {
        constraint: String,
        holds: bool,
    },
    Private {
        constraint: String,
        holds: bool,
        knowers: Vec<String>,
        others_believe: OpinionName,
        #[serde(default)]
        knowers_think_others_believe: Option<OpinionName>,
        #[serde(default)]
        distrusted_by: Vec<String>,
    },
    Choice {
        variable: String,
        chosen: String,
        #[serde(default)]
        candidates: Option<Vec<String>>,
        choosers: Vec<String>,
        #[serde(default)]
        others_believe: Option<String>,
    },
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelEntry {
    worlds: Vec<WorldEntry>,
    plausibility: NamedLevels,
    truth: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorldEntry {
    name: String,
    kb: Vec<KbEntry>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum HistoryEntry {
    /// A time point executed by its owner.
    Execute(String),
    /// An intent announced: `{"agent": …, "constraint": …}`.
    Intent { agent: String, constraint: String },
    /// An explanation: `{"agent": …, "formula": …}`.
    Explain { agent: String, formula: String },
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckEntry {
    formula: String,
    expect: bool,
    #[serde(default)]
    why: Option<String>,
}

/// Load a case from its text; `file` names it in errors and `id` identifies it.
pub fn load_case(text: &str, file: &str, id: &str) -> Result<Case> {
    let doc: CaseDocument = from_json(text, file)?;
    build(doc, id).map_err(|e| at_file(e, file))
}

/// Read and load a case file; its id is the file stem.
pub fn load_case_file(path: &Path) -> Result<Case> {
    let text = read_text(path)?;
    let id = path.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    load_case(&text, &path.display().to_string(), &id)
}

fn check_text(location: &str, text: &str) -> Result<()> {
    if text.trim().is_empty() {
        return Err(Error::invalid(location, "must not be empty"));
    }
    if text.len() > 4000 {
        return Err(Error::limit(location, "a text for people has at most 4000 bytes"));
    }
    Ok(())
}

fn agent(language: &Language, name: &str, at: &str) -> Result<AgentId> {
    language
        .agent(name)
        .ok_or_else(|| Error::invalid(at, format!("unknown agent {name:?} (agents: {})", language.agents().join(", "))))
}

fn guard(text: &str, voc: &Vocabulary, at: &str) -> Result<Vec<(VarId, u32)>> {
    let expr = parse_constraint(text, voc).map_err(|e| Error::parse(at, e))?;
    let mut out = Vec::new();
    guard_assignments(&expr, voc, &mut out).map_err(|m| Error::invalid(at, m))?;
    Ok(out)
}

fn build(doc: CaseDocument, id: &str) -> Result<Case> {
    check_text("name", &doc.name)?;
    check_text("family", &doc.family)?;
    if doc.description.is_empty() {
        return Err(Error::invalid("description", "give at least one paragraph for people"));
    }
    for (i, p) in doc.description.iter().enumerate() {
        check_text(&format!("description[{i}]"), p)?;
    }
    // Vocabulary: variables, then time points with their guards.
    let mut voc = Vocabulary::new();
    let mut value_labels = Vec::new();
    let mut variable_labels = Vec::new();
    if let Some((_, n)) = doc.variables.duplicate() {
        return Err(Error::invalid(format!("variables.{n}"), format!("variable {n} is given twice")));
    }
    for (name, entry) in &doc.variables.0 {
        let here = format!("variables.{name}");
        if let Some((_, v)) = entry.values.duplicate() {
            return Err(Error::invalid(format!("{here}.values.{v}"), format!("value {v} is given twice")));
        }
        let values: Vec<&str> = entry.values.0.iter().map(|(v, _)| v.as_str()).collect();
        voc.add_variable(name, &values).map_err(|e| e.within(&here))?;
        for (v, label) in &entry.values.0 {
            check_text(&format!("{here}.values.{v}"), label)?;
        }
        value_labels.push(entry.values.0.iter().map(|(_, l)| l.clone()).collect());
        variable_labels.push(entry.label.clone().unwrap_or_else(|| name.clone()));
    }
    if let Some((_, n)) = doc.time_points.duplicate() {
        return Err(Error::invalid(format!("time_points.{n}"), format!("time point {n} is given twice")));
    }
    for (name, entry) in &doc.time_points.0 {
        let here = format!("time_points.{name}");
        let g = guard(&entry.guard, &voc, &format!("{here}.guard"))?;
        voc.add_time_point(name, g).map_err(|e| e.within(&here))?;
        check_text(&format!("{here}.label"), &entry.label)?;
    }
    if let Some((_, n)) = doc.agents.duplicate() {
        return Err(Error::invalid(format!("agents.{n}"), format!("agent {n} is given twice")));
    }
    let agent_ids: Vec<&str> = doc.agents.0.iter().map(|(a, _)| a.as_str()).collect();
    let mut language = Language::new(voc.clone(), &agent_ids).map_err(|e| e.within("agents"))?;
    for (a, label) in &doc.agents.0 {
        check_text(&format!("agents.{a}"), label)?;
    }
    let ego = agent(&language, &doc.ego, "ego")?;

    // The plan library: owners and orderings.
    let mut owners = Vec::new();
    for (name, entry) in &doc.time_points.0 {
        owners.push(agent(&language, &entry.owner, &format!("time_points.{name}.owner"))?);
    }
    let mut orderings = Vec::new();
    for (k, o) in doc.orderings.iter().enumerate() {
        let here = format!("orderings[{k}]");
        let tp = |n: &str, f: &str| {
            voc.time_point_id(n)
                .ok_or_else(|| Error::invalid(format!("{here}.{f}"), format!("unknown time point {n:?}")))
        };
        orderings.push(OrderingConstraint {
            before: tp(&o.before, "before")?,
            after: tp(&o.after, "after")?,
            guard: guard(&o.guard, &voc, &format!("{here}.guard"))?,
        });
    }
    let library = PlanLibrary::new(&mut language, owners, orderings)?;

    // Named constraints of the task.
    if let Some((_, n)) = doc.constraints.duplicate() {
        return Err(Error::invalid(format!("constraints.{n}"), format!("constraint {n} is given twice")));
    }
    for (name, entry) in &doc.constraints.0 {
        let here = format!("constraints.{name}");
        let expr = parse_constraint(&entry.constraint, language.vocabulary())
            .map_err(|e| Error::parse(format!("{here}.constraint"), e))?;
        check_text(&format!("{here}.label"), &entry.label)?;
        language.add_named(name, &expr, Some(&entry.label), ConstraintKind::Task).map_err(|e| e.within(&here))?;
    }

    // The initial global pointed model (M, w*).
    let mut reasoner = Reasoner::new(&language);
    let initial = match (&doc.beliefs, &doc.model) {
        (Some(beliefs), None) => from_beliefs(beliefs, &doc.constraints, &mut language, &mut reasoner)?,
        (None, Some(model)) => from_worlds(model, &mut language, &mut reasoner)?,
        _ => return Err(Error::invalid("", "give exactly one of \"beliefs\" and \"model\"")),
    };
    let mut initial = library.compile(&mut reasoner, &initial);

    // The history: actions taken before the case starts.
    if doc.history.len() > MAX_HISTORY {
        return Err(Error::limit("history", format!("at most {MAX_HISTORY} actions")));
    }
    let mut history = Vec::new();
    for (i, h) in doc.history.iter().enumerate() {
        let here = format!("history[{i}]");
        let action = history_action(h, &library, &mut language, &here)?;
        initial = initial.update(&language, &mut reasoner, &action).map_err(|e| e.within(&here))?;
        history.push(action);
    }

    if doc.checks.len() > MAX_CHECKS {
        return Err(Error::limit("checks", format!("at most {MAX_CHECKS} checks")));
    }
    let mut checks = Vec::new();
    for (i, c) in doc.checks.iter().enumerate() {
        let formula = parse_formula_at(&c.formula, &mut language, &format!("checks[{i}].formula"))?;
        checks.push(Check { text: c.formula.clone(), formula, expect: c.expect, why: c.why.clone() });
    }
    let text = CaseText {
        agents: doc.agents.0.iter().map(|(_, l)| l.clone()).collect(),
        variables: variable_labels,
        values: value_labels,
        time_points: doc.time_points.0.iter().map(|(_, e)| e.label.clone()).collect(),
    };
    Ok(Case {
        id: id.to_string(),
        name: doc.name,
        family: doc.family,
        description: doc.description,
        expected_behaviour: doc.expected_behaviour,
        text,
        ego,
        language,
        reasoner,
        library,
        initial,
        history,
        checks,
    })
}

fn history_action(h: &HistoryEntry, library: &PlanLibrary, language: &mut Language, here: &str) -> Result<ActionModel> {
    match h {
        HistoryEntry::Execute(name) => {
            let e: TimePointId = language
                .vocabulary()
                .time_point_id(name)
                .ok_or_else(|| Error::invalid(format!("{here}.execute"), format!("unknown time point {name:?}")))?;
            library.execution(language, e)
        }
        HistoryEntry::Intent { agent: a, constraint } => {
            let who = agent(language, a, &format!("{here}.intent.agent"))?;
            let expr = parse_constraint(constraint, language.vocabulary())
                .map_err(|e| Error::parse(format!("{here}.intent.constraint"), e))?;
            actions::intent(language, who, &expr)
        }
        HistoryEntry::Explain { agent: a, formula } => {
            let who = agent(language, a, &format!("{here}.explain.agent"))?;
            let f = parse_formula_at(formula, language, &format!("{here}.explain.formula"))?;
            actions::explanation(language, who, f).map_err(|e| e.within(&format!("{here}.explain")))
        }
    }
}

fn agents_of(language: &Language, names: &[String], at: &str) -> Result<Vec<AgentId>> {
    names.iter().enumerate().map(|(i, n)| agent(language, n, &format!("{at}[{i}]"))).collect()
}

fn from_beliefs(
    beliefs: &[BeliefEntry],
    constraints: &Named<ConstraintEntry>,
    language: &mut Language,
    reasoner: &mut Reasoner,
) -> Result<State> {
    let agents = language.agents().len();
    let mut pieces = Vec::new();
    let mut described = Vec::new();
    for (i, b) in beliefs.iter().enumerate() {
        let here = format!("beliefs[{i}]");
        let named = |name: &str, at: &str| {
            language.constraint_by_name(name).ok_or_else(|| {
                Error::invalid(at, format!("unknown constraint {name:?}: name one of the case's constraints"))
            })
        };
        let piece = match b {
            BeliefEntry::Shared { constraint, holds } => {
                let c = named(constraint, &format!("{here}.shared.constraint"))?;
                described.push((c, format!("{here}.shared.constraint")));
                BeliefPiece::Shared { constraint: c, present: *holds }
            }
            BeliefEntry::Private {
                constraint,
                holds,
                knowers,
                others_believe,
                knowers_think_others_believe,
                distrusted_by,
            } => {
                let at = format!("{here}.private");
                let c = named(constraint, &format!("{at}.constraint"))?;
                described.push((c, format!("{at}.constraint")));
                let knowers = agents_of(language, knowers, &format!("{at}.knowers"))?;
                if knowers.len() == agents {
                    return Err(Error::invalid(
                        format!("{at}.knowers"),
                        "everyone knows it: describe it as \"shared\"",
                    ));
                }
                BeliefPiece::Private {
                    constraint: c,
                    present: *holds,
                    knowers,
                    others_believe: others_believe.opinion(),
                    knowers_think_others_believe: knowers_think_others_believe.unwrap_or(*others_believe).opinion(),
                    distrusted_by: agents_of(language, distrusted_by, &format!("{at}.distrusted_by"))?,
                }
            }
            BeliefEntry::Choice { variable, chosen, candidates, choosers, others_believe } => {
                let at = format!("{here}.choice");
                let voc = language.vocabulary().clone();
                let v = voc.variable_id(variable).ok_or_else(|| {
                    Error::invalid(format!("{at}.variable"), format!("unknown decision variable {variable:?}"))
                })?;
                let value = |name: &str, where_: &str| {
                    voc.value_index(v, name)
                        .ok_or_else(|| Error::invalid(where_, format!("{name:?} is not a value of {variable}")))
                };
                let candidates: Vec<u32> = match candidates {
                    Some(cs) => cs
                        .iter()
                        .enumerate()
                        .map(|(k, c)| value(c, &format!("{at}.candidates[{k}]")))
                        .collect::<Result<_>>()?,
                    None => (0..voc.variable(v).values.len() as u32).collect(),
                };
                let chosen_d = value(chosen, &format!("{at}.chosen"))?;
                let chosen_i = candidates.iter().position(|&d| d == chosen_d).ok_or_else(|| {
                    Error::invalid(format!("{at}.chosen"), "the chosen value must be one of the candidates")
                })?;
                let others = match others_believe {
                    Some(o) => {
                        let d = value(o, &format!("{at}.others_believe"))?;
                        Some(candidates.iter().position(|&x| x == d).ok_or_else(|| {
                            Error::invalid(format!("{at}.others_believe"), "must be one of the candidates")
                        })?)
                    }
                    None => None,
                };
                let ids = candidates
                    .iter()
                    .map(|&d| language.intern(&Expr::Assign(v, d), ConstraintKind::Intent))
                    .collect::<Result<Vec<_>>>()?;
                BeliefPiece::Choice {
                    candidates: ids,
                    chosen: chosen_i,
                    choosers: agents_of(language, choosers, &format!("{at}.choosers"))?,
                    others_believe: others,
                }
            }
        };
        let kind = match b {
            BeliefEntry::Shared { .. } => "shared",
            BeliefEntry::Private { .. } => "private",
            BeliefEntry::Choice { .. } => "choice",
        };
        pieces.push(piece.local_model(agents).map_err(|e| e.within(&format!("{here}.{kind}")))?);
    }
    for (i, (c, at)) in described.iter().enumerate() {
        if described[..i].iter().any(|(d, _)| d == c) {
            return Err(Error::invalid(at, "this constraint is described twice"));
        }
    }
    // Constraints not described are common knowledge and hold.
    for (name, _) in &constraints.0 {
        if let Some(c) = language.constraint_by_name(name) {
            if !described.iter().any(|(d, _)| *d == c) {
                pieces.push(BeliefPiece::Shared { constraint: c, present: true }.local_model(agents)?);
            }
        }
    }
    let (local, order) = product(agents, &pieces)?;
    let kbs = local.worlds.iter().map(|cs| reasoner.kb(cs.iter().copied())).collect();
    let names = (0..local.worlds.len()).map(|i| format!("w{}", i + 1)).collect();
    let model = PlausibilityModel::new(kbs, names, order)?;
    State::new(Rc::new(model), vec![local.truth])
}

fn from_worlds(model: &ModelEntry, language: &mut Language, reasoner: &mut Reasoner) -> Result<State> {
    let mut names: Vec<String> = Vec::new();
    let mut kbs = Vec::new();
    for (i, world) in model.worlds.iter().enumerate() {
        let here = format!("model.worlds[{i}]");
        if names.contains(&world.name) {
            return Err(Error::invalid(format!("{here}.name"), format!("world {} is given twice", world.name)));
        }
        let mut members = Vec::new();
        for (k, entry) in world.kb.iter().enumerate() {
            members.push(kb_member(entry, language, &format!("{here}.kb[{k}]"))?);
        }
        names.push(world.name.clone());
        kbs.push(reasoner.kb(members));
    }
    let order = plausibility(&model.plausibility, &names, language, "model.plausibility", "world")?;
    let truth = names.iter().position(|n| *n == model.truth).ok_or_else(|| {
        Error::invalid("model.truth", format!("unknown world {:?} (worlds: {})", model.truth, names.join(", ")))
    })?;
    let m = PlausibilityModel::new(kbs, names, order).map_err(|e| e.within("model"))?;
    State::new(Rc::new(m), vec![truth])
}
