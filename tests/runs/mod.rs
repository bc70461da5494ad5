//! Helpers shared by the behaviour and search tests: a registered case, a
//! team's run on it, the root of the ego's search on it, a run for people,
//! and its steps; the error of a case file that must not load.
#![allow(dead_code)]

use epike::agents::{run_team, AgentKind, RunOptions, RunRecord};
use epike::cases::{load_case, load_case_file, Case, CaseIndex};
use epike::error::{Error, ErrorKind};
use epike::logic::AgentId;
use epike::search::{StateId, Workspace};
use std::path::Path;

/// The case registered under `id` in `domains/index.json`.
pub fn registered(id: &str) -> Case {
    let index_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/index.json");
    let index = CaseIndex::read(&index_path).unwrap();
    let entry = index.find(id).unwrap_or_else(|| panic!("{id} is not registered"));
    load_case_file(&CaseIndex::path_of(&index_path, entry)).unwrap_or_else(|e| panic!("{id}: {}", e.report()))
}

/// A run of `team` on the registered case `id` with `iterations` per decision
/// and run seed `seed` (every other option the default); a failure to run
/// panics with the case, the seed and the error.
pub fn run_with(id: &str, team: [AgentKind; 2], seed: u64, iterations: u32) -> RunRecord {
    let options = RunOptions { iterations, seed, ..RunOptions::default() };
    run_team(registered(id), &team, options).unwrap_or_else(|e| panic!("{id} seed {seed}: {}", e.report()))
}

/// A workspace on a registered case and the root of the ego's search, built
/// as a team agent builds it: `(M, min_a(cc_a(w*)))`.
pub fn search_root(id: &str) -> (Workspace, StateId, AgentId) {
    search_root_of(registered(id))
}

/// [`search_root`] on a case given whole.
pub fn search_root_of(case: Case) -> (Workspace, StateId, AgentId) {
    let (ego, initial) = (case.ego, case.initial.clone());
    let mut ws = Workspace::new(case.language, case.reasoner, case.library).unwrap();
    let own = ws.intern(&initial.local(ego));
    let believed = ws.state(own).believed_by(ego);
    let root = ws.intern(&believed);
    (ws, root, ego)
}

/// The run for people: transcript, then every decision with its root scores.
pub fn show(r: &RunRecord) -> String {
    let mut out = format!("case {} team {:?} seed {}\n", r.case, r.team, r.options.seed);
    for l in &r.transcript {
        out.push_str(&format!("  {l}\n"));
    }
    for d in &r.decisions {
        let root: Vec<String> = d.root.iter().map(|a| format!("{}={:.3}/{}", a.action, a.score, a.visits)).collect();
        out.push_str(&format!(
            "  decision {} {} {:?} -> {:?} [{}]\n",
            d.index,
            d.agent,
            d.subroutine,
            d.action,
            root.join(", ")
        ));
    }
    out
}

/// The steps as (agent, action).
pub fn steps(r: &RunRecord) -> Vec<(&str, &str)> {
    r.steps.iter().map(|s| (s.agent.as_str(), s.action.as_str())).collect()
}

/// The error of case-file text that must not load (as `case.json`, id `case`).
pub fn error_of(text: &str) -> Error {
    match load_case(text, "case.json", "case") {
        Ok(_) => panic!("the case should not load"),
        Err(e) => e,
    }
}

/// An error's message, whatever its kind.
pub fn message(e: &Error) -> String {
    match &e.kind {
        ErrorKind::Invalid(m) | ErrorKind::Limit(m) | ErrorKind::NotApplicable(m) | ErrorKind::Io(m) => m.clone(),
        ErrorKind::Parse(p) => p.message.clone(),
    }
}

/// Case-file text that fails to load at `location` with a message containing `says`.
pub fn assert_error(text: &str, location: &str, says: &str) {
    let e = error_of(text);
    assert_eq!(e.location, location, "{e}");
    assert!(message(&e).contains(says), "{e} should say {says:?}");
}
