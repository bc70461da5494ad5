//! WebAssembly bindings for the browser page (its Web Worker) and for Node.
//!
//! This is the only module that names `wasm-bindgen`; it is compiled only for
//! `target_arch = "wasm32"`. Everything here is a thin wrapper: the logic
//! lives in the rest of the crate and is tested natively.
//!
//! Conventions, for every function that returns a `JsValue`:
//! - values in and out are JSON-shaped (plain objects, arrays, strings,
//!   numbers), made with serde-wasm-bindgen's JSON-compatible serializer;
//! - success is `{ok: true, ...fields}`, failure is
//!   `{ok: false, error: {message, location, kind, caret?, position?}}`:
//!   errors are data, never exceptions; nothing here unwraps or indexes
//!   unchecked, so no panic crosses the boundary on bad input;
//! - loaded models live in a per-thread registry and are named by a handle
//!   (a number); [`drop_model`] frees one.
//!
//! A *perspective* is a chain of agent names, e.g. `["R", "H"]` for "R thinks
//! H thinks…": starting from the file's designated worlds, each agent `a` of
//! the chain in turn replaces them by `min_a(cc_a(W_d))`
//! ([`State::perspective`]). The truth of `φ` at the designated worlds of the
//! view is the truth of `B[R] B[H] φ` at the state. `[]` (or `undefined`) is
//! the outside view.
//!
//! Build the page bundle with `./build.sh web` (runs
//! `wasm-bindgen --target web --out-dir web/pkg ...`); test these bindings
//! with `cargo test --target wasm32-unknown-unknown` (runs in Node).

use crate::error::{Error, ErrorKind};
use crate::files::{load_model as load_model_file_text, LoadedModel};
use crate::logic::{parse_formula_at, AgentId};
use crate::model::{State, Truth};
use crate::view::{agent_colour, ModelGraph};
use serde::Serialize;
use std::cell::RefCell;
use std::collections::BTreeMap;
use wasm_bindgen::prelude::*;

/// Most models one registry keeps open at once (the page drops the old one).
pub const MAX_OPEN_MODELS: usize = 64;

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

/// The open models of this thread (the worker), by handle.
#[derive(Default)]
struct Registry {
    next: u32,
    models: BTreeMap<u32, LoadedModel>,
}

thread_local! {
    static REGISTRY: RefCell<Registry> = RefCell::new(Registry::default());
}

/// Run `f` on the model with this handle, or return the unknown-handle error.
fn with_model<T>(handle: u32, f: impl FnOnce(&mut LoadedModel) -> Result<T, Error>) -> Result<T, Error> {
    REGISTRY.with(|r| {
        let mut r = r.borrow_mut();
        match r.models.get_mut(&handle) {
            Some(m) => f(m),
            None => Err(Error::invalid("handle", format!("no open model with handle {handle}"))),
        }
    })
}

// -------------------------------------------------------- values out --

/// An error as the page shows it.
#[derive(Serialize)]
struct ErrorData {
    /// What went wrong, without the location.
    message: String,
    /// Where: file and JSON path (`model.json: worlds[1].kb[0]`), or `formula`.
    location: String,
    /// `parse`, `invalid`, `limit`, `not_applicable`, `io` or `internal`.
    kind: &'static str,
    /// For parse errors: the source line and a caret line under the position.
    #[serde(skip_serializing_if = "Option::is_none")]
    caret: Option<String>,
    /// For parse errors: the character (not byte) position, 0-based.
    #[serde(skip_serializing_if = "Option::is_none")]
    position: Option<usize>,
}

impl From<&Error> for ErrorData {
    fn from(e: &Error) -> Self {
        let message = Error { location: String::new(), kind: e.kind.clone() }.to_string();
        let (kind, caret, position) = match &e.kind {
            ErrorKind::Parse(p) => ("parse", Some(p.caret()), Some(p.position)),
            ErrorKind::Invalid(_) => ("invalid", None, None),
            ErrorKind::Limit(_) => ("limit", None, None),
            ErrorKind::NotApplicable(_) => ("not_applicable", None, None),
            ErrorKind::Io(_) => ("io", None, None),
        };
        ErrorData { message, location: e.location.clone(), kind, caret, position }
    }
}

#[derive(Serialize)]
struct Failure<'a> {
    ok: bool,
    error: &'a ErrorData,
}

#[derive(Serialize)]
struct Success<'a, T: Serialize> {
    ok: bool,
    #[serde(flatten)]
    value: &'a T,
}

fn to_js<T: Serialize + ?Sized>(value: &T) -> JsValue {
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    value.serialize(&serializer).unwrap_or_else(|e| {
        let error = ErrorData {
            message: format!("cannot pass the result to JavaScript: {e}"),
            location: String::new(),
            kind: "internal",
            caret: None,
            position: None,
        };
        Failure { ok: false, error: &error }.serialize(&serializer).unwrap_or(JsValue::NULL)
    })
}

/// `{ok: true, ...value}` or `{ok: false, error}`.
fn reply<T: Serialize>(result: Result<T, Error>) -> JsValue {
    match result {
        Ok(value) => to_js(&Success { ok: true, value: &value }),
        Err(e) => to_js(&Failure { ok: false, error: &ErrorData::from(&e) }),
    }
}

// ------------------------------------------------------------ views --

/// One of the file's formulas, with its truth at the state.
#[derive(Serialize)]
struct FormulaData {
    /// As written in the file.
    text: String,
    /// As the core prints it (`var=value` atoms, minimal parentheses).
    display: String,
    description: Option<String>,
    expect: Option<bool>,
    /// True at every designated world.
    holds: bool,
}

/// A view of the model from a perspective: the picture as data and as DOT.
#[derive(Serialize)]
struct ViewData {
    /// The perspective chain (agent names), `[]` for the outside view.
    perspective: Vec<String>,
    /// The designated worlds of the view (bold in the picture).
    designated: Vec<usize>,
    /// The worlds the last agent of the chain cannot rule out
    /// (`cc_a` of the previous view's designated worlds); all for the outside view.
    considered: Vec<usize>,
    /// The picture as data (`crate::view::ModelGraph`).
    graph: ModelGraph,
    /// The picture as Graphviz DOT, with its legend (for export).
    dot: String,
    /// The same without the legend, for the page (which draws its own).
    picture_dot: String,
}

#[derive(Serialize)]
struct AgentData {
    name: String,
    colour: &'static str,
}

#[derive(Serialize)]
struct LoadedData {
    handle: u32,
    description: Option<String>,
    agents: Vec<AgentData>,
    formulas: Vec<FormulaData>,
    view: ViewData,
}

#[derive(Serialize)]
struct WorldTruth {
    index: usize,
    name: String,
    holds: bool,
}

#[derive(Serialize)]
struct EvaluationData {
    /// As typed.
    text: String,
    /// As the core prints it.
    display: String,
    /// What its truth at the view's designated worlds says about the state:
    /// `B[R] B[H] φ` for the perspective `["R", "H"]`.
    reading: String,
    perspective: Vec<String>,
    /// The truth at every world.
    worlds: Vec<WorldTruth>,
    /// The worlds where it holds.
    matching: Vec<usize>,
    /// The designated worlds of the view.
    designated: Vec<usize>,
    /// True at every designated world of the view.
    holds: bool,
}

/// The perspective chain from a JS value: `undefined`/`null` or an array of agent names.
fn perspective_names(value: &JsValue) -> Result<Vec<String>, Error> {
    if value.is_undefined() || value.is_null() {
        return Ok(Vec::new());
    }
    serde_wasm_bindgen::from_value(value.clone())
        .map_err(|e| Error::invalid("perspective", format!("a perspective is a list of agent names ({e})")))
}

/// A view: the state seen along a perspective chain.
struct View {
    /// The chain's agents.
    agents: Vec<AgentId>,
    /// The state with the view's designated worlds.
    state: State,
    /// The worlds the chain's last agent cannot rule out.
    considered: Vec<usize>,
}

fn view_state(m: &LoadedModel, chain: &[String]) -> Result<View, Error> {
    let mut state = m.state.clone();
    let mut considered: Vec<usize> = (0..state.model().len()).collect();
    let mut agents = Vec::with_capacity(chain.len());
    for (i, name) in chain.iter().enumerate() {
        let Some(a) = m.language.agent(name) else {
            return Err(Error::invalid(
                format!("perspective[{i}]"),
                format!("unknown agent {name:?} (agents: {})", m.language.agents().join(", ")),
            ));
        };
        considered = state.local(a).designated().to_vec();
        state = state.perspective(a);
        agents.push(a);
    }
    Ok(View { agents, state, considered })
}

fn view(m: &mut LoadedModel, chain: Vec<String>) -> Result<ViewData, Error> {
    let View { state, considered, .. } = view_state(m, &chain)?;
    let mut graph = ModelGraph::new(&m.language, &mut m.reasoner, &state);
    let dot = graph.to_dot();
    let legend = std::mem::take(&mut graph.legend);
    let picture_dot = graph.to_dot();
    graph.legend = legend;
    Ok(ViewData { perspective: chain, designated: state.designated().to_vec(), considered, graph, dot, picture_dot })
}

// -------------------------------------------------------- functions --

/// Parse a model file (`docs/formats.md`) and keep it open.
///
/// `file` names it in error locations (default `model.json`). Returns
/// `{ok, handle, description, agents: [{name, colour}], formulas: [{text,
/// display, description, expect, holds}], view}` where `view` is the outside
/// view (as [`model_view`]), or `{ok: false, error}` naming the JSON path.
#[wasm_bindgen]
pub fn load_model(text: String, file: Option<String>) -> JsValue {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| "model.json".to_string());
    reply(load(&text, &file))
}

fn load(text: &str, file: &str) -> Result<LoadedData, Error> {
    let open = REGISTRY.with(|r| r.borrow().models.len());
    if open >= MAX_OPEN_MODELS {
        return Err(Error::limit("", format!("{open} models are open (at most {MAX_OPEN_MODELS}): drop one first")));
    }
    let mut m = load_model_file_text(text, file)?;
    let agents = m
        .language
        .agents()
        .iter()
        .enumerate()
        .map(|(a, n)| AgentData { name: n.clone(), colour: agent_colour(a) })
        .collect();
    let mut formulas = Vec::with_capacity(m.formulas.len());
    {
        let LoadedModel { language, reasoner, state, formulas: file_formulas, .. } = &mut m;
        let mut truth = Truth::new(state.model());
        for f in file_formulas.iter() {
            let ext = truth.extension(language, reasoner, &f.formula);
            formulas.push(FormulaData {
                text: f.text.clone(),
                display: f.formula.display(language).to_string(),
                description: f.description.clone(),
                expect: f.expect,
                holds: state.designated().iter().all(|&w| ext.contains(w)),
            });
        }
    }
    let view = view(&mut m, Vec::new())?;
    let description = m.description.clone();
    let handle = REGISTRY.with(|r| {
        let mut r = r.borrow_mut();
        let handle = r.next;
        r.next = r.next.wrapping_add(1);
        r.models.insert(handle, m);
        handle
    });
    Ok(LoadedData { handle, description, agents, formulas, view })
}

/// Evaluate a formula typed by a person on an open model.
///
/// Returns `{ok, text, display, reading, perspective, worlds: [{index, name,
/// holds}], matching, designated, holds}`: the truth at every world, and `holds` at
/// the designated worlds of the perspective's view (see the module doc), or
/// `{ok: false, error}` with `position` and `caret` for a parse error.
#[wasm_bindgen]
pub fn evaluate(handle: u32, formula: String, perspective: JsValue) -> JsValue {
    reply(perspective_names(&perspective).and_then(|chain| {
        with_model(handle, |m| {
            let View { agents, state, .. } = view_state(m, &chain)?;
            let parsed = parse_formula_at(&formula, &mut m.language, "formula")?;
            let reading = agents.iter().rev().fold(parsed.clone(), |f, &a| f.believed_by(a));
            let model = m.state.model();
            let ext = Truth::new(model).extension(&m.language, &mut m.reasoner, &parsed);
            let worlds = (0..model.len()).map(|w| WorldTruth {
                index: w,
                name: model.name(w).to_string(),
                holds: ext.contains(w),
            });
            let worlds: Vec<WorldTruth> = worlds.collect();
            Ok(EvaluationData {
                display: parsed.display(&m.language).to_string(),
                reading: reading.display(&m.language).to_string(),
                text: formula.clone(),
                perspective: chain,
                matching: worlds.iter().filter(|w| w.holds).map(|w| w.index).collect(),
                designated: state.designated().to_vec(),
                holds: state.designated().iter().all(|&w| ext.contains(w)),
                worlds,
            })
        })
    }))
}

/// The picture of an open model from a perspective (`undefined` or `[]`: the
/// outside view): `{ok, perspective, designated, considered, graph, dot,
/// picture_dot}` (`picture_dot`: the DOT without its legend).
#[wasm_bindgen]
pub fn model_view(handle: u32, perspective: JsValue) -> JsValue {
    reply(perspective_names(&perspective).and_then(|chain| with_model(handle, |m| view(m, chain))))
}

/// The Graphviz DOT of an open model from a perspective (`undefined`: the
/// outside view); `""` for an unknown handle or agent.
#[wasm_bindgen]
pub fn model_dot(handle: u32, perspective: JsValue) -> String {
    perspective_names(&perspective)
        .and_then(|chain| with_model(handle, |m| view(m, chain)))
        .map(|v| v.dot)
        .unwrap_or_default()
}

/// Close an open model; false when the handle was not open.
#[wasm_bindgen]
pub fn drop_model(handle: u32) -> bool {
    REGISTRY.with(|r| r.borrow_mut().models.remove(&handle).is_some())
}

/// How many models are open.
#[wasm_bindgen]
pub fn open_models() -> usize {
    REGISTRY.with(|r| r.borrow().models.len())
}
