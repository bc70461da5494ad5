//! `epike bench`: time knowledge-base queries on a model, the ego's first
//! decision on each case at several budgets, and a whole sweep of EPike and
//! Pike teams over many seeds; optionally write the KB query trace. The
//! clock, the memory figure and the machine are `main.rs`'s, passed in
//! through [`Env`]; the workloads are deterministic given the seeds.

mod decisions;
mod kb;
mod sweep;
mod trace;

use super::args::Args;
use super::source::{family_ids, index_path, CaseSource};
use super::{load, usage, Env, Failure, Outcome};
use epike::error::{Error, ErrorKind};
use epike::files::load_model;
use epike::kb::Engine;
use epike::search::MAX_ITERATIONS;
use serde_json::json;
use std::fmt::Write;

const HELP: &str = "\
epike bench — time KB queries, decisions and a whole sweep

Usage: epike bench [MODEL] [--only PARTS] [--cases IDS] [--iterations N,...]
                   [--seeds N] [--engines E,...] [--sweep-seeds N] [--sweep-iterations N]
                   [--rounds N] [--seed S] [--trace FILE] [--json] [--index PATH]

Three parts, all run unless --only names some (comma-separated):

  kb         knowledge-base queries on MODEL (default: the built-in copy of
             domains/models/breakfast_case1.json): each of --rounds rounds
             (default 1000) gives every world a fresh random KB, evaluates a
             set of formulas on it, then applies a chain of up to 3 random
             actions; queries per second, SAT calls, cache hit rate, wall time.
             --seed (default 1) fixes the workload.
  decisions  the ego's first decision of an EPike team on each case, from a
             freshly loaded case (cold caches), at each budget of --iterations
             (default 500,1000) for seeds 0 to --seeds - 1 (default 10), with
             each KB query engine of --engines (sat, witness, exact, auto;
             default auto): median, min and max wall ms, median CPU ms and ms
             inside the solver; per decision the SAT calls, the cache misses
             answered without the solver, the KB cache hit rate, the
             workspace's states, updates, transition and extension cache
             hits, and the tree's nodes; totals. With several engines, seeds
             run with each in turn and a table gives the speed-up and the SAT
             calls saved against the first, and whether the decisions agree.
  sweep      whole runs of an all-EPike and an all-Pike team on each case for
             seeds 0 to --sweep-seeds - 1 (default 20) at --sweep-iterations
             (default: the largest of --iterations): the success / failure /
             hang table and its wall time.

--cases takes registry ids or case files, comma-separated (default: every
case of the breakfast family in domains/index.json, or --index PATH).
The peak memory (VmHWM, Linux) and the machine are reported at the end.

--trace FILE writes the KB query trace of the kb and decisions parts: every
query a reasoner answered itself (not from its cache) with the KB's
constraints, the query and the answer, one line each, per reasoner a section
with the vocabulary and the constraint table (format: docs/cli.md). Timings
then include the recording. Each decision's traced queries are then replayed
on a fresh reasoner with the same engine and timed: the query engine alone on
exactly the queries a replay on another solver answers (every answer is
checked against the trace).

--json prints the reports as one JSON object.

Examples:
  cargo run --release -- bench --only decisions,sweep
  cargo run --release -- bench --only decisions --cases random/v8-d3-o14-c8-diff3-s0 --engines sat,auto

Exit codes: 0 ok; 2 bad input.
";

const PARTS: [&str; 3] = ["kb", "decisions", "sweep"];

fn list_of_numbers(a: &Args, flag: &str, default: &[u32], max: u32) -> Result<Vec<u32>, Failure> {
    let Some(v) = a.value(flag) else { return Ok(default.to_vec()) };
    let mut out = Vec::new();
    for part in v.split(',') {
        match part.trim().parse::<u32>() {
            Ok(n) if (1..=max).contains(&n) => out.push(n),
            _ => {
                return Err(Failure::Usage(
                    format!("{flag} takes whole numbers from 1 to {max}, comma-separated, not {v:?}"),
                    "bench",
                ))
            }
        }
    }
    Ok(out)
}

/// Run `epike bench` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(
        Args::parse(
            args,
            &["--json"],
            &[
                "--only",
                "--cases",
                "--iterations",
                "--seeds",
                "--engines",
                "--sweep-seeds",
                "--sweep-iterations",
                "--rounds",
                "--seed",
                "--trace",
                "--index",
            ],
        ),
        "bench",
    )?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let u = |m: String| Failure::Usage(m, "bench");
    let parts: Vec<&str> = match a.value("--only") {
        None => PARTS.to_vec(),
        Some(v) => {
            let mut out = Vec::new();
            for p in v.split(',').map(str::trim) {
                match PARTS.iter().find(|&&q| q == p) {
                    Some(&q) => out.push(q),
                    None => return Err(u(format!("--only: unknown part {p:?} (parts: kb, decisions, sweep)"))),
                }
            }
            out
        }
    };
    let rounds = a.number("--rounds", 1000, 1, 10_000_000).map_err(u)?;
    let seed = a.number("--seed", 1, 0, u64::MAX).map_err(u)?;
    let budgets = list_of_numbers(&a, "--iterations", &[500, 1000], MAX_ITERATIONS)?;
    let seeds = a.number("--seeds", 10, 1, 10_000).map_err(u)?;
    let engines: Vec<Engine> = match a.value("--engines") {
        None => vec![Engine::Auto],
        Some(v) => {
            let mut out = Vec::new();
            for name in v.split(',').map(str::trim) {
                let e = Engine::from_name(name).map_err(|_| u(format!("--engines: {}", Engine::unknown(name))))?;
                if !out.contains(&e) {
                    out.push(e);
                }
            }
            out
        }
    };
    let sweep_seeds = a.number("--sweep-seeds", 20, 1, 10_000).map_err(u)?;
    let largest = budgets.iter().copied().max().unwrap_or(1000);
    let sweep_iterations = a.number("--sweep-iterations", largest as u64, 1, MAX_ITERATIONS as u64).map_err(u)? as u32;
    if a.positional.len() > 1 {
        return Err(u("bench takes at most one model file".into()));
    }
    if !a.positional.is_empty() && !parts.contains(&"kb") {
        return Err(u("a model file is for the kb part; add kb to --only".into()));
    }
    let index = index_path(&a);
    let need_cases = parts.contains(&"decisions") || parts.contains(&"sweep");
    let mut sources = Vec::new();
    if need_cases {
        let ids: Vec<String> = match a.value("--cases") {
            Some(v) => v.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect(),
            None => family_ids(&index, "breakfast")?,
        };
        if ids.is_empty() {
            return Err(u("no cases to benchmark (--cases is empty, or the registry has no breakfast cases)".into()));
        }
        for id in &ids {
            if id == "-" {
                return Err(u("--cases cannot read standard input".into()));
            }
            sources.push(CaseSource::read(id, env, &index)?);
        }
    }
    let mut trace = match a.value("--trace") {
        Some(path) => {
            let file = std::fs::File::create(path).map_err(|e| {
                Failure::Input(Error { location: path.to_string(), kind: ErrorKind::Io(format!("cannot create: {e}")) })
            })?;
            Some(trace::Trace::new(Box::new(std::io::BufWriter::new(file))))
        }
        None => None,
    };

    let mut text = String::new();
    let mut doc = serde_json::Map::new();
    let env_ro: &Env<'_> = env;
    let _ = writeln!(text, "epike bench — {}", (env_ro.machine)());
    doc.insert("machine".into(), json!((env_ro.machine)()));
    if parts.contains(&"kb") {
        let (mut m, name) = match a.positional.first() {
            None => (load_model(kb::DEFAULT_MODEL, kb::DEFAULT_NAME)?, kb::DEFAULT_NAME.to_string()),
            Some(path) => (load(path, env)?, path.clone()),
        };
        let r = kb::bench_kb(&mut m, &name, rounds, seed, env, trace.as_mut())?;
        text.push('\n');
        text.push_str(&kb::kb_text(&r));
        doc.insert("kb".into(), serde_json::to_value(&r).unwrap_or_default());
    }
    let ids: Vec<String> = sources.iter().map(|s| s.id.clone()).collect();
    let mut loader = |id: &str| match sources.iter().find(|s| s.id == id) {
        Some(s) => s.load(),
        None => Err(Failure::Usage(format!("unknown case {id}"), "bench")),
    };
    if parts.contains(&"decisions") {
        let r = decisions::bench_decisions(&ids, &mut loader, &budgets, seeds, &engines, env, trace.as_mut())?;
        text.push('\n');
        text.push_str(&decisions::decisions_text(&r, seeds));
        doc.insert("decisions".into(), serde_json::to_value(&r).unwrap_or_default());
    }
    if parts.contains(&"sweep") {
        let r = sweep::bench_sweep(&ids, &mut loader, sweep_seeds, sweep_iterations, env)?;
        text.push('\n');
        text.push_str(&sweep::sweep_text(&r));
        doc.insert("sweep".into(), serde_json::to_value(&r).unwrap_or_default());
    }
    let peak = (env.peak_memory)();
    let _ = writeln!(text, "\npeak memory (VmHWM): {}", peak.as_deref().unwrap_or("n/a"));
    doc.insert("peak_memory".into(), json!(peak));
    if let (Some(t), Some(path)) = (trace.take(), a.value("--trace")) {
        let queries = t.queries();
        t.finish().map_err(|e| {
            Failure::Input(Error { location: path.to_string(), kind: ErrorKind::Io(format!("cannot write: {e}")) })
        })?;
        let _ = writeln!(text, "KB query trace: {queries} queries written to {path}");
        doc.insert("trace".into(), json!({"file": path, "queries": queries}));
    }
    if a.flag("--json") {
        let mut s = serde_json::to_string_pretty(&serde_json::Value::Object(doc)).unwrap_or_default();
        s.push('\n');
        return Ok(Outcome::ok(s));
    }
    Ok(Outcome::ok(text))
}
