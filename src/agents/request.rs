//! A run and a random task asked for as data (the page's settings, a
//! link's parameters): parsed and checked here once, so every front end
//! gives the same errors (`docs/algorithm.md`, "The run session"; `docs/generator.md`).

use super::agent::AgentKind;
use super::kept_trees::KeptTrees;
use super::simulator::{RunOptions, MAX_PATIENCE, MAX_STEPS};
use crate::cases::{Knower, RandomTask};
use crate::error::{Error, Result};
use crate::search::MAX_ITERATIONS;
use serde::{Deserialize, Serialize};

/// A seed as data: a number, or a decimal string (seeds go up to 2^64 − 1,
/// beyond the integers a JavaScript number holds exactly).
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(untagged)]
pub enum SeedValue {
    /// A number.
    Number(u64),
    /// A decimal string.
    Text(String),
}

impl SeedValue {
    /// The seed, or an error naming `seed`.
    pub fn value(&self) -> Result<u64> {
        match self {
            SeedValue::Number(n) => Ok(*n),
            SeedValue::Text(t) => t
                .trim()
                .parse::<u64>()
                .map_err(|_| Error::invalid("seed", format!("{t:?} is not a whole number from 0 to 2^64 − 1"))),
        }
    }
}

/// A run as asked for: the team by name and the options (absent: defaults).
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRequest {
    /// One of `epike`, `pike`, `me` (or `human`) per agent, in the case's order.
    #[serde(default)]
    pub team: Vec<String>,
    /// MCTS iterations per decision.
    #[serde(default)]
    pub iterations: Option<u32>,
    /// The seed.
    #[serde(default)]
    pub seed: Option<SeedValue>,
    /// The step cap.
    #[serde(default)]
    pub max_steps: Option<u32>,
    /// Patience (`RunOptions::patience`); absent or null: none.
    #[serde(default)]
    pub patience: Option<u32>,
}

impl RunRequest {
    /// The options, checked: each out-of-range one an error naming it.
    pub fn options(&self) -> Result<RunOptions> {
        let d = RunOptions::default();
        let seed = self.seed.as_ref().map_or(Ok(d.seed), SeedValue::value)?;
        let iterations = self.iterations.unwrap_or(d.iterations);
        if iterations == 0 || iterations > MAX_ITERATIONS {
            return Err(Error::invalid("iterations", format!("between 1 and {MAX_ITERATIONS}, not {iterations}")));
        }
        let max_steps = self.max_steps.unwrap_or(d.max_steps);
        if max_steps == 0 || max_steps > MAX_STEPS {
            return Err(Error::invalid("max_steps", format!("between 1 and {MAX_STEPS}, not {max_steps}")));
        }
        if let Some(p) = self.patience.filter(|&p| p == 0 || p > MAX_PATIENCE) {
            return Err(Error::invalid("patience", format!("between 1 and {MAX_PATIENCE}, not {p}")));
        }
        Ok(RunOptions { iterations, seed, max_steps, keep_tree: KeptTrees::None, patience: self.patience })
    }

    /// The team for a case with these agents (names in formulas), checked.
    pub fn team_for(&self, agents: &[String]) -> Result<Vec<AgentKind>> {
        if self.team.len() != agents.len() {
            return Err(Error::invalid(
                "team",
                format!(
                    "the case has {} agents ({}); the team names {}",
                    agents.len(),
                    agents.join(", "),
                    self.team.len()
                ),
            ));
        }
        self.team
            .iter()
            .enumerate()
            .map(|(i, k)| {
                AgentKind::parse(k)
                    .ok_or_else(|| Error::invalid(format!("team[{i}]"), format!("{k:?} is not epike, pike or me")))
            })
            .collect()
    }
}

/// A random task as asked for (`docs/generator.md`): the parameters, the
/// seed as a number or a decimal string, the knower by name.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct RandomTaskRequest {
    /// `V`.
    pub variables: u32,
    /// Values per variable.
    pub domain: u32,
    /// `O`.
    pub orderings: u32,
    /// `C`.
    pub constraints: u32,
    /// `Diff`.
    pub diff: u32,
    /// The seed (default 0).
    #[serde(default)]
    pub seed: Option<SeedValue>,
    /// `random` (default), `ego` or `other`.
    #[serde(default)]
    pub knower: Option<String>,
}

impl RandomTaskRequest {
    /// The task, or an error naming the bad parameter (ranges are checked when it is generated).
    pub fn task(&self) -> Result<RandomTask> {
        let knower = match self.knower.as_deref() {
            None | Some("") => Knower::Random,
            Some(k) => Knower::parse(k)
                .ok_or_else(|| Error::invalid("knower", format!("must be random, ego or other (got {k:?})")))?,
        };
        Ok(RandomTask {
            variables: self.variables,
            domain: self.domain,
            orderings: self.orderings,
            constraints: self.constraints,
            diff: self.diff,
            seed: self.seed.as_ref().map_or(Ok(0), SeedValue::value)?,
            knower,
        })
    }

    /// The task's case file, generated (`docs/generator.md`), or the error naming the bad parameter.
    pub fn generate(&self) -> Result<GeneratedCase> {
        let task = self.task()?;
        let text = task.generate()?;
        Ok(GeneratedCase { id: task.id(), name: task.name(), text, max_orderings: task.max_orderings() })
    }
}

/// A random task's case file, generated, with its id and title.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct GeneratedCase {
    /// The case id, e.g. `random/v3-d2-o4-c3-diff1-s0`.
    pub id: String,
    /// Title for people.
    pub name: String,
    /// The case file.
    pub text: String,
    /// The most orderings these dimensions allow.
    pub max_orderings: u32,
}

/// A random task's parameters as data for a page (the seed as a decimal string).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RandomTaskParams {
    /// `V`.
    pub variables: u32,
    /// Values per variable.
    pub domain: u32,
    /// `O`.
    pub orderings: u32,
    /// `C`.
    pub constraints: u32,
    /// `Diff`.
    pub diff: u32,
    /// The seed, as a decimal string.
    pub seed: String,
    /// `random`, `ego` or `other`.
    pub knower: &'static str,
}

impl From<&RandomTask> for RandomTaskParams {
    fn from(t: &RandomTask) -> Self {
        RandomTaskParams {
            variables: t.variables,
            domain: t.domain,
            orderings: t.orderings,
            constraints: t.constraints,
            diff: t.diff,
            seed: t.seed.to_string(),
            knower: t.knower.name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_request_defaults_seeds_as_text_and_errors_name_the_field() {
        let r: RunRequest =
            serde_json::from_str(r#"{"team": ["epike", "me"], "seed": "18446744073709551615"}"#).unwrap();
        let o = r.options().unwrap();
        assert_eq!(o.seed, u64::MAX);
        assert_eq!(o.iterations, RunOptions::default().iterations);
        let agents = ["R".to_string(), "H".to_string()];
        assert_eq!(r.team_for(&agents).unwrap(), [AgentKind::Epike, AgentKind::Human]);
        let bad = RunRequest { iterations: Some(0), ..RunRequest::default() };
        assert_eq!(bad.options().unwrap_err().location, "iterations");
        let bad = RunRequest { seed: Some(SeedValue::Text("-1".into())), ..RunRequest::default() };
        assert_eq!(bad.options().unwrap_err().location, "seed");
        let bad = RunRequest { patience: Some(MAX_PATIENCE + 1), ..RunRequest::default() };
        assert_eq!(bad.options().unwrap_err().location, "patience");
        let bad = RunRequest { team: vec!["epike".into(), "robot".into()], ..RunRequest::default() };
        assert_eq!(bad.team_for(&agents).unwrap_err().location, "team[1]");
        assert_eq!(RunRequest::default().team_for(&agents).unwrap_err().location, "team");
        assert!(serde_json::from_str::<RunRequest>(r#"{"teams": []}"#).is_err(), "unknown fields are refused");
    }

    #[test]
    fn random_task_request_round_trips_through_params_and_id() {
        let r: RandomTaskRequest = serde_json::from_str(
            r#"{"variables": 8, "domain": 3, "orderings": 14, "constraints": 8, "diff": 3, "seed": "7", "knower": "ego"}"#,
        )
        .unwrap();
        let t = r.task().unwrap();
        assert_eq!(t.knower, Knower::Ego);
        let p = RandomTaskParams::from(&RandomTask::from_id(&t.id()).unwrap());
        assert_eq!((p.variables, p.seed.as_str(), p.knower), (8, "7", "ego"));
        let g = r.generate().unwrap();
        assert_eq!((g.id.as_str(), g.text.clone()), (t.id().as_str(), t.generate().unwrap()));
        let bad = RandomTaskRequest { knower: Some("both".into()), ..r };
        assert_eq!(bad.task().unwrap_err().location, "knower");
    }
}
