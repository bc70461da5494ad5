//! Fuzz target: action files as raw bytes (format: `docs/formats.md`),
//! applied as updates (paper, "Dynamic Model of Evolution") to each example
//! model of `domains/models/` (`epike_fuzz::fixtures::MODELS`), as
//! `epike update MODEL ACTION` does. Loading and applying return a result or
//! an error, never panic; an updated state has the model's formulas
//! evaluated, and is written as a model file that must load again.
#![no_main]

use epike::files::{apply_actions, load_actions, load_model};
use epike_fuzz::fixtures::{model, MODELS};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // Text that is not JSON is refused by serde_json before any model is
    // looked at, whatever the model: skip the model loads (most of the time).
    if serde_json::from_str::<serde_json::Value>(text).is_err() {
        return;
    }
    for (i, (name, _)) in MODELS.iter().enumerate() {
        let mut m = model(i);
        let Ok(actions) = load_actions(text, "fuzz.json", &mut m.language) else { continue };
        let Ok(state) = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions) else { continue };
        m.state = state;
        for f in &m.formulas {
            let _ = m.state.satisfies(&m.language, &mut m.reasoner, &f.formula);
        }
        let written = m.to_json();
        if let Err(e) = load_model(&written, "written.json") {
            panic!("{name}: the updated model does not load: {}\n{written}", e.report());
        }
    }
});
