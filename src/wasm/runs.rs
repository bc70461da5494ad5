//! Bindings for runs: open, step, act, answer, go back, look at states
//! and search trees, and the ego's first decision (see `src/wasm.rs`).

use super::models::{open_model, LoadedData};
use super::{from_js, names, new_handle, progress_fn, reply, with_run, Opened, RunEntry, REGISTRY};
use super::{performance_now, MAX_OPEN_RUNS};
use crate::agents::{AgentKind, Person, RunCursor, RunEvent, RunRequest, RunSession, SeedValue, StateSpec, Status};
use crate::cases::{load_case, CaseSummary};
use crate::error::Error;
use crate::search::{RootAction, StopReason};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// A run's data as every run function returns it.
#[derive(Serialize)]
struct RunData<'a> {
    handle: u32,
    case: &'a CaseSummary,
    /// The team, by agent: `epike`, `pike` or `human`.
    team: &'a [AgentKind],
    /// The seed as a decimal string (exact beyond 2^53).
    seed: String,
    iterations: u32,
    max_steps: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    patience: Option<u32>,
    steps: usize,
    done: bool,
    #[serde(flatten)]
    status: &'a Status,
    /// What changed since the previous reply for this handle.
    change: crate::agents::RunChange<'a>,
    /// Per position p (0 = the start, p = after step p): the decisions asked for there.
    positions: Vec<Vec<usize>>,
    people: &'a [Person],
    /// The decisions whose search tree is kept.
    trees: Vec<usize>,
}

fn reply_run(handle: u32, result: Result<(), Error>) -> JsValue {
    let data = result.and_then(|()| {
        with_run(handle, |run| {
            let (session, o) = (&run.session, run.session.sim().record().options);
            Ok(reply(Ok(RunData {
                handle,
                case: &run.case,
                team: session.team(),
                seed: o.seed.to_string(),
                iterations: o.iterations,
                max_steps: o.max_steps,
                patience: o.patience,
                steps: session.steps(),
                done: session.sim().is_done(),
                status: session.status(),
                change: session.change_since(&mut run.sent),
                positions: session.positions(),
                people: session.people(),
                trees: session.trees(),
            })))
        })
    });
    data.unwrap_or_else(|e| reply::<()>(Err(e)))
}

fn new_session(text: &str, file: &str, id: &str, request: &RunRequest) -> Result<(CaseSummary, RunSession), Error> {
    let mut case = load_case(text, file, id)?;
    let summary = CaseSummary::of(&mut case);
    let team = request.team_for(case.language.agents())?;
    Ok((summary, RunSession::new(case, &team, request.options()?)?))
}

/// Set up a team on a case and keep the run open. `text` is the case file,
/// `file` names it in errors, `id` identifies it (`breakfast/case1`);
/// `config` is `{team: ["epike"|"pike"|"me", …], iterations?, seed? (number
/// or decimal string), max_steps?, patience?}`; `events`, when given, are an
/// earlier run's events, replayed now. Returns the run's data (see the module doc).
#[wasm_bindgen]
pub fn open_run(
    text: String,
    file: Option<String>,
    id: Option<String>,
    config: JsValue,
    events: JsValue,
    progress: JsValue,
) -> JsValue {
    let (file, id) = names(file, id, "case.json");
    let opened = (|| {
        let open = REGISTRY.with(|r| r.borrow().runs.len());
        if open >= MAX_OPEN_RUNS {
            return Err(Error::limit("", format!("{open} runs are open (at most {MAX_OPEN_RUNS}): close one first")));
        }
        let request: RunRequest = from_js(config, "config")?;
        let events: Vec<RunEvent> = from_js(events, "events")?;
        let (case, mut session) = new_session(&text, &file, &id, &request)?;
        session.replay(&events, None, &mut progress_fn(&progress))?;
        let run = RunEntry { text, file, case, session, sent: RunCursor::default() };
        Ok(REGISTRY.with(|r| {
            let mut r = r.borrow_mut();
            let h = new_handle(&mut r);
            r.runs.insert(h, run);
            h
        }))
    })();
    match opened {
        Ok(h) => reply_run(h, Ok(())),
        Err(e) => reply::<()>(Err(e)),
    }
}

/// The run's data: `{ok, handle, case, team, seed, iterations, max_steps,
/// patience?, steps, done, status, (from, to, question: for needs_answer),
/// change, positions, people: [{agent, label, options: [{action, words,
/// kind}]}], trees}`; `change` holds what changed since the previous reply.
#[wasm_bindgen]
pub fn run_data_of(handle: u32) -> JsValue {
    reply_run(handle, Ok(()))
}

/// One step (`to_end` false), or steps until the run ends or a person must act or answer.
#[wasm_bindgen]
pub fn run_advance(handle: u32, to_end: bool, progress: JsValue) -> JsValue {
    let r = with_run(handle, |run| {
        let mut progress = progress_fn(&progress);
        if to_end {
            run.session.advance_to_end(&mut progress)
        } else {
            run.session.advance(&mut progress)
        }
    });
    reply_run(handle, r)
}

/// A person's action at their turn (one of `people[].options[].action`), or `null` to wait.
#[wasm_bindgen]
pub fn run_act(handle: u32, agent: String, action: Option<String>) -> JsValue {
    reply_run(handle, with_run(handle, |run| run.session.act(&agent, action)))
}

/// A person's answer to the waiting question: 0 yes, 1 no, 2 I don't know.
#[wasm_bindgen]
pub fn run_answer(handle: u32, answer: u8) -> JsValue {
    reply_run(handle, with_run(handle, |run| run.session.answer(answer)))
}

/// Go back to step `steps` for good: the run is replayed up to it and the later steps are dropped.
#[wasm_bindgen]
pub fn run_truncate(handle: u32, steps: u32, progress: JsValue) -> JsValue {
    let r = with_run(handle, |run| {
        let (team, options) = (run.session.team().to_vec(), run.session.sim().record().options);
        let (text, file, id) = (&run.text, &run.file, &run.case.id);
        let fresh = || RunSession::new(load_case(text, file, id)?, &team, options);
        run.session.truncate(steps as usize, fresh, &mut progress_fn(&progress))
    });
    reply_run(handle, r)
}

/// The run record as JSON text, exactly as `epike run CASE --json` prints it.
#[wasm_bindgen]
pub fn run_record_json(handle: u32) -> String {
    with_run(handle, |run| Ok(serde_json::to_string_pretty(run.session.sim().record()).unwrap_or_default()))
        .unwrap_or_default()
}

/// Close a run; false when the handle was not open.
#[wasm_bindgen]
pub fn close_run(handle: u32) -> bool {
    REGISTRY.with(|r| r.borrow_mut().runs.remove(&handle).is_some())
}

/// How many runs are open.
#[wasm_bindgen]
pub fn open_runs() -> usize {
    REGISTRY.with(|r| r.borrow().runs.len())
}

#[derive(Serialize)]
struct RunStateData {
    #[serde(flatten)]
    model: LoadedData,
    of: &'static str,
    step: usize,
    chain: Vec<String>,
    chain_labels: Vec<String>,
    suggested_perspective: Vec<String>,
    node: Option<crate::agents::TreeNodeInfo>,
}

/// Open a state of a run as a model of its own: `request` is `{of: "truth"|"agent"|"node",
/// step?, agent?, decision?, node?}` (`crate::agents::StateRequest`). Returns what
/// [`load_model`] returns plus `{of, step, chain, chain_labels, suggested_perspective, node}`.
#[wasm_bindgen]
pub fn run_state(handle: u32, request: JsValue) -> JsValue {
    reply(from_js::<StateSpec>(request, "state").and_then(|s| s.request()).and_then(|request| {
        let (view, model) = with_run(handle, |run| {
            let view = run.session.state_view(&request)?;
            let model = view.to_model(&run.session);
            Ok((view, model))
        })?;
        let model = open_model(Opened { model, words: Some(view.words), true_world: view.true_world })?;
        let (of, step, chain, chain_labels) = (request.wire_name(), view.step, view.chain, view.chain_labels);
        Ok(RunStateData {
            model,
            of,
            step,
            chain,
            chain_labels,
            suggested_perspective: view.suggested_perspective,
            node: view.node,
        })
    }))
}

/// The search tree of a decision as data (`crate::agents::TreeInfo`): `{ok, decision, record,
/// total_nodes, nodes: [{id, parent, kind, agent, action, words, view, perspective, chain,
/// chain_words, score, visits, terminal, revision, state, children, depth, child_count}]}`.
#[wasm_bindgen]
pub fn run_tree(handle: u32, decision: u32, max_nodes: u32, min_visits: u32) -> JsValue {
    reply(with_run(handle, |run| run.session.tree_info(decision as usize, max_nodes as usize, min_visits)))
}

/// The search tree of a decision as Graphviz DOT (as `epike tree` draws it); `""` when there is none.
#[wasm_bindgen]
pub fn run_tree_dot(handle: u32, decision: u32, max_nodes: u32, min_visits: u32) -> String {
    with_run(handle, |run| run.session.tree_dot(decision as usize, max_nodes as usize, min_visits)).unwrap_or_default()
}

/// `{iterations?, seed?}` of [`decide`].
#[derive(Default, Deserialize)]
struct DecideConfig {
    #[serde(default)]
    iterations: Option<u32>,
    #[serde(default)]
    seed: Option<SeedValue>,
}

/// What [`decide`] returns.
#[derive(Serialize)]
struct DecideData {
    agent: String,
    subroutine: Option<&'static str>,
    action: Option<String>,
    root: Vec<RootAction>,
    iterations: u32,
    stop: Option<StopReason>,
    /// The decision's wall time by `performance.now()`, ms; `null` where there is none.
    ms: Option<f64>,
    tree_nodes: usize,
    queries: u64,
    cache_hits: u64,
    sat_calls: u64,
    states: usize,
    updates: u64,
}

/// The ego's first decision of an EPike team on a freshly loaded case, its
/// search seeded with `seed` itself ([`crate::agents::Simulation::decide_alone`]).
/// `config` is `{iterations?, seed?}`. Returns `{ok, agent, subroutine,
/// action, root, iterations, stop, ms, tree_nodes, queries, cache_hits,
/// sat_calls, states, updates}`.
#[wasm_bindgen]
pub fn decide(text: String, file: Option<String>, id: Option<String>, config: JsValue) -> JsValue {
    let (file, id) = names(file, id, "case.json");
    reply((|| {
        let c: DecideConfig = from_js(config, "config")?;
        let options = RunRequest { iterations: c.iterations, seed: c.seed, ..RunRequest::default() }.options()?;
        let case = load_case(&text, &file, &id)?;
        let team = vec![AgentKind::Epike; case.language.agents().len()];
        let mut sim = crate::agents::Simulation::new(case, &team, options)?;
        let ego = sim.ego();
        let (r0, w0) = (sim.workspace().reasoner.stats(), sim.workspace().stats());
        let start = performance_now().ok();
        let d = sim.decide_alone(ego, options.iterations, options.seed)?;
        let ms = start.and_then(|t| performance_now().ok().map(|now| now - t));
        let (r1, w1) = (sim.workspace().reasoner.stats(), sim.workspace().stats());
        Ok(DecideData {
            agent: sim.text().agent(ego).to_string(),
            subroutine: d.goal.map(|g| g.wire_name()),
            action: d.act.as_ref().map(|a| a.text(&sim.workspace().language)),
            root: d.root,
            iterations: d.iterations,
            stop: d.stop,
            ms,
            tree_nodes: d.tree.as_ref().map_or(0, |t| t.nodes.len()),
            queries: r1.queries - r0.queries,
            cache_hits: r1.cache_hits - r0.cache_hits,
            sat_calls: r1.sat_calls - r0.sat_calls,
            states: w1.states - w0.states,
            updates: w1.updates - w0.updates,
        })
    })())
}
