//! Bindings for models: model files and states of runs (see `src/wasm.rs`).

use super::{count, free, from_js, keep_model, reply, reply_in, with};
use crate::agents::{file_and_id, OpenModel};
use wasm_bindgen::prelude::*;

/// Parse a model file (`docs/formats.md`) and keep it open: its handle and `crate::agents::ModelSummary`.
#[wasm_bindgen]
pub fn load_model(text: String, file: Option<String>) -> JsValue {
    let (file, _) = file_and_id(file, None, "model.json");
    let opened = OpenModel::load(&text, &file).and_then(|mut m| m.summary().map(|s| (m, s)));
    reply_in(&text, &file, opened.and_then(|(m, s)| keep_model(m, s)))
}

/// Evaluate a formula typed by a person from a perspective (`crate::view::Evaluation`).
#[wasm_bindgen]
pub fn evaluate(handle: u32, formula: String, perspective: JsValue) -> JsValue {
    reply(
        from_js(perspective, "perspective")
            .and_then(|chain| with(handle, |m: &mut OpenModel| m.evaluate(&formula, chain))),
    )
}

/// The picture of an open model from a perspective (`crate::view::ModelView`).
#[wasm_bindgen]
pub fn model_view(handle: u32, perspective: JsValue) -> JsValue {
    reply(from_js(perspective, "perspective").and_then(|chain| with(handle, |m: &mut OpenModel| m.view(chain))))
}

/// The Graphviz DOT of an open model from a perspective; `""` for an unknown handle or agent.
#[wasm_bindgen]
pub fn model_dot(handle: u32, perspective: JsValue) -> String {
    let view = from_js(perspective, "perspective").and_then(|chain| with(handle, |m: &mut OpenModel| m.view(chain)));
    view.map(|v| v.dot).unwrap_or_default()
}

/// The open model as a model file (`docs/formats.md`); `""` for an unknown handle.
#[wasm_bindgen]
pub fn model_file(handle: u32) -> String {
    with(handle, |m: &mut OpenModel| Ok(m.file())).unwrap_or_default()
}

/// The feasible subplans of one world's KB (`crate::view::SubplanList`).
#[wasm_bindgen]
pub fn world_subplans(handle: u32, world: u32) -> JsValue {
    reply(with(handle, |m: &mut OpenModel| m.subplans(world as usize)))
}

/// Close an open model; false when the handle was not open.
#[wasm_bindgen]
pub fn drop_model(handle: u32) -> bool {
    free::<OpenModel>(handle)
}

/// How many models are open.
#[wasm_bindgen]
pub fn open_models() -> usize {
    count::<OpenModel>()
}
