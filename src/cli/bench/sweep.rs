//! The sweep of `epike bench`: whole runs of an EPike team and of a Pike
//! team on every case over many seeds — the success / failure / hang table of
//! the paper's "Experiment Results", and how long it takes.

use crate::cli::{Env, Failure};
use epike::agents::{run_team, AgentKind, Outcome, RunOptions};
use epike::cases::Case;
use std::fmt::Write;

/// One team on one case over the seeds.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct TeamCell {
    /// Runs that succeeded.
    pub success: u64,
    /// Runs that failed.
    pub failure: u64,
    /// Failed runs after which every agent believed the task had failed.
    pub failure_all_believe: u64,
    /// Runs that hung (nobody acts, or the step cap).
    pub hang: u64,
    /// Runs that hit the step cap.
    pub step_cap: u64,
    /// Steps, summed.
    pub steps: u64,
    /// Decisions, summed.
    pub decisions: u64,
    /// Wall time, s (case loading included).
    pub seconds: f64,
}

/// One case.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepRow {
    /// The case.
    pub case: String,
    /// An all-EPike team.
    pub epike: TeamCell,
    /// An all-Pike team.
    pub pike: TeamCell,
}

/// The sweep.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepReport {
    /// Seeds per case and team (0 to seeds-1).
    pub seeds: u64,
    /// MCTS iterations per decision.
    pub iterations: u32,
    /// One row per case.
    pub rows: Vec<SweepRow>,
    /// Wall time of the whole sweep, s.
    pub seconds: f64,
}

/// Run the sweep.
pub fn bench_sweep(
    cases: &[String],
    load: &mut dyn FnMut(&str) -> Result<Case, Failure>,
    seeds: u64,
    iterations: u32,
    env: &Env<'_>,
) -> Result<SweepReport, Failure> {
    let start = (env.now)();
    let mut rows = Vec::new();
    for id in cases {
        let mut cells = [TeamCell::default(), TeamCell::default()];
        for (k, kind) in [AgentKind::Epike, AgentKind::Pike].into_iter().enumerate() {
            let cell = &mut cells[k];
            let t0 = (env.now)();
            for seed in 0..seeds {
                let case = load(id)?;
                let team = vec![kind; case.language.agents().len()];
                let r = run_team(case, &team, RunOptions { iterations, seed, ..RunOptions::default() })?;
                match r.outcome {
                    Outcome::Success => cell.success += 1,
                    Outcome::Failure => cell.failure += 1,
                    Outcome::Hang => cell.hang += 1,
                }
                cell.failure_all_believe += u64::from(r.all_believe_failure);
                cell.step_cap += u64::from(r.step_cap_hit);
                cell.steps += r.steps.len() as u64;
                cell.decisions += r.decisions.len() as u64;
            }
            cell.seconds = ((env.now)() - t0).as_secs_f64();
        }
        let [epike, pike] = cells;
        rows.push(SweepRow { case: id.clone(), epike, pike });
    }
    Ok(SweepReport { seeds, iterations, rows, seconds: ((env.now)() - start).as_secs_f64() })
}

fn cell_text(c: &TeamCell) -> String {
    format!("{:>3} {:>3} ({:>2}) {:>3}  {:>7.2}", c.success, c.failure, c.failure_all_believe, c.hang, c.seconds)
}

/// The sweep as a table.
pub fn sweep_text(r: &SweepReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Sweep: {} seeds × {} cases × 2 teams (all EPike, all Pike), {} iterations per decision",
        r.seeds,
        r.rows.len(),
        r.iterations
    );
    let width = r.rows.iter().map(|x| x.case.len()).max().unwrap_or(4).max(4);
    let _ = writeln!(out, "  {:width$}  {:^27}  {:^27}", "", "EPike team", "Pike team");
    let head = format!("{:>3} {:>3} {:>4} {:>3}  {:>7}", "S", "F", "(FB)", "H", "time s");
    let _ = writeln!(out, "  {:width$}  {head}  {head}", "case");
    let mut sums = [TeamCell::default(), TeamCell::default()];
    for x in &r.rows {
        let _ = writeln!(out, "  {:width$}  {}  {}", x.case, cell_text(&x.epike), cell_text(&x.pike));
        for (s, c) in sums.iter_mut().zip([&x.epike, &x.pike]) {
            s.success += c.success;
            s.failure += c.failure;
            s.failure_all_believe += c.failure_all_believe;
            s.hang += c.hang;
            s.seconds += c.seconds;
            s.step_cap += c.step_cap;
        }
    }
    let _ = writeln!(out, "  {:width$}  {}  {}", "total", cell_text(&sums[0]), cell_text(&sums[1]));
    let _ = writeln!(
        out,
        "  S success, F failure (FB: of which every agent believed it failed), H hang; step cap hit: EPike {}, Pike {}",
        sums[0].step_cap, sums[1].step_cap
    );
    let _ = writeln!(out, "  sweep wall time: {:.2} s", r.seconds);
    out
}
