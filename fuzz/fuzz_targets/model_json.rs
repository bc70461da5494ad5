//! Fuzz target: model files as raw bytes (format: `docs/formats.md`). The
//! loader returns a model or an error, never panics. A model that loads has
//! its formulas evaluated, and it is written back as a model file
//! (`epike::files::write_model`), which must load again and give every
//! formula the same truth value.
#![no_main]

use epike::files::load_model;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(mut m) = load_model(text, "fuzz.json") else { return };
    let truth: Vec<bool> =
        m.formulas.iter().map(|f| m.state.satisfies(&m.language, &mut m.reasoner, &f.formula)).collect();
    let written = m.to_json();
    let mut back = load_model(&written, "written.json")
        .unwrap_or_else(|e| panic!("the written model does not load: {}\n{written}", e.report()));
    assert_eq!(back.formulas.len(), m.formulas.len(), "formulas lost in writing:\n{written}");
    for (f, want) in back.formulas.iter().zip(&truth) {
        let got = back.state.satisfies(&back.language, &mut back.reasoner, &f.formula);
        assert_eq!(got, *want, "{}: another truth value after writing and loading:\n{written}", f.text);
    }
});
