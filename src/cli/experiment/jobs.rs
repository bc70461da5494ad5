//! The experiment grids (paper, "Experiment Results"; `docs/results.md`) as lists
//! of jobs, and one job run: a team on a case with a seed and a budget.

use epike::agents::{AgentKind, Outcome, RunOptions, Simulation};
use epike::cases::{load_case, RandomTask};
use std::time::{Duration, Instant};

/// Where a job's case comes from.
#[derive(Clone, Debug)]
pub enum CaseSource {
    /// A hand-crafted case: its id, family and file text.
    Registry { id: String, family: String, text: String },
    /// A random task.
    Random(RandomTask),
}

/// A search budget: iterations, and natively an optional wall-clock timeout per decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Iterations per decision (the cap when a timeout is given).
    pub iterations: u32,
    /// Timeout per decision in milliseconds.
    pub timeout_ms: Option<u64>,
}

impl Budget {
    /// `it1000` or `t50ms`.
    pub fn label(&self) -> String {
        match self.timeout_ms {
            Some(t) => format!("{t}ms"),
            None => format!("{}it", self.iterations),
        }
    }
}

/// One run to make.
#[derive(Clone, Debug)]
pub struct Job {
    /// The condition this run belongs to (a resume unit), e.g. `random v5 diff2 50ms`.
    pub condition: String,
    /// The case.
    pub source: CaseSource,
    /// The team kind (every agent runs it).
    pub team: AgentKind,
    /// Run seed.
    pub seed: u64,
    /// Budget.
    pub budget: Budget,
    /// Patience (`RunOptions::patience`), if any.
    pub patience: Option<u32>,
}

impl Job {
    /// The key identifying the job's row (for resuming). Its team part is the
    /// kind's `Debug` form (`Epike`, `Pike`), kept so that existing CSVs resume.
    pub fn key(&self) -> String {
        let patience = self.patience.map_or(String::new(), |p| format!("|patience{p}"));
        format!("{}|{}|{:?}|{}|{}{patience}", self.condition, self.case_id(), self.team, self.seed, self.budget.label())
    }

    /// The case id.
    pub fn case_id(&self) -> String {
        match &self.source {
            CaseSource::Registry { id, .. } => id.clone(),
            CaseSource::Random(t) => t.id(),
        }
    }
}

/// What one run gave.
#[derive(Clone, Debug)]
pub struct JobResult {
    /// Outcome.
    pub outcome: Outcome,
    /// On failure, did every agent believe it?
    pub all_believe_failure: bool,
    /// Steps taken.
    pub steps: usize,
    /// Callbacks that ran a search.
    pub searches: usize,
    /// Wall time of those callbacks, in seconds.
    pub search_seconds: f64,
    /// CPU time of the whole run on its thread, in seconds (0 where unknown).
    pub cpu_seconds: f64,
    /// Decisions taken out of patience.
    pub impatient: usize,
}

/// CPU time of the calling thread.
fn thread_cpu() -> f64 {
    #[cfg(unix)]
    {
        let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: clock_gettime writes one timespec into the valid pointer it is given.
        if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0 {
            return t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9;
        }
    }
    0.0
}

/// CPU time of the whole process (user and system), in seconds (0 where unknown).
pub fn process_cpu() -> f64 {
    #[cfg(unix)]
    {
        let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: as above.
        if unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) } == 0 {
            return t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9;
        }
    }
    0.0
}

/// Run one job (its own case, reasoner and workspace), timing each callback.
pub fn run_job(job: &Job) -> Result<JobResult, String> {
    let cpu0 = thread_cpu();
    let case = match &job.source {
        CaseSource::Registry { id, text, .. } => load_case(text, id, id),
        CaseSource::Random(t) => t.load(),
    }
    .map_err(|e| e.report())?;
    let team = vec![job.team; case.language.agents().len()];
    let options =
        RunOptions { iterations: job.budget.iterations, seed: job.seed, patience: job.patience, ..Default::default() };
    let mut sim = Simulation::new(case, &team, options).map_err(|e| e.report())?;
    let timeout = job.budget.timeout_ms.map(Duration::from_millis);
    let mut started = Instant::now();
    let mut search_seconds = 0.0;
    let mut searches = 0;
    loop {
        let before = sim.record().decisions.len();
        let t = Instant::now();
        let more = {
            let mut stop = |i: u32| {
                if i == 0 {
                    started = Instant::now();
                    return false;
                }
                timeout.is_some_and(|d| started.elapsed() >= d)
            };
            sim.step(&mut stop).map_err(|e| e.report())?
        };
        let elapsed = t.elapsed().as_secs_f64();
        let ran = sim.record().decisions[before..].iter().filter(|d| d.iterations > 0).count();
        if ran > 0 {
            searches += ran;
            search_seconds += elapsed;
        }
        if !more {
            break;
        }
    }
    let r = sim.record();
    Ok(JobResult {
        outcome: r.outcome,
        all_believe_failure: r.all_believe_failure,
        steps: r.steps.len(),
        searches,
        search_seconds,
        cpu_seconds: thread_cpu() - cpu0,
        impatient: r.decisions.iter().filter(|d| d.impatient).count(),
    })
}
