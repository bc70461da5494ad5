//! Fuzz target: case files as raw bytes (format: `domains/README.md`,
//! schema: `domains/case.schema.json`). The loader returns a case or an
//! error, never panics; a case that loads has its checks evaluated and each
//! agent's initial state taken (`docs/algorithm.md`, "Cases").
#![no_main]

use epike::cases::load_case;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(mut case) = load_case(text, "fuzz.json", "fuzz") else { return };
    let _ = case.run_checks();
    for a in case.language.agent_ids() {
        let _ = case.initial_state_of(a);
    }
});
