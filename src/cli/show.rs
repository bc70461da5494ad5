//! `epike show CASE|MODEL [--json | --dot]`: a case — its plan library, the
//! encoding's size, the feasible subplans of the true world's KB, the
//! initial model and each agent's perspective — or a model file, as text,
//! JSON or Graphviz DOT.

use super::args::Args;
use super::source::{index_path, load_any, Loaded};
use super::{usage, Env, Failure, Format, Outcome};
use epike::agents::act_sentence;
use epike::cases::{Case, CaseSummary};
use epike::error::ErrorKind;
use epike::files::LoadedModel;
use epike::logic::{ConstraintId, ConstraintKind, Expr, Language, TimePointId, VarId};
use epike::plan::{feasible_subplans, MAX_SUBPLANS};
use epike::search::Act;
use epike::update::{ActionKind, ActionModel};
use epike::view::{model_text, worlds_text, ModelGraph};
use serde_json::{json, Value};
use std::fmt::Write;

const HELP: &str = "\
epike show — print a case or a model file

Usage: epike show CASE|MODEL [--json | --dot] [--index PATH]

For a case (a case file, or a registry id such as breakfast/case1):
  (default)  text: the description; the plan library (agents, variables with
             their values and people's names, time points with owner, guard
             and phrase, orderings, named constraints); the size of the KB
             encoding (guards e -> guard(e), ordering nogoods); the feasible
             subplans of the true world's KB; the initial model (M, w*) with
             the true world w* designated; and each agent's perspective
             min_a(cc_a(w*)) and the worlds it cannot tell from w*
  --json     all of that as one JSON object (the model as the picture's data)
  --dot      Graphviz DOT of the initial model (render with `dot -Tsvg`)

For a model file:
  (default)  text: variables, constraints, worlds with their knowledge bases,
             and each agent's plausibility order
  --json     the model-file JSON (normalised; can be read back by every command)
  --dot      Graphviz DOT of the plausibility model

A file is a case when it has the fields of one (\"ego\", \"family\", ...).
Registry ids are looked up in domains/index.json, or in --index PATH.

Exit codes: 0 ok; 2 bad input.
";

/// The model in the chosen format.
pub(super) fn render(m: &mut LoadedModel, format: Format) -> String {
    match format {
        Format::Json => m.to_json(),
        Format::Dot => ModelGraph::new(&m.language, &mut m.reasoner, &m.state).to_dot(),
        Format::Text => {
            let graph = ModelGraph::new(&m.language, &mut m.reasoner, &m.state);
            let mut out = String::new();
            if let Some(d) = &m.description {
                out.push_str(d);
                out.push('\n');
            }
            out.push_str(&model_text(&m.language, &graph));
            out
        }
    }
}

/// `v=d` as written in formulas.
fn assignment(language: &Language, v: VarId, d: u32) -> String {
    let var = language.vocabulary().variable(v);
    format!("{}={}", var.name, var.values[d as usize])
}

fn guard_text(language: &Language, guard: &[(VarId, u32)]) -> String {
    Expr::guard(guard).display(language.vocabulary()).to_string()
}

/// The named task constraints of a case, in table order.
fn named_constraints(language: &Language) -> Vec<ConstraintId> {
    (0..language.constraint_count() as u32)
        .map(ConstraintId::new)
        .filter(|&c| {
            let info = language.constraint(c);
            info.name.is_some() && info.kind == ConstraintKind::Task
        })
        .collect()
}

/// An action of the case's history as an [`Act`], for its words.
fn history_act(a: &ActionModel) -> Option<(epike::logic::AgentId, Act)> {
    Some(match a.kind() {
        ActionKind::Execution { agent, time_point } => (*agent, Act::Execute(*time_point)),
        ActionKind::Intent { agent, constraint } => (*agent, Act::Intent(*constraint)),
        ActionKind::Explanation { agent, formula } => (*agent, Act::Explain(formula.clone())),
        ActionKind::Question { from, to, formula } => (*from, Act::Ask { to: *to, formula: formula.clone() }),
        ActionKind::Noop { agent } => (*agent, Act::Noop),
        ActionKind::Custom => return None,
    })
}

/// Everything `show` prints about a case, computed once.
struct CaseFacts {
    graph: ModelGraph,
    truth: usize,
    subplans: Vec<Vec<u32>>,
    /// More than [`MAX_SUBPLANS`] feasible subplans: `subplans` is empty, not listed.
    too_many: bool,
    all_subplans: Option<u128>,
    guards: usize,
    nogoods: usize,
    /// Per agent: its most plausible worlds at w*, and the worlds it cannot tell from w*.
    perspectives: Vec<(Vec<usize>, Vec<usize>)>,
}

fn facts(case: &mut Case) -> Result<CaseFacts, Failure> {
    let graph = ModelGraph::new(&case.language, &mut case.reasoner, &case.initial);
    let truth = case.initial.designated()[0];
    let kb = case.initial.model().kb(truth);
    // A case with more than MAX_SUBPLANS of them (a large random task) is still shown, without the list.
    let (subplans, too_many) = match feasible_subplans(&case.language, &mut case.reasoner, kb) {
        Ok(plans) => (plans, false),
        Err(e) if matches!(e.kind, ErrorKind::Limit(_)) => (Vec::new(), true),
        Err(e) => return Err(e.into()),
    };
    let all_subplans =
        case.language.vocabulary().variables().iter().try_fold(1u128, |n, v| n.checked_mul(v.values.len() as u128));
    let guards = case.language.vocabulary().time_points().iter().filter(|e| !e.guard.is_empty()).count();
    let perspectives = case
        .language
        .agent_ids()
        .map(|a| (case.initial.perspective(a).designated().to_vec(), case.initial.local(a).designated().to_vec()))
        .collect();
    Ok(CaseFacts {
        graph,
        truth,
        subplans,
        too_many,
        all_subplans,
        guards,
        nogoods: case.library.nogood_count(),
        perspectives,
    })
}

fn world_names(case: &Case, ws: &[usize]) -> Vec<String> {
    ws.iter().map(|&w| case.initial.model().name(w).to_string()).collect()
}

fn case_text(case: &Case, file: &str, f: &CaseFacts) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_case_text(case, file, f, &mut out);
    out
}

fn write_case_text(case: &Case, file: &str, f: &CaseFacts, out: &mut String) -> std::fmt::Result {
    let lang = &case.language;
    let voc = lang.vocabulary();
    let text = &case.text;
    writeln!(out, "{}", case.name)?;
    writeln!(out, "case {} · family {} · {file}", case.id, case.family)?;
    for p in &case.description {
        writeln!(out, "\n  {p}")?;
    }
    if let Some(b) = &case.expected_behaviour {
        writeln!(out, "\n  Expected behaviour: {b}")?;
    }

    writeln!(out, "\nPlan library")?;
    let agents: Vec<String> = lang
        .agent_ids()
        .map(|a| {
            let ego = if a == case.ego { ", the ego" } else { "" };
            format!("{} ({}{ego})", lang.agent_name(a), text.agent(a))
        })
        .collect();
    writeln!(out, "  agents: {}", agents.join(", "))?;
    writeln!(out, "  variables:")?;
    for (v, var) in voc.variables().iter().enumerate() {
        let values: Vec<String> =
            var.values.iter().zip(&text.values[v]).map(|(name, label)| format!("{name} ({label})")).collect();
        let label = &text.variables[v];
        let label = if *label != var.name { format!(" ({label})") } else { String::new() };
        writeln!(out, "    {}{label} ∈ {{{}}}", var.name, values.join(", "))?;
    }
    writeln!(out, "  time points:")?;
    let width = voc.time_points().iter().map(|e| e.name.chars().count()).max().unwrap_or(0);
    for (i, e) in voc.time_points().iter().enumerate() {
        let owner = case.library.owner(TimePointId::new(i as u32));
        writeln!(
            out,
            "    {:width$}  owner {} · guard {} · \"{}\"",
            e.name,
            lang.agent_name(owner),
            guard_text(lang, &e.guard),
            text.time_points[i]
        )?;
    }
    if case.library.orderings().is_empty() {
        writeln!(out, "  orderings: none")?;
    } else {
        writeln!(out, "  orderings:")?;
        for o in case.library.orderings() {
            let when =
                if o.guard.is_empty() { "always".to_string() } else { format!("when {}", guard_text(lang, &o.guard)) };
            writeln!(out, "    {} before {} {when}", voc.time_point(o.before).name, voc.time_point(o.after).name)?;
        }
    }
    let named = named_constraints(lang);
    if !named.is_empty() {
        writeln!(out, "  constraints:")?;
        for c in named {
            let info = lang.constraint(c);
            writeln!(
                out,
                "    {} = {} — {}",
                info.name.as_deref().unwrap_or_default(),
                info.expr.display(voc),
                info.label.as_deref().unwrap_or_default()
            )?;
        }
    }
    writeln!(
        out,
        "  encoding (in every world's KB): {} constraints — {} guards e -> guard(e), {} ordering nogoods",
        case.library.encoding().len(),
        f.guards,
        f.nogoods
    )?;
    if !case.history.is_empty() {
        writeln!(out, "  history (before the case starts):")?;
        for a in &case.history {
            match history_act(a) {
                Some((who, act)) => writeln!(out, "    {}", act_sentence(lang, text, who, &act))?,
                None => writeln!(out, "    (an action given event by event)")?,
            }
        }
    }

    let truth = case.initial.model().name(f.truth);
    let of = match f.all_subplans {
        Some(n) => format!(" of {n}"),
        // More full assignments than a u128 holds: say how many digits.
        None => {
            let digits: f64 = voc.variables().iter().map(|v| (v.values.len() as f64).log10()).sum();
            format!(" of about 10^{}", digits.floor())
        }
    };
    if f.too_many {
        writeln!(
            out,
            "\nFeasible subplans of the true world's KB ({truth}): more than {MAX_SUBPLANS}{of} (not listed)"
        )?;
    } else {
        writeln!(out, "\nFeasible subplans of the true world's KB ({truth}): {}{of}", f.subplans.len())?;
    }
    if f.subplans.is_empty() && !f.too_many {
        writeln!(out, "  none: the task cannot succeed")?;
    }
    for g in &f.subplans {
        let assigned: Vec<String> =
            g.iter().enumerate().map(|(v, &d)| assignment(lang, VarId::new(v as u32), d)).collect();
        let words: Vec<&str> = g.iter().enumerate().map(|(v, &d)| text.values[v][d as usize].as_str()).collect();
        writeln!(out, "  {}  ({})", assigned.join(", "), words.join(", "))?;
    }

    writeln!(
        out,
        "\nInitial model (M, w*): {} world{}; the true world w* = {truth} is designated",
        f.graph.worlds.len(),
        if f.graph.worlds.len() == 1 { "" } else { "s" }
    )?;
    out.push_str(&worlds_text(&f.graph));

    writeln!(out, "\nPerspectives at w* (* marks the agent's most plausible worlds min_a(cc_a(w*))):")?;
    for (a, (best, class)) in lang.agent_ids().zip(&f.perspectives) {
        let marked: Vec<String> = class
            .iter()
            .map(|&w| {
                let name = case.initial.model().name(w);
                if best.contains(&w) {
                    format!("*{name}")
                } else {
                    name.to_string()
                }
            })
            .collect();
        let tells = if class.len() == 1 {
            "tells every other world from w*".to_string()
        } else {
            format!("cannot tell {} apart", marked.join(", "))
        };
        writeln!(
            out,
            "  {} ({}): believes {} — {tells}",
            lang.agent_name(a),
            text.agent(a),
            world_names(case, best).join(", "),
        )?;
    }
    if !case.checks.is_empty() {
        writeln!(out, "\n{} checks: `epike check {}` runs them", case.checks.len(), case.id)?;
    }
    Ok(())
}

/// The case as one JSON object: its [`CaseSummary`] and everything else `show` prints.
fn case_json(case: &Case, summary: &CaseSummary, file: &str, f: &CaseFacts) -> Value {
    let lang = &case.language;
    let voc = lang.vocabulary();
    let text = &case.text;
    let variables: Vec<Value> = voc
        .variables()
        .iter()
        .enumerate()
        .map(|(v, var)| {
            let values: Vec<Value> =
                var.values.iter().zip(&text.values[v]).map(|(n, l)| json!({"name": n, "label": l})).collect();
            json!({"name": var.name, "label": text.variables[v], "values": values})
        })
        .collect();
    let time_points: Vec<Value> = voc
        .time_points()
        .iter()
        .enumerate()
        .map(|(i, e)| {
            json!({
                "name": e.name,
                "owner": lang.agent_name(case.library.owner(TimePointId::new(i as u32))),
                "guard": guard_text(lang, &e.guard),
                "label": text.time_points[i],
            })
        })
        .collect();
    let orderings: Vec<Value> = case
        .library
        .orderings()
        .iter()
        .map(|o| {
            json!({
                "before": voc.time_point(o.before).name,
                "after": voc.time_point(o.after).name,
                "guard": guard_text(lang, &o.guard),
            })
        })
        .collect();
    let encoding: Vec<String> =
        case.library.encoding().iter().map(|&c| lang.constraint(c).expr.display(voc).to_string()).collect();
    let history: Vec<Value> = case
        .history
        .iter()
        .map(|a| match history_act(a) {
            Some((who, act)) => json!({
                "agent": lang.agent_name(who),
                "action": act.text(lang),
                "words": act_sentence(lang, text, who, &act),
            }),
            None => json!({"action": "custom"}),
        })
        .collect();
    let subplans: Vec<Vec<String>> = f
        .subplans
        .iter()
        .map(|g| g.iter().enumerate().map(|(v, &d)| assignment(lang, VarId::new(v as u32), d)).collect())
        .collect();
    let perspectives: Vec<Value> = lang
        .agent_ids()
        .zip(&f.perspectives)
        .map(|(a, (best, class))| {
            json!({
                "agent": lang.agent_name(a),
                "most_plausible": world_names(case, best),
                "considers": world_names(case, class),
            })
        })
        .collect();
    let mut out = match serde_json::to_value(summary) {
        Ok(Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    out.insert("file".into(), json!(file));
    let more = json!({
        "variables": variables,
        "time_points": time_points,
        "orderings": orderings,
        "encoding": {"guards": f.guards, "nogoods": f.nogoods, "constraints": encoding},
        "history": history,
        "true_world": case.initial.model().name(f.truth),
        "feasible_subplans": subplans,
        "feasible_subplans_more_than": if f.too_many { json!(MAX_SUBPLANS) } else { Value::Null },
        "model": f.graph,
        "perspectives": perspectives,
    });
    if let Value::Object(m) = more {
        out.extend(m);
    }
    Value::Object(out)
}

/// Run `epike show` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &["--json", "--dot"], &["--index"]), "show")?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let format = Format::from_args(&a, "show")?;
    let [path] = a.positional.as_slice() else {
        return Err(Failure::Usage("show needs exactly one case or model file".into(), "show"));
    };
    match load_any(path, env, &index_path(&a))? {
        Loaded::Model(mut m, _) => Ok(Outcome::ok(render(&mut m, format))),
        Loaded::Case(mut case, file) => {
            let f = facts(&mut case)?;
            Ok(Outcome::ok(match format {
                Format::Text => case_text(&case, &file, &f),
                Format::Dot => f.graph.to_dot(),
                Format::Json => {
                    let summary = CaseSummary::of(&mut case);
                    let mut s = serde_json::to_string_pretty(&case_json(&case, &summary, &file, &f))
                        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
                    s.push('\n');
                    s
                }
            }))
        }
    }
}
