//! The decision part of `epike bench`: the ego's first decision (an EPike
//! team) on each case, from a freshly loaded case with cold caches, at each
//! budget over several seeds and with each KB query engine — median, min and
//! max wall time, CPU time, time inside the solver, with what the reasoner,
//! the workspace and the search tree did — and, with several engines, their
//! side-by-side ratios and whether their decisions agree.

use super::trace::Trace;
use crate::cli::Env;
use epike::agents::{AgentKind, RunOptions, Simulation};
use epike::cases::Case;
use epike::error::Result;
use epike::kb::{Engine, Reasoner, TraceEntry, TracedQuery};
use epike::logic::Language;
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
    /// Cache misses settled by a kept witness.
    pub witness_answers: u64,
    /// Cache misses settled by a kept unsatisfiable core.
    pub core_answers: u64,
    /// Cache misses settled syntactically.
    pub syntactic_answers: u64,
    /// Cache misses settled by the exact engine.
    pub exact_answers: u64,
    /// Nanoseconds inside the SAT solver.
    pub solver_nanos: u64,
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
        self.witness_answers += o.witness_answers;
        self.core_answers += o.core_answers;
        self.syntactic_answers += o.syntactic_answers;
        self.exact_answers += o.exact_answers;
        self.solver_nanos += o.solver_nanos;
    }

    /// Cache misses answered without a solver call.
    pub fn without_solver(&self) -> u64 {
        self.witness_answers + self.core_answers + self.syntactic_answers + self.exact_answers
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
    /// The KB query engine (as asked; `auto` resolves per case).
    pub engine: Engine,
    /// The engine `auto` chose, or the engine itself.
    pub resolved_engine: Engine,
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
    /// Median CPU time of a decision (this thread), ms; 0 where the platform has no CPU clock.
    pub median_cpu_ms: f64,
    /// Median time inside the SAT solver per decision, ms.
    pub median_solver_ms: f64,
    /// Summed counters over the seeds.
    pub totals: Counters,
    /// With `--trace`: the median time per decision of the project's query
    /// engine alone on the decision's traced queries, replayed ([`replay`]),
    /// ms (CPU where the platform has a CPU clock, else wall).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub median_replay_ms: Option<f64>,
}

/// Two engines on the same case and budget, side by side.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EngineComparison {
    /// The case.
    pub case: String,
    /// MCTS iterations per decision.
    pub iterations: u32,
    /// The reference engine (the first of `--engines`).
    pub baseline: Engine,
    /// The engine compared with it.
    pub engine: Engine,
    /// Median CPU ms of the baseline over this engine's (wall ms where there is no CPU clock).
    pub speedup: f64,
    /// SAT calls of the baseline over this engine's (per decision).
    pub fewer_sat_calls: f64,
    /// Did every seed give the same decision (choice, root scores and visits) with both engines?
    pub same_decisions: bool,
}

/// The decision benchmark.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DecisionReport {
    /// One row per case, budget and engine.
    pub rows: Vec<DecisionRow>,
    /// With several engines: each engine after the first against the first.
    pub comparisons: Vec<EngineComparison>,
    /// Every decision's counters summed.
    pub totals: Counters,
    /// Wall time of every timed decision, s.
    pub decision_seconds: f64,
    /// With `--trace`: the replays of every decision's traced queries
    /// ([`replay`]), summed: their time in s and the answers that differed
    /// from the traced ones (always 0 unless there is a bug).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replay: Option<ReplayTotals>,
}

/// The replays of the traced queries, summed over the decisions.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct ReplayTotals {
    /// Traced queries replayed (once per decision).
    pub queries: u64,
    /// Time of the query engine on them, s (the median repetition of each decision).
    pub seconds: f64,
    /// Answers that differed from the trace's.
    pub disagreements: u64,
}

fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

/// What one decision gave, to compare engines.
type Fingerprint = (String, Vec<(String, u64, u32)>);

/// One timed decision.
struct Timed {
    wall_ms: f64,
    cpu_ms: f64,
    counters: Counters,
    goal: String,
    choice: String,
    fingerprint: Fingerprint,
    resolved: Engine,
    /// With the trace: the replay of the decision's traced queries.
    replay: Option<Replayed>,
}

/// The replay of one decision's traced queries.
#[derive(Clone, Copy, Debug)]
struct Replayed {
    queries: u64,
    ms: f64,
    disagreements: u64,
}

/// Repetitions of a replay of fewer than this many queries (the median is kept).
const REPLAY_REPEATS: usize = 5;
const REPLAY_SMALL: usize = 20_000;

/// The project's query engine alone on a decision's traced queries — what
/// `bench/z3_replay.py` times on z3: a fresh reasoner with the same engine
/// over the same language, the traced KBs interned first (not timed, as z3's
/// assumption lists are built outside its timing), then every traced query
/// asked in the trace's order (timed). The trace holds the cache misses of
/// the decision, sub-queries first (consistency before any query, the
/// executed time points before `suc`), so the fresh reasoner meets them as
/// misses in the same order, and the ones it answers on the way (the other
/// time points of an executed row) come back from its cache. Small traces
/// are replayed [`REPLAY_REPEATS`] times, each on a fresh reasoner, and the
/// median kept. Every answer is checked against the trace's.
fn replay(language: &Language, traced: &Reasoner, entries: &[TraceEntry], env: &Env<'_>) -> Result<Replayed> {
    let engine = traced.engine();
    let repeats = if entries.len() < REPLAY_SMALL { REPLAY_REPEATS } else { 1 };
    let mut times = Vec::with_capacity(repeats);
    let mut disagreements = 0;
    for _ in 0..repeats {
        let mut r = Reasoner::with_engine(language, engine)?;
        let kbs: Vec<_> = entries.iter().map(|e| r.kb(traced.constraints(e.kb).iter().copied())).collect();
        let mut wrong = 0;
        let cpu0 = (env.cpu)();
        let start = (env.now)();
        for (e, &kb) in entries.iter().zip(&kbs) {
            let a = match &e.query {
                TracedQuery::Query(q) => r.ask(language, kb, *q),
                TracedQuery::SatisfiableWith(a) => r.satisfiable_with(language, kb, a),
            };
            wrong += u64::from(a != e.answer);
        }
        let wall = (env.now)() - start;
        let ms = match (cpu0, (env.cpu)()) {
            (Some(a), Some(b)) => (b - a).as_secs_f64() * 1000.0,
            _ => wall.as_secs_f64() * 1000.0,
        };
        times.push(ms);
        disagreements = disagreements.max(wrong);
    }
    times.sort_by(f64::total_cmp);
    Ok(Replayed { queries: entries.len() as u64, ms: median(&times), disagreements })
}

/// Time the ego's first decision of an EPike team on `load()`'s case, with
/// each engine in turn for every seed (interleaved, so that a noisy machine
/// affects them alike).
#[allow(clippy::too_many_arguments)]
pub fn bench_decisions(
    cases: &[String],
    load: &mut dyn FnMut(&str) -> std::result::Result<Case, crate::cli::Failure>,
    budgets: &[u32],
    seeds: u64,
    engines: &[Engine],
    env: &Env<'_>,
    mut trace: Option<&mut Trace>,
) -> std::result::Result<DecisionReport, crate::cli::Failure> {
    let mut rows = Vec::new();
    let mut comparisons = Vec::new();
    let mut totals = Counters::default();
    let mut decision_seconds = 0.0;
    let mut replay: Option<ReplayTotals> = None;
    for id in cases {
        for &iterations in budgets {
            // runs[engine][seed]
            let mut runs: Vec<Vec<Timed>> = engines.iter().map(|_| Vec::new()).collect();
            for seed in 0..seeds {
                for (k, &engine) in engines.iter().enumerate() {
                    let mut case = load(id)?;
                    case.reasoner.set_engine(&case.language, engine)?;
                    // Only the first engine's queries go into the trace (the others answer the same).
                    if trace.is_some() && k == 0 {
                        case.reasoner.enable_trace();
                    }
                    let t = if k == 0 { trace.as_deref_mut() } else { None };
                    let timed = one_decision(case, iterations, seed, env, t, id)?;
                    decision_seconds += timed.wall_ms / 1000.0;
                    if let Some(r) = timed.replay {
                        let t = replay.get_or_insert_with(ReplayTotals::default);
                        t.queries += r.queries;
                        t.seconds += r.ms / 1000.0;
                        t.disagreements += r.disagreements;
                    }
                    runs[k].push(timed);
                }
            }
            let first = rows.len();
            for (k, &engine) in engines.iter().enumerate() {
                let row = summarize(id, iterations, seeds, engine, &runs[k]);
                totals.add(&row.totals);
                rows.push(row);
            }
            for k in 1..engines.len() {
                let (base, this) = (&rows[first], &rows[first + k]);
                let cpu = base.median_cpu_ms > 0.0 && this.median_cpu_ms > 0.0;
                let (b, t) =
                    if cpu { (base.median_cpu_ms, this.median_cpu_ms) } else { (base.median_ms, this.median_ms) };
                let ratio = |x: f64, y: f64| if y > 0.0 { x / y } else { f64::INFINITY };
                comparisons.push(EngineComparison {
                    case: id.clone(),
                    iterations,
                    baseline: engines[0],
                    engine: engines[k],
                    speedup: ratio(b, t),
                    fewer_sat_calls: ratio(base.totals.sat_calls as f64, this.totals.sat_calls as f64),
                    same_decisions: runs[0].iter().zip(&runs[k]).all(|(x, y)| x.fingerprint == y.fingerprint),
                });
            }
        }
    }
    Ok(DecisionReport { rows, comparisons, totals, decision_seconds, replay })
}

fn summarize(id: &str, iterations: u32, seeds: u64, engine: Engine, runs: &[Timed]) -> DecisionRow {
    let mut totals = Counters::default();
    let mut subroutines: Vec<String> = Vec::new();
    let mut choices: Vec<(String, u64)> = Vec::new();
    for r in runs {
        totals.add(&r.counters);
        if !subroutines.contains(&r.goal) {
            subroutines.push(r.goal.clone());
        }
        match choices.iter_mut().find(|(a, _)| *a == r.choice) {
            Some((_, n)) => *n += 1,
            None => choices.push((r.choice.clone(), 1)),
        }
    }
    let sorted = |f: &dyn Fn(&Timed) -> f64| {
        let mut v: Vec<f64> = runs.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let wall = sorted(&|r| r.wall_ms);
    DecisionRow {
        case: id.to_string(),
        iterations,
        engine,
        resolved_engine: runs.first().map_or(engine, |r| r.resolved),
        seeds,
        subroutines,
        choices,
        median_ms: median(&wall),
        min_ms: wall.first().copied().unwrap_or(0.0),
        max_ms: wall.last().copied().unwrap_or(0.0),
        median_cpu_ms: median(&sorted(&|r| r.cpu_ms)),
        median_solver_ms: median(&sorted(&|r| r.counters.solver_nanos as f64 / 1e6)),
        totals,
        median_replay_ms: runs
            .iter()
            .all(|r| r.replay.is_some())
            .then(|| median(&sorted(&|r| r.replay.map_or(0.0, |x| x.ms))))
            .filter(|_| !runs.is_empty()),
    }
}

fn one_decision(
    case: Case,
    iterations: u32,
    seed: u64,
    env: &Env<'_>,
    trace: Option<&mut Trace>,
    id: &str,
) -> Result<Timed> {
    let ego = case.ego;
    let team = vec![AgentKind::Epike; case.language.agents().len()];
    let options = RunOptions { iterations, seed, ..RunOptions::default() };
    let mut sim = Simulation::new(case, &team, options)?;
    sim.workspace_mut().reasoner.set_clock(Some((env.solver_clock)()));
    let r0 = sim.workspace().reasoner.stats();
    let w0 = sim.workspace().stats();
    let cpu0 = (env.cpu)();
    let start = (env.now)();
    let d = sim.decide_alone(ego, iterations, seed)?;
    let wall_ms = ((env.now)() - start).as_secs_f64() * 1000.0;
    let cpu_ms = match (cpu0, (env.cpu)()) {
        (Some(a), Some(b)) => (b - a).as_secs_f64() * 1000.0,
        _ => 0.0,
    };
    sim.workspace_mut().reasoner.set_clock(None);
    let (r1, w1) = (sim.workspace().reasoner.stats(), sim.workspace().stats());
    let counters = Counters {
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
        witness_answers: r1.witness_answers - r0.witness_answers,
        core_answers: r1.core_answers - r0.core_answers,
        syntactic_answers: r1.syntactic_answers - r0.syntactic_answers,
        exact_answers: r1.exact_answers - r0.exact_answers,
        solver_nanos: r1.solver_nanos - r0.solver_nanos,
    };
    let mut replayed = None;
    if let Some(t) = trace {
        let entries = sim.workspace_mut().reasoner.take_trace();
        t.section(
            &format!("decision {id} iterations={iterations} seed={seed}"),
            &sim.workspace().language,
            &sim.workspace().reasoner,
            &entries,
        );
        replayed = Some(replay(&sim.workspace().language, &sim.workspace().reasoner, &entries, env)?);
    }
    let goal = d.goal.map_or("none".to_string(), |g| g.wire_name().to_string());
    let choice = d.act.as_ref().map_or("wait".to_string(), |a| a.text(&sim.workspace().language));
    let fingerprint =
        (choice.clone(), d.root.iter().map(|r| (r.action.clone(), r.score.to_bits(), r.visits)).collect());
    Ok(Timed {
        wall_ms,
        cpu_ms,
        counters,
        goal,
        choice,
        fingerprint,
        resolved: sim.workspace().reasoner.engine(),
        replay: replayed,
    })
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
        "  {:width$}  {:>5} {:>13}  {:>8} {:>8} {:>8} {:>8} {:>8}  {:>8} {:>8} {:>6}  {:>7} {:>7} {:>8} {:>8}  {:>7}  subroutine → choices",
        "case",
        "iters",
        "engine",
        "median",
        "min",
        "max",
        "cpu",
        "solver",
        "SAT",
        "no-SAT",
        "hit%",
        "states",
        "updates",
        "tr.hits",
        "ext.hits",
        "nodes",
    );
    let _ = writeln!(
        out,
        "  {:width$}  {:>5} {:>13}  {:>8} {:>8} {:>8} {:>8} {:>8}  (wall; cpu, solver: medians; SAT to nodes: per decision, means)",
        "", "", "", "ms", "ms", "ms", "ms", "ms"
    );
    for x in &r.rows {
        let t = &x.totals;
        let choices: Vec<String> = x.choices.iter().map(|(a, n)| format!("{a} ×{n}")).collect();
        let engine = if x.engine == x.resolved_engine {
            x.engine.name().to_string()
        } else {
            format!("{}→{}", x.engine.name(), x.resolved_engine.name())
        };
        let _ = writeln!(
            out,
            "  {:width$}  {:>5} {:>13}  {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2}  {:>8.0} {:>8.0} {:>6.1}  {:>7.0} {:>7.0} {:>8.0} {:>8.0}  {:>7.0}  {} → {}",
            x.case,
            x.iterations,
            engine,
            x.median_ms,
            x.min_ms,
            x.max_ms,
            x.median_cpu_ms,
            x.median_solver_ms,
            t.per(t.sat_calls),
            t.per(t.without_solver()),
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
    let _ = writeln!(
        out,
        "  (no-SAT: cache misses answered without the solver — by witnesses, cores, syntax or truth tables)"
    );
    if !r.comparisons.is_empty() {
        let _ = writeln!(out, "\nEngines side by side (the first engine over each other; same seeds, interleaved):");
        let _ = writeln!(
            out,
            "  {:width$}  {:>5}  {:>17}  {:>9}  {:>10}  same decisions",
            "case", "iters", "engines", "speed-up", "fewer SAT"
        );
        for c in &r.comparisons {
            let _ = writeln!(
                out,
                "  {:width$}  {:>5}  {:>17}  {:>8.1}×  {:>9.1}×  {}",
                c.case,
                c.iterations,
                format!("{} / {}", c.baseline.name(), c.engine.name()),
                c.speedup,
                c.fewer_sat_calls,
                if c.same_decisions { "yes" } else { "NO — the engines disagree" }
            );
        }
    }
    if let Some(p) = &r.replay {
        let _ = writeln!(
            out,
            "  replay of the traced queries on the query engine alone: {} queries in {:.3} ms (median repetition per decision, summed), {}",
            p.queries,
            p.seconds * 1000.0,
            if p.disagreements == 0 { "every answer as traced".to_string() } else { format!("{} ANSWERS DIFFER", p.disagreements) }
        );
    }
    let t = &r.totals;
    let _ = writeln!(
        out,
        "  totals: {} decisions in {:.3} s; {} SAT calls ({:.3} s in the solver), {} queries, KB cache hit rate {:.1}%, \
         {} misses answered without the solver; workspace: {} states, {} updates, {} transition cache hits, {} extensions, \
         {} extension cache hits; {} tree nodes; {} iterations",
        t.decisions,
        r.decision_seconds,
        t.sat_calls,
        t.solver_nanos as f64 / 1e9,
        t.queries,
        t.hit_rate(),
        t.without_solver(),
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
