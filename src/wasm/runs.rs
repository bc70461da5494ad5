//! Bindings for runs: open, step, act, answer, go back, look at states
//! and search trees, and the ego's first decision (see `src/wasm.rs`).

use super::{count, free, from_js, keep, keep_model, performance_now, progress_fn, reply, room, with};
use crate::agents::{file_and_id, DecideRequest, FirstDecision, Handled, OpenRun, RunEvent, RunRequest, StateSpec};
use crate::cases::load_case;
use crate::error::Error;
use wasm_bindgen::prelude::*;

/// The data (`crate::agents::RunData`) of the run `handle`, or the error.
fn reply_run(handle: Result<u32, Error>) -> JsValue {
    let data = handle
        .and_then(|handle| with(handle, |run: &mut OpenRun| Ok(reply(Ok(Handled { handle, value: run.data() })))));
    data.unwrap_or_else(|e| reply::<()>(Err(e)))
}

/// Set up a team on a case (`config`: `crate::agents::RunRequest`), replay `events` if given,
/// and keep the run open (`crate::agents::OpenRun::open`): the run's data.
#[wasm_bindgen]
pub fn open_run(
    text: String,
    file: Option<String>,
    id: Option<String>,
    config: JsValue,
    events: JsValue,
    progress: JsValue,
) -> JsValue {
    let (file, id) = file_and_id(file, id, "case.json");
    let opened = room::<OpenRun>().and_then(|()| {
        let request: RunRequest = from_js(config, "config")?;
        let events: Vec<RunEvent> = from_js(events, "events")?;
        keep(OpenRun::open(text, file, &id, &request, &events, &mut progress_fn(&progress))?)
    });
    reply_run(opened)
}

/// The run's data (`crate::agents::RunData`; `change`: what changed since the previous reply).
#[wasm_bindgen]
pub fn run_data_of(handle: u32) -> JsValue {
    reply_run(Ok(handle))
}

/// One step (`to_end` false), or steps until the run ends or a person must act or answer.
#[wasm_bindgen]
pub fn run_advance(handle: u32, to_end: bool, progress: JsValue) -> JsValue {
    reply_run(with(handle, |run: &mut OpenRun| run.advance(to_end, &mut progress_fn(&progress))).map(|()| handle))
}

/// A person's action at their turn (one of `people[].options[].action`), or `null` to wait.
#[wasm_bindgen]
pub fn run_act(handle: u32, agent: String, action: Option<String>) -> JsValue {
    reply_run(with(handle, |run: &mut OpenRun| run.session_mut().act(&agent, action)).map(|()| handle))
}

/// A person's answer to the waiting question: 0 yes, 1 no, 2 I don't know.
#[wasm_bindgen]
pub fn run_answer(handle: u32, answer: u8) -> JsValue {
    reply_run(with(handle, |run: &mut OpenRun| run.session_mut().answer(answer)).map(|()| handle))
}

/// Go back to step `steps` for good: the run is replayed up to it and the later steps are dropped.
#[wasm_bindgen]
pub fn run_truncate(handle: u32, steps: u32, progress: JsValue) -> JsValue {
    reply_run(
        with(handle, |run: &mut OpenRun| run.truncate(steps as usize, &mut progress_fn(&progress))).map(|()| handle),
    )
}

/// The run record as JSON text, exactly as `epike run CASE --json` prints it.
#[wasm_bindgen]
pub fn run_record_json(handle: u32) -> String {
    with(handle, |run: &mut OpenRun| Ok(run.record_json())).unwrap_or_default()
}

/// Close a run; false when the handle was not open.
#[wasm_bindgen]
pub fn close_run(handle: u32) -> bool {
    free::<OpenRun>(handle)
}

/// How many runs are open.
#[wasm_bindgen]
pub fn open_runs() -> usize {
    count::<OpenRun>()
}

/// Open a state of a run (`request`: `crate::agents::StateSpec`) as a model of its own (`crate::agents::RunStateData`).
#[wasm_bindgen]
pub fn run_state(handle: u32, request: JsValue) -> JsValue {
    let spec = from_js::<StateSpec>(request, "state");
    reply(
        spec.and_then(|s| with(handle, |run: &mut OpenRun| run.state(&s)))
            .and_then(|(model, data)| keep_model(model, data)),
    )
}

/// The search tree of a decision as data (`crate::agents::TreeInfo`).
#[wasm_bindgen]
pub fn run_tree(handle: u32, decision: u32, max_nodes: u32, min_visits: u32) -> JsValue {
    reply(with(handle, |run: &mut OpenRun| run.session().tree_info(decision as usize, max_nodes as usize, min_visits)))
}

/// The search tree of a decision as Graphviz DOT (as `epike tree` draws it); `""` when there is none.
#[wasm_bindgen]
pub fn run_tree_dot(handle: u32, decision: u32, max_nodes: u32, min_visits: u32) -> String {
    with(handle, |run: &mut OpenRun| run.session().tree_dot(decision as usize, max_nodes as usize, min_visits))
        .unwrap_or_default()
}

/// The ego's first decision on a fresh case (`config`: `crate::agents::DecideRequest`), timed by `performance.now()` (`crate::agents::FirstDecision`).
#[wasm_bindgen]
pub fn decide(text: String, file: Option<String>, id: Option<String>, config: JsValue) -> JsValue {
    let (file, id) = file_and_id(file, id, "case.json");
    reply(
        from_js::<DecideRequest>(config, "config").and_then(|request| {
            FirstDecision::of(load_case(&text, &file, &id)?, &request, &mut || performance_now().ok())
        }),
    )
}
