//! Writing a state back as a model file (the format of [`super::load_model`]),
//! so that an updated state can be loaded, evaluated and updated again.
//!
//! Named constraints are written by name; an unnamed intent as its text; an
//! unnamed constraint of another kind (an execution record, an encoding
//! constraint) as `{"constraint": text, "kind": …}`. World names are made
//! unique if an update produced duplicates. The output is deterministic:
//! the language's order of variables, time points, agents and constraints,
//! the model's order of worlds.

use super::json::{compact, Layout, Member, Named};
use super::levels::named_levels;
use super::model_file::{ConstraintEntry, FormulaEntry, KbEntry, KindName, KindedConstraint, ModelFormula};
use crate::kb::Reasoner;
use crate::logic::{ConstraintId, ConstraintKind, Expr, Language};
use crate::model::State;
use std::collections::{HashMap, HashSet};

/// World names, made unique (and non-empty) for a file; hash sets keep it
/// linear when many names are equal.
fn unique_names(names: &[String]) -> Vec<String> {
    let given: HashSet<&str> = names.iter().map(String::as_str).collect();
    let mut taken: HashSet<String> = HashSet::with_capacity(names.len());
    // The next suffix to try for each base, so that equal names do not retry from 2.
    let mut next: HashMap<String, usize> = HashMap::new();
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    for (i, n) in names.iter().enumerate() {
        let base = if n.trim().is_empty() { format!("w{i}") } else { n.clone() };
        let mut name = base.clone();
        let k = next.entry(base.clone()).or_insert(2);
        while taken.contains(&name) || (name != *n && given.contains(name.as_str())) {
            name = format!("{base}#{k}");
            *k += 1;
        }
        taken.insert(name.clone());
        out.push(name);
    }
    out
}

/// How a member of a KB is written.
fn kb_entry(language: &Language, c: ConstraintId) -> KbEntry {
    let info = language.constraint(c);
    if let Some(name) = &info.name {
        return KbEntry::Text(name.clone());
    }
    let text = info.expr.display(language.vocabulary()).to_string();
    match info.kind {
        ConstraintKind::Intent | ConstraintKind::Query => KbEntry::Text(text),
        kind => KbEntry::WithKind(KindedConstraint { constraint: text, kind: KindName::of(kind) }),
    }
}

/// The model file of `state` over `language`, with a description and formulas.
pub fn write_model(
    language: &Language,
    reasoner: &Reasoner,
    state: &State,
    description: Option<&str>,
    formulas: &[ModelFormula],
) -> String {
    let voc = language.vocabulary();
    let model = state.model();
    let given: Vec<String> = model.names().iter().map(|n| n.to_string()).collect();
    let names = unique_names(&given);
    let mut doc = Layout::default();
    if let Some(d) = description {
        doc.field("description", compact(d));
    }
    doc.expanded(
        "variables",
        true,
        voc.variables().iter().map(|v| Member::Keyed(v.name.clone(), compact(&v.values))).collect(),
    );
    doc.expanded(
        "time_points",
        true,
        voc.time_points()
            .iter()
            .map(|e| Member::Keyed(e.name.clone(), compact(&Expr::guard(&e.guard).display(voc).to_string())))
            .collect(),
    );
    doc.field("agents", compact(language.agents()));
    let constraints: Vec<Member> = (0..language.constraint_count() as u32)
        .map(ConstraintId::new)
        .filter_map(|c| {
            let info = language.constraint(c);
            let name = info.name.clone()?;
            let entry = ConstraintEntry {
                constraint: info.expr.display(voc).to_string(),
                label: info.label.clone(),
                kind: match info.kind {
                    ConstraintKind::Task | ConstraintKind::Query => None,
                    kind => Some(KindName::of(kind)),
                },
            };
            Some(Member::Keyed(name, compact(&entry)))
        })
        .collect();
    doc.expanded("constraints", true, constraints);
    let worlds: Vec<Member> = (0..model.len())
        .map(|w| {
            let kb: Vec<KbEntry> = reasoner.constraints(model.kb(w)).iter().map(|&c| kb_entry(language, c)).collect();
            Member::Item(format!("{{\"name\": {}, \"kb\": {}}}", compact(&names[w]), compact(&kb)))
        })
        .collect();
    doc.expanded("worlds", false, worlds);
    let Named(levels) = named_levels(model.order(), &names, language);
    doc.expanded("plausibility", true, levels.into_iter().map(|(a, l)| Member::Keyed(a, compact(&l))).collect());
    let designated: Vec<&String> = state.designated().iter().map(|&w| &names[w]).collect();
    doc.field("designated", compact(&designated));
    if !formulas.is_empty() {
        let entries = formulas
            .iter()
            .map(|f| {
                Member::Item(compact(&FormulaEntry {
                    formula: f.text.clone(),
                    expect: f.expect,
                    description: f.description.clone(),
                }))
            })
            .collect();
        doc.expanded("formulas", false, entries);
    }
    doc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::{apply_actions, load_actions, load_model};

    const CASE1: &str = include_str!("../../domains/models/breakfast_case1.json");
    const SEQUENCE: &str = include_str!("../../domains/models/explain_c1_then_coffee.json");

    #[test]
    fn model_writer_round_trip_is_a_fixed_point() {
        let m = load_model(CASE1, "case1.json").unwrap();
        let once = m.to_json();
        let again = load_model(&once, "once.json").unwrap();
        assert_eq!(again.to_json(), once);
        assert_eq!(again.state.designated(), m.state.designated());
        assert_eq!(again.state.model().order(), m.state.model().order());
    }

    #[test]
    fn model_writer_keeps_kinds_of_unnamed_constraints() {
        let mut m = load_model(CASE1, "case1.json").unwrap();
        let actions = load_actions(SEQUENCE, "seq.json", &mut m.language).unwrap();
        m.state = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions).unwrap();
        let text = m.to_json();
        assert!(text.contains(r#"{"constraint": "e_mug", "kind": "execution"}"#), "{text}");
        assert!(text.contains(r#""drink=coffee""#), "{text}");
        let back = load_model(&text, "back.json").unwrap();
        assert_eq!(back.to_json(), text);
        let e_mug = back.language.find(&Expr::Time(crate::logic::TimePointId::new(0))).unwrap();
        assert_eq!(back.language.constraint(e_mug).kind, ConstraintKind::Execution);
    }

    #[test]
    fn model_writer_makes_world_names_unique() {
        let names: Vec<String> = ["w", "w", "", "w#2"].iter().map(|s| s.to_string()).collect();
        assert_eq!(unique_names(&names), ["w", "w#3", "w2", "w#2"]);
    }
}
