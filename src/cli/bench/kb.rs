//! The knowledge-base part of `epike bench`: formulas evaluated over many
//! fresh combinations of KBs on a model, and chains of updates by the
//! paper's communication actions — queries per second, SAT calls, the cache
//! hit rate and the wall time. The workload is deterministic given the seed.

use super::trace::Trace;
use crate::cli::Env;
use epike::error::{Error, ErrorKind, Result};
use epike::files::LoadedModel;
use epike::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, TimePointId, VarId};
use epike::model::{PlausibilityModel, State, Truth};
use epike::update::{actions, ActionModel};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::fmt::Write;
use std::rc::Rc;

/// The model benchmarked when none is given.
pub const DEFAULT_MODEL: &str = include_str!("../../../domains/models/breakfast_case1.json");
/// Its name in reports.
pub const DEFAULT_NAME: &str = "domains/models/breakfast_case1.json (built in)";

/// Largest pool of constraints that fresh KBs are drawn from.
const MAX_POOL: usize = 24;
/// Length of each chain of updates.
const CHAIN: usize = 3;

/// What the workload did.
struct Work {
    formulas: usize,
    models: u64,
    evaluations: u64,
    updates: u64,
    not_applicable: u64,
}

/// The constraints fresh KBs are drawn from: named ones, `var=value`, time points.
fn pool(m: &mut LoadedModel) -> Result<Vec<ConstraintId>> {
    let lang = &mut m.language;
    let mut out: Vec<ConstraintId> = (0..lang.constraint_count() as u32)
        .map(ConstraintId::new)
        .filter(|&c| lang.constraint(c).name.is_some())
        .collect();
    let vars: Vec<(u32, u32)> = lang
        .vocabulary()
        .variables()
        .iter()
        .enumerate()
        .flat_map(|(v, var)| (0..var.values.len() as u32).map(move |d| (v as u32, d)))
        .collect();
    for (v, d) in vars {
        out.push(lang.intern(&Expr::Assign(VarId::new(v), d), ConstraintKind::Intent)?);
    }
    for e in 0..lang.vocabulary().time_points().len() as u32 {
        out.push(lang.intern(&Expr::Time(TimePointId::new(e)), ConstraintKind::Execution)?);
    }
    out.sort_unstable();
    out.dedup();
    out.truncate(MAX_POOL);
    Ok(out)
}

/// The formulas evaluated on every fresh combination of KBs.
fn formulas(m: &LoadedModel, pool: &[ConstraintId]) -> Vec<Formula> {
    let mut out: Vec<Formula> = m.formulas.iter().map(|f| f.formula.clone()).collect();
    out.push(Formula::Suc);
    let agents: Vec<AgentId> = m.language.agent_ids().collect();
    for &c in pool {
        for &a in &agents {
            out.push(Formula::Sat(c).believed_by(a));
            out.push(Formula::Entailed(c).believed_by(a));
            for &b in &agents {
                if a != b {
                    out.push(Formula::In(c).believed_by(b).believed_by(a));
                }
            }
        }
    }
    out
}

/// The actions chains are drawn from.
fn candidate_actions(m: &LoadedModel, pool: &[ConstraintId]) -> Result<Vec<ActionModel>> {
    let lang = &m.language;
    let agents: Vec<AgentId> = lang.agent_ids().collect();
    let mut out = Vec::new();
    for &a in &agents {
        out.push(actions::noop(lang, a));
        for &c in pool {
            let info = lang.constraint(c);
            match info.kind {
                ConstraintKind::Intent => out.push(actions::intent_of(lang, a, c)),
                ConstraintKind::Task => {
                    out.push(actions::explanation(lang, a, Formula::In(c))?);
                    out.push(actions::explanation(lang, a, Formula::In(c).not())?);
                }
                _ => {}
            }
            if matches!(info.kind, ConstraintKind::Intent | ConstraintKind::Task) {
                for &b in &agents {
                    if a != b {
                        out.push(actions::question(lang, a, b, Formula::In(c))?);
                    }
                }
            }
        }
    }
    Ok(out)
}

fn workload(m: &mut LoadedModel, rounds: u64, seed: u64) -> Result<Work> {
    let pool = pool(m)?;
    let formulas = formulas(m, &pool);
    let candidates = candidate_actions(m, &pool)?;
    let mut rng = StdRng::seed_from_u64(seed);
    let initial = m.state.clone();
    let base = initial.model().clone();
    let mut work = Work { formulas: formulas.len(), models: 0, evaluations: 0, updates: 0, not_applicable: 0 };
    for _ in 0..rounds {
        // Fresh KBs on the same plausibility order.
        let kbs = (0..base.len())
            .map(|_| {
                let members: Vec<ConstraintId> = pool.iter().copied().filter(|_| rng.random_bool(0.3)).collect();
                m.reasoner.kb(members)
            })
            .collect();
        let model = PlausibilityModel::with_shared_names(kbs, base.names().to_vec(), base.order().clone())?;
        let state = State::new(Rc::new(model), initial.designated().to_vec())?;
        let mut truth = Truth::new(state.model());
        for f in &formulas {
            truth.extension(&m.language, &mut m.reasoner, f);
        }
        work.models += 1;
        work.evaluations += formulas.len() as u64;

        // A chain of updates from the model's own state.
        let mut s = initial.clone();
        for _ in 0..CHAIN {
            if candidates.is_empty() {
                break;
            }
            let action = &candidates[rng.random_range(0..candidates.len())];
            match s.update(&m.language, &mut m.reasoner, action) {
                Ok(next) => {
                    s = next;
                    work.updates += 1;
                    for f in &m.formulas {
                        s.satisfies(&m.language, &mut m.reasoner, &f.formula);
                        work.evaluations += 1;
                    }
                }
                Err(Error { kind: ErrorKind::NotApplicable(_), .. }) => {
                    work.not_applicable += 1;
                    break;
                }
                Err(e) => return Err(e),
            }
        }
    }
    Ok(work)
}

/// What the KB benchmark measured.
#[derive(serde::Serialize)]
pub struct KbReport {
    /// The model.
    pub model: String,
    /// Rounds run.
    pub rounds: u64,
    /// The seed.
    pub seed: u64,
    /// Formulas evaluated per fresh model.
    pub formulas: usize,
    /// Fresh models.
    pub models: u64,
    /// Formula evaluations in all.
    pub evaluations: u64,
    /// Updates applied.
    pub updates: u64,
    /// Updates not applicable.
    pub not_applicable: u64,
    /// Reasoner queries.
    pub queries: u64,
    /// SAT calls.
    pub sat_calls: u64,
    /// Queries answered from the cache.
    pub cache_hits: u64,
    /// Distinct KBs.
    pub kbs: usize,
    /// Clauses in the solver.
    pub clauses: usize,
    /// Wall time.
    pub seconds: f64,
}

/// Run the KB benchmark on `m`, recording its queries in `trace` if given.
pub fn bench_kb(
    m: &mut LoadedModel,
    name: &str,
    rounds: u64,
    seed: u64,
    env: &Env<'_>,
    trace: Option<&mut Trace>,
) -> Result<KbReport> {
    if trace.is_some() {
        m.reasoner.enable_trace();
    }
    let start = (env.now)();
    let work = workload(m, rounds, seed)?;
    let seconds = ((env.now)() - start).as_secs_f64();
    if let Some(t) = trace {
        let entries = m.reasoner.take_trace();
        t.section(&format!("kb {name} rounds={rounds} seed={seed}"), &m.language, &m.reasoner, &entries);
    }
    let stats = m.reasoner.stats();
    Ok(KbReport {
        model: name.to_string(),
        rounds,
        seed,
        formulas: work.formulas,
        models: work.models,
        evaluations: work.evaluations,
        updates: work.updates,
        not_applicable: work.not_applicable,
        queries: stats.queries,
        sat_calls: stats.sat_calls,
        cache_hits: stats.cache_hits,
        kbs: stats.kbs,
        clauses: stats.clauses,
        seconds,
    })
}

/// The KB benchmark's report as text.
pub fn kb_text(r: &KbReport) -> String {
    let rate = |n: u64| if r.seconds > 0.0 { format!("{:.0}/s", n as f64 / r.seconds) } else { "n/a".to_string() };
    let percent = |n: u64, of: u64| if of > 0 { 100.0 * n as f64 / of as f64 } else { 0.0 };
    let mut out = String::new();
    let _ = writeln!(out, "KB queries: {}, {} rounds, seed {}", r.model, r.rounds, r.seed);
    let _ = writeln!(
        out,
        "  fresh KB combinations: {} models x {} formulas; {} formula evaluations in all",
        r.models, r.formulas, r.evaluations
    );
    let _ = writeln!(out, "  updates: {} applied, {} not applicable", r.updates, r.not_applicable);
    let _ = writeln!(out, "  queries: {} ({})", r.queries, rate(r.queries));
    let _ = writeln!(out, "  SAT calls: {} ({:.2}% of queries)", r.sat_calls, percent(r.sat_calls, r.queries));
    let _ = writeln!(out, "  cache hit rate: {:.2}%", percent(r.cache_hits, r.queries));
    let _ = writeln!(out, "  knowledge bases: {}, clauses: {}", r.kbs, r.clauses);
    let _ = writeln!(out, "  wall time: {:.3} s", r.seconds);
    out
}
