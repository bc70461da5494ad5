//! `epike run CASE --team epike,epike --iterations N --seed S`: run a team
//! of EPike and Pike agents on a case (the team simulator) and print the
//! transcript and the outcome, or the whole run record as JSON.

use super::args::Args;
use super::source::{index_path, load_case_arg};
use super::{usage, Env, Failure, Outcome, EXIT_FALSE, EXIT_OK};
use epike::agents::{
    AgentKind, KeptTrees, Outcome as RunOutcome, RunOptions, RunRecord, RunSession, MAX_PATIENCE, MAX_STEPS,
};
use epike::cases::Case;
use epike::search::{StopReason, DEFAULT_ITERATIONS, MAX_ITERATIONS};
use std::fmt::Write;
use std::time::Duration;

const HELP: &str = "\
epike run — run a team on a case

Usage: epike run CASE [--team KINDS] [--iterations N] [--seed S] [--max-steps K]
                      [--timeout-ms T] [--patience N] [--json] [--index PATH]

Each agent of the case starts from its own state (M, cc_a(w*)); after every
action the ego is asked first, then the others; the run ends when nobody acts
or at the step cap. Prints the transcript — who did what, in the case's
words, with the beliefs that changed — the outcome (success, failure or
hang), and each decision's subroutine, choice and best-scored root actions.

  --team KINDS       one of epike or pike per agent of the case, in the case's
                     agent order, comma-separated (default: epike for everyone),
                     e.g. --team epike,pike
  --iterations N     MCTS iterations per decision, 1 to 1000000 (default 1000)
  --seed S           the seed, 0 to 2^64-1 (default 0); the same seed gives the
                     same run
  --max-steps K      the step cap, 1 to 1000 (default 40)
  --timeout-ms T     a wall-clock deadline per decision, 1 to 3600000 ms: a
                     search stops early when it is reached, within a few
                     milliseconds even inside a slow update (runs are then no
                     longer reproducible)
  --patience N       beyond the paper: when nobody acts, ask everyone again
                     (a new search each) instead of ending the run, and let an
                     agent that has waited N callbacks in a row while nobody
                     acted take its best non-wait action, 1 to 100 (default:
                     none, the paper's agents)
  --json             the full run record as JSON: the options, every step,
                     every decision with the root's actions, scores and visits,
                     the outcome and the transcript

Examples:
  epike run breakfast/case1 --team epike,epike --seed 1
  epike run breakfast/case3 --team pike,pike --json

Exit codes: 0 the run succeeded; 1 it ended in failure or a hang; 2 bad input.
";

/// Parse a team spec against a case: one kind per agent.
pub(super) fn parse_team(spec: Option<&str>, case: &Case, command: &'static str) -> Result<Vec<AgentKind>, Failure> {
    let agents = case.language.agents();
    let Some(spec) = spec else { return Ok(vec![AgentKind::Epike; agents.len()]) };
    let mut team = Vec::new();
    for part in spec.split(',') {
        match AgentKind::parse(part) {
            Some(AgentKind::Human) => {
                return Err(Failure::Usage(
                    format!("--team: {:?} plays through the web page; here an agent is epike or pike", part.trim()),
                    command,
                ))
            }
            Some(k) => team.push(k),
            None => {
                return Err(Failure::Usage(
                    format!("--team: {:?} is not an agent kind (use epike or pike)", part.trim()),
                    command,
                ))
            }
        }
    }
    if team.len() != agents.len() {
        let example = vec!["epike"; agents.len()].join(",");
        return Err(Failure::Usage(
            format!(
                "--team names {} agent{} but case {} has {} ({}): give one kind per agent, e.g. --team {example}",
                team.len(),
                if team.len() == 1 { "" } else { "s" },
                case.id,
                agents.len(),
                agents.join(", ")
            ),
            command,
        ));
    }
    Ok(team)
}

/// The options shared by `run` and `tree`.
pub(super) fn run_options(a: &Args, command: &'static str) -> Result<RunOptions, Failure> {
    let u = |m: String| Failure::Usage(m, command);
    let defaults = RunOptions::default();
    Ok(RunOptions {
        iterations: a.number("--iterations", DEFAULT_ITERATIONS as u64, 1, MAX_ITERATIONS as u64).map_err(u)? as u32,
        seed: a.number("--seed", defaults.seed, 0, u64::MAX).map_err(u)?,
        max_steps: a.number("--max-steps", defaults.max_steps as u64, 1, MAX_STEPS as u64).map_err(u)? as u32,
        keep_tree: KeptTrees::None,
        patience: match a.value("--patience") {
            None => None,
            Some(_) => Some(a.number("--patience", 1, 1, MAX_PATIENCE as u64).map_err(u)? as u32),
        },
    })
}

/// A `stop` closure for the searches: a per-decision wall-clock deadline, or never.
/// The search calls `stop(0)` as it begins, which starts the decision's clock.
pub(super) fn deadline<'a>(
    a: &Args,
    env: &Env<'a>,
    command: &'static str,
) -> Result<Box<dyn FnMut(u32) -> bool + 'a>, Failure> {
    let Some(_) = a.value("--timeout-ms") else { return Ok(Box::new(|_| false)) };
    let ms = a.number("--timeout-ms", 0, 1, 3_600_000).map_err(|m| Failure::Usage(m, command))?;
    let limit = Duration::from_millis(ms);
    let now = env.now;
    let mut started = now();
    Ok(Box::new(move |i| {
        if i == 0 {
            started = now();
            return false;
        }
        now().saturating_sub(started) >= limit
    }))
}

/// Why a search stopped, in words ([`StopReason::label`]).
pub(super) fn stop_words(r: StopReason) -> &'static str {
    r.label()
}

/// The transcript and a summary of the decisions, for people.
fn run_text(case_name: &str, record: &RunRecord, agents: &[String], names: &[String]) -> String {
    let mut out = String::new();
    let o = &record.options;
    let team: Vec<String> = record
        .team
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let kind = k.label();
            format!("{} ({}) {kind}", agents[i], names[i])
        })
        .collect();
    let _ = writeln!(out, "{case_name} ({})", record.case);
    let _ = writeln!(
        out,
        "Team: {} · {} iterations per decision · seed {} · step cap {}{}\n",
        team.join(", "),
        o.iterations,
        o.seed,
        o.max_steps,
        o.patience.map_or(String::new(), |p| format!(" · patience {p}"))
    );
    for line in &record.transcript {
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(
        out,
        "\nDecisions ({}; the best root actions as score/visits; --json for all):",
        record.decisions.len()
    );
    for d in &record.decisions {
        let what = d.subroutine.as_deref().unwrap_or("nothing to search");
        let choice = d.action.as_deref().unwrap_or("wait");
        let mut root = d.root.clone();
        root.sort_by(|x, y| y.score.total_cmp(&x.score).then(y.visits.cmp(&x.visits)));
        let best: Vec<String> =
            root.iter().take(3).map(|r| format!("{} {:.3}/{}", r.action, r.score, r.visits)).collect();
        let cut = match d.stop {
            Some(r @ (StopReason::Deadline | StopReason::NodeLimit | StopReason::StorageLimit)) => {
                format!(" ({})", stop_words(r))
            }
            _ => String::new(),
        };
        let tail = if best.is_empty() { String::new() } else { format!(" [{}]", best.join(", ")) };
        let cut = if d.impatient { format!("{cut} (out of patience: the best non-wait action)") } else { cut };
        let _ = writeln!(out, "  #{} {}: {what} → {choice}{cut}{tail}", d.index, d.agent);
    }
    out
}

/// Run `epike run` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(
        Args::parse(
            args,
            &["--json"],
            &["--team", "--iterations", "--seed", "--max-steps", "--timeout-ms", "--patience", "--index"],
        ),
        "run",
    )?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let [path] = a.positional.as_slice() else {
        return Err(Failure::Usage("run needs exactly one case".into(), "run"));
    };
    let options = run_options(&a, "run")?;
    let mut stop = deadline(&a, env, "run")?;
    let (case, _) = load_case_arg(path, env, &index_path(&a))?;
    let team = parse_team(a.value("--team"), &case, "run")?;
    let name = case.name.clone();
    let agents = case.language.agents().to_vec();
    let names = case.text.agents.clone();
    // The same loop as the page's: a session advanced until the run ends.
    let mut session = RunSession::new(case, &team, options)?;
    session.advance_to_end(&mut |p| stop(p.done))?;
    let record = session.into_record();
    let code = if record.outcome == RunOutcome::Success { EXIT_OK } else { EXIT_FALSE };
    let out = if a.flag("--json") {
        let mut s = serde_json::to_string_pretty(&record).unwrap_or_default();
        s.push('\n');
        s
    } else {
        run_text(&name, &record, &agents, &names)
    };
    Ok(Outcome::with_code(out, code))
}
