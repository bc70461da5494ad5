//! WebAssembly bindings for the browser page (its Web Worker) and for Node.
//!
//! This module (with `src/wasm/models.rs`, `cases.rs` and `runs.rs`) is the
//! only one that names `wasm-bindgen`; it is compiled only for
//! `target_arch = "wasm32"`. It only translates: it keeps the open models
//! and runs by handle, converts values (`JsValue` to and from serde types,
//! errors) and exports one-line functions; the values and replies come from
//! the core (`crate::agents::OpenModel`, `crate::agents::OpenRun`,
//! `crate::agents::Reply`, `crate::cases::CaseSummary`, …), built and
//! tested natively.
//!
//! Conventions, for every function that returns a `JsValue`:
//! - values in and out are JSON-shaped (plain objects, arrays, strings,
//!   numbers), made with serde-wasm-bindgen's JSON-compatible serializer;
//! - success is `{ok: true, ...fields}`, failure is
//!   `{ok: false, error: {message, location, kind, caret?, position?, line?,
//!   column?, end_line?, end_column?}}` (`crate::agents::ErrorData`):
//!   errors are data, never exceptions; nothing here unwraps or indexes
//!   unchecked, so no panic crosses the boundary on bad input;
//! - open models and runs live in per-thread registries and are named by a
//!   handle (a number); [`drop_model`] and [`close_run`] free one.
//!
//! **Models.** A model is a state `(M, W_d)` to look at and ask about: a
//! model file ([`load_model`]), or a state of a run opened with
//! [`run_state`] (`crate::agents::StateRequest`), copied with the run's
//! language into a model of its own (`RunStateView::to_model`), so that
//! formulas typed by people never touch the run's language. A
//! *perspective* is a chain of agent names (`crate::view::Perspective`):
//! `["R", "H"]` reads "R thinks H thinks"; `[]` (or `undefined`) is the
//! outside view.
//!
//! **Runs.** [`open_run`] sets up a team on a case (`epike`, `pike` or `me`
//! per agent; `crate::agents::RunRequest`); [`run_advance`] takes a step (or
//! runs to the end) and stops where a person must act ([`run_act`]) or
//! answer ([`run_answer`]). Every reply on a run carries `change`
//! (`crate::agents::RunChange`): the steps, decisions, transcript lines and
//! events since the previous reply for that handle (the page keeps the
//! rest) and the outcome; [`run_record_json`] gives the whole record as
//! `epike run --json` prints it. The events and the seed reproduce the run
//! ([`open_run`] with `events` replays them). A `progress` argument, when a
//! function, is called as `progress(iterations, total, steps, decision)`
//! once (with 0) as a search begins, then before every iteration and inside
//! long ones; a truthy answer stops that search early (a deadline; the run
//! is then no longer reproducible).
//!
//! **Decisions.** [`decide`] makes the ego's first decision on a freshly
//! loaded case, as `epike bench --only decisions` does, and times it with
//! `performance.now()` (`bench/wasm_decisions.mjs`).
//!
//! Build the page bundle with `./build.sh web`; test these bindings with
//! `cargo test --target wasm32-unknown-unknown` (runs in Node).

mod cases;
mod models;
mod runs;

pub use cases::{case_index, case_info, generate_case, limits, random_limits, random_task_of_id};
pub use models::{drop_model, evaluate, load_model, model_dot, model_file, model_view, open_models, world_subplans};
pub use runs::{
    close_run, decide, open_run, open_runs, run_act, run_advance, run_answer, run_data_of, run_record_json, run_state,
    run_tree, run_tree_dot, run_truncate,
};

use crate::agents::{ErrorData, Handled, OpenModel, OpenRun, Progress, Reply};
use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::BTreeMap;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Most models one registry keeps open at once (the page drops the old one).
pub const MAX_OPEN_MODELS: usize = 64;
/// Most runs open at once.
pub const MAX_OPEN_RUNS: usize = 16;

/// Runs once when the module is instantiated: routes Rust panics to
/// `console.error` with their message instead of a bare `unreachable`.
#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version (`CARGO_PKG_VERSION`), e.g. `"0.1.0"`.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

// ------------------------------------------------------------ registry --

/// The open models and runs of this thread (the worker), by handle.
#[derive(Default)]
struct Registry {
    next: u32,
    models: BTreeMap<u32, OpenModel>,
    runs: BTreeMap<u32, OpenRun>,
}

thread_local! {
    static REGISTRY: RefCell<Registry> = RefCell::new(Registry::default());
}

impl Registry {
    fn handle(&mut self) -> u32 {
        let h = self.next;
        self.next = self.next.wrapping_add(1);
        h
    }
}

fn with_model<T>(handle: u32, f: impl FnOnce(&mut OpenModel) -> Result<T, Error>) -> Result<T, Error> {
    REGISTRY.with(|r| match r.borrow_mut().models.get_mut(&handle) {
        Some(m) => f(m),
        None => Err(Error::invalid("handle", format!("no open model with handle {handle}"))),
    })
}

/// Keep `model` open: its handle with `value`, or an error when [`MAX_OPEN_MODELS`] are open.
fn keep_model<T: Serialize>(model: OpenModel, value: T) -> Result<Handled<T>, Error> {
    REGISTRY.with(|r| {
        let mut r = r.borrow_mut();
        let open = r.models.len();
        if open >= MAX_OPEN_MODELS {
            return Err(Error::limit(
                "",
                format!("{open} models are open (at most {MAX_OPEN_MODELS}): drop one first"),
            ));
        }
        let handle = r.handle();
        r.models.insert(handle, model);
        Ok(Handled { handle, value })
    })
}

/// Take a run out of the registry for `f` (a long search does not hold the registry), then put it back.
fn with_run<T>(handle: u32, f: impl FnOnce(&mut OpenRun) -> Result<T, Error>) -> Result<T, Error> {
    let Some(mut run) = REGISTRY.with(|r| r.borrow_mut().runs.remove(&handle)) else {
        return Err(Error::invalid("handle", format!("no open run with handle {handle}")));
    };
    let out = f(&mut run);
    REGISTRY.with(|r| r.borrow_mut().runs.insert(handle, run));
    out
}

// ------------------------------------------------------- values in, out --

/// `{ok: true, ...value}` or `{ok: false, error}`.
fn reply<T: Serialize>(result: Result<T, Error>) -> JsValue {
    send(result.map_err(|e| ErrorData::from(&e)))
}

/// As [`reply`], for a result of reading `text` (the file `file`): an error carries its place in it.
fn reply_in<T: Serialize>(text: &str, file: &str, result: Result<T, Error>) -> JsValue {
    send(result.map_err(|e| ErrorData::in_text(&e, text, file)))
}

fn send<T: Serialize>(result: Result<T, ErrorData>) -> JsValue {
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    Reply::of(&result).serialize(&serializer).unwrap_or_else(|e| {
        let error = Err(ErrorData::internal(format!("cannot pass the result to JavaScript: {e}")));
        Reply::<()>::of(&error).serialize(&serializer).unwrap_or(JsValue::NULL)
    })
}

/// A JSON-shaped argument as a Rust value; `what` names it in errors.
fn parse<T: for<'de> Deserialize<'de>>(value: JsValue, what: &str) -> Result<T, Error> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| Error::invalid(what, e.to_string().trim_start_matches("Error: ").to_string()))
}

/// As [`parse`], `undefined` and `null` being the default.
fn from_js<T: for<'de> Deserialize<'de> + Default>(value: JsValue, what: &str) -> Result<T, Error> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    parse(value, what)
}

#[wasm_bindgen]
extern "C" {
    /// A JavaScript function (the page's progress callback).
    #[wasm_bindgen(typescript_type = "Function")]
    type ProgressCallback;

    #[wasm_bindgen(method, catch, js_name = call)]
    fn call4(this: &ProgressCallback, this_arg: &JsValue, a: u32, b: u32, c: u32, d: u32) -> Result<JsValue, JsValue>;

    /// `performance.now()` (ms; Node and browsers, windows and workers).
    #[wasm_bindgen(catch, js_namespace = performance, js_name = now)]
    fn performance_now() -> Result<f64, JsValue>;
}

/// The progress callback `(done, total, steps, decision) → stop?` as the session's progress.
fn progress_fn(progress: &JsValue) -> impl FnMut(Progress) -> bool + '_ {
    let f = progress.is_function().then(|| progress.unchecked_ref::<ProgressCallback>());
    move |p: Progress| {
        f.and_then(|f| f.call4(&JsValue::NULL, p.done, p.total, p.steps as u32, p.decision as u32).ok())
            .is_some_and(|v| v.is_truthy())
    }
}
