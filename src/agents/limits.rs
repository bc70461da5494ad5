//! The limits and defaults of runs and random tasks, and the people's label
//! of every name on the wire, as one value a page reads once (so no number
//! or label is copied into the page's code).

use super::agent::AgentKind;
use super::run_view::MAX_TREE_VIEW_NODES;
use super::session::{Status, MAX_KEPT_TREE_NODES};
use super::simulator::{Outcome, RunOptions, MAX_PATIENCE, MAX_STEPS};
use crate::cases::{
    Knower, RandomTask, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, MAX_RANDOM_DOMAIN, MAX_RANDOM_VARIABLES,
    MIN_RANDOM_DOMAIN, MIN_RANDOM_VARIABLES,
};
use crate::logic::ConstraintKind;
use crate::search::{ActKind, Goal, NodeKind, StopReason, MAX_ITERATIONS};
use serde::Serialize;
use std::collections::BTreeMap;

/// The ranges and defaults of a run's options.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RunLimits {
    /// `[min, max]` iterations per decision.
    pub iterations: [u32; 2],
    /// `[min, max]` step cap.
    pub max_steps: [u32; 2],
    /// `[min, max]` patience (absent: none).
    pub patience: [u32; 2],
    /// The defaults: iterations, seed (decimal string), step cap.
    pub defaults: RunDefaults,
    /// Most nodes kept over all of a page's search trees.
    pub kept_tree_nodes: usize,
    /// Most nodes one tree view returns.
    pub tree_view_nodes: usize,
}

/// A run's default options.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RunDefaults {
    /// Iterations per decision.
    pub iterations: u32,
    /// The seed, as a decimal string.
    pub seed: String,
    /// The step cap.
    pub max_steps: u32,
}

/// The ranges of the random task generator's parameters and its defaults.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RandomLimits {
    /// `[min, max]` variables.
    pub variables: [u32; 2],
    /// `[min, max]` values per variable.
    pub domain: [u32; 2],
    /// `[min, max]` constraints.
    pub constraints: [u32; 2],
    /// `[min, max]` differing constraints.
    pub diff: [u32; 2],
    /// Who may know the private constraints, the default first.
    pub knowers: Vec<&'static str>,
    /// The generator's defaults.
    pub defaults: RandomTask,
}

/// People's label of each wire name, per enum.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Labels {
    /// [`AgentKind`].
    pub agent_kind: BTreeMap<&'static str, &'static str>,
    /// [`Outcome`].
    pub outcome: BTreeMap<&'static str, &'static str>,
    /// [`Goal`] (a decision's `subroutine`).
    pub goal: BTreeMap<&'static str, &'static str>,
    /// [`ActKind`].
    pub act_kind: BTreeMap<&'static str, &'static str>,
    /// [`NodeKind`].
    pub node_kind: BTreeMap<&'static str, &'static str>,
    /// [`StopReason`].
    pub stop_reason: BTreeMap<&'static str, &'static str>,
    /// [`Status`].
    pub status: BTreeMap<&'static str, &'static str>,
    /// [`ConstraintKind`].
    pub constraint_kind: BTreeMap<&'static str, &'static str>,
}

/// Everything a page reads once: run and random-task limits, and labels.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Limits {
    /// Runs.
    pub run: RunLimits,
    /// Random tasks.
    pub random: RandomLimits,
    /// Labels of wire names.
    pub labels: Labels,
}

impl RandomLimits {
    /// The generator's limits.
    pub fn new() -> RandomLimits {
        RandomLimits {
            variables: [MIN_RANDOM_VARIABLES, MAX_RANDOM_VARIABLES],
            domain: [MIN_RANDOM_DOMAIN, MAX_RANDOM_DOMAIN],
            constraints: [0, MAX_RANDOM_CONSTRAINTS],
            diff: [0, MAX_RANDOM_DIFF],
            knowers: Knower::ALL.iter().map(|k| k.name()).collect(),
            defaults: RandomTask::default(),
        }
    }
}

impl Default for RandomLimits {
    fn default() -> Self {
        RandomLimits::new()
    }
}

fn table<T: Copy>(
    all: &[T],
    wire: fn(T) -> &'static str,
    label: fn(T) -> &'static str,
) -> BTreeMap<&'static str, &'static str> {
    all.iter().map(|&x| (wire(x), label(x))).collect()
}

impl Labels {
    /// Every enum's labels.
    pub fn new() -> Labels {
        Labels {
            agent_kind: table(&AgentKind::ALL, AgentKind::wire_name, AgentKind::label),
            outcome: table(&Outcome::ALL, Outcome::wire_name, Outcome::label),
            goal: table(&Goal::ALL, Goal::wire_name, Goal::label),
            act_kind: table(&ActKind::ALL, ActKind::wire_name, ActKind::label),
            node_kind: table(&NodeKind::ALL, NodeKind::wire_name, NodeKind::label),
            stop_reason: table(&StopReason::ALL, StopReason::wire_name, StopReason::label),
            status: Status::LABELS.iter().copied().collect(),
            constraint_kind: table(&ConstraintKind::ALL, ConstraintKind::wire_name, ConstraintKind::label),
        }
    }
}

impl Default for Labels {
    fn default() -> Self {
        Labels::new()
    }
}

impl Limits {
    /// The limits, defaults and labels of this build.
    pub fn new() -> Limits {
        let d = RunOptions::default();
        Limits {
            run: RunLimits {
                iterations: [1, MAX_ITERATIONS],
                max_steps: [1, MAX_STEPS],
                patience: [1, MAX_PATIENCE],
                defaults: RunDefaults { iterations: d.iterations, seed: d.seed.to_string(), max_steps: d.max_steps },
                kept_tree_nodes: MAX_KEPT_TREE_NODES,
                tree_view_nodes: MAX_TREE_VIEW_NODES,
            },
            random: RandomLimits::new(),
            labels: Labels::new(),
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_match_each_enums_serde_name() {
        let l = Labels::new();
        for o in Outcome::ALL {
            assert_eq!(serde_json::to_value(o).unwrap(), o.wire_name());
        }
        for k in ActKind::ALL {
            assert_eq!(serde_json::to_value(k).unwrap(), k.wire_name());
        }
        for k in NodeKind::ALL {
            assert_eq!(serde_json::to_value(k).unwrap(), k.wire_name());
        }
        for r in StopReason::ALL {
            assert_eq!(serde_json::to_value(r).unwrap(), r.wire_name());
        }
        for k in AgentKind::ALL {
            assert_eq!(serde_json::to_value(k).unwrap(), k.wire_name());
        }
        for g in Goal::ALL {
            // A decision's subroutine is recorded as the goal's Debug name.
            assert_eq!(format!("{g:?}"), g.wire_name());
        }
        assert_eq!(l.outcome["hang"], "Nobody acts: unfinished");
        assert_eq!(l.goal["SearchAction"], "looking for the best next action");
        assert_eq!(l.status.len(), 5);
        let done = serde_json::to_value(Status::Done).unwrap();
        assert!(l.status.contains_key(done["status"].as_str().unwrap()));
    }

    #[test]
    fn limits_are_the_cores_constants() {
        let l = Limits::new();
        assert_eq!(l.run.max_steps, [1, MAX_STEPS]);
        assert_eq!(l.run.defaults.iterations, RunOptions::default().iterations);
        assert_eq!(l.random.variables[0], MIN_RANDOM_VARIABLES);
        assert_eq!(l.random.knowers[0], "random");
    }
}
