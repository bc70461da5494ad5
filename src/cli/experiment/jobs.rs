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
}

impl Job {
    /// The key identifying the job's row (for resuming).
    pub fn key(&self) -> String {
        format!("{}|{}|{:?}|{}|{}", self.condition, self.case_id(), self.team, self.seed, self.budget.label())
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
}

/// Run one job (its own case, reasoner and workspace), timing each callback.
pub fn run_job(job: &Job) -> Result<JobResult, String> {
    let case = match &job.source {
        CaseSource::Registry { id, text, .. } => load_case(text, id, id),
        CaseSource::Random(t) => t.load(),
    }
    .map_err(|e| e.report())?;
    let team = vec![job.team; case.language.agents().len()];
    let options = RunOptions { iterations: job.budget.iterations, seed: job.seed, ..Default::default() };
    let mut sim = Simulation::new(case, &team, options).map_err(|e| e.report())?;
    let timeout = job.budget.timeout_ms.map(Duration::from_millis);
    let mut started = Instant::now();
    let mut search_seconds = 0.0;
    let mut searches = 0;
    loop {
        let before = sim.record.decisions.len();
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
        let ran = sim.record.decisions[before..].iter().filter(|d| d.iterations > 0).count();
        if ran > 0 {
            searches += ran;
            search_seconds += elapsed;
        }
        if !more {
            break;
        }
    }
    let r = &sim.record;
    Ok(JobResult {
        outcome: r.outcome,
        all_believe_failure: r.all_believe_failure,
        steps: r.steps.len(),
        searches,
        search_seconds,
    })
}
