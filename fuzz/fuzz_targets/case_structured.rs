//! Fuzz target: structure-aware cases (`epike_fuzz::case_gen`). The input
//! is drawn into a small case — variables, values, time points, orderings,
//! constraints, agents, beliefs or an explicit model, history, checks —
//! written as a case file and loaded; a case that loads has its checks
//! evaluated and a team of EPike and Pike agents run on it (paper,
//! "Experiment Results"; `docs/algorithm.md`, "The team simulator") with a
//! tiny iteration budget and step cap, seeded from the input, so the same
//! input always makes the same run.
#![no_main]

use epike::agents::run_team;
use epike::cases::load_case;
use epike_fuzz::case_gen::CaseSpec;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|spec: CaseSpec| {
    let text = spec.to_json();
    let Ok(mut case) = load_case(&text, "fuzz.json", "fuzz") else { return };
    let _ = case.run_checks();
    let _ = run_team(case, &spec.team(), spec.run_options());
});
