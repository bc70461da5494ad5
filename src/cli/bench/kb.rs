//! `epike bench [MODEL.json]`: a short benchmark of knowledge-base queries on
//! a model — formulas evaluated over many fresh combinations of KBs, and
//! chains of updates by the paper's communication actions — reporting
//! queries per second, SAT calls, the cache hit rate and the wall time. The
//! clock is `main.rs`'s, passed in through [`Env`]; the workload is
//! deterministic given the seed.

use super::args::Args;
use super::{load, usage, Env, Failure, Outcome};
use epike::error::{Error, ErrorKind, Result};
use epike::files::{load_model, LoadedModel};
use epike::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, TimePointId, VarId};
use epike::model::{PlausibilityModel, State, Truth};
use epike::update::{actions, ActionModel};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::fmt::Write;
use std::rc::Rc;

const HELP: &str = "\
epike bench — benchmark knowledge-base queries on a model

Usage: epike bench [MODEL.json] [--rounds N] [--seed S]

Without a model file, the built-in copy of domains/models/breakfast_case1.json.
Each round (default 1000) gives every world a fresh random knowledge base
(a subset of the named constraints, the assignments var=value and the time
points) and evaluates a set of formulas on it (the file's formulas and
B[a] sat(c), B[a] entailed(c), B[a] B[b] in(c) for those constraints), then
applies a chain of up to 3 random actions (intents, explanations,
questions, noops) to the model's state and evaluates the file's formulas after
each. Reports queries per second, SAT calls, the cache hit rate and the wall
time. --seed (default 1) makes the workload reproducible.

Exit codes: 0 ok; 2 bad input.
";

const DEFAULT_MODEL: &str = include_str!("../../domains/models/breakfast_case1.json");
const DEFAULT_NAME: &str = "domains/models/breakfast_case1.json (built in)";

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
    let mut out: Vec<ConstraintId> =
        (0..lang.constraint_count() as u32).map(ConstraintId).filter(|&c| lang.constraint(c).name.is_some()).collect();
    let vars: Vec<(u32, u32)> = lang
        .vocabulary()
        .variables()
        .iter()
        .enumerate()
        .flat_map(|(v, var)| (0..var.values.len() as u32).map(move |d| (v as u32, d)))
        .collect();
    for (v, d) in vars {
        out.push(lang.intern(&Expr::Assign(VarId(v), d), ConstraintKind::Intent)?);
    }
    for e in 0..lang.vocabulary().time_points().len() as u32 {
        out.push(lang.intern(&Expr::Time(TimePointId(e)), ConstraintKind::Execution)?);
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
        let model = PlausibilityModel::new(kbs, base.names().to_vec(), base.order().clone())?;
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

/// Run `epike bench` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> std::result::Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &[], &["--rounds", "--seed"]), "bench")?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let rounds = a.number("--rounds", 1000, 1, 10_000_000).map_err(|m| Failure::Usage(m, "bench"))?;
    let seed = a.number("--seed", 1, 0, u64::MAX).map_err(|m| Failure::Usage(m, "bench"))?;
    let (mut m, name) = match a.positional.as_slice() {
        [] => (load_model(DEFAULT_MODEL, DEFAULT_NAME)?, DEFAULT_NAME.to_string()),
        [path] => (load(path, env)?, path.clone()),
        _ => return Err(Failure::Usage("bench takes at most one model file".into(), "bench")),
    };
    let start = (env.now)();
    let work = workload(&mut m, rounds, seed)?;
    let seconds = ((env.now)() - start).as_secs_f64();
    let stats = m.reasoner.stats();
    let rate = |n: u64| if seconds > 0.0 { format!("{:.0}/s", n as f64 / seconds) } else { "n/a".to_string() };
    let percent = |n: u64, of: u64| if of > 0 { 100.0 * n as f64 / of as f64 } else { 0.0 };
    let mut out = String::new();
    let _ = writeln!(out, "bench: {name}, {rounds} rounds, seed {seed}");
    let _ = writeln!(
        out,
        "  fresh KB combinations: {} models x {} formulas; {} formula evaluations in all",
        work.models, work.formulas, work.evaluations
    );
    let _ = writeln!(out, "  updates: {} applied, {} not applicable", work.updates, work.not_applicable);
    let _ = writeln!(out, "  queries: {} ({})", stats.queries, rate(stats.queries));
    let _ =
        writeln!(out, "  SAT calls: {} ({:.2}% of queries)", stats.sat_calls, percent(stats.sat_calls, stats.queries));
    let _ = writeln!(out, "  cache hit rate: {:.2}%", percent(stats.cache_hits, stats.queries));
    let _ = writeln!(out, "  knowledge bases: {}, clauses: {}", stats.kbs, stats.clauses);
    let _ = writeln!(out, "  wall time: {seconds:.3} s");
    Ok(Outcome::ok(out))
}
