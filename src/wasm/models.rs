//! Bindings for models: model files and states of runs (see `src/wasm.rs`).

use super::{from_js, keep_model, names, reply, reply_in, with_model, Opened, REGISTRY};
use crate::error::Error;
use crate::files::load_model as load_model_file_text;
use crate::view::{
    evaluate as evaluate_at, formula_truths, model_agents, model_view as view_of, world_subplans as subplans_of,
    FormulaTruth, ModelAgent, ModelView,
};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// What [`load_model`] and [`run_state`] return about a model.
#[derive(Serialize)]
pub(super) struct LoadedData {
    handle: u32,
    description: Option<String>,
    agents: Vec<ModelAgent>,
    formulas: Vec<FormulaTruth>,
    view: ModelView,
}

pub(super) fn open_model(mut o: Opened) -> Result<LoadedData, Error> {
    let agents = model_agents(&o.model.language, o.words.as_ref());
    let formulas = formula_truths(&mut o.model);
    let view = view_of(&mut o.model, Vec::new(), o.words.as_ref(), o.true_world)?;
    let description = o.model.description.clone();
    Ok(LoadedData { handle: keep_model(o)?, description, agents, formulas, view })
}

/// Parse a model file (`docs/formats.md`; `file` names it in errors, default
/// `model.json`) and keep it open: `{ok, handle, description, agents: [{name,
/// label, colour}], formulas: [{text, display, description, expect, holds}],
/// view}` (`view` as [`model_view`] gives it).
#[wasm_bindgen]
pub fn load_model(text: String, file: Option<String>) -> JsValue {
    let (file, _) = names(file, None, "model.json");
    let opened = load_model_file_text(&text, &file);
    reply_in(&text, &file, opened.and_then(|model| open_model(Opened { model, words: None, true_world: None })))
}

/// Evaluate a formula typed by a person (`crate::view::Evaluation`): `{ok, text, display,
/// reading, perspective, worlds: [{index, name, holds}], matching, designated, holds}`.
#[wasm_bindgen]
pub fn evaluate(handle: u32, formula: String, perspective: JsValue) -> JsValue {
    reply(
        from_js(perspective, "perspective")
            .and_then(|chain| with_model(handle, |o| evaluate_at(&mut o.model, &formula, chain))),
    )
}

/// The picture of an open model from a perspective (`crate::view::ModelView`): `{ok,
/// perspective, designated, considered, true_world, graph, words, dot, picture_dot, no_picture}`.
#[wasm_bindgen]
pub fn model_view(handle: u32, perspective: JsValue) -> JsValue {
    reply(
        from_js(perspective, "perspective")
            .and_then(|chain| with_model(handle, |o| view_of(&mut o.model, chain, o.words.as_ref(), o.true_world))),
    )
}

/// The Graphviz DOT of an open model from a perspective; `""` for an unknown handle or agent.
#[wasm_bindgen]
pub fn model_dot(handle: u32, perspective: JsValue) -> String {
    from_js(perspective, "perspective")
        .and_then(|chain| with_model(handle, |o| view_of(&mut o.model, chain, o.words.as_ref(), o.true_world)))
        .map(|v| v.dot)
        .unwrap_or_default()
}

/// The open model as a model file (`docs/formats.md`); `""` for an unknown handle.
#[wasm_bindgen]
pub fn model_file(handle: u32) -> String {
    with_model(handle, |o| Ok(o.model.to_json())).unwrap_or_default()
}

/// The feasible subplans of one world's KB (`crate::view::SubplanList`): `{ok, world, name, variables, plans, count}`.
#[wasm_bindgen]
pub fn world_subplans(handle: u32, world: u32) -> JsValue {
    reply(with_model(handle, |o| subplans_of(&mut o.model, world as usize, o.words.as_ref())))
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
