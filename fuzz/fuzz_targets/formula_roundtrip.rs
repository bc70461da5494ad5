//! Fuzz target: the formula parser and printer (`docs/formats.md`,
//! "Formula syntax"; paper, "Conditional Doxastic Logic on Knowledge Bases").
//! The input is formula text, parsed in the language of every fixture
//! (`epike_fuzz::fixtures`). Parsing never panics; a formula that parses
//! prints as text that parses back to the same formula, and printing that
//! one again gives the same text (printing is a fixed point).
#![no_main]

use epike::logic::parse_formula;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    for base in epike_fuzz::fixtures::languages() {
        let mut language = base.clone();
        let Ok(formula) = parse_formula(text, &mut language) else { continue };
        let printed = formula.display(&language).to_string();
        let again = parse_formula(&printed, &mut language)
            .unwrap_or_else(|e| panic!("{text:?} printed as {printed:?}, which does not parse: {}", e.message));
        assert_eq!(formula, again, "{text:?} printed as {printed:?}, which parses to another formula");
        let reprinted = again.display(&language).to_string();
        assert_eq!(printed, reprinted, "{text:?}: printing is not a fixed point");
    }
});
