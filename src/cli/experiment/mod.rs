//! `epike experiment success|runtime`: the paper's experiments ("Experiment
//! Results"; `docs/results.md`) — EPike and Pike teams on the hand-crafted cases
//! and on random sequential tasks under several budgets, and the time per
//! callback against Diff, V, O and C. Writes CSV and SVG plots, runs on every
//! core (threads live here, in the binary, never in the library), shows
//! progress on stderr, and resumes: rows already in the CSV are not run again.

mod jobs;
mod plots;

use super::args::Args;
use super::source::{index_path, read_index};
use super::{usage, Env, Failure, Outcome};
use epike::agents::{AgentKind, Outcome as RunOutcome};
use epike::cases::{CaseIndex, RandomTask};
use epike::files::read_text;
use jobs::{run_job, Budget, CaseSource, Job};
use plots::{Line, Panel};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

const HELP: &str = "\
epike experiment — reproduce the paper's experiments

Usage: epike experiment success [--quick] [--out DIR] [--threads N] [--fresh] [--index PATH]
       epike experiment runtime [--quick] [--out DIR] [--threads N] [--fresh]

success: EPike and Pike teams (every agent the same kind) on every
hand-crafted case of the registry (20 runs each, 1000 iterations), and on
random sequential tasks (V in 3, 5, 7; Diff in 0..3; 10 tasks per condition,
2 runs each) under budgets of 20, 100 and 1000 iterations and wall-clock
timeouts of 5, 20 and 100 ms per decision (at most 1000 iterations).
Writes DIR/success.csv, DIR/success_handcrafted.svg, DIR/success_random.svg.

runtime: time per callback (a decision that ran a search) at 500
iterations, for EPike and Pike teams on random tasks, varying one parameter
at a time around V=5, domain 2, O=4, C=4, Diff=1: Diff 0..3, V 3..9, O 0..8,
C 2..8 (10 tasks per value). Writes DIR/runtime.csv and DIR/runtime.svg.

  --quick        a small grid that runs in seconds (for CI)
  --out DIR      output folder (default target/experiments, or
                 target/experiments-quick with --quick)
  --threads N    worker threads (default: the number of processors)
  --fresh        start over instead of resuming from the CSV

Progress goes to stderr; the summary tables to stdout. Timings depend on the
machine; runs with a timeout are not reproducible, the others are.
";

/// The summary row of a finished job.
struct Row {
    key: String,
    fields: Vec<String>,
}

fn budgets(quick: bool) -> Vec<Budget> {
    if quick {
        vec![Budget { iterations: 50, timeout_ms: None }, Budget { iterations: 1000, timeout_ms: Some(10) }]
    } else {
        let mut b: Vec<Budget> = [20, 100, 1000].iter().map(|&i| Budget { iterations: i, timeout_ms: None }).collect();
        b.extend([5, 20, 100].iter().map(|&t| Budget { iterations: 1000, timeout_ms: Some(t) }));
        b
    }
}

fn teams() -> [AgentKind; 2] {
    [AgentKind::Epike, AgentKind::Pike]
}

fn success_jobs(index: &Path, quick: bool) -> Result<Vec<Job>, Failure> {
    let registry = read_index(index, None)?;
    let mut jobs = Vec::new();
    let (seeds, iterations) = if quick { (2, 200) } else { (20, 1000) };
    for entry in &registry.cases {
        if entry.family == "random" {
            continue;
        }
        let text = read_text(&CaseIndex::path_of(index, entry))?;
        for team in teams() {
            for seed in 0..seeds {
                jobs.push(Job {
                    condition: "handcrafted".into(),
                    source: CaseSource::Registry {
                        id: entry.id.clone(),
                        family: entry.family.clone(),
                        text: text.clone(),
                    },
                    team,
                    seed,
                    budget: Budget { iterations, timeout_ms: None },
                });
            }
        }
    }
    let (vs, diffs, tasks, runs): (&[u32], &[u32], u64, u64) =
        if quick { (&[3], &[0, 2], 2, 1) } else { (&[3, 5, 7], &[0, 1, 2, 3], 10, 2) };
    for &v in vs {
        for &diff in diffs {
            for budget in budgets(quick) {
                for task in 0..tasks {
                    let t = RandomTask {
                        variables: v,
                        domain: 2,
                        orderings: 2 * (v - 1),
                        constraints: 4,
                        diff,
                        seed: task,
                    };
                    for team in teams() {
                        for seed in 0..runs {
                            jobs.push(Job {
                                condition: format!("random v{v} diff{diff} {}", budget.label()),
                                source: CaseSource::Random(t),
                                team,
                                seed,
                                budget,
                            });
                        }
                    }
                }
            }
        }
    }
    Ok(jobs)
}

fn runtime_jobs(quick: bool) -> Vec<Job> {
    let base = RandomTask { variables: 5, domain: 2, orderings: 4, constraints: 4, diff: 1, seed: 0 };
    let tasks = if quick { 2 } else { 10 };
    let mut jobs = Vec::new();
    let mut add = |param: &str, value: u32, t: RandomTask| {
        for seed in 0..tasks {
            for team in teams() {
                jobs.push(Job {
                    condition: format!("runtime {param}={value}"),
                    source: CaseSource::Random(RandomTask { seed, ..t }),
                    team,
                    seed: 0,
                    budget: Budget { iterations: 500, timeout_ms: None },
                });
            }
        }
    };
    let pick = |full: &'static [u32], small: &'static [u32]| if quick { small } else { full };
    for &d in pick(&[0, 1, 2, 3], &[0, 2]) {
        add("diff", d, RandomTask { diff: d, ..base });
    }
    for &v in pick(&[3, 5, 7, 9], &[3, 5]) {
        add("variables", v, RandomTask { variables: v, orderings: base.orderings.min(4 * (v - 1)), ..base });
    }
    for &o in pick(&[0, 2, 4, 8], &[0, 4]) {
        add("orderings", o, RandomTask { orderings: o, ..base });
    }
    for &c in pick(&[2, 4, 6, 8], &[2, 4]) {
        add("constraints", c, RandomTask { constraints: c, ..base });
    }
    jobs
}

fn team_name(k: AgentKind) -> &'static str {
    match k {
        AgentKind::Epike => "EPike",
        AgentKind::Pike => "Pike",
        AgentKind::Human => "human",
    }
}

fn outcome_name(o: RunOutcome) -> &'static str {
    match o {
        RunOutcome::Success => "success",
        RunOutcome::Failure => "failure",
        RunOutcome::Hang => "hang",
    }
}

const HEADER: &str =
    "key,condition,family,case,variables,orderings,constraints,diff,team,seed,budget,iterations,timeout_ms,outcome,all_believe_failure,steps,searches,search_seconds";

fn row_of(job: &Job, r: &jobs::JobResult) -> Row {
    let (family, t) = match &job.source {
        CaseSource::Registry { family, .. } => (family.clone(), None),
        CaseSource::Random(t) => ("random".to_string(), Some(*t)),
    };
    let num = |f: fn(&RandomTask) -> u32| t.as_ref().map_or(String::new(), |t| f(t).to_string());
    let fields = vec![
        job.condition.clone(),
        family,
        job.case_id(),
        num(|t| t.variables),
        num(|t| t.orderings),
        num(|t| t.constraints),
        num(|t| t.diff),
        team_name(job.team).to_string(),
        job.seed.to_string(),
        job.budget.label(),
        job.budget.iterations.to_string(),
        job.budget.timeout_ms.map_or(String::new(), |t| t.to_string()),
        outcome_name(r.outcome).to_string(),
        r.all_believe_failure.to_string(),
        r.steps.to_string(),
        r.searches.to_string(),
        format!("{:.6}", r.search_seconds),
    ];
    Row { key: job.key(), fields }
}

/// Rows already in the CSV, by key.
fn read_rows(path: &Path) -> BTreeMap<String, Vec<String>> {
    let mut out = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(path) else { return out };
    for line in text.lines().skip(1) {
        let cells: Vec<String> = line.split(',').map(str::to_string).collect();
        if cells.len() == HEADER.split(',').count() {
            out.insert(cells[0].clone(), cells[1..].to_vec());
        }
    }
    out
}

/// Run the jobs not yet in `csv` on `threads` threads, appending rows as they finish.
fn run_all(jobs: Vec<Job>, csv: &Path, threads: usize, fresh: bool) -> Result<BTreeMap<String, Vec<String>>, Failure> {
    let io = |e: std::io::Error| Failure::Usage(format!("cannot write {}: {e}", csv.display()), "experiment");
    if fresh {
        let _ = std::fs::remove_file(csv);
    }
    let mut rows = read_rows(csv);
    let todo: Vec<Job> = jobs.iter().filter(|j| !rows.contains_key(&j.key())).cloned().collect();
    let all: Vec<String> = jobs.iter().map(Job::key).collect();
    if rows.is_empty() {
        std::fs::write(csv, format!("{HEADER}\n")).map_err(io)?;
    }
    let total = todo.len();
    eprintln!("{} runs ({} already in {}), {threads} threads", jobs.len(), jobs.len() - total, csv.display());
    let mut file = std::fs::OpenOptions::new().append(true).open(csv).map_err(io)?;
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<Result<Row, String>>();
    std::thread::scope(|scope| -> Result<(), Failure> {
        for _ in 0..threads.max(1) {
            let tx = tx.clone();
            let (todo, next) = (&todo, &next);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = todo.get(i) else { break };
                let r = run_job(job).map(|r| row_of(job, &r)).map_err(|e| format!("{}: {e}", job.key()));
                if tx.send(r).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (done, r) in rx.into_iter().enumerate() {
            match r {
                Ok(row) => {
                    writeln!(file, "{},{}", row.key, row.fields.join(",")).map_err(io)?;
                    if done % 25 == 0 || done + 1 == total {
                        eprintln!("[{}/{total}] {} → {}", done + 1, row.key, row.fields[12]);
                    }
                    rows.insert(row.key, row.fields);
                }
                Err(e) => eprintln!("skipped: {e}"),
            }
        }
        Ok(())
    })?;
    rows.retain(|k, _| all.contains(k));
    Ok(rows)
}

/// Counts of success, failure (and believed failure), hang.
#[derive(Default, Clone, Copy)]
struct Tally {
    s: u32,
    f: u32,
    fb: u32,
    h: u32,
    searches: u64,
    seconds: f64,
}

impl Tally {
    fn add(&mut self, fields: &[String]) {
        match fields[12].as_str() {
            "success" => self.s += 1,
            "failure" => self.f += 1,
            _ => self.h += 1,
        }
        if fields[13] == "true" {
            self.fb += 1;
        }
        self.searches += fields[15].parse::<u64>().unwrap_or(0);
        self.seconds += fields[16].parse::<f64>().unwrap_or(0.0);
    }
    fn n(&self) -> u32 {
        self.s + self.f + self.h
    }
    fn rate(&self, x: u32) -> f64 {
        if self.n() == 0 {
            0.0
        } else {
            x as f64 / self.n() as f64
        }
    }
    fn ms_per_callback(&self) -> f64 {
        if self.searches == 0 {
            0.0
        } else {
            1000.0 * self.seconds / self.searches as f64
        }
    }
}

fn success_report(rows: &BTreeMap<String, Vec<String>>, out: &Path, quick: bool) -> Result<String, Failure> {
    let mut text = String::new();
    // Hand-crafted: per case and team.
    let mut per_case: BTreeMap<(String, String), Tally> = BTreeMap::new();
    let mut order: Vec<String> = Vec::new();
    for f in rows.values().filter(|f| f[0] == "handcrafted") {
        if !order.contains(&f[2]) {
            order.push(f[2].clone());
        }
        per_case.entry((f[2].clone(), f[7].clone())).or_default().add(f);
    }
    order.sort();
    let _ = writeln!(
        text,
        "## Hand-crafted cases (runs per case and team; S success, F failure (FB believed by all), H hang)\n"
    );
    let _ = writeln!(text, "| case | EPike S | F (FB) | H | Pike S | F (FB) | H |\n|---|---|---|---|---|---|---|");
    let mut totals = [Tally::default(); 2];
    for case in &order {
        let e = per_case.get(&(case.clone(), "EPike".into())).copied().unwrap_or_default();
        let p = per_case.get(&(case.clone(), "Pike".into())).copied().unwrap_or_default();
        for (t, x) in totals.iter_mut().zip([e, p]) {
            t.s += x.s;
            t.f += x.f;
            t.fb += x.fb;
            t.h += x.h;
        }
        let _ = writeln!(
            text,
            "| {case} | {} | {} ({}) | {} | {} | {} ({}) | {} |",
            e.s, e.f, e.fb, e.h, p.s, p.f, p.fb, p.h
        );
    }
    let [e, p] = totals;
    let _ = writeln!(
        text,
        "| **total** | {} | {} ({}) | {} | {} | {} ({}) | {} |\n",
        e.s, e.f, e.fb, e.h, p.s, p.f, p.fb, p.h
    );
    let bars: Vec<plots::BarRow> = order
        .iter()
        .map(|case| plots::BarRow {
            label: case.clone(),
            teams: ["EPike", "Pike"]
                .iter()
                .map(|team| {
                    let t = per_case.get(&(case.clone(), team.to_string())).copied().unwrap_or_default();
                    (team.to_string(), t.rate(t.s), t.rate(t.f), t.rate(t.h))
                })
                .collect(),
        })
        .collect();
    plots::draw_bars(&out.join("success_handcrafted.svg"), "Hand-crafted cases: EPike vs Pike teams", &bars)
        .map_err(|e| Failure::Usage(e, "experiment"))?;

    // Random: per V, budget and team; and per Diff.
    let budget_labels: Vec<String> = budgets(quick).iter().map(Budget::label).collect();
    let mut per: BTreeMap<(u32, String, String), Tally> = BTreeMap::new();
    let mut per_diff: BTreeMap<(u32, String), Tally> = BTreeMap::new();
    let mut vs: Vec<u32> = Vec::new();
    for f in rows.values().filter(|f| f[1] == "random") {
        let v: u32 = f[3].parse().unwrap_or(0);
        if !vs.contains(&v) {
            vs.push(v);
        }
        per.entry((v, f[9].clone(), f[7].clone())).or_default().add(f);
        if f[9] == "1000it" || (quick && f[9] == "50it") {
            per_diff.entry((f[6].parse().unwrap_or(0), f[7].clone())).or_default().add(f);
        }
    }
    vs.sort();
    let _ = writeln!(text, "## Random tasks: success / failure rate by V and budget\n");
    let _ = writeln!(text, "| V | budget | EPike success | EPike failure | Pike success | Pike failure | runs |\n|---|---|---|---|---|---|---|");
    let mut panels = Vec::new();
    for &v in &vs {
        let mut lines = Vec::new();
        for (i, team) in ["EPike", "Pike"].iter().enumerate() {
            let t = |b: &String| per.get(&(v, b.clone(), team.to_string())).copied().unwrap_or_default();
            let pts = |which: bool| {
                budget_labels
                    .iter()
                    .enumerate()
                    .map(|(x, b)| (x as f64, if which { t(b).rate(t(b).s) } else { t(b).rate(t(b).f) }))
                    .collect()
            };
            lines.push(Line { name: format!("{team} success"), colour: i, dashed: false, points: pts(true) });
            lines.push(Line { name: format!("{team} failure"), colour: i, dashed: true, points: pts(false) });
        }
        for b in &budget_labels {
            let e = per.get(&(v, b.clone(), "EPike".into())).copied().unwrap_or_default();
            let p = per.get(&(v, b.clone(), "Pike".into())).copied().unwrap_or_default();
            let _ = writeln!(
                text,
                "| {v} | {b} | {:.2} | {:.2} | {:.2} | {:.2} | {} |",
                e.rate(e.s),
                e.rate(e.f),
                p.rate(p.s),
                p.rate(p.f),
                e.n() + p.n()
            );
        }
        panels.push(Panel {
            title: format!("Random tasks, V = {v}"),
            x_name: "budget per decision".into(),
            y_name: "rate".into(),
            x_labels: budget_labels.clone(),
            y_max: 1.05,
            lines,
        });
    }
    let _ = writeln!(text, "\n## Random tasks at the largest iteration budget, by Diff\n");
    let _ = writeln!(text, "| Diff | EPike S/F/H | Pike S/F/H |\n|---|---|---|");
    let diffs: Vec<u32> = per_diff.keys().map(|k| k.0).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    for d in diffs {
        let e = per_diff.get(&(d, "EPike".into())).copied().unwrap_or_default();
        let p = per_diff.get(&(d, "Pike".into())).copied().unwrap_or_default();
        let _ = writeln!(text, "| {d} | {}/{}/{} | {}/{}/{} |", e.s, e.f, e.h, p.s, p.f, p.h);
    }
    if !panels.is_empty() {
        plots::draw(&out.join("success_random.svg"), &panels).map_err(|e| Failure::Usage(e, "experiment"))?;
    }
    let _ = writeln!(text, "\nFiles: {}/success.csv, success_handcrafted.svg, success_random.svg", out.display());
    Ok(text)
}

fn runtime_report(rows: &BTreeMap<String, Vec<String>>, out: &Path) -> Result<String, Failure> {
    let mut text = String::from("## Time per callback (ms, 500 iterations), mean over tasks\n\n");
    let mut per: BTreeMap<(String, u32, String), Tally> = BTreeMap::new();
    for f in rows.values() {
        let Some((param, value)) = f[0].strip_prefix("runtime ").and_then(|c| c.split_once('=')) else { continue };
        per.entry((param.to_string(), value.parse().unwrap_or(0), f[7].clone())).or_default().add(f);
    }
    let mut panels = Vec::new();
    for (param, title) in [("diff", "Diff"), ("variables", "V"), ("orderings", "O"), ("constraints", "C")] {
        let values: Vec<u32> = per
            .keys()
            .filter(|k| k.0 == param)
            .map(|k| k.1)
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        if values.is_empty() {
            continue;
        }
        let _ = writeln!(text, "| {title} | EPike ms/callback | Pike ms/callback |\n|---|---|---|");
        let mut lines = Vec::new();
        let mut y_max: f64 = 0.1;
        for (i, team) in ["EPike", "Pike"].iter().enumerate() {
            let points: Vec<(f64, f64)> = values
                .iter()
                .enumerate()
                .map(|(x, v)| {
                    let t = per.get(&(param.to_string(), *v, team.to_string())).copied().unwrap_or_default();
                    (x as f64, t.ms_per_callback())
                })
                .collect();
            y_max = points.iter().fold(y_max, |m, p| m.max(p.1 * 1.15));
            lines.push(Line { name: team.to_string(), colour: i, dashed: false, points });
        }
        for (x, v) in values.iter().enumerate() {
            let _ = writeln!(text, "| {v} | {:.2} | {:.2} |", lines[0].points[x].1, lines[1].points[x].1);
        }
        text.push('\n');
        panels.push(Panel {
            title: format!("Runtime vs {title}"),
            x_name: title.to_string(),
            y_name: "ms per callback".into(),
            x_labels: values.iter().map(u32::to_string).collect(),
            y_max,
            lines,
        });
    }
    plots::draw(&out.join("runtime.svg"), &panels).map_err(|e| Failure::Usage(e, "experiment"))?;
    let _ = writeln!(text, "Files: {}/runtime.csv, runtime.svg", out.display());
    Ok(text)
}

/// `epike experiment …`.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &["--quick", "--fresh"], &["--out", "--threads", "--index"]), "experiment")?;
    if a.help || a.positional.is_empty() {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let quick = a.flag("--quick");
    let default_out = if quick { "target/experiments-quick" } else { "target/experiments" };
    let out = PathBuf::from(a.value("--out").unwrap_or(default_out));
    std::fs::create_dir_all(&out)
        .map_err(|e| Failure::Usage(format!("cannot create {}: {e}", out.display()), "experiment"))?;
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get()) as u64;
    let threads = a.number("--threads", cores, 1, 256).map_err(|m| Failure::Usage(m, "experiment"))? as usize;
    let start = (env.now)();
    let which = a.positional[0].as_str();
    let report = match which {
        "success" => {
            let jobs = success_jobs(&index_path(&a), quick)?;
            let rows = run_all(jobs, &out.join("success.csv"), threads, a.flag("--fresh"))?;
            success_report(&rows, &out, quick)?
        }
        "runtime" => {
            let rows = run_all(runtime_jobs(quick), &out.join("runtime.csv"), threads, a.flag("--fresh"))?;
            runtime_report(&rows, &out)?
        }
        other => {
            return Err(Failure::Usage(format!("unknown experiment {other:?} (success or runtime)"), "experiment"));
        }
    };
    let elapsed = (env.now)() - start;
    Ok(Outcome::ok(format!(
        "{report}\nwall time {:.1} s on {} ({threads} threads)\n",
        elapsed.as_secs_f64(),
        (env.machine)()
    )))
}
