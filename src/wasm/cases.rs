//! Bindings for cases, limits and random tasks (see `src/wasm.rs`).

use super::{names, reply, reply_in};
use crate::agents::{Limits, RandomLimits, RandomTaskParams, RandomTaskRequest};
use crate::cases::{load_case, CaseIndex, CaseSummary, RandomTask};
use crate::error::Error;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// Check a case registry (`domains/index.json`): `{ok, families, cases}`.
#[wasm_bindgen]
pub fn case_index(text: String, file: Option<String>) -> JsValue {
    let (file, _) = names(file, None, "index.json");
    reply_in(&text, &file, CaseIndex::parse(&text, &file))
}

/// Load a case file and describe it without keeping it (`crate::cases::CaseSummary`).
#[wasm_bindgen]
pub fn case_info(text: String, file: Option<String>, id: Option<String>) -> JsValue {
    let (file, id) = names(file, id, "case.json");
    reply_in(&text, &file, load_case(&text, &file, &id).map(|mut c| CaseSummary::of(&mut c)))
}

/// The limits and defaults of runs and random tasks, and the labels of every
/// wire name (`crate::agents::Limits`): `{ok, run, random, labels}`.
#[wasm_bindgen]
pub fn limits() -> JsValue {
    reply(Ok(Limits::new()))
}

/// The random task generator's ranges and defaults (`crate::agents::RandomLimits`).
#[wasm_bindgen]
pub fn random_limits() -> JsValue {
    reply(Ok(RandomLimits::new()))
}

/// A random task's parameters named by its id (`random/v3-d2-o4-c3-diff1-s0`):
/// `{ok, variables, domain, orderings, constraints, diff, seed, knower}`, or the error naming the bad part.
#[wasm_bindgen]
pub fn random_task_of_id(id: String) -> JsValue {
    reply(RandomTask::from_id(&id).map(|t| RandomTaskParams::from(&t)))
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

/// Generate a random task (`crate::agents::RandomTaskRequest`): `{ok, id, name, text, max_orderings}`.
#[wasm_bindgen]
pub fn generate_case(params: JsValue) -> JsValue {
    let request = serde_wasm_bindgen::from_value::<RandomTaskRequest>(params)
        .map_err(|e| Error::invalid("random task", e.to_string().trim_start_matches("Error: ").to_string()));
    reply(request.and_then(|p| p.task()).and_then(|task| {
        let text = task.generate()?;
        Ok(GeneratedCase { id: task.id(), name: task.name(), text, max_orderings: task.max_orderings() })
    }))
}
