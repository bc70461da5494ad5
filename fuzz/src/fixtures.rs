//! The fixed inputs of the targets: the example model files of
//! `domains/models/` (format: `docs/formats.md`) and the languages of a few
//! example cases (format: `domains/README.md`), built into the binaries so
//! that a target needs no file at run time.

use epike::cases::load_case;
use epike::files::{load_model, LoadedModel};
use epike::logic::Language;
use std::sync::OnceLock;

/// The example model files: (file name, text).
pub const MODELS: &[(&str, &str)] = &[
    ("breakfast_case1.json", include_str!("../../domains/models/breakfast_case1.json")),
    ("breakfast_case2.json", include_str!("../../domains/models/breakfast_case2.json")),
    ("figure1.json", include_str!("../../domains/models/figure1.json")),
];

/// Case files whose languages the formula target parses with: one per family
/// (file name, text); each has named constraints, orderings and its own words.
pub const CASES: &[(&str, &str)] = &[
    ("breakfast/case3.json", include_str!("../../domains/breakfast/case3.json")),
    ("sar/three_rooms.json", include_str!("../../domains/sar/three_rooms.json")),
    ("word_puzzle/hat_or_cap.json", include_str!("../../domains/word_puzzle/hat_or_cap.json")),
];

/// Load example model `i` of [`MODELS`]; they are known to load.
pub fn model(i: usize) -> LoadedModel {
    let (name, text) = MODELS[i];
    load_model(text, name).unwrap_or_else(|e| panic!("fixture {name} does not load: {}", e.report()))
}

/// The languages of [`MODELS`] and [`CASES`], loaded once; clone one before
/// parsing with it, since parsing interns constraints.
pub fn languages() -> &'static [Language] {
    static LANGUAGES: OnceLock<Vec<Language>> = OnceLock::new();
    LANGUAGES.get_or_init(|| {
        let mut out: Vec<Language> = (0..MODELS.len()).map(|i| model(i).language).collect();
        for (name, text) in CASES {
            let case =
                load_case(text, name, name).unwrap_or_else(|e| panic!("fixture {name} does not load: {}", e.report()));
            out.push(case.language);
        }
        out
    })
}
