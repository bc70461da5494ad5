//! WebAssembly bindings for the browser page (its Web Worker) and for Node,
//! compiled only for `target_arch = "wasm32"`; with `src/wasm/models.rs`,
//! `cases.rs` and `runs.rs`, the only module that names `wasm-bindgen`. It
//! only translates: it keeps open models and runs by handle, converts values
//! (`JsValue` to and from serde types, errors) and exports one-line
//! functions; what they do and reply is the core's (`crate::agents::OpenModel`,
//! `OpenRun`, `FirstDecision`, `Reply`; `crate::cases::CaseSummary`), built
//! and tested natively (`docs/algorithm.md`, "The run session").
//!
//! Conventions, for every function that returns a `JsValue`:
//! - values in and out are JSON-shaped (serde-wasm-bindgen's JSON-compatible
//!   serializer); each reply is the serde type its export names, typed for
//!   JavaScript in `npm/types.d.ts` (checked against real replies by a test);
//! - success is `{ok: true, ...fields}`, failure `{ok: false, error}`
//!   (`crate::agents::ErrorData`): errors are data, never exceptions, and no
//!   panic crosses the boundary on bad input;
//! - open models and runs are named by a handle (a number); [`drop_model`]
//!   and [`close_run`] free one;
//! - a *perspective* is a chain of agent names: `["R", "H"]` reads "R thinks
//!   H thinks"; `[]` (or `undefined`) is the outside view;
//! - every reply on a run carries `change`, what changed since the previous
//!   reply for that handle; a `progress` argument, when a function, is
//!   called as `progress(iterations, total, steps, decision)` as a search
//!   begins and before every iteration, and a truthy answer stops that
//!   search early (the run is then no longer reproducible).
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
use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::thread::LocalKey;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Most models one registry keeps open at once (the page drops the old one).
pub const MAX_OPEN_MODELS: usize = 64;
/// Most runs open at once.
pub const MAX_OPEN_RUNS: usize = 16;

/// Runs once when the module is instantiated: routes Rust panics to
/// `console.error` with their message instead of a bare `unreachable`.
/// `private`: the generated glue calls it from its start-up
/// (`__wbindgen_start`) but exports no `start()` of the package's API.
#[wasm_bindgen(start, private)]
fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version (`CARGO_PKG_VERSION`), e.g. `"0.1.0"`.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

// ------------------------------------------------------------ registry --

thread_local! {
    /// The next handle (models and runs share the numbers).
    static NEXT: Cell<u32> = const { Cell::new(0) };
    static MODELS: RefCell<BTreeMap<u32, OpenModel>> = RefCell::default();
    static RUNS: RefCell<BTreeMap<u32, OpenRun>> = RefCell::default();
}

/// A kind of value this thread (the worker) keeps open by handle.
trait Kept: Sized + 'static {
    /// Its name, the most open at once, and how to free one (for errors).
    const WHAT: (&'static str, usize, &'static str);
    /// The open ones.
    fn shelf() -> &'static LocalKey<RefCell<BTreeMap<u32, Self>>>;
}

impl Kept for OpenModel {
    const WHAT: (&'static str, usize, &'static str) = ("model", MAX_OPEN_MODELS, "drop");
    fn shelf() -> &'static LocalKey<RefCell<BTreeMap<u32, Self>>> {
        &MODELS
    }
}

impl Kept for OpenRun {
    const WHAT: (&'static str, usize, &'static str) = ("run", MAX_OPEN_RUNS, "close");
    fn shelf() -> &'static LocalKey<RefCell<BTreeMap<u32, Self>>> {
        &RUNS
    }
}

/// Ok when one more `T` may be opened.
fn room<T: Kept>() -> Result<(), Error> {
    let ((what, max, free), open) = (T::WHAT, count::<T>());
    match open >= max {
        true => Err(Error::limit("", format!("{open} {what}s are open (at most {max}): {free} one first"))),
        false => Ok(()),
    }
}

/// Keep `item` open: its new handle, or an error when too many are open.
fn keep<T: Kept>(item: T) -> Result<u32, Error> {
    room::<T>()?;
    let handle = NEXT.with(|n| n.replace(n.get().wrapping_add(1)));
    T::shelf().with_borrow_mut(|s| s.insert(handle, item));
    Ok(handle)
}

/// Take an open value out for `f` (a long search holds no borrow), then put it back.
fn with<T: Kept, R>(handle: u32, f: impl FnOnce(&mut T) -> Result<R, Error>) -> Result<R, Error> {
    let Some(mut item) = T::shelf().with_borrow_mut(|s| s.remove(&handle)) else {
        return Err(Error::invalid("handle", format!("no open {} with handle {handle}", T::WHAT.0)));
    };
    let out = f(&mut item);
    T::shelf().with_borrow_mut(|s| s.insert(handle, item));
    out
}

/// Free an open value; false when the handle was not open.
fn free<T: Kept>(handle: u32) -> bool {
    T::shelf().with_borrow_mut(|s| s.remove(&handle).is_some())
}

/// How many `T` are open.
fn count<T: Kept>() -> usize {
    T::shelf().with_borrow(BTreeMap::len)
}

/// Keep `model` open: `{handle, ...value}`.
fn keep_model<T: Serialize>(model: OpenModel, value: T) -> Result<Handled<T>, Error> {
    Ok(Handled { handle: keep(model)?, value })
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
