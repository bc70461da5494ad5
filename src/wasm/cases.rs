//! Bindings for cases, limits and random tasks (see `src/wasm.rs`).

use super::{parse, reply, reply_in};
use crate::agents::{file_and_id, Limits, RandomLimits, RandomTaskParams, RandomTaskRequest};
use crate::cases::{load_case, CaseIndex, CaseSummary, RandomTask};
use wasm_bindgen::prelude::*;

/// Check a case registry (`domains/index.json`): `{ok, families, cases}`.
#[wasm_bindgen]
pub fn case_index(text: String, file: Option<String>) -> JsValue {
    let (file, _) = file_and_id(file, None, "index.json");
    reply_in(&text, &file, CaseIndex::parse(&text, &file))
}

/// Load a case file and describe it without keeping it (`crate::cases::CaseSummary::of_text`).
#[wasm_bindgen]
pub fn case_info(text: String, file: Option<String>, id: Option<String>) -> JsValue {
    let (file, id) = file_and_id(file, id, "case.json");
    reply_in(&text, &file, load_case(&text, &file, &id).map(|mut c| CaseSummary::of_text(&mut c, &text)))
}

/// The limits and defaults of runs and random tasks, and every wire name's label (`crate::agents::Limits`).
#[wasm_bindgen]
pub fn limits() -> JsValue {
    reply(Ok(Limits::new()))
}

/// The random task generator's ranges and defaults (`crate::agents::RandomLimits`).
#[wasm_bindgen]
pub fn random_limits() -> JsValue {
    reply(Ok(RandomLimits::new()))
}

/// A random task's parameters from its id (`crate::agents::RandomTaskParams`), or the error naming the bad part.
#[wasm_bindgen]
pub fn random_task_of_id(id: String) -> JsValue {
    reply(RandomTask::from_id(&id).map(|t| RandomTaskParams::from(&t)))
}

/// Generate a random task (`crate::agents::RandomTaskRequest::generate`).
#[wasm_bindgen]
pub fn generate_case(params: JsValue) -> JsValue {
    reply(parse::<RandomTaskRequest>(params, "random task").and_then(|r| r.generate()))
}
