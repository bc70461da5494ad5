//! The case file: a plan library with people's words for it, named
//! constraints, the initial global pointed model `(M, w*)` (explicit, or as a
//! compact belief description), a description for people, and checks
//! (`docs/algorithm.md`, "Cases"; format: `domains/README.md`, schema: `domains/case.schema.json`).

use super::beliefs::{product, BeliefPiece, Opinion};
use super::case::{Case, CaseText, Check};
use crate::error::{echo, Error, Result};
use crate::files::json::{at_file, at_most, from_json, listing, read_text, Named};
use crate::files::levels::{plausibility, NamedLevels};
use crate::files::model_file::{guard_assignments, kb_members, KbEntry};
use crate::files::names::Names;
use crate::files::MAX_NAMED_CONSTRAINTS;
use crate::kb::Reasoner;
use crate::logic::{
    parse_constraint, parse_formula_at, AgentId, ConstraintId, ConstraintKind, Expr, Language, TimePointId, VarId,
    Vocabulary, MAX_AGENTS, MAX_DOMAIN, MAX_TIME_POINTS, MAX_VARIABLES,
};
use crate::model::{PlausibilityModel, State, MAX_WORLDS};
use crate::plan::{OrderingConstraint, PlanLibrary};
use crate::update::{actions, ActionModel};
use serde::Deserialize;
use std::collections::HashMap;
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
    /// Who sees it executed (default: everyone).
    #[serde(default)]
    observed_by: Option<Vec<String>>,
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

/// One history entry as written: exactly one of `execute`, `intent` and
/// `explain`; `observed_by` only with `execute`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HistoryEntry {
    /// A time point executed by its owner.
    #[serde(default)]
    execute: Option<String>,
    /// Who sees that execution (default: the time point's `observed_by`).
    #[serde(default)]
    observed_by: Option<Vec<String>>,
    /// An intent announced.
    #[serde(default)]
    intent: Option<IntentEntry>,
    /// An explanation.
    #[serde(default)]
    explain: Option<ExplainEntry>,
}

/// An intent announced: `{"agent": …, "constraint": …}`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntentEntry {
    agent: String,
    constraint: String,
}

/// An explanation: `{"agent": …, "formula": …}`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExplainEntry {
    agent: String,
    formula: String,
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

/// Longest text for people (a name, a label, a paragraph), in bytes.
const MAX_LABEL_BYTES: usize = 4000;

fn check_text(location: &str, text: &str) -> Result<()> {
    if text.trim().is_empty() {
        return Err(Error::invalid(location, "must not be empty"));
    }
    if text.len() > MAX_LABEL_BYTES {
        return Err(Error::limit(location, format!("a text for people has at most {MAX_LABEL_BYTES} bytes")));
    }
    Ok(())
}

fn agent(language: &Language, name: &str, at: &str) -> Result<AgentId> {
    language.agent(name).ok_or_else(|| {
        Error::invalid(at, format!("unknown agent {:?} (agents: {})", echo(name), language.agents().join(", ")))
    })
}

/// Every count limit of a case file, checked before anything else is read:
/// the work after them is linear in what they bound.
fn check_limits(doc: &CaseDocument) -> Result<()> {
    at_most(doc.variables.len(), MAX_VARIABLES, "decision variables", "variables")?;
    for (name, entry) in &doc.variables.0 {
        at_most(entry.values.len(), MAX_DOMAIN, "values", &format!("variables.{}.values", echo(name)))?;
    }
    at_most(doc.time_points.len(), MAX_TIME_POINTS, "time points", "time_points")?;
    at_most(doc.agents.len(), MAX_AGENTS, "agents", "agents")?;
    at_most(doc.constraints.len(), MAX_NAMED_CONSTRAINTS, "named constraints", "constraints")?;
    if let Some(model) = &doc.model {
        at_most(model.worlds.len(), MAX_WORLDS, "worlds", "model.worlds")?;
    }
    at_most(doc.history.len(), MAX_HISTORY, "actions", "history")?;
    at_most(doc.checks.len(), MAX_CHECKS, "checks", "checks")
}

/// Variables, values, time points, constraints and agents: identifiers, and
/// one name means one thing (`docs/formats.md`, "Fields": Names).
fn check_names(doc: &CaseDocument) -> Result<()> {
    let mut names = Names::default();
    for (name, entry) in &doc.variables.0 {
        let here = format!("variables.{name}");
        names.declare("variable", name, &here)?;
        names.values(entry.values.0.iter().map(|(v, _)| (v.as_str(), format!("{here}.values.{v}"))))?;
    }
    names.declare_keys("time point", "time_points", doc.time_points.0.iter().map(|(n, _)| n))?;
    names.declare_keys("constraint", "constraints", doc.constraints.0.iter().map(|(n, _)| n))?;
    names.declare_keys("agent", "agents", doc.agents.0.iter().map(|(n, _)| n))
}

fn guard(text: &str, voc: &Vocabulary, at: &str) -> Result<Vec<(VarId, u32)>> {
    let expr = parse_constraint(text, voc).map_err(|e| Error::parse(at, e))?;
    let mut out = Vec::new();
    guard_assignments(&expr, voc, &mut out).map_err(|m| Error::invalid(at, m))?;
    Ok(out)
}

fn build(doc: CaseDocument, id: &str) -> Result<Case> {
    check_limits(&doc)?;
    check_names(&doc)?;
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
    for (name, entry) in &doc.variables.0 {
        let here = format!("variables.{name}");
        let values: Vec<&str> = entry.values.0.iter().map(|(v, _)| v.as_str()).collect();
        voc.add_variable(name, &values).map_err(|e| e.within(&here))?;
        for (v, label) in &entry.values.0 {
            check_text(&format!("{here}.values.{v}"), label)?;
        }
        value_labels.push(entry.values.0.iter().map(|(_, l)| l.clone()).collect());
        variable_labels.push(entry.label.clone().unwrap_or_else(|| name.clone()));
    }
    for (name, entry) in &doc.time_points.0 {
        let here = format!("time_points.{name}");
        let g = guard(&entry.guard, &voc, &format!("{here}.guard"))?;
        voc.add_time_point(name, g).map_err(|e| e.within(&here))?;
        check_text(&format!("{here}.label"), &entry.label)?;
    }
    let agent_ids: Vec<&str> = doc.agents.0.iter().map(|(a, _)| a.as_str()).collect();
    // Names and counts are checked above; what is left is "at least one agent".
    let mut language = Language::new(voc.clone(), &agent_ids)?;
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
                .ok_or_else(|| Error::invalid(format!("{here}.{f}"), format!("unknown time point {:?}", echo(n))))
        };
        orderings.push(OrderingConstraint {
            before: tp(&o.before, "before")?,
            after: tp(&o.after, "after")?,
            guard: guard(&o.guard, &voc, &format!("{here}.guard"))?,
        });
    }
    let library = PlanLibrary::new(&mut language, owners, orderings)?;
    // Who sees each time point executed (default: everyone).
    for (i, (name, entry)) in doc.time_points.0.iter().enumerate() {
        if let Some(names) = &entry.observed_by {
            let e = TimePointId::new(i as u32);
            let at = format!("time_points.{name}.observed_by");
            let observers = observers_of(&language, library.owner(e), names, &at)?;
            language.set_observers(e, &observers).map_err(|err| err.within(&at))?;
        }
    }

    // Named constraints of the task.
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
    let mut history = Vec::new();
    for (i, h) in doc.history.iter().enumerate() {
        let here = format!("history[{i}]");
        let action = history_action(h, &library, &mut language, &here)?;
        initial = initial.update(&language, &mut reasoner, &action).map_err(|e| e.within(&here))?;
        history.push(action);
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
    let given = [h.execute.is_some(), h.intent.is_some(), h.explain.is_some()].iter().filter(|&&x| x).count();
    if given != 1 {
        return Err(Error::invalid(here, "give exactly one of \"execute\", \"intent\" and \"explain\""));
    }
    if h.observed_by.is_some() && h.execute.is_none() {
        return Err(Error::invalid(
            format!("{here}.observed_by"),
            "only an execution may be unobserved: communication is public",
        ));
    }
    if let Some(name) = &h.execute {
        let e: TimePointId = language
            .vocabulary()
            .time_point_id(name)
            .ok_or_else(|| Error::invalid(format!("{here}.execute"), format!("unknown time point {:?}", echo(name))))?;
        let Some(names) = &h.observed_by else { return library.execution(language, e) };
        let at = format!("{here}.observed_by");
        let owner = library.owner(e);
        let observers = observers_of(language, owner, names, &at)?;
        let predecessors = library.predecessors(e);
        return actions::execution_seen_by(language, owner, e, &predecessors, Some(&observers))
            .map_err(|err| err.within(&at));
    }
    if let Some(IntentEntry { agent: a, constraint }) = &h.intent {
        let who = agent(language, a, &format!("{here}.intent.agent"))?;
        let expr = parse_constraint(constraint, language.vocabulary())
            .map_err(|e| Error::parse(format!("{here}.intent.constraint"), e))?;
        return actions::intent(language, who, &expr);
    }
    let ExplainEntry { agent: a, formula } = h.explain.as_ref().expect("exactly one entry kind, checked above");
    let who = agent(language, a, &format!("{here}.explain.agent"))?;
    let f = parse_formula_at(formula, language, &format!("{here}.explain.formula"))?;
    actions::explanation(language, who, f).map_err(|e| e.within(&format!("{here}.explain")))
}

/// The observers named at `at` (`observed_by`): known agents, each once,
/// at least one, the actor `owner` among them.
fn observers_of(language: &Language, owner: AgentId, names: &[String], at: &str) -> Result<Vec<AgentId>> {
    if names.is_empty() {
        return Err(Error::invalid(
            at,
            format!("must not be empty: {} always observes its own action", language.agent_name(owner)),
        ));
    }
    let observers = agents_of(language, names, at)?;
    if !observers.contains(&owner) {
        return Err(Error::invalid(
            at,
            format!(
                "must include {}: the agent who executes it always observes its own action",
                language.agent_name(owner)
            ),
        ));
    }
    Ok(observers)
}

/// The agents named at `at`, each once.
fn agents_of(language: &Language, names: &[String], at: &str) -> Result<Vec<AgentId>> {
    let mut out: Vec<AgentId> = Vec::with_capacity(names.len().min(MAX_AGENTS));
    for (i, n) in names.iter().enumerate() {
        let here = format!("{at}[{i}]");
        let a = agent(language, n, &here)?;
        if let Some(j) = out.iter().position(|&b| b == a) {
            return Err(Error::invalid(here, format!("agent {n} is already {at}[{j}]")));
        }
        out.push(a);
    }
    Ok(out)
}

/// The values of `variable` named in `names` (at `at[i]`), each once.
fn choice_values(voc: &Vocabulary, v: VarId, names: &[String], at: &str) -> Result<Vec<u32>> {
    let var = voc.variable(v);
    let mut seen = vec![None; var.values.len()];
    let mut out = Vec::with_capacity(names.len().min(var.values.len()));
    for (k, name) in names.iter().enumerate() {
        let here = format!("{at}[{k}]");
        let d = value_of(voc, v, name, &here)?;
        if let Some(j) = seen[d as usize].replace(k) {
            return Err(Error::invalid(here, format!("{name} is already {at}[{j}]")));
        }
        out.push(d);
    }
    Ok(out)
}

fn value_of(voc: &Vocabulary, v: VarId, name: &str, at: &str) -> Result<u32> {
    let var = voc.variable(v);
    voc.value_index(v, name).ok_or_else(|| {
        Error::invalid(
            at,
            format!("{:?} is not a value of {} (values: {})", echo(name), var.name, var.values.join(", ")),
        )
    })
}

fn from_beliefs(
    beliefs: &[BeliefEntry],
    constraints: &Named<ConstraintEntry>,
    language: &mut Language,
    reasoner: &mut Reasoner,
) -> Result<State> {
    let agents = language.agents().len();
    let mut pieces = Vec::new();
    // The constraints described so far, with where; and how many worlds the product will have.
    let mut described: HashMap<ConstraintId, String> = HashMap::new();
    let mut chosen_at: HashMap<VarId, String> = HashMap::new();
    let mut worlds = 1usize;
    for (i, b) in beliefs.iter().enumerate() {
        let here = format!("beliefs[{i}]");
        let mut describe = |name: &str, at: String, language: &Language| -> Result<ConstraintId> {
            let c = language.constraint_by_name(name).ok_or_else(|| {
                Error::invalid(&at, format!("unknown constraint {:?}: name one of the case's constraints", echo(name)))
            })?;
            if let Some(first) = described.get(&c) {
                return Err(Error::invalid(at, format!("this constraint is described twice (first at {first})")));
            }
            described.insert(c, at);
            Ok(c)
        };
        let (piece, kind) = match b {
            BeliefEntry::Shared { constraint, holds } => {
                let c = describe(constraint, format!("{here}.shared.constraint"), language)?;
                (BeliefPiece::Shared { constraint: c, present: *holds }, "shared")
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
                let c = describe(constraint, format!("{at}.constraint"), language)?;
                let knowers = agents_of(language, knowers, &format!("{at}.knowers"))?;
                if knowers.len() == agents {
                    return Err(Error::invalid(
                        format!("{at}.knowers"),
                        "everyone knows it: describe it as \"shared\"",
                    ));
                }
                let piece = BeliefPiece::Private {
                    constraint: c,
                    present: *holds,
                    knowers,
                    others_believe: others_believe.opinion(),
                    knowers_think_others_believe: knowers_think_others_believe.unwrap_or(*others_believe).opinion(),
                    distrusted_by: agents_of(language, distrusted_by, &format!("{at}.distrusted_by"))?,
                };
                (piece, "private")
            }
            BeliefEntry::Choice { variable, chosen, candidates, choosers, others_believe } => {
                let at = format!("{here}.choice");
                let voc = language.vocabulary();
                let v = voc.variable_id(variable).ok_or_else(|| {
                    Error::invalid(format!("{at}.variable"), format!("unknown decision variable {:?}", echo(variable)))
                })?;
                if let Some(first) = chosen_at.insert(v, format!("{at}.variable")) {
                    return Err(Error::invalid(
                        format!("{at}.variable"),
                        format!("the choice of {variable} is described twice (first at {first})"),
                    ));
                }
                let candidates: Vec<u32> = match candidates {
                    Some(cs) => choice_values(voc, v, cs, &format!("{at}.candidates"))?,
                    None => (0..voc.variable(v).values.len() as u32).collect(),
                };
                let chosen_d = value_of(voc, v, chosen, &format!("{at}.chosen"))?;
                let chosen_i = candidates.iter().position(|&d| d == chosen_d).ok_or_else(|| {
                    Error::invalid(format!("{at}.chosen"), "the chosen value must be one of the candidates")
                })?;
                let others = match others_believe {
                    Some(o) => {
                        let d = value_of(voc, v, o, &format!("{at}.others_believe"))?;
                        Some(candidates.iter().position(|&x| x == d).ok_or_else(|| {
                            Error::invalid(format!("{at}.others_believe"), "must be one of the candidates")
                        })?)
                    }
                    None => None,
                };
                let choosers = agents_of(language, choosers, &format!("{at}.choosers"))?;
                let ids = candidates
                    .iter()
                    .map(|&d| language.intern(&Expr::Assign(v, d), ConstraintKind::Intent))
                    .collect::<Result<Vec<_>>>()?;
                (BeliefPiece::Choice { candidates: ids, chosen: chosen_i, choosers, others_believe: others }, "choice")
            }
        };
        let local = piece.local_model(agents).map_err(|e| e.within(&format!("{here}.{kind}")))?;
        // Refuse a description too large before building more of it.
        worlds = worlds.saturating_mul(local.worlds.len());
        if worlds > MAX_WORLDS {
            return Err(Error::limit(
                here,
                format!("the belief description expands to more than {MAX_WORLDS} worlds (at this entry)"),
            ));
        }
        pieces.push(local);
    }
    // Constraints not described are common knowledge and hold.
    for (name, _) in &constraints.0 {
        if let Some(c) = language.constraint_by_name(name) {
            if !described.contains_key(&c) {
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
    let mut names: Vec<String> = Vec::with_capacity(model.worlds.len());
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(model.worlds.len());
    let mut kbs = Vec::with_capacity(model.worlds.len());
    for (i, world) in model.worlds.iter().enumerate() {
        let here = format!("model.worlds[{i}]");
        if let Some(j) = index.insert(&world.name, i) {
            return Err(Error::invalid(
                format!("{here}.name"),
                format!("world {} is given twice (first at model.worlds[{j}])", echo(&world.name)),
            ));
        }
        let members = kb_members(&world.kb, language, &here)?;
        names.push(world.name.clone());
        kbs.push(reasoner.kb(members));
    }
    let order = plausibility(&model.plausibility, &names, language, "model.plausibility", "world")?;
    let truth = *index.get(model.truth.as_str()).ok_or_else(|| {
        Error::invalid(
            "model.truth",
            format!("unknown world {:?} (worlds: {})", echo(&model.truth), listing(&names, 12)),
        )
    })?;
    let m = PlausibilityModel::new(kbs, names, order).map_err(|e| e.within("model"))?;
    State::new(Rc::new(m), vec![truth])
}
