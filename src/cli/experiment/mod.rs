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
use epike::agents::{AgentKind, MAX_PATIENCE};
use epike::cases::{CaseIndex, Knower, RandomTask};
use epike::files::read_text;
use jobs::{run_job, Budget, CaseSource, Job};
use plots::{Line, Panel, Point, Stroke};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

const HELP: &str = "\
epike experiment — reproduce the paper's experiments

Usage: epike experiment success [--quick] [COMMON] [--index PATH]
       epike experiment runtime [--quick] [COMMON]
       epike experiment grid [--quick | --smoke] [--knower K,...] [COMMON]
       epike experiment merge DIR... [--out DIR]
COMMON: [--out DIR] [--threads N] [--fresh] [--patience N] [--shard K/N]

success: EPike and Pike teams (every agent the same kind) on every
hand-crafted case of the registry (20 runs each, 1000 iterations), and on
random sequential tasks (V in 3, 5, 7; Diff in 0..3; 10 tasks per condition,
2 runs each) under budgets of 20, 100 and 1000 iterations and wall-clock
timeouts of 5, 20 and 100 ms per decision (at most 1000 iterations).
Writes DIR/success.csv, success.md, success_handcrafted.svg, success_random.svg.

runtime: time per callback (a decision that ran a search) at 500
iterations, for EPike and Pike teams on random tasks, varying one parameter
at a time around V=5, domain 2, O=4, C=4, Diff=1: Diff 0..3, V 3..9, O 0..8,
C 2..8 (10 tasks per value). Writes DIR/runtime.csv, runtime.md, runtime.svg.

grid: the grid where the budget binds: V in 5, 8, 12, 16, 20, domain 3,
O = 2(V-1), C = V, Diff 0..3, budgets of 10, 30, 100, 300, 1000 iterations
and timeouts of 1, 5, 20, 100, 500 ms per decision (at most 1000
iterations); 10 tasks per condition, 2 runs each, EPike and Pike teams
(8000 runs per knower). --quick: V in 5, 12, 20, budgets 10, 100, 1000
iterations and 1, 20, 500 ms, 5 tasks, 1 run each (720 runs per knower);
--smoke: a tiny grid for tests. Writes DIR/grid.csv, grid.md, grid_*.svg.

merge: the tables and plots of the CSVs in the DIRs (the parts of a sharded
grid, or runs of different readings), as one run of all their rows would
give them; writes DIR/*.csv, *.md, *.svg (default target/experiments-merged).

  --quick        a smaller grid (success, runtime: seconds, for CI; grid: minutes)
  --smoke        grid only: a tiny grid that runs in seconds
  --knower K,... grid only: who knows the private constraints, each of
                 random, ego, other (default random; docs/generator.md)
  --patience N   every run with patience N, 1 to 100 (docs/algorithm.md,
                 \"Patience\"; default: none, the paper's agents)
  --shard K/N    run only the K-th of N parts of the grid (1 <= K <= N <= 10000;
                 every N-th run from the K-th); merge the parts' folders
  --out DIR      output folder (default target/experiments, or
                 target/experiments-quick with --quick or --smoke)
  --threads N    worker threads (default: the number of processors)
  --fresh        start over instead of resuming from the CSV

Progress goes to stderr; the summary tables to stdout and DIR/NAME.md. Runs
with an iteration budget are reproducible (the same outcome, steps and
searches on every machine, any thread count or shard); runs with a timeout,
and every time column, depend on the machine and its load.
";

/// The CSV columns; a row is one run.
const COLUMNS: [&str; 23] = [
    "key",
    "condition",
    "family",
    "case",
    "variables",
    "domain",
    "orderings",
    "constraints",
    "diff",
    "knower",
    "patience",
    "team",
    "seed",
    "budget",
    "iterations",
    "timeout_ms",
    "outcome",
    "all_believe_failure",
    "steps",
    "searches",
    "impatient",
    "search_seconds",
    "cpu_seconds",
];

/// The index of a column.
fn col(name: &str) -> usize {
    COLUMNS.iter().position(|c| *c == name).unwrap_or(0)
}

/// A row of the CSV: every column, the key first.
type Row = Vec<String>;
/// Rows by key.
type Rows = BTreeMap<String, Row>;

/// The three experiments with their CSV names.
const KINDS: [&str; 3] = ["success", "runtime", "grid"];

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

/// The runs of one case under one budget: each team, `runs` seeds (team by team).
fn push_runs(
    jobs: &mut Vec<Job>,
    condition: &str,
    source: &CaseSource,
    budget: Budget,
    runs: u64,
    patience: Option<u32>,
) {
    for team in teams() {
        for seed in 0..runs {
            jobs.push(Job { condition: condition.to_string(), source: source.clone(), team, seed, budget, patience });
        }
    }
}

fn success_jobs(index: &Path, quick: bool, patience: Option<u32>) -> Result<Vec<Job>, Failure> {
    let registry = read_index(index, None)?;
    let mut jobs = Vec::new();
    let (seeds, iterations) = if quick { (2, 200) } else { (20, 1000) };
    for entry in &registry.cases {
        if entry.family == "random" {
            continue;
        }
        let text = read_text(&CaseIndex::path_of(index, entry))?;
        let source = CaseSource::Registry { id: entry.id.clone(), family: entry.family.clone(), text };
        push_runs(&mut jobs, "handcrafted", &source, Budget { iterations, timeout_ms: None }, seeds, patience);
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
                        knower: Knower::Random,
                    };
                    let condition = format!("random v{v} diff{diff} {}", budget.label());
                    push_runs(&mut jobs, &condition, &CaseSource::Random(t), budget, runs, patience);
                }
            }
        }
    }
    Ok(jobs)
}

fn runtime_jobs(quick: bool, patience: Option<u32>) -> Vec<Job> {
    let base =
        RandomTask { variables: 5, domain: 2, orderings: 4, constraints: 4, diff: 1, seed: 0, knower: Knower::Random };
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
                    patience,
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

/// The size of the budget grid.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Size {
    Full,
    Quick,
    Smoke,
}

/// The grid where the budget binds: V up to 20, domain 3, Diff 0..3, ten budgets.
fn grid_jobs(size: Size, knowers: &[Knower], patience: Option<u32>) -> Vec<Job> {
    let it = |i: u32| Budget { iterations: i, timeout_ms: None };
    let ms = |t: u64| Budget { iterations: 1000, timeout_ms: Some(t) };
    let (vs, diffs, budgets, tasks, runs): (&[u32], &[u32], Vec<Budget>, u64, u64) = match size {
        Size::Full => (
            &[5, 8, 12, 16, 20],
            &[0, 1, 2, 3],
            vec![it(10), it(30), it(100), it(300), it(1000), ms(1), ms(5), ms(20), ms(100), ms(500)],
            10,
            2,
        ),
        Size::Quick => (&[5, 12, 20], &[0, 1, 2, 3], vec![it(10), it(100), it(1000), ms(1), ms(20), ms(500)], 5, 1),
        Size::Smoke => (&[4, 5], &[0, 2], vec![it(10), it(60)], 2, 1),
    };
    let mut jobs = Vec::new();
    for &knower in knowers {
        for &v in vs {
            for &diff in diffs {
                for &budget in &budgets {
                    for task in 0..tasks {
                        let t = RandomTask {
                            variables: v,
                            domain: 3,
                            orderings: 2 * (v - 1),
                            constraints: v,
                            diff,
                            seed: task,
                            knower,
                        };
                        let condition = format!("grid v{v} diff{diff} {}", budget.label());
                        push_runs(&mut jobs, &condition, &CaseSource::Random(t), budget, runs, patience);
                    }
                }
            }
        }
    }
    jobs
}

fn row_of(job: &Job, r: &jobs::JobResult) -> Row {
    let (family, t) = match &job.source {
        CaseSource::Registry { family, .. } => (family.clone(), None),
        CaseSource::Random(t) => ("random".to_string(), Some(*t)),
    };
    let num = |f: fn(&RandomTask) -> u32| t.as_ref().map_or(String::new(), |t| f(t).to_string());
    vec![
        job.key(),
        job.condition.clone(),
        family,
        job.case_id(),
        num(|t| t.variables),
        num(|t| t.domain),
        num(|t| t.orderings),
        num(|t| t.constraints),
        num(|t| t.diff),
        t.map_or(String::new(), |t| t.knower.name().to_string()),
        job.patience.map_or(String::new(), |p| p.to_string()),
        job.team.label().to_string(),
        job.seed.to_string(),
        job.budget.label(),
        job.budget.iterations.to_string(),
        job.budget.timeout_ms.map_or(String::new(), |t| t.to_string()),
        r.outcome.wire_name().to_string(),
        r.all_believe_failure.to_string(),
        r.steps.to_string(),
        r.searches.to_string(),
        r.impatient.to_string(),
        format!("{:.6}", r.search_seconds),
        format!("{:.6}", r.cpu_seconds),
    ]
}

fn header() -> String {
    COLUMNS.join(",")
}

/// Rows of a CSV written by this command, by key; `Ok(None)` when there is no file.
fn read_rows(path: &Path) -> Result<Option<Rows>, Failure> {
    let Ok(text) = std::fs::read_to_string(path) else { return Ok(None) };
    let mut lines = text.lines();
    if lines.next() != Some(header().as_str()) {
        return Err(Failure::Usage(
            format!(
                "{}: the first line is not this version's header ({}): run again with --fresh",
                path.display(),
                header()
            ),
            "experiment",
        ));
    }
    let mut out = Rows::new();
    for line in lines {
        let cells: Vec<String> = line.split(',').map(str::to_string).collect();
        // A line cut short by an interrupted run is dropped (and run again).
        if cells.len() == COLUMNS.len() {
            out.insert(cells[0].clone(), cells);
        }
    }
    Ok(Some(out))
}

/// Run the jobs not yet in `csv` on `threads` threads, appending rows as they finish.
fn run_all(jobs: Vec<Job>, csv: &Path, threads: usize, fresh: bool) -> Result<Rows, Failure> {
    let io = |e: std::io::Error| Failure::Usage(format!("cannot write {}: {e}", csv.display()), "experiment");
    if fresh {
        let _ = std::fs::remove_file(csv);
    }
    let mut rows = read_rows(csv)?.unwrap_or_default();
    let todo: Vec<Job> = jobs.iter().filter(|j| !rows.contains_key(&j.key())).cloned().collect();
    let all: std::collections::BTreeSet<String> = jobs.iter().map(Job::key).collect();
    if rows.is_empty() {
        std::fs::write(csv, format!("{}\n", header())).map_err(io)?;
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
                    writeln!(file, "{}", row.join(",")).map_err(io)?;
                    if done % 25 == 0 || done + 1 == total {
                        eprintln!("[{}/{total}] {} → {}", done + 1, row[0], row[col("outcome")]);
                    }
                    rows.insert(row[0].clone(), row);
                }
                Err(e) => eprintln!("skipped: {e}"),
            }
        }
        Ok(())
    })?;
    rows.retain(|k, _| all.contains(k));
    Ok(rows)
}

/// `--shard K/N`: the K-th (1-based) of N parts, as (K − 1, N).
fn parse_shard(value: Option<&str>) -> Result<Option<(usize, usize)>, Failure> {
    let Some(v) = value else { return Ok(None) };
    let bad = || {
        Failure::Usage(
            format!("--shard takes K/N with whole numbers 1 <= K <= N <= 10000 (e.g. --shard 2/8), not {v:?}"),
            "experiment",
        )
    };
    let (k, n) = v.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if k == 0 || n == 0 || k > n || n > 10_000 {
        return Err(bad());
    }
    Ok(Some((k - 1, n)))
}

/// Every N-th job from the K-th: the parts together are the grid, each job in one part.
fn shard(jobs: Vec<Job>, part: Option<(usize, usize)>) -> Vec<Job> {
    match part {
        None => jobs,
        Some((k, n)) => jobs.into_iter().enumerate().filter(|(i, _)| i % n == k).map(|(_, j)| j).collect(),
    }
}

/// Counts of success, failure (and believed failure), hang.
#[derive(Default, Clone, Copy)]
struct Tally {
    s: u32,
    f: u32,
    fb: u32,
    h: u32,
    impatient_runs: u32,
    searches: u64,
    seconds: f64,
    cpu: f64,
}

impl Tally {
    fn add(&mut self, r: &Row) {
        match r[col("outcome")].as_str() {
            "success" => self.s += 1,
            "failure" => self.f += 1,
            _ => self.h += 1,
        }
        if r[col("all_believe_failure")] == "true" {
            self.fb += 1;
        }
        if r[col("impatient")].parse::<u32>().unwrap_or(0) > 0 {
            self.impatient_runs += 1;
        }
        self.searches += r[col("searches")].parse::<u64>().unwrap_or(0);
        self.seconds += r[col("search_seconds")].parse::<f64>().unwrap_or(0.0);
        self.cpu += r[col("cpu_seconds")].parse::<f64>().unwrap_or(0.0);
    }
    fn plus(mut self, o: Tally) -> Tally {
        self.s += o.s;
        self.f += o.f;
        self.fb += o.fb;
        self.h += o.h;
        self.impatient_runs += o.impatient_runs;
        self.searches += o.searches;
        self.seconds += o.seconds;
        self.cpu += o.cpu;
        self
    }
    fn n(&self) -> u32 {
        self.s + self.f + self.h
    }
    fn rate(&self, x: u32) -> f64 {
        if self.n() == 0 {
            0.0
        } else {
            f64::from(x) / f64::from(self.n())
        }
    }
    /// A rate as a point with its Wilson interval.
    fn point(&self, x: f64, k: u32) -> Point {
        Point { x, y: self.rate(k), interval: (self.n() > 0).then(|| plots::wilson(k, self.n())) }
    }
    /// Wall time of the searches per callback that searched, in ms.
    fn ms_per_callback(&self) -> f64 {
        if self.searches == 0 {
            0.0
        } else {
            1000.0 * self.seconds / self.searches as f64
        }
    }
    /// CPU time of the runs per callback that searched, in ms (the runs'
    /// other work — set-up, observing — is small and counted in).
    fn cpu_ms_per_callback(&self) -> f64 {
        if self.searches == 0 {
            0.0
        } else {
            1000.0 * self.cpu / self.searches as f64
        }
    }
    fn sfh(&self) -> String {
        format!("{}/{}/{}", self.s, self.f, self.h)
    }
}

/// Budget labels in order: iteration budgets ascending, then timeouts ascending.
fn budget_order(labels: impl Iterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = labels.collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let key = |l: &String| {
        let (n, timed) = match l.strip_suffix("ms") {
            Some(n) => (n, true),
            None => (l.strip_suffix("it").unwrap_or(l), false),
        };
        (timed, n.parse::<u64>().unwrap_or(0))
    };
    v.sort_by_key(key);
    v
}

fn distinct<T: Ord + Clone>(xs: impl Iterator<Item = T>) -> Vec<T> {
    xs.collect::<std::collections::BTreeSet<_>>().into_iter().collect()
}

fn num(r: &Row, c: &str) -> u32 {
    r[col(c)].parse().unwrap_or(0)
}

/// An outcome's name, its line's stroke, and its count in a tally.
type Rate = (&'static str, Stroke, fn(&Tally) -> u32);

/// One team's success and failure lines (and hang, with `hang`) over the
/// budgets of a panel, one tally per budget.
fn rate_lines(team: &str, colour: usize, tallies: &[Tally], hang: bool) -> Vec<Line> {
    let rates: [Rate; 3] =
        [("success", Stroke::Solid, |t| t.s), ("failure", Stroke::Dashed, |t| t.f), ("hang", Stroke::Dotted, |t| t.h)];
    let kinds = if hang { &rates[..] } else { &rates[..2] };
    kinds
        .iter()
        .map(|&(what, stroke, k)| Line {
            name: format!("{team} {what}"),
            colour,
            stroke,
            points: tallies.iter().enumerate().map(|(x, t)| t.point(x as f64, k(t))).collect(),
        })
        .collect()
}

fn plot_err(e: String) -> Failure {
    Failure::Usage(e, "experiment")
}

fn success_report(rows: &Rows, out: &Path) -> Result<String, Failure> {
    let mut text = String::new();
    // Hand-crafted: per case and team.
    let mut per_case: BTreeMap<(String, String), Tally> = BTreeMap::new();
    for r in rows.values().filter(|r| r[col("condition")] == "handcrafted") {
        per_case.entry((r[col("case")].clone(), r[col("team")].clone())).or_default().add(r);
    }
    let order = distinct(per_case.keys().map(|k| k.0.clone()));
    if !order.is_empty() {
        let _ = writeln!(
            text,
            "## Hand-crafted cases (runs per case and team; S success, F failure (FB believed by all), H hang)\n"
        );
        let _ = writeln!(text, "| case | EPike S | F (FB) | H | Pike S | F (FB) | H |\n|---|---|---|---|---|---|---|");
        let mut totals = [Tally::default(); 2];
        let get =
            |case: &String, team: &str| per_case.get(&(case.clone(), team.to_string())).copied().unwrap_or_default();
        for case in &order {
            let (e, p) = (get(case, "EPike"), get(case, "Pike"));
            totals = [totals[0].plus(e), totals[1].plus(p)];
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
                        let t = get(case, team);
                        (team.to_string(), t.rate(t.s), t.rate(t.f), t.rate(t.h))
                    })
                    .collect(),
            })
            .collect();
        plots::draw_bars(&out.join("success_handcrafted.svg"), "Hand-crafted cases: EPike vs Pike teams", &bars)
            .map_err(plot_err)?;
    }

    // Random: per V, budget and team; and per Diff at the largest iteration budget.
    let random: Vec<&Row> = rows.values().filter(|r| r[col("condition")].starts_with("random ")).collect();
    if random.is_empty() {
        return Ok(text);
    }
    let labels = budget_order(random.iter().map(|r| r[col("budget")].clone()));
    let largest_it = labels.iter().rfind(|l| l.ends_with("it")).cloned().unwrap_or_default();
    let mut per: BTreeMap<(u32, String, String), Tally> = BTreeMap::new();
    let mut per_diff: BTreeMap<(u32, String), Tally> = BTreeMap::new();
    for r in &random {
        per.entry((num(r, "variables"), r[col("budget")].clone(), r[col("team")].clone())).or_default().add(r);
        if r[col("budget")] == largest_it {
            per_diff.entry((num(r, "diff"), r[col("team")].clone())).or_default().add(r);
        }
    }
    let vs = distinct(per.keys().map(|k| k.0));
    let _ = writeln!(text, "## Random tasks: success / failure rate by V and budget\n");
    let _ = writeln!(
        text,
        "| V | budget | EPike success | EPike failure | Pike success | Pike failure | runs |\n|---|---|---|---|---|---|---|"
    );
    let mut panels = Vec::new();
    for &v in &vs {
        let t = |b: &String, team: &str| per.get(&(v, b.clone(), team.to_string())).copied().unwrap_or_default();
        let mut lines = Vec::new();
        for (i, team) in ["EPike", "Pike"].iter().enumerate() {
            let tallies: Vec<Tally> = labels.iter().map(|b| t(b, team)).collect();
            lines.extend(rate_lines(team, i, &tallies, false));
        }
        for b in &labels {
            let (e, p) = (t(b, "EPike"), t(b, "Pike"));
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
            y_name: "rate (95% Wilson interval)".into(),
            x_labels: labels.clone(),
            y_max: 1.0,
            lines,
        });
    }
    let _ = writeln!(text, "\n## Random tasks at the largest iteration budget ({largest_it}), by Diff\n");
    let _ = writeln!(text, "| Diff | EPike S/F/H | Pike S/F/H |\n|---|---|---|");
    for d in distinct(per_diff.keys().map(|k| k.0)) {
        let g = |team: &str| per_diff.get(&(d, team.to_string())).copied().unwrap_or_default();
        let _ = writeln!(text, "| {d} | {} | {} |", g("EPike").sfh(), g("Pike").sfh());
    }
    plots::draw(&out.join("success_random.svg"), &panels, panels.len(), "").map_err(plot_err)?;
    Ok(text)
}

/// The `q`-quantile (0 ≤ q ≤ 1) of ascending `sorted` values, interpolated
/// linearly between the two nearest ranks (`q·(n − 1)`, R's default "type 7");
/// 0 for no values.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let Some(last) = sorted.len().checked_sub(1) else { return 0.0 };
    let at = q.clamp(0.0, 1.0) * last as f64;
    let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo as f64)
}

/// Median and interquartile range (25th, 75th percentile) of `values`.
fn median_iqr(values: &[f64]) -> (f64, (f64, f64)) {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    (quantile(&v, 0.5), (quantile(&v, 0.25), quantile(&v, 0.75)))
}

/// What the runtime plot's points and error bars are (its caption and the table's heading).
const RUNTIME_CAPTION: &str = "Points: median over the runs of a run's CPU ms per callback that searched; \
                               bars: interquartile range (25th to 75th percentile) of the runs";

fn runtime_report(rows: &Rows, out: &Path) -> Result<String, Failure> {
    let mut text = String::from(
        "## Time per callback (500 iterations): CPU ms of the run's thread per callback that searched, \
         and in brackets the searches' wall ms (which the machine's load inflates)\n\n",
    );
    let mut per: BTreeMap<(String, u32, String), Tally> = BTreeMap::new();
    // Per condition and team: each run's CPU ms per callback that searched
    // (runs that never searched have no time per callback and are left out).
    let mut per_run: BTreeMap<(String, u32, String), Vec<f64>> = BTreeMap::new();
    for r in rows.values() {
        let Some((param, value)) = r[col("condition")].strip_prefix("runtime ").and_then(|c| c.split_once('=')) else {
            continue;
        };
        let key = (param.to_string(), value.parse().unwrap_or(0), r[col("team")].clone());
        let mut one = Tally::default();
        one.add(r);
        if one.searches > 0 {
            per_run.entry(key.clone()).or_default().push(one.cpu_ms_per_callback());
        }
        per.entry(key).or_default().add(r);
    }
    let spread = |key: &(String, u32, String)| per_run.get(key).map(|v| median_iqr(v));
    let params = [("diff", "Diff"), ("variables", "V"), ("orderings", "O"), ("constraints", "C")];
    let mut panels = Vec::new();
    let mut spreads = String::new();
    for (param, title) in params {
        let values = distinct(per.keys().filter(|k| k.0 == param).map(|k| k.1));
        if values.is_empty() {
            continue;
        }
        let _ = writeln!(text, "| {title} | EPike CPU ms (wall) | Pike CPU ms (wall) |\n|---|---|---|");
        let mut lines = Vec::new();
        let mut y_max: f64 = 0.1;
        for (i, team) in ["EPike", "Pike"].iter().enumerate() {
            let points: Vec<Point> = values
                .iter()
                .enumerate()
                .filter_map(|(x, v)| {
                    let (median, iqr) = spread(&(param.to_string(), *v, team.to_string()))?;
                    Some(Point { x: x as f64, y: median, interval: Some(iqr) })
                })
                .collect();
            y_max = points.iter().fold(y_max, |m, p| m.max(p.interval.map_or(p.y, |i| i.1) * 1.15));
            lines.push(Line { name: team.to_string(), colour: i, stroke: Stroke::Solid, points });
        }
        for v in &values {
            let key = |team: &str| (param.to_string(), *v, team.to_string());
            let t = |team: &str| per.get(&key(team)).copied().unwrap_or_default();
            let (e, p) = (t("EPike"), t("Pike"));
            let _ = writeln!(
                text,
                "| {v} | {:.2} ({:.2}) | {:.2} ({:.2}) |",
                e.cpu_ms_per_callback(),
                e.ms_per_callback(),
                p.cpu_ms_per_callback(),
                p.ms_per_callback()
            );
            let run = |team: &str| {
                spread(&key(team)).map_or("—".to_string(), |(m, (lo, hi))| format!("{m:.2} [{lo:.2}–{hi:.2}]"))
            };
            let n = |team: &str| per_run.get(&key(team)).map_or(0, Vec::len);
            let _ = writeln!(
                spreads,
                "| {title} = {v} | {} | {} | {} |",
                run("EPike"),
                run("Pike"),
                n("EPike").max(n("Pike"))
            );
        }
        text.push('\n');
        panels.push(Panel {
            title: format!("Runtime vs {title}"),
            x_name: title.to_string(),
            y_name: "CPU ms per callback (median, IQR)".into(),
            x_labels: values.iter().map(u32::to_string).collect(),
            y_max,
            lines,
        });
    }
    if !spreads.is_empty() {
        let _ = writeln!(
            text,
            "The plot's points and error bars: per run, its CPU ms per callback that searched; the median \
             over the runs and, in brackets, their interquartile range (25th–75th percentile).\n\n\
             | condition | EPike median [IQR] | Pike median [IQR] | runs |\n|---|---|---|---|\n{spreads}"
        );
    }
    plots::draw(&out.join("runtime.svg"), &panels, panels.len(), RUNTIME_CAPTION).map_err(plot_err)?;
    Ok(text)
}

/// A reading of the grid: who knows, and the patience ("" for none).
type Reading = (String, String);

fn reading_words((knower, patience): &Reading) -> String {
    let p = if patience.is_empty() { "no patience".to_string() } else { format!("patience {patience}") };
    format!("knower {knower}, {p}")
}

fn reading_file((knower, patience): &Reading) -> String {
    let p = if patience.is_empty() { String::new() } else { format!("_patience{patience}") };
    format!("grid_{knower}{p}.svg")
}

fn grid_report(rows: &Rows, out: &Path) -> Result<String, Failure> {
    let grid: Vec<&Row> = rows.values().filter(|r| r[col("condition")].starts_with("grid ")).collect();
    let readings: Vec<Reading> = distinct(grid.iter().map(|r| (r[col("knower")].clone(), r[col("patience")].clone())));
    let labels = budget_order(grid.iter().map(|r| r[col("budget")].clone()));
    let largest_it = labels.iter().rfind(|l| l.ends_with("it")).cloned().unwrap_or_default();
    let mut text = String::from("## The budget grid (domain 3, O = 2(V−1), C = V)\n\n");
    // Summary: every reading over the whole grid, and at the largest iteration budget.
    let mut total: BTreeMap<(Reading, String), Tally> = BTreeMap::new();
    let mut at_largest: BTreeMap<(Reading, String), Tally> = BTreeMap::new();
    for r in &grid {
        let key = ((r[col("knower")].clone(), r[col("patience")].clone()), r[col("team")].clone());
        total.entry(key.clone()).or_default().add(r);
        if r[col("budget")] == largest_it {
            at_largest.entry(key).or_default().add(r);
        }
    }
    let _ = writeln!(
        text,
        "Runs S/F/H (success/failure/hang) per team; runs with a decision taken out of patience in brackets.\n"
    );
    let _ = writeln!(
        text,
        "| reading | EPike, all budgets | Pike, all budgets | EPike at {largest_it} | Pike at {largest_it} |\n|---|---|---|---|---|"
    );
    for rd in &readings {
        let g = |m: &BTreeMap<(Reading, String), Tally>, team: &str| {
            let t = m.get(&(rd.clone(), team.to_string())).copied().unwrap_or_default();
            if rd.1.is_empty() {
                t.sfh()
            } else {
                format!("{} [{}]", t.sfh(), t.impatient_runs)
            }
        };
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} | {} |",
            reading_words(rd),
            g(&total, "EPike"),
            g(&total, "Pike"),
            g(&at_largest, "EPike"),
            g(&at_largest, "Pike")
        );
    }
    text.push('\n');
    for rd in &readings {
        let mine: Vec<&&Row> = grid.iter().filter(|r| r[col("knower")] == rd.0 && r[col("patience")] == rd.1).collect();
        let mut per: BTreeMap<(u32, String, String), Tally> = BTreeMap::new();
        let mut per_diff: BTreeMap<(u32, u32, String), Tally> = BTreeMap::new();
        for r in &mine {
            per.entry((num(r, "variables"), r[col("budget")].clone(), r[col("team")].clone())).or_default().add(r);
            if r[col("budget")] == largest_it {
                per_diff.entry((num(r, "variables"), num(r, "diff"), r[col("team")].clone())).or_default().add(r);
            }
        }
        let vs = distinct(per.keys().map(|k| k.0));
        let _ = writeln!(text, "### {}\n", upper(&reading_words(rd)));
        let _ = writeln!(
            text,
            "Rates of success / failure / hang; runs per cell and team in the last column; plot: {}.\n",
            reading_file(rd)
        );
        let _ = writeln!(text, "| V | budget | EPike S / F / H | Pike S / F / H | runs |\n|---|---|---|---|---|");
        let mut panels = Vec::new();
        let timed: Vec<&String> = labels.iter().filter(|l| l.ends_with("ms")).collect();
        let counted: Vec<&String> = labels.iter().filter(|l| l.ends_with("it")).collect();
        for group in [&counted, &timed] {
            if group.is_empty() {
                continue;
            }
            for &v in &vs {
                let t =
                    |b: &String, team: &str| per.get(&(v, b.clone(), team.to_string())).copied().unwrap_or_default();
                let mut lines = Vec::new();
                for (i, team) in ["EPike", "Pike"].iter().enumerate() {
                    let tallies: Vec<Tally> = group.iter().map(|b| t(b, team)).collect();
                    lines.extend(rate_lines(team, i, &tallies, true));
                }
                let timed_group = group.first().is_some_and(|l| l.ends_with("ms"));
                panels.push(Panel {
                    title: format!("V = {v}"),
                    x_name: if timed_group {
                        "timeout per decision (≤ 1000 iterations)"
                    } else {
                        "iterations per decision"
                    }
                    .into(),
                    y_name: "rate (95% Wilson interval)".into(),
                    x_labels: group.iter().map(|l| l.to_string()).collect(),
                    y_max: 1.0,
                    lines,
                });
            }
        }
        for &v in &vs {
            for b in &labels {
                let t = |team: &str| per.get(&(v, b.clone(), team.to_string())).copied().unwrap_or_default();
                let (e, p) = (t("EPike"), t("Pike"));
                if e.n() + p.n() == 0 {
                    continue;
                }
                let _ = writeln!(
                    text,
                    "| {v} | {b} | {:.2} / {:.2} / {:.2} | {:.2} / {:.2} / {:.2} | {} |",
                    e.rate(e.s),
                    e.rate(e.f),
                    e.rate(e.h),
                    p.rate(p.s),
                    p.rate(p.f),
                    p.rate(p.h),
                    e.n().max(p.n())
                );
            }
        }
        let _ = writeln!(text, "\nAt {largest_it}, by V and Diff (runs S/F/H):\n");
        let diffs = distinct(per_diff.keys().map(|k| k.1));
        let head: Vec<String> = diffs.iter().map(|d| format!("Diff {d} EPike | Diff {d} Pike")).collect();
        let _ = writeln!(text, "| V | {} |\n|---|{}", head.join(" | "), "---|".repeat(2 * diffs.len()));
        for &v in &distinct(per_diff.keys().map(|k| k.0)) {
            let cells: Vec<String> = diffs
                .iter()
                .map(|&d| {
                    let g = |team: &str| per_diff.get(&(v, d, team.to_string())).copied().unwrap_or_default().sfh();
                    format!("{} | {}", g("EPike"), g("Pike"))
                })
                .collect();
            let _ = writeln!(text, "| {v} | {} |", cells.join(" | "));
        }
        text.push('\n');
        plots::draw(&out.join(reading_file(rd)), &panels, vs.len().max(1), "").map_err(plot_err)?;
    }
    Ok(text)
}

fn upper(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().collect::<String>() + c.as_str())
}

/// The report of one experiment's rows: tables (also written to DIR/NAME.md) and plots.
fn report(kind: &str, rows: &Rows, out: &Path) -> Result<String, Failure> {
    let text = match kind {
        "success" => success_report(rows, out)?,
        "runtime" => runtime_report(rows, out)?,
        _ => grid_report(rows, out)?,
    };
    let md = out.join(format!("{kind}.md"));
    std::fs::write(&md, &text)
        .map_err(|e| Failure::Usage(format!("cannot write {}: {e}", md.display()), "experiment"))?;
    Ok(text)
}

/// `epike experiment merge DIR... [--out DIR]`.
fn merge(dirs: &[String], out: &Path) -> Result<String, Failure> {
    if dirs.is_empty() {
        return Err(Failure::Usage("merge needs at least one folder with CSVs of this command".into(), "experiment"));
    }
    let mut text = String::new();
    let mut found = false;
    for kind in KINDS {
        let mut rows = Rows::new();
        let mut from = 0;
        for d in dirs {
            let path = Path::new(d).join(format!("{kind}.csv"));
            let Some(part) = read_rows(&path)? else { continue };
            from += 1;
            for (k, r) in part {
                if let Some(old) = rows.get(&k) {
                    if old[col("outcome")] != r[col("outcome")] {
                        eprintln!("merge: {k} is in two folders with different outcomes; keeping the first");
                    }
                    continue;
                }
                rows.insert(k, r);
            }
        }
        if from == 0 {
            continue;
        }
        found = true;
        let csv = out.join(format!("{kind}.csv"));
        let mut body = header();
        body.push('\n');
        for r in rows.values() {
            body.push_str(&r.join(","));
            body.push('\n');
        }
        std::fs::write(&csv, body)
            .map_err(|e| Failure::Usage(format!("cannot write {}: {e}", csv.display()), "experiment"))?;
        eprintln!("{kind}: {} runs from {from} folder(s)", rows.len());
        text.push_str(&report(kind, &rows, out)?);
    }
    if !found {
        return Err(Failure::Usage(
            format!("merge: none of {} holds success.csv, runtime.csv or grid.csv", dirs.join(", ")),
            "experiment",
        ));
    }
    Ok(text)
}

/// `epike experiment …`.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(
        Args::parse(
            args,
            &["--quick", "--smoke", "--fresh"],
            &["--out", "--threads", "--index", "--patience", "--shard", "--knower"],
        ),
        "experiment",
    )?;
    if a.help || a.positional.is_empty() {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let bad = |m: String| Failure::Usage(m, "experiment");
    let which = a.positional[0].as_str();
    if !matches!(which, "success" | "runtime" | "grid" | "merge") {
        return Err(bad(format!("unknown experiment {which:?} (success, runtime, grid or merge)")));
    }
    if which != "merge" && a.positional.len() > 1 {
        return Err(bad(format!("{which} takes no folder or file arguments (got {:?})", a.positional[1])));
    }
    let (quick, smoke) = (a.flag("--quick"), a.flag("--smoke"));
    if smoke && which != "grid" {
        return Err(bad("--smoke is for the grid experiment only".into()));
    }
    if quick && smoke {
        return Err(bad("give --quick or --smoke, not both".into()));
    }
    if which != "grid" && a.value("--knower").is_some() {
        return Err(bad("--knower is for the grid experiment only".into()));
    }
    let default_out = match which {
        "merge" => "target/experiments-merged",
        _ if quick || smoke => "target/experiments-quick",
        _ => "target/experiments",
    };
    let out = PathBuf::from(a.value("--out").unwrap_or(default_out));
    std::fs::create_dir_all(&out).map_err(|e| bad(format!("cannot create {}: {e}", out.display())))?;
    let start = (env.now)();
    let cpu_start = jobs::process_cpu();
    if which == "merge" {
        for flag in ["--quick", "--fresh"] {
            if a.flag(flag) {
                return Err(bad(format!("merge takes only folders and --out, not {flag}")));
            }
        }
        for flag in ["--threads", "--patience", "--shard", "--index"] {
            if a.value(flag).is_some() {
                return Err(bad(format!("merge takes only folders and --out, not {flag}")));
            }
        }
        let text = merge(&a.positional[1..], &out)?;
        return Ok(Outcome::ok(format!("{text}\nFiles: {}/*.csv, *.md, *.svg\n", out.display())));
    }
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get()) as u64;
    let threads = a.number("--threads", cores, 1, 256).map_err(bad)? as usize;
    let patience = match a.value("--patience") {
        None => None,
        Some(_) => Some(a.number("--patience", 1, 1, u64::from(MAX_PATIENCE)).map_err(bad)? as u32),
    };
    let part = parse_shard(a.value("--shard"))?;
    let jobs = match which {
        "success" => success_jobs(&index_path(&a), quick, patience)?,
        "runtime" => runtime_jobs(quick, patience),
        _ => {
            let mut knowers = Vec::new();
            for k in a.value("--knower").unwrap_or("random").split(',') {
                let k = Knower::parse(k.trim()).ok_or_else(|| {
                    bad(format!("--knower takes random, ego or other (comma-separated), not {:?}", k.trim()))
                })?;
                if !knowers.contains(&k) {
                    knowers.push(k);
                }
            }
            let size = if smoke {
                Size::Smoke
            } else if quick {
                Size::Quick
            } else {
                Size::Full
            };
            grid_jobs(size, &knowers, patience)
        }
    };
    let jobs = shard(jobs, part);
    let rows = run_all(jobs, &out.join(format!("{which}.csv")), threads, a.flag("--fresh"))?;
    let report = report(which, &rows, &out)?;
    let elapsed = (env.now)() - start;
    let shard_words = part.map_or(String::new(), |(k, n)| format!(", part {} of {n}", k + 1));
    Ok(Outcome::ok(format!(
        "{report}\nFiles: {dir}/{which}.csv, {which}.md and the plots in {dir}\nwall time {:.1} s, CPU time {:.1} s, on {} ({threads} threads{shard_words})\n",
        elapsed.as_secs_f64(),
        jobs::process_cpu() - cpu_start,
        (env.machine)(),
        dir = out.display(),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_ranks() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert!((quantile(&v, 0.5) - 2.5).abs() < 1e-12);
        assert!((quantile(&v, 0.25) - 1.75).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.75), 7.0);
        assert_eq!(quantile(&[], 0.5), 0.0);
        // Unsorted input is sorted first.
        assert_eq!(median_iqr(&[3.0, 1.0, 2.0]), (2.0, (1.5, 2.5)));
    }

    /// A runtime row: `searches` callbacks that searched in `cpu` seconds.
    fn runtime_row(seed: u32, team: &str, searches: u32, cpu: f64) -> Row {
        let mut r: Row = COLUMNS.iter().map(|_| String::new()).collect();
        r[col("key")] = format!("runtime diff=1 {team} {seed}");
        r[col("condition")] = "runtime diff=1".into();
        r[col("team")] = team.into();
        r[col("outcome")] = "success".into();
        r[col("all_believe_failure")] = "false".into();
        r[col("impatient")] = "0".into();
        r[col("searches")] = searches.to_string();
        r[col("search_seconds")] = format!("{cpu:.6}");
        r[col("cpu_seconds")] = format!("{cpu:.6}");
        r
    }

    #[test]
    fn runtime_report_plots_medians_with_interquartile_bars() {
        // EPike: runs at 1, 2, 3 and 12 ms per callback, and one that never
        // searched (no time per callback: left out of the spread, its CPU
        // time counted in the pooled figure: 48 ms / 8 callbacks = 6.00 ms).
        let epike = [(2, 0.002), (1, 0.002), (2, 0.006), (3, 0.036), (0, 0.002)];
        let mut rows = Rows::new();
        for (seed, (searches, cpu)) in epike.into_iter().enumerate() {
            let r = runtime_row(seed as u32, "EPike", searches, cpu);
            rows.insert(r[0].clone(), r);
        }
        let r = runtime_row(0, "Pike", 4, 0.004);
        rows.insert(r[0].clone(), r);
        let out = std::env::temp_dir().join(format!("epike-runtime-report-{}", std::process::id()));
        std::fs::create_dir_all(&out).unwrap();
        let Ok(text) = runtime_report(&rows, &out) else { panic!("runtime_report failed") };
        // Pooled mean, then median [25th–75th]: sorted 1, 2, 3, 12 → 2.5 [1.75–5.25].
        assert!(text.contains("| 1 | 6.00 (6.00) | 1.00 (1.00) |"), "{text}");
        assert!(text.contains("| Diff = 1 | 2.50 [1.75–5.25] | 1.00 [1.00–1.00] | 4 |"), "{text}");
        let svg = std::fs::read_to_string(out.join("runtime.svg")).unwrap();
        std::fs::remove_dir_all(&out).unwrap();
        assert!(svg.contains(RUNTIME_CAPTION.split(';').next().unwrap()), "the caption says what the points are");
        // One error bar per team (a path with the bar's whiskers), drawn in the team's colour.
        assert_eq!(svg.matches("stroke-opacity=\"0.55\"").count(), 2, "{svg}");
    }
}
