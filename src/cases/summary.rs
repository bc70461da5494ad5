//! What a case is, for people and programs: its title, description, agents,
//! named constraints and checks with their results (`docs/cli.md`, "show").
//! One shape, used by `epike show --json` and by the page's case chooser;
//! made from the case's text, each check also says where its entry is, for
//! the page's case editor (`docs/formats.md`, "Errors").

use super::case::Case;
use crate::files::TextSpan;
use crate::logic::ConstraintId;
use crate::view::agent_colour;
use serde::Serialize;

/// A case described once: `epike show --json` prints these fields (and more),
/// the page's `case_info` returns exactly these ([`CaseSummary::of_text`]:
/// with each check's place in the text).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CaseSummary {
    /// The case id (`breakfast/case1`).
    pub id: String,
    /// Title for people.
    pub name: String,
    /// Family id (`breakfast`, `word_puzzle`, `sar`, `random`).
    pub family: String,
    /// Description paragraphs for people.
    pub description: Vec<String>,
    /// The behaviour EPike should show, for people and tests.
    pub expected_behaviour: Option<String>,
    /// The agents, in the case's order.
    pub agents: Vec<CaseAgent>,
    /// The ego's name in formulas.
    pub ego: String,
    /// The named constraints, in constraint-table order.
    pub constraints: Vec<NamedConstraint>,
    /// The checks with their truth at `(M, w*)`.
    pub checks: Vec<CaseCheck>,
}

/// An agent of a case.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CaseAgent {
    /// Name in formulas (`R`).
    pub name: String,
    /// Name for people (`Robot`).
    pub label: String,
    /// Its colour in pictures.
    pub colour: &'static str,
    /// Is it the ego (asked first after every action)?
    pub ego: bool,
}

/// A constraint with a name (`C1`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct NamedConstraint {
    /// Its name.
    pub name: String,
    /// Its sentence for people, if it has one.
    pub label: Option<String>,
    /// The constraint as written in formulas (`var=value` atoms).
    pub text: String,
    /// Where it comes from ([`crate::logic::ConstraintKind::wire_name`]): `task` or `intent`.
    pub kind: &'static str,
}

/// A check of a case with its result.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CaseCheck {
    /// The formula as written.
    pub formula: String,
    /// Its expected truth at `(M, w*)`.
    pub expect: bool,
    /// Its actual truth at `(M, w*)`.
    pub actual: bool,
    /// Why, for people.
    pub why: Option<String>,
    /// Where the check's entry is in the case file's text, when the summary
    /// was made from it ([`CaseSummary::of_text`]): flattened as `line`,
    /// `column`, `end_line`, `end_column`.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub span: Option<TextSpan>,
}

impl CaseSummary {
    /// The summary of `case` (runs its checks).
    pub fn of(case: &mut Case) -> CaseSummary {
        let results = case.run_checks();
        let checks = case
            .checks
            .iter()
            .zip(results)
            .map(|(c, r)| CaseCheck {
                formula: c.text.clone(),
                expect: c.expect,
                actual: r.actual,
                why: c.why.clone(),
                span: None,
            })
            .collect();
        let language = &case.language;
        let constraints = (0..language.constraint_count() as u32)
            .map(ConstraintId::new)
            .filter_map(|c| {
                let info = language.constraint(c);
                Some(NamedConstraint {
                    name: info.name.clone()?,
                    label: info.label.clone(),
                    text: info.expr.display(language.vocabulary()).to_string(),
                    kind: info.kind.wire_name(),
                })
            })
            .collect();
        let agents = language
            .agent_ids()
            .map(|a| CaseAgent {
                name: language.agent_name(a).to_string(),
                label: case.text.agent(a).to_string(),
                colour: agent_colour(a.index()),
                ego: a == case.ego,
            })
            .collect();
        CaseSummary {
            id: case.id.clone(),
            name: case.name.clone(),
            family: case.family.clone(),
            description: case.description.clone(),
            expected_behaviour: case.expected_behaviour.clone(),
            agents,
            ego: language.agent_name(case.ego).to_string(),
            constraints,
            checks,
        }
    }

    /// The summary of `case`, loaded from `text`: each check also says where
    /// its entry (`checks[i]`) is in the text, for an editor's mark.
    pub fn of_text(case: &mut Case, text: &str) -> CaseSummary {
        let mut summary = CaseSummary::of(case);
        for (i, check) in summary.checks.iter_mut().enumerate() {
            check.span = Some(TextSpan::of_path(text, &format!("checks[{i}]")));
        }
        summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::load_case;

    const CASE1: &str = include_str!("../../domains/breakfast/case1.json");

    #[test]
    fn summary_of_breakfast_case1_names_agents_constraints_and_checks() {
        let mut case = load_case(CASE1, "case1.json", "breakfast/case1").unwrap();
        let s = CaseSummary::of(&mut case);
        assert_eq!(s.id, "breakfast/case1");
        let agents: Vec<(&str, &str, bool)> = s.agents.iter().map(|a| (&*a.name, &*a.label, a.ego)).collect();
        assert_eq!(agents, [("R", "Robot", true), ("H", "Human", false)]);
        assert_eq!(s.ego, "R");
        assert_ne!(s.agents[0].colour, s.agents[1].colour);
        let c1 = s.constraints.iter().find(|c| c.name == "C1").expect("C1 is named");
        assert_eq!(c1.kind, "task");
        assert!(c1.text.contains("mug"), "{}", c1.text);
        assert!(!s.checks.is_empty());
        assert!(s.checks.iter().all(|c| c.actual == c.expect), "the case's checks hold");
    }
}
