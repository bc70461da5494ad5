//! The ego's first decision on a freshly loaded case, measured: what
//! `epike bench --only decisions` times, as the page's bindings run it
//! (`bench/README.md`; `docs/algorithm.md`, "Limits").

use super::agent::AgentKind;
use super::request::{RunRequest, SeedValue};
use super::simulator::Simulation;
use crate::cases::Case;
use crate::error::Result;
use crate::search::{RootAction, StopReason};
use serde::{Deserialize, Serialize};

/// The first decision as asked for: `{iterations?, seed?}` (absent: the run defaults).
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
pub struct DecideRequest {
    /// MCTS iterations.
    #[serde(default)]
    pub iterations: Option<u32>,
    /// The seed of the search.
    #[serde(default)]
    pub seed: Option<SeedValue>,
}

/// The ego's first decision and what it cost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FirstDecision {
    /// The ego's name for people.
    pub agent: String,
    /// The subroutine chosen, by its wire name, if any.
    pub subroutine: Option<&'static str>,
    /// The action's machine text, if it acts.
    pub action: Option<String>,
    /// The root's actions with their scores and visits.
    pub root: Vec<RootAction>,
    /// Iterations run.
    pub iterations: u32,
    /// Why the search stopped early, if it did.
    pub stop: Option<StopReason>,
    /// The decision's wall time by the caller's clock, ms; `null` without one.
    pub ms: Option<f64>,
    /// Nodes of the search tree.
    pub tree_nodes: usize,
    /// Reasoner queries.
    pub queries: u64,
    /// Reasoner queries answered from its cache.
    pub cache_hits: u64,
    /// SAT calls.
    pub sat_calls: u64,
    /// States interned.
    pub states: usize,
    /// Belief updates.
    pub updates: u64,
}

impl FirstDecision {
    /// The first decision of an EPike team's ego on `case`, its search seeded
    /// with the seed itself ([`Simulation::decide_alone`]); `now` is the
    /// clock in ms (None: no time is given).
    pub fn of(case: Case, request: &DecideRequest, now: &mut dyn FnMut() -> Option<f64>) -> Result<FirstDecision> {
        let options =
            RunRequest { iterations: request.iterations, seed: request.seed.clone(), ..RunRequest::default() }
                .options()?;
        let team = vec![AgentKind::Epike; case.language.agents().len()];
        let mut sim = Simulation::new(case, &team, options)?;
        let ego = sim.ego();
        let (r0, w0) = (sim.workspace().reasoner.stats(), sim.workspace().stats());
        let start = now();
        let d = sim.decide_alone(ego, options.iterations, options.seed)?;
        let ms = start.and_then(|t| now().map(|end| end - t));
        let (r1, w1) = (sim.workspace().reasoner.stats(), sim.workspace().stats());
        Ok(FirstDecision {
            agent: sim.text().agent(ego).to_string(),
            subroutine: d.goal.map(|g| g.wire_name()),
            action: d.act.as_ref().map(|a| a.text(&sim.workspace().language)),
            root: d.root,
            iterations: d.iterations,
            stop: d.stop,
            ms,
            tree_nodes: d.tree.as_ref().map_or(0, |t| t.nodes.len()),
            queries: r1.queries - r0.queries,
            cache_hits: r1.cache_hits - r0.cache_hits,
            sat_calls: r1.sat_calls - r0.sat_calls,
            states: w1.states - w0.states,
            updates: w1.updates - w0.updates,
        })
    }
}
