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
//! - open models and runs live in per-thread registries and are named by a
//!   handle (a number); [`drop_model`] and [`close_run`] free one.
//!
//! **Models.** A model is a state `(M, W_d)` to look at and ask about: a
//! model file ([`load_model`]), or a state of a run opened with
//! [`run_state`] (the real situation at some step, an agent's own state, or
//! the state of a node of a search tree). A run's state is copied into a
//! model of its own (written as a model file and loaded again), so that
//! formulas typed by people never touch the run's language: runs stay
//! reproducible whatever is asked of them.
//!
//! A *perspective* is a chain of agent names, e.g. `["R", "H"]` for "R thinks
//! H thinks…": starting from the model's designated worlds, each agent `a` of
//! the chain in turn replaces them by `min_a(cc_a(W_d))`
//! ([`State::perspective`]). The truth of `φ` at the designated worlds of the
//! view is the truth of `B[R] B[H] φ` at the state. `[]` (or `undefined`) is
//! the outside view.
//!
//! **Runs.** [`open_run`] sets up a team on a case (`epike`, `pike` or `me`
//! per agent); [`run_advance`] takes a step (or runs to the end), and stops
//! where a person must act ([`run_act`]) or answer ([`run_answer`]). Every
//! call that changes a run is recorded as an *event*; the events and the seed
//! reproduce the run exactly ([`open_run`] with `events` replays them), which
//! is how the page recovers from a cancelled search and follows a link.
//! A `progress` argument, when a function, is called as
//! `progress(iterations, total, steps, decision)` once (with 0) as a search
//! begins, then before every iteration and inside long ones, `iterations`
//! the iterations completed so far (at least 1); a truthy answer stops that
//! search early (a deadline; the run is then no longer reproducible).
//!
//! **Decisions.** [`decide`] makes the ego's first decision on a freshly
//! loaded case without a run, as `epike bench --only decisions` does, and
//! times it with `performance.now()`: for measuring the wasm build
//! (`bench/wasm_decisions.mjs`).
//!
//! Build the page bundle with `./build.sh web` (runs
//! `wasm-bindgen --target web --out-dir web/pkg ...`); test these bindings
//! with `cargo test --target wasm32-unknown-unknown` (runs in Node).

use crate::agents::{
    act_words, AgentKind, Person, Progress, RunEvent, RunOptions, RunSession, Simulation, StateWords, Status,
    MAX_KEPT_TREE_NODES, MAX_PATIENCE, MAX_STEPS,
};
use crate::cases::{
    load_case, CaseIndex, CaseSummary, Knower, RandomTask, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, MAX_RANDOM_DOMAIN,
    MAX_RANDOM_VARIABLES, MIN_RANDOM_DOMAIN, MIN_RANDOM_VARIABLES,
};
use crate::error::{Error, ErrorKind};
use crate::files::{load_model as load_model_file_text, write_model, LoadedModel};
use crate::logic::{parse_formula_at, Language};
use crate::model::Truth;
use crate::plan::feasible_subplans;
use crate::search::{tree_dot, NodeView, RootAction, StopReason, Tree, MAX_ITERATIONS};
use crate::view::{
    agent_colour, chain_without_repeats, chain_words, DotOptions, ModelGraph, Perspective, MAX_DRAWN_WORLDS,
};
use rand::rngs::StdRng;
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::BTreeMap;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Most models one registry keeps open at once (the page drops the old one).
pub const MAX_OPEN_MODELS: usize = 64;
/// Most runs open at once.
pub const MAX_OPEN_RUNS: usize = 16;
/// Most nodes one tree view returns.
pub const MAX_TREE_VIEW_NODES: usize = 20_000;
/// Most feasible subplans listed for one world.
pub const MAX_LISTED_SUBPLANS: usize = 200;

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

/// An open model: a model file, or a copy of a run's state.
struct Opened {
    model: LoadedModel,
    /// For a run's state: people's words (the picture uses them).
    words: Option<StateWords>,
    /// The true world, when this model is the real situation's.
    true_world: Option<usize>,
}

/// The open models and runs of this thread (the worker), by handle.
#[derive(Default)]
struct Registry {
    next: u32,
    models: BTreeMap<u32, Opened>,
    runs: BTreeMap<u32, RunEntry>,
}

impl Registry {
    fn handle(&mut self) -> u32 {
        let h = self.next;
        self.next = self.next.wrapping_add(1);
        h
    }
}

thread_local! {
    static REGISTRY: RefCell<Registry> = RefCell::new(Registry::default());
}

/// Run `f` on the model with this handle, or return the unknown-handle error.
fn with_model<T>(handle: u32, f: impl FnOnce(&mut Opened) -> Result<T, Error>) -> Result<T, Error> {
    REGISTRY.with(|r| {
        let mut r = r.borrow_mut();
        match r.models.get_mut(&handle) {
            Some(m) => f(m),
            None => Err(Error::invalid("handle", format!("no open model with handle {handle}"))),
        }
    })
}

/// Keep a model open; its handle.
fn keep_model(opened: Opened) -> Result<u32, Error> {
    REGISTRY.with(|r| {
        let mut r = r.borrow_mut();
        let open = r.models.len();
        if open >= MAX_OPEN_MODELS {
            return Err(Error::limit(
                "",
                format!("{open} models are open (at most {MAX_OPEN_MODELS}): drop one first"),
            ));
        }
        let h = r.handle();
        r.models.insert(h, opened);
        Ok(h)
    })
}

/// Take a run out of the registry for `f` (so that a long search does not
/// hold the registry), and put it back afterwards.
fn with_run<T>(handle: u32, f: impl FnOnce(&mut RunEntry) -> Result<T, Error>) -> Result<T, Error> {
    let Some(mut run) = REGISTRY.with(|r| r.borrow_mut().runs.remove(&handle)) else {
        return Err(Error::invalid("handle", format!("no open run with handle {handle}")));
    };
    let out = f(&mut run);
    REGISTRY.with(|r| r.borrow_mut().runs.insert(handle, run));
    out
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

/// A JSON-shaped argument as a Rust value; `what` names it in the error.
fn from_js<T: for<'de> Deserialize<'de>>(value: JsValue, what: &str) -> Result<T, Error> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| Error::invalid(what, e.to_string().trim_start_matches("Error: ").to_string()))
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
    /// The true world, when the model is the real situation's (or shares its worlds).
    true_world: Option<usize>,
    /// The picture as data (`crate::view::ModelGraph`), with people's words
    /// for each constraint (`words`) when the model comes from a case.
    graph: ModelGraph,
    /// People's words of each world's constraints, in the order of `graph`.
    words: Vec<Vec<String>>,
    /// The picture as Graphviz DOT, with its legend (for export).
    dot: String,
    /// The same without the legend, for the page (which draws its own).
    /// Both are empty, and the graph lists no arrows, when the model has more
    /// than [`MAX_DRAWN_WORLDS`] worlds; `no_picture` then says why.
    picture_dot: String,
    /// Why there is no picture, when there is none.
    no_picture: Option<String>,
}

#[derive(Serialize)]
struct AgentData {
    /// The agent's name in formulas (`R`).
    name: String,
    /// The agent's name for people (`Robot`); the same as `name` for model files.
    label: String,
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

fn view(o: &mut Opened, chain: Vec<String>) -> Result<ViewData, Error> {
    let Perspective { state, considered, .. } = Perspective::along(&o.model.language, &o.model.state, &chain)?;
    let mut graph = ModelGraph::new(&o.model.language, &mut o.model.reasoner, &state);
    let words = crate::agents::world_words(&graph, o.words.as_ref());
    let worlds = graph.worlds.len();
    let no_picture = (worlds > MAX_DRAWN_WORLDS).then(|| {
        format!(
            "This model has {worlds} worlds: too many to draw (pictures have at most {MAX_DRAWN_WORLDS}). \
             Its worlds are listed below; a formula can still be checked on them."
        )
    });
    if no_picture.is_some() {
        graph.edges = Vec::new();
    }
    let (dot, picture_dot) = if no_picture.is_some() {
        (String::new(), String::new())
    } else {
        let words = o.words.as_ref().map(|_| words.as_slice());
        let options = DotOptions { words, true_world: o.true_world, legend: true };
        (graph.to_dot_with(&options), graph.to_dot_with(&DotOptions { legend: false, ..options }))
    };
    Ok(ViewData {
        perspective: chain,
        designated: state.designated().to_vec(),
        considered,
        true_world: o.true_world,
        graph,
        words,
        dot,
        picture_dot,
        no_picture,
    })
}

fn agents_data(language: &Language, words: Option<&StateWords>) -> Vec<AgentData> {
    language
        .agents()
        .iter()
        .enumerate()
        .map(|(a, n)| AgentData {
            name: n.clone(),
            label: words.and_then(|w| w.agents.get(a)).cloned().unwrap_or_else(|| n.clone()),
            colour: agent_colour(a),
        })
        .collect()
}

/// Open a model and describe it (`{handle, description, agents, formulas, view}`).
fn open_model(mut o: Opened, chain: Vec<String>) -> Result<LoadedData, Error> {
    let agents = agents_data(&o.model.language, o.words.as_ref());
    let mut formulas = Vec::with_capacity(o.model.formulas.len());
    {
        let LoadedModel { language, reasoner, state, formulas: file_formulas, .. } = &mut o.model;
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
    let view = view(&mut o, chain)?;
    let description = o.model.description.clone();
    let handle = keep_model(o)?;
    Ok(LoadedData { handle, description, agents, formulas, view })
}

// -------------------------------------------------- model functions --

/// Parse a model file (`docs/formats.md`) and keep it open.
///
/// `file` names it in error locations (default `model.json`). Returns
/// `{ok, handle, description, agents: [{name, label, colour}], formulas: [{text,
/// display, description, expect, holds}], view}` where `view` is the outside
/// view (as [`model_view`]), or `{ok: false, error}` naming the JSON path.
#[wasm_bindgen]
pub fn load_model(text: String, file: Option<String>) -> JsValue {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| "model.json".to_string());
    reply(
        load_model_file_text(&text, &file)
            .and_then(|model| open_model(Opened { model, words: None, true_world: None }, Vec::new())),
    )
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
        with_model(handle, |o| {
            let m = &mut o.model;
            let view = Perspective::along(&m.language, &m.state, &chain)?;
            let parsed = parse_formula_at(&formula, &mut m.language, "formula")?;
            let (reading, state) = (view.reading(&parsed), view.state);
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
/// outside view): `{ok, perspective, designated, considered, true_world,
/// graph, words, dot, picture_dot}` (`picture_dot`: the DOT without its legend).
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

/// The open model as a model file (`docs/formats.md`), e.g. to download a
/// run's state; `""` for an unknown handle.
#[wasm_bindgen]
pub fn model_file(handle: u32) -> String {
    with_model(handle, |o| Ok(o.model.to_json())).unwrap_or_default()
}

#[derive(Serialize)]
struct SubplansData {
    world: usize,
    name: String,
    /// The decision variables, for people.
    variables: Vec<String>,
    /// The feasible subplans (at most [`MAX_LISTED_SUBPLANS`]): one value name per variable.
    plans: Vec<Vec<String>>,
    /// How many there are in all.
    count: usize,
}

/// The feasible subplans of one world's knowledge base (paper, "Task
/// Representation & Encoding"): `{ok, world, name, variables, plans, count}`.
#[wasm_bindgen]
pub fn world_subplans(handle: u32, world: u32) -> JsValue {
    reply(with_model(handle, |o| {
        let m = &mut o.model;
        let w = world as usize;
        if w >= m.state.model().len() {
            return Err(Error::invalid("world", format!("no world {w} (the model has {})", m.state.model().len())));
        }
        let kb = m.state.model().kb(w);
        let plans = feasible_subplans(&m.language, &mut m.reasoner, kb)?;
        let vars = m.language.vocabulary().variables();
        let words = o.words.as_ref();
        let variables = vars
            .iter()
            .enumerate()
            .map(|(i, v)| words.and_then(|x| x.variables.get(i)).cloned().unwrap_or_else(|| v.name.clone()))
            .collect();
        let name_of = |v: usize, d: u32| -> String {
            words
                .and_then(|x| x.values.get(v))
                .and_then(|vs| vs.get(d as usize))
                .cloned()
                .or_else(|| vars.get(v).and_then(|x| x.values.get(d as usize)).cloned())
                .unwrap_or_default()
        };
        let count = plans.len();
        let plans = plans
            .iter()
            .take(MAX_LISTED_SUBPLANS)
            .map(|p| p.iter().enumerate().map(|(v, &d)| name_of(v, d)).collect())
            .collect();
        Ok(SubplansData { world: w, name: m.state.model().name(w).to_string(), variables, plans, count })
    }))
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

// ------------------------------------------------------------ cases --

/// Check a case registry (`domains/index.json`): `{ok, families: [{id, name,
/// description}], cases: [{id, family, file}]}`, or the error naming the field.
#[wasm_bindgen]
pub fn case_index(text: String, file: Option<String>) -> JsValue {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| "index.json".to_string());
    reply(CaseIndex::parse(&text, &file))
}

/// Load a case file (`domains/README.md`) and describe it, without keeping
/// it: `{ok, id, name, family, description, expected_behaviour, agents:
/// [{name, label, colour}], ego, constraints, checks: [{formula, expect,
/// actual, why}]}`, or `{ok: false, error}` naming the file and JSON path.
#[wasm_bindgen]
pub fn case_info(text: String, file: Option<String>, id: Option<String>) -> JsValue {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| "case.json".to_string());
    let id = id.filter(|f| !f.is_empty()).unwrap_or_else(|| file.trim_end_matches(".json").to_string());
    reply(load_case(&text, &file, &id).map(|mut c| CaseSummary::of(&mut c)))
}

/// The parameters of a random task as the page sends them (`docs/generator.md`).
#[derive(Deserialize)]
struct RandomTaskConfig {
    variables: u32,
    domain: u32,
    orderings: u32,
    constraints: u32,
    diff: u32,
    #[serde(default)]
    seed: Option<SeedValue>,
    /// `random` (default), `ego` or `other`.
    #[serde(default)]
    knower: Option<String>,
}

#[derive(Serialize)]
struct GeneratedCase {
    /// The case id, e.g. `random/v3-d2-o4-c3-diff1-s0`.
    id: String,
    name: String,
    /// The case file (open it with [`open_run`]).
    text: String,
    /// The most orderings these dimensions allow.
    max_orderings: u32,
}

#[derive(Serialize)]
struct RandomLimits {
    variables: [u32; 2],
    domain: [u32; 2],
    constraints: [u32; 2],
    diff: [u32; 2],
    /// Who may know the private constraints, the default first.
    knowers: Vec<&'static str>,
    /// The generator's defaults.
    defaults: RandomTask,
}

/// The ranges of the random task generator's parameters and its defaults:
/// `{ok, variables: [min, max], domain, constraints, diff, knowers, defaults}`
/// (orderings: 0 to (variables − 1) · domain²).
#[wasm_bindgen]
pub fn random_limits() -> JsValue {
    reply(Ok(RandomLimits {
        variables: [MIN_RANDOM_VARIABLES, MAX_RANDOM_VARIABLES],
        domain: [MIN_RANDOM_DOMAIN, MAX_RANDOM_DOMAIN],
        constraints: [0, MAX_RANDOM_CONSTRAINTS],
        diff: [0, MAX_RANDOM_DIFF],
        knowers: Knower::ALL.iter().map(|k| k.name()).collect(),
        defaults: RandomTask::default(),
    }))
}

/// Generate a random sequential task (`{variables, domain, orderings,
/// constraints, diff, seed, knower}`, seed a number or decimal string): `{ok, id,
/// name, text, max_orderings}`, the same text for the same parameters, or
/// the error naming the parameter.
#[wasm_bindgen]
pub fn generate_case(params: JsValue) -> JsValue {
    reply(from_js::<RandomTaskConfig>(params, "random task").and_then(|p| {
        let seed = match p.seed {
            None => 0,
            Some(SeedValue::Number(n)) => n,
            Some(SeedValue::Text(t)) => t
                .trim()
                .parse::<u64>()
                .map_err(|_| Error::invalid("seed", format!("{t:?} is not a whole number from 0 to 2^64 − 1")))?,
        };
        let knower = match p.knower.as_deref() {
            None | Some("") => Knower::Random,
            Some(k) => Knower::parse(k)
                .ok_or_else(|| Error::invalid("knower", format!("must be random, ego or other (got {k:?})")))?,
        };
        let task = RandomTask {
            variables: p.variables,
            domain: p.domain,
            orderings: p.orderings,
            constraints: p.constraints,
            diff: p.diff,
            seed,
            knower,
        };
        let text = task.generate()?;
        Ok(GeneratedCase { id: task.id(), name: task.name(), text, max_orderings: task.max_orderings() })
    }))
}

// ------------------------------------------------------------- runs --

/// An open run: the case it was opened from (to rewind it) and its session.
struct RunEntry {
    text: String,
    file: String,
    case: CaseSummary,
    session: RunSession,
}

/// The options of a run as the page sends them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RunConfig {
    /// One of `epike`, `pike`, `me` per agent, in the case's order.
    team: Vec<String>,
    #[serde(default)]
    iterations: Option<u32>,
    /// A number or a decimal string (seeds go up to 2^64 − 1).
    #[serde(default)]
    seed: Option<SeedValue>,
    #[serde(default)]
    max_steps: Option<u32>,
    /// Patience (`RunOptions::patience`); absent or null: none.
    #[serde(default)]
    patience: Option<u32>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum SeedValue {
    Number(u64),
    Text(String),
}

fn run_options(c: &RunConfig) -> Result<RunOptions, Error> {
    let d = RunOptions::default();
    let seed = match &c.seed {
        None => d.seed,
        Some(SeedValue::Number(n)) => *n,
        Some(SeedValue::Text(t)) => t
            .trim()
            .parse::<u64>()
            .map_err(|_| Error::invalid("seed", format!("{t:?} is not a whole number from 0 to 2^64 − 1")))?,
    };
    let iterations = c.iterations.unwrap_or(d.iterations);
    if iterations == 0 || iterations > MAX_ITERATIONS {
        return Err(Error::invalid("iterations", format!("between 1 and {MAX_ITERATIONS}, not {iterations}")));
    }
    let max_steps = c.max_steps.unwrap_or(d.max_steps);
    if max_steps == 0 || max_steps > MAX_STEPS {
        return Err(Error::invalid("max_steps", format!("between 1 and {MAX_STEPS}, not {max_steps}")));
    }
    if let Some(p) = c.patience.filter(|&p| p == 0 || p > MAX_PATIENCE) {
        return Err(Error::invalid("patience", format!("between 1 and {MAX_PATIENCE}, not {p}")));
    }
    Ok(RunOptions { iterations, seed, max_steps, keep_tree: None, patience: c.patience })
}

fn team_of(c: &RunConfig, agents: &[String]) -> Result<Vec<AgentKind>, Error> {
    if c.team.len() != agents.len() {
        return Err(Error::invalid(
            "team",
            format!("the case has {} agents ({}); the team names {}", agents.len(), agents.join(", "), c.team.len()),
        ));
    }
    c.team
        .iter()
        .enumerate()
        .map(|(i, k)| {
            AgentKind::parse(k)
                .ok_or_else(|| Error::invalid(format!("team[{i}]"), format!("{k:?} is not epike, pike or me")))
        })
        .collect()
}

/// The progress callback as a `stop` closure for the searches.
/// The progress callback `(done, total, steps, decision) → stop?` as the session's progress.
fn progress_fn(progress: &JsValue) -> impl FnMut(Progress) -> bool + '_ {
    let f = progress.is_function().then(|| progress.unchecked_ref::<ProgressCallback>());
    move |p: Progress| match f {
        Some(f) => f
            .call4(&JsValue::NULL, p.done, p.total, p.steps as u32, p.decision as u32)
            .map(|v| v.is_truthy())
            .unwrap_or(false),
        None => false,
    }
}

#[wasm_bindgen]
extern "C" {
    /// A JavaScript function (the page's progress callback).
    #[wasm_bindgen(typescript_type = "Function")]
    type ProgressCallback;

    #[wasm_bindgen(method, catch, js_name = call)]
    fn call4(this: &ProgressCallback, this_arg: &JsValue, a: u32, b: u32, c: u32, d: u32) -> Result<JsValue, JsValue>;
}

impl RunEntry {
    fn new(text: String, file: String, id: String, config: &RunConfig) -> Result<RunEntry, Error> {
        let mut case = load_case(&text, &file, &id)?;
        let info = CaseSummary::of(&mut case);
        let team = team_of(config, case.language.agents())?;
        let session = RunSession::new(case, &team, run_options(config)?)?;
        Ok(RunEntry { text, file, case: info, session })
    }
}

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
    /// Patience (`RunOptions::patience`), absent when none.
    #[serde(skip_serializing_if = "Option::is_none")]
    patience: Option<u32>,
    steps: usize,
    done: bool,
    #[serde(flatten)]
    status: &'a Status,
    /// The run record, as `epike run --json` prints it.
    record_json: String,
    /// The events so far (give them to [`open_run`] to replay the run).
    events: &'a [RunEvent],
    /// Per position p (0 = the start, p = after step p): the decisions asked for there.
    positions: Vec<Vec<usize>>,
    /// At a person's turn: what each person may do.
    people: &'a [Person],
    /// The decisions whose search tree is kept.
    trees: Vec<usize>,
}

fn run_data(handle: u32, run: &RunEntry) -> RunData<'_> {
    let (session, sim) = (&run.session, run.session.sim());
    let o = &sim.record.options;
    RunData {
        handle,
        case: &run.case,
        team: session.team(),
        seed: o.seed.to_string(),
        iterations: o.iterations,
        max_steps: o.max_steps,
        patience: o.patience,
        steps: session.steps(),
        done: sim.is_done(),
        status: session.status(),
        record_json: serde_json::to_string_pretty(&sim.record).unwrap_or_default(),
        events: session.events(),
        positions: session.positions(),
        people: session.people(),
        trees: session.trees(),
    }
}

fn reply_run(handle: u32, result: Result<(), Error>) -> JsValue {
    let data =
        result.and_then(|()| with_run(handle, |run| Ok(to_js(&Success { ok: true, value: &run_data(handle, run) }))));
    match data {
        Ok(v) => v,
        Err(e) => to_js(&Failure { ok: false, error: &ErrorData::from(&e) }),
    }
}

/// Set up a team on a case and keep the run open.
///
/// `text` is the case file (`domains/README.md`), `file` names it in errors,
/// `id` identifies the case (`breakfast/case1`). `config` is `{team:
/// ["epike"|"pike"|"me", …], iterations?, seed? (number or decimal string),
/// max_steps?}`. `events`, when given, are the events of an earlier run with
/// the same case and config, replayed now (see the module doc); `progress`
/// is called during their searches. Returns the run's data (as
/// [`run_data`]) or `{ok: false, error}`.
#[wasm_bindgen]
pub fn open_run(
    text: String,
    file: Option<String>,
    id: Option<String>,
    config: JsValue,
    events: JsValue,
    progress: JsValue,
) -> JsValue {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| "case.json".to_string());
    let id = id.filter(|f| !f.is_empty()).unwrap_or_else(|| file.trim_end_matches(".json").to_string());
    let opened = (|| {
        let open = REGISTRY.with(|r| r.borrow().runs.len());
        if open >= MAX_OPEN_RUNS {
            return Err(Error::limit("", format!("{open} runs are open (at most {MAX_OPEN_RUNS}): close one first")));
        }
        let config: RunConfig = from_js(config, "config")?;
        let events: Vec<RunEvent> =
            if events.is_undefined() || events.is_null() { Vec::new() } else { from_js(events, "events")? };
        let mut run = RunEntry::new(text, file, id, &config)?;
        run.session.replay(&events, None, &mut progress_fn(&progress))?;
        Ok(REGISTRY.with(|r| {
            let mut r = r.borrow_mut();
            let h = r.handle();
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
/// steps, done, status: "ready"|"acted"|"human_turn"|"needs_answer"|"done",
/// (from, to, question: for needs_answer), record_json, events, positions,
/// people: [{agent, label, options: [{action, words, kind}]}], trees}`.
#[wasm_bindgen]
pub fn run_data_of(handle: u32) -> JsValue {
    reply_run(handle, Ok(()))
}

/// Ask the team: one step (`to_end` false), or steps until the run ends or
/// a person must act or answer (`to_end` true). Returns the run's data.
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

/// A person's action at their turn: `action` is one of the `people[].options[].action`
/// texts, or `null` to wait (which ends the run if nobody else acts).
#[wasm_bindgen]
pub fn run_act(handle: u32, agent: String, action: Option<String>) -> JsValue {
    let r = with_run(handle, |run| run.session.act(&agent, action));
    reply_run(handle, r)
}

/// A person's answer to the waiting question: 0 yes, 1 no, 2 I don't know.
#[wasm_bindgen]
pub fn run_answer(handle: u32, answer: u8) -> JsValue {
    let r = with_run(handle, |run| run.session.answer(answer));
    reply_run(handle, r)
}

/// Go back to step `steps` for good: the run is replayed up to it and the
/// later steps are dropped (to take another way from there).
#[wasm_bindgen]
pub fn run_truncate(handle: u32, steps: u32, progress: JsValue) -> JsValue {
    let r = with_run(handle, |run| {
        let (team, options) = (run.session.team().to_vec(), run.session.sim().record.options);
        let (text, file, id) = (&run.text, &run.file, &run.case.id);
        let fresh = || RunSession::new(load_case(text, file, id)?, &team, options);
        run.session.truncate(steps as usize, fresh, &mut progress_fn(&progress))
    });
    reply_run(handle, r)
}

/// The run record as JSON text, exactly as `epike run CASE --json` prints it.
#[wasm_bindgen]
pub fn run_record_json(handle: u32) -> String {
    with_run(handle, |run| Ok(serde_json::to_string_pretty(&run.session.sim().record).unwrap_or_default()))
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

// ------------------------------------------------------------ decide --

#[wasm_bindgen]
extern "C" {
    /// `performance.now()` (ms; Node and browsers, windows and workers).
    #[wasm_bindgen(catch, js_namespace = performance, js_name = now)]
    fn performance_now() -> Result<f64, JsValue>;
}

/// `{iterations?, seed?}` of [`decide`] (as in a run's config).
#[derive(Deserialize)]
struct DecideConfig {
    #[serde(default)]
    iterations: Option<u32>,
    #[serde(default)]
    seed: Option<SeedValue>,
}

/// What [`decide`] returns.
#[derive(Serialize)]
struct DecideData {
    /// The agent that decided (the case's ego), as people call it.
    agent: String,
    /// The subroutine of Algorithm 1 that ran (`None`: nothing to search).
    subroutine: Option<String>,
    /// The chosen action (`None`: wait).
    action: Option<String>,
    /// The root's actions with scores and visits.
    root: Vec<RootAction>,
    iterations: u32,
    stop: Option<StopReason>,
    /// The decision's wall time by `performance.now()`, ms (loading the case
    /// is not in it); `null` where there is no `performance`.
    ms: Option<f64>,
    /// Nodes of the search tree.
    tree_nodes: usize,
    /// During the decision: reasoner queries, those answered from the cache,
    /// SAT solver calls, states interned, updates computed.
    queries: u64,
    cache_hits: u64,
    sat_calls: u64,
    states: usize,
    updates: u64,
}

/// The ego's first decision of an EPike team on a freshly loaded case,
/// without taking the step: the decision `epike bench --only decisions`
/// times (its search seeded with `seed` itself, so the same seed gives the
/// same decision as the bench's; a run mixes the step and the agent into
/// its seeds). For measuring the wasm build (`bench/wasm_decisions.mjs`).
/// `text`, `file`, `id` as for [`open_run`]; `config` is `{iterations?,
/// seed? (number or decimal string)}`. Returns `{ok, agent, subroutine,
/// action, root: [{action, score, visits}], iterations, stop, ms,
/// tree_nodes, queries, cache_hits, sat_calls, states, updates}` or `{ok:
/// false, error}`.
#[wasm_bindgen]
pub fn decide(text: String, file: Option<String>, id: Option<String>, config: JsValue) -> JsValue {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| "case.json".to_string());
    let id = id.filter(|f| !f.is_empty()).unwrap_or_else(|| file.trim_end_matches(".json").to_string());
    reply((|| {
        let c: DecideConfig = if config.is_undefined() || config.is_null() {
            DecideConfig { iterations: None, seed: None }
        } else {
            from_js(config, "config")?
        };
        let options = run_options(&RunConfig {
            team: Vec::new(),
            iterations: c.iterations,
            seed: c.seed,
            max_steps: None,
            patience: None,
        })?;
        let (iterations, seed) = (options.iterations, options.seed);
        let case = load_case(&text, &file, &id)?;
        let ego = case.ego;
        let team = vec![AgentKind::Epike; case.language.agents().len()];
        let mut sim = Simulation::new(case, &team, options)?;
        let agent = sim.agents.get(ego.0 as usize).ok_or_else(|| Error::invalid("ego", "not an agent of the team"))?;
        let (r0, w0) = (sim.ws.reasoner.stats(), sim.ws.stats());
        let start = performance_now().ok();
        let d = agent.decide(&mut sim.ws, iterations, StdRng::seed_from_u64(seed), true, &mut |_| false);
        let ms = start.and_then(|t| performance_now().ok().map(|now| now - t));
        let (r1, w1) = (sim.ws.reasoner.stats(), sim.ws.stats());
        let language = &sim.ws.language;
        Ok(DecideData {
            agent: sim.text.agent(ego).to_string(),
            subroutine: d.goal.map(|g| format!("{g:?}")),
            action: d.act.as_ref().map(|a| a.text(language)),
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

/// Which state of a run to look at.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateSpec {
    /// After this many steps (default: the last).
    #[serde(default)]
    step: Option<usize>,
    /// `truth` (the real situation), `agent` (that agent's own state) or
    /// `node` (a node of a decision's search tree).
    of: String,
    #[serde(default)]
    agent: Option<String>,
    #[serde(default)]
    decision: Option<usize>,
    #[serde(default)]
    node: Option<usize>,
}

#[derive(Serialize)]
struct RunStateData {
    #[serde(flatten)]
    model: LoadedData,
    of: String,
    step: usize,
    /// The perspective the state is already in (a tree node's chain, names).
    chain: Vec<String>,
    /// The same, for people ("Robot", "Human").
    chain_labels: Vec<String>,
    /// For an agent's state: the perspective that shows what it believes.
    suggested_perspective: Vec<String>,
    /// For a node: its kind, action, score and visits.
    node: Option<TreeNodeData>,
}

fn find_tree(run: &RunEntry, decision: usize) -> Result<&Tree, Error> {
    if decision >= run.session.sim().record.decisions.len() {
        return Err(Error::invalid("decision", format!("no decision {decision} in this run")));
    }
    run.session.sim().tree(decision).ok_or_else(|| {
        let d = &run.session.sim().record.decisions[decision];
        if d.subroutine.is_none() || d.iterations == 0 {
            Error::invalid("decision", format!("decision {decision} needed no search, so it has no tree"))
        } else {
            let why = if run.session.sim().trees_let_go() {
                "the run's states filled the storage limit, so its trees were let go".to_string()
            } else {
                format!("more than {MAX_KEPT_TREE_NODES} nodes kept already")
            };
            Error::limit("decision", format!("the tree of decision {decision} was not kept ({why})"))
        }
    })
}

/// Open a state of a run as a model of its own (see the module doc):
/// `spec` is `{of: "truth"|"agent"|"node", step?, agent?, decision?, node?}`.
/// Returns what [`load_model`] returns, plus `{of, step, chain,
/// chain_labels, suggested_perspective, node}`; the model's words are the
/// case's, and for the real situation (and agents' states that share its
/// worlds) `view.true_world` is marked. Drop the model when done.
#[wasm_bindgen]
pub fn run_state(handle: u32, spec: JsValue) -> JsValue {
    reply(from_js::<StateSpec>(spec, "state").and_then(|spec| {
        let (opened, of, step, chain, chain_labels, suggested, node) = with_run(handle, |run| {
            let last = run.session.steps();
            let step = spec.step.unwrap_or(last);
            let Some(snap) = run.session.sim().history().get(step).cloned() else {
                return Err(Error::invalid("step", format!("no step {step}: the run has {last} steps")));
            };
            let truth = run.session.sim().ws.state(snap.truth).clone();
            let true_world = truth.designated().first().copied();
            let (state, chain, suggested, node, tw) = match spec.of.as_str() {
                "truth" => (truth.clone(), vec![], vec![], None, true_world),
                "agent" => {
                    let name = spec.agent.clone().unwrap_or_default();
                    let a = run.session.agent(&name)?;
                    let Some(&id) = snap.agents.get(a.0 as usize) else {
                        return Err(Error::invalid("agent", format!("no state for agent {name}")));
                    };
                    let s = run.session.sim().ws.state(id).clone();
                    let same = s.model().kbs() == truth.model().kbs() && s.model().order() == truth.model().order();
                    (s, vec![], vec![name], None, if same { true_world } else { None })
                }
                "node" => {
                    let d = spec.decision.ok_or_else(|| Error::invalid("decision", "which decision's tree?"))?;
                    let n = spec.node.ok_or_else(|| Error::invalid("node", "which node?"))?;
                    let tree = find_tree(run, d)?;
                    if n >= tree.nodes.len() {
                        return Err(Error::invalid("node", format!("no node {n} (the tree has {})", tree.nodes.len())));
                    }
                    let s = run.session.sim().ws.state(tree.nodes[n].state).clone();
                    let data = node_data(run, tree, n);
                    let chain = data.chain.clone();
                    (s, chain, vec![], Some(data), None)
                }
                other => return Err(Error::invalid("of", format!("{other:?} is not truth, agent or node"))),
            };
            let sim = run.session.sim();
            let words = StateWords::of(&sim.ws.language, &sim.ws.reasoner, &sim.text, &state);
            let file = write_model(
                &run.session.sim().ws.language,
                &run.session.sim().ws.reasoner,
                &state,
                Some(&run.case.name),
                &[],
            );
            let model = load_model_file_text(&file, "state.json")?;
            let labels = chain.iter().map(|n| label_of(run, n)).collect();
            Ok((
                Opened { model, words: Some(words), true_world: tw },
                spec.of.clone(),
                step,
                chain,
                labels,
                suggested,
                node,
            ))
        })?;
        let model = open_model(opened, Vec::new())?;
        Ok(RunStateData { model, of, step, chain, chain_labels, suggested_perspective: suggested, node })
    }))
}

fn label_of(run: &RunEntry, name: &str) -> String {
    run.session
        .sim()
        .ws
        .language
        .agent(name)
        .map(|a| run.session.sim().text.agent(a).to_string())
        .unwrap_or_else(|| name.to_string())
}

/// A node of a search tree as the page shows it.
#[derive(Serialize)]
struct TreeNodeData {
    #[serde(flatten)]
    view: NodeView,
    /// The action in the case's words (split nodes).
    words: Option<String>,
    /// The perspective chain without repeats (`R R H` is `R H`: an agent
    /// believes what it believes it believes).
    chain: Vec<String>,
    /// The same for people: "Robot thinks Human thinks".
    chain_words: String,
    /// Actions from the root.
    depth: u32,
    /// All children in the tree (the view may show fewer).
    child_count: usize,
}

fn node_data(run: &RunEntry, tree: &Tree, id: usize) -> TreeNodeData {
    decorate_node(run, tree, tree.node_view(&run.session.sim().ws.language, id))
}

fn decorate_node(run: &RunEntry, tree: &Tree, view: NodeView) -> TreeNodeData {
    let n = &tree.nodes[view.id];
    let words = match (&n.act, n.agent) {
        (Some(act), Some(a)) => Some(act_words(&run.session.sim().ws.language, &run.session.sim().text, a, act)),
        _ => None,
    };
    let chain = chain_without_repeats(&view.perspective);
    let labels: Vec<String> = chain.iter().map(|a| label_of(run, a)).collect();
    let chain_words = chain_words(&labels);
    TreeNodeData { depth: n.depth, child_count: tree.children_of(view.id).len(), words, chain, chain_words, view }
}

#[derive(Serialize)]
struct TreeData {
    decision: usize,
    /// The decision as recorded (agent, subroutine, action, root actions, iterations, stop).
    record: serde_json::Value,
    /// Nodes in the whole tree.
    total_nodes: usize,
    /// The nodes shown: breadth-first from the root, most visited children first.
    nodes: Vec<TreeNodeData>,
}

/// The search tree of a decision as data: `{ok, decision, record, total_nodes,
/// nodes: [{id, parent, kind, agent, action, words, view, perspective,
/// chain_words, score, visits, terminal, revision, state, children, depth,
/// child_count}]}` with at most `max_nodes` nodes of at least `min_visits`
/// visits (breadth-first, most visited children first).
#[wasm_bindgen]
pub fn run_tree(handle: u32, decision: u32, max_nodes: u32, min_visits: u32) -> JsValue {
    reply(with_run(handle, |run| {
        let d = decision as usize;
        let tree = find_tree(run, d)?;
        let max = (max_nodes as usize).clamp(1, MAX_TREE_VIEW_NODES);
        let views = tree.view(&run.session.sim().ws.language, max, min_visits);
        let nodes = views.into_iter().map(|v| decorate_node(run, tree, v)).collect();
        let record = serde_json::to_value(&run.session.sim().record.decisions[d]).unwrap_or_default();
        Ok(TreeData { decision: d, record, total_nodes: tree.nodes.len(), nodes })
    }))
}

/// The search tree of a decision as Graphviz DOT (the paper's node shapes;
/// as `epike tree` draws it), at most `max_nodes` nodes; `""` when there is none.
#[wasm_bindgen]
pub fn run_tree_dot(handle: u32, decision: u32, max_nodes: u32, min_visits: u32) -> String {
    with_run(handle, |run| {
        let tree = find_tree(run, decision as usize)?;
        let max = (max_nodes as usize).clamp(1, MAX_TREE_VIEW_NODES);
        Ok(tree_dot(&tree.view(&run.session.sim().ws.language, max, min_visits)))
    })
    .unwrap_or_default()
}
