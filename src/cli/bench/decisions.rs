//! The decision part of `epike bench`: the ego's first decision (an EPike
//! team) on each case, from a freshly loaded case with cold caches, at each
//! budget over several seeds — median, min and max wall time, with what the
//! reasoner, the workspace and the search tree did.

use super::trace::Trace;
use crate::cli::Env;
use epike::agents::{AgentKind, RunOptions, Simulation};
use epike::cases::Case;
use epike::error::Result;
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::fmt::Write;

/// The counters of one or more decisions.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Counters {
    /// Decisions.
    pub decisions: u64,
    /// Reasoner queries.
    pub queries: u64,
    /// Queries answered from the cache.
    pub cache_hits: u64,
    /// SAT solver calls.
    pub sat_calls: u64,
    /// States interned by the workspace.
    pub states: u64,
    /// Updates computed.
    pub updates: u64,
    /// Transitions answered from the workspace's cache.
    pub transition_hits: u64,
    /// Formula extensions computed.
    pub extensions: u64,
    /// Formula extensions answered from the cache.
    pub extension_hits: u64,
    /// Search-tree nodes.
    pub tree_nodes: u64,
    /// MCTS iterations run.
    pub iterations: u64,
}

impl Counters {
    fn add(&mut self, o: &Counters) {
        self.decisions += o.decisions;
        self.queries += o.queries;
        self.cache_hits += o.cache_hits;
        self.sat_calls += o.sat_calls;
        self.states += o.states;
        self.updates += o.updates;
        self.transition_hits += o.transition_hits;
        self.extensions += o.extensions;
        self.extension_hits += o.extension_hits;
        self.tree_nodes += o.tree_nodes;
        self.iterations += o.iterations;
    }

    /// Queries answered from the cache, in percent.
    pub fn hit_rate(&self) -> f64 {
        if self.queries == 0 {
            0.0
        } else {
            100.0 * self.cache_hits as f64 / self.queries as f64
        }
    }

    fn per(&self, n: u64) -> f64 {
        if self.decisions == 0 {
            0.0
        } else {
            n as f64 / self.decisions as f64
        }
    }
}

/// One case at one budget.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DecisionRow {
    /// The case.
    pub case: String,
    /// MCTS iterations per decision.
    pub iterations: u32,
    /// Seeds timed.
    pub seeds: u64,
    /// The subroutines that ran (normally `SearchAction`).
    pub subroutines: Vec<String>,
    /// The actions chosen, with how often.
    pub choices: Vec<(String, u64)>,
    /// Median wall time of a decision, ms.
    pub median_ms: f64,
    /// Fastest, ms.
    pub min_ms: f64,
    /// Slowest, ms.
    pub max_ms: f64,
    /// Summed counters over the seeds.
    pub totals: Counters,
}

/// The decision benchmark.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DecisionReport {
    /// One row per case and budget.
    pub rows: Vec<DecisionRow>,
    /// Every decision's counters summed.
    pub totals: Counters,
    /// Wall time of every timed decision, s.
    pub decision_seconds: f64,
}

fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

/// Time the ego's first decision of an EPike team on `load()`'s case.
pub fn bench_decisions(
    cases: &[String],
    load: &mut dyn FnMut(&str) -> std::result::Result<Case, crate::cli::Failure>,
    budgets: &[u32],
    seeds: u64,
    env: &Env<'_>,
    mut trace: Option<&mut Trace>,
) -> std::result::Result<DecisionReport, crate::cli::Failure> {
    let mut rows = Vec::new();
    let mut totals = Counters::default();
    let mut decision_seconds = 0.0;
    for id in cases {
        for &iterations in budgets {
            let mut times = Vec::new();
            let mut row_totals = Counters::default();
            let mut subroutines: Vec<String> = Vec::new();
            let mut choices: Vec<(String, u64)> = Vec::new();
            for seed in 0..seeds {
                let mut case = load(id)?;
                if trace.is_some() {
                    case.reasoner.enable_trace();
                }
                let (ms, c, goal, choice) = one_decision(case, iterations, seed, env, trace.as_deref_mut(), id)?;
                times.push(ms);
                decision_seconds += ms / 1000.0;
                row_totals.add(&c);
                if !subroutines.contains(&goal) {
                    subroutines.push(goal);
                }
                match choices.iter_mut().find(|(a, _)| *a == choice) {
                    Some((_, n)) => *n += 1,
                    None => choices.push((choice, 1)),
                }
            }
            times.sort_by(f64::total_cmp);
            totals.add(&row_totals);
            rows.push(DecisionRow {
                case: id.clone(),
                iterations,
                seeds,
                subroutines,
                choices,
                median_ms: median(&times),
                min_ms: times.first().copied().unwrap_or(0.0),
                max_ms: times.last().copied().unwrap_or(0.0),
                totals: row_totals,
            });
        }
    }
    Ok(DecisionReport { rows, totals, decision_seconds })
}

fn one_decision(
    case: Case,
    iterations: u32,
    seed: u64,
    env: &Env<'_>,
    trace: Option<&mut Trace>,
    id: &str,
) -> Result<(f64, Counters, String, String)> {
    let ego = case.ego;
    let team = vec![AgentKind::Epike; case.language.agents().len()];
    let options = RunOptions { iterations, seed, ..RunOptions::default() };
    let mut sim = Simulation::new(case, &team, options)?;
    let r0 = sim.ws.reasoner.stats();
    let w0 = sim.ws.stats();
    let start = (env.now)();
    let d =
        sim.agents[ego.0 as usize].decide(&mut sim.ws, iterations, StdRng::seed_from_u64(seed), true, &mut |_| false);
    let ms = ((env.now)() - start).as_secs_f64() * 1000.0;
    let (r1, w1) = (sim.ws.reasoner.stats(), sim.ws.stats());
    let c = Counters {
        decisions: 1,
        queries: r1.queries - r0.queries,
        cache_hits: r1.cache_hits - r0.cache_hits,
        sat_calls: r1.sat_calls - r0.sat_calls,
        states: (w1.states - w0.states) as u64,
        updates: w1.updates - w0.updates,
        transition_hits: w1.transition_hits - w0.transition_hits,
        extensions: w1.extensions - w0.extensions,
        extension_hits: w1.extension_hits - w0.extension_hits,
        tree_nodes: d.tree.as_ref().map_or(0, |t| t.nodes.len() as u64),
        iterations: d.iterations as u64,
    };
    if let Some(t) = trace {
        let entries = sim.ws.reasoner.take_trace();
        t.section(
            &format!("decision {id} iterations={iterations} seed={seed}"),
            &sim.ws.language,
            &sim.ws.reasoner,
            &entries,
        );
    }
    let goal = d.goal.map_or("none".to_string(), |g| format!("{g:?}"));
    let choice = d.act.map_or("wait".to_string(), |a| a.text(&sim.ws.language));
    Ok((ms, c, goal, choice))
}

/// The decision benchmark as text.
pub fn decisions_text(r: &DecisionReport, seeds: u64) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Decisions: the ego's first decision of an EPike team, from a freshly loaded case (cold caches), {seeds} seeds"
    );
    let width = r.rows.iter().map(|x| x.case.len()).max().unwrap_or(4).max(4);
    let _ = writeln!(
        out,
        "  {:width$}  {:>5} {:>5}  {:>8} {:>8} {:>8}  {:>8} {:>6}  {:>7} {:>7} {:>8} {:>8}  {:>7}  subroutine → choices",
        "case",
        "iters",
        "run",
        "median",
        "min",
        "max",
        "SAT",
        "hit%",
        "states",
        "updates",
        "tr.hits",
        "ext.hits",
        "nodes",
    );
    let _ = writeln!(
        out,
        "  {:width$}  {:>5} {:>5}  {:>8} {:>8} {:>8}  (\"run\": iterations run; SAT to nodes: per decision, means)",
        "", "", "", "ms", "ms", "ms"
    );
    for x in &r.rows {
        let t = &x.totals;
        let choices: Vec<String> = x.choices.iter().map(|(a, n)| format!("{a} ×{n}")).collect();
        let _ = writeln!(
            out,
            "  {:width$}  {:>5} {:>5.0}  {:>8.2} {:>8.2} {:>8.2}  {:>8.0} {:>6.1}  {:>7.0} {:>7.0} {:>8.0} {:>8.0}  {:>7.0}  {} → {}",
            x.case,
            x.iterations,
            t.per(t.iterations),
            x.median_ms,
            x.min_ms,
            x.max_ms,
            t.per(t.sat_calls),
            t.hit_rate(),
            t.per(t.states),
            t.per(t.updates),
            t.per(t.transition_hits),
            t.per(t.extension_hits),
            t.per(t.tree_nodes),
            x.subroutines.join("/"),
            choices.join(", "),
        );
    }
    let t = &r.totals;
    let _ = writeln!(
        out,
        "  totals: {} decisions in {:.3} s; {} SAT calls, {} queries, KB cache hit rate {:.1}%; workspace: {} states, \
         {} updates, {} transition cache hits, {} extensions, {} extension cache hits; {} tree nodes; {} iterations",
        t.decisions,
        r.decision_seconds,
        t.sat_calls,
        t.queries,
        t.hit_rate(),
        t.states,
        t.updates,
        t.transition_hits,
        t.extensions,
        t.extension_hits,
        t.tree_nodes,
        t.iterations
    );
    out
}
