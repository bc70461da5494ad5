//! The line and column of an error in its file's text (`Error::position_in`):
//! JSON syntax errors, field errors of the case and model loaders, and
//! formulas that do not parse, on the shipped example files; and the range
//! an editor marks for an error (`Error::span_in`) or a failed check
//! (`CaseSummary::of_text`), columns in UTF-16 code units.

use epike::cases::{load_case, CaseSummary};
use epike::files::{load_model, TextPosition, TextSpan};

fn case1() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/domains/breakfast/case1.json")).unwrap()
}

/// Line and column (from 1) of the first occurrence of `needle` in `text`, plus `skip` bytes.
fn place_of(text: &str, needle: &str, skip: usize) -> (usize, usize) {
    let p = TextPosition::at_offset(text, text.find(needle).unwrap() + skip);
    (p.line, p.column)
}

#[test]
fn a_field_error_is_at_the_fields_value() {
    let text = case1().replace("\"ego\": \"R\"", "\"ego\": \"Q\"");
    let e = load_case(&text, "yours.json", "yours").err().unwrap();
    assert_eq!(e.location, "yours.json: ego");
    let p = e.position_in(&text, "yours.json").unwrap();
    assert_eq!((p.line, p.column), place_of(&text, "\"Q\"", 0));
    assert_eq!(&text[p.offset..p.offset + 3], "\"Q\"");
}

#[test]
fn a_syntax_error_is_where_the_json_breaks() {
    let text = case1().replace("\"ego\": \"R\",", "\"ego\": \"R\",,");
    let e = load_case(&text, "yours.json", "yours").err().unwrap();
    let p = e.position_in(&text, "yours.json").unwrap();
    assert_eq!((p.line, p.column), place_of(&text, ",,", 1), "{e}");
    let eof = "{\"a\": [1, 2";
    let e = load_model(eof, "m.json").err().unwrap();
    let p = e.position_in(eof, "m.json").unwrap();
    assert_eq!(p.line, 1, "{e}");
    assert!(p.column >= 11, "{e}: {p:?}");
}

#[test]
fn a_formula_error_is_at_its_character_inside_the_string() {
    let good = case1();
    let text = good.replace("\"formula\": \"B[H] in(C1)\"", "\"formula\": \"B[H] in(C1 &\"");
    assert_ne!(text, good, "the example still has the formula this test breaks");
    let e = load_case(&text, "yours.json", "yours").err().unwrap();
    assert!(e.location.ends_with(".formula"), "{}", e.location);
    let p = e.position_in(&text, "yours.json").unwrap();
    let string = text.find("\"B[H] in(C1 &\"").unwrap();
    assert!(p.offset > string && p.offset <= string + 13, "{e}: {p:?}");
}

#[test]
fn a_missing_field_is_at_the_object_that_lacks_it_and_another_file_has_no_place() {
    let text = "{\"worlds\": [{\"name\": \"w\"}]}";
    let e = load_model(text, "m.json").err().unwrap();
    assert_eq!(e.location, "m.json: worlds[0]", "{e}");
    let p = e.position_in(text, "m.json").unwrap();
    assert_eq!((p.line, p.column, p.offset), (1, 13, text.find("{\"name\"").unwrap()), "{e}");
    assert!(e.position_in(text, "other.json").is_none());
}

/// The text of `span` in `text` (UTF-16 columns read as JavaScript reads them).
fn spanned(text: &str, span: TextSpan) -> String {
    let at = |line: usize, column: usize| -> usize {
        let start: usize = text.split_inclusive('\n').take(line - 1).map(str::len).sum();
        let mut units = 0;
        for (i, c) in text[start..].char_indices() {
            if units >= column - 1 {
                return start + i;
            }
            units += c.len_utf16();
        }
        text.len()
    };
    text[at(span.line, span.column)..at(span.end_line, span.end_column)].to_string()
}

#[test]
fn an_editor_marks_a_fields_whole_value_and_one_character_of_a_syntax_or_parse_error() {
    let text = case1().replace("\"ego\": \"R\"", "\"ego\": \"Q\"");
    let e = load_case(&text, "yours.json", "yours").err().unwrap();
    assert_eq!(spanned(&text, e.span_in(&text, "yours.json").unwrap()), "\"Q\"");
    let broken = case1().replace("\"ego\": \"R\",", "\"ego\": \"R\",,");
    let e = load_case(&broken, "yours.json", "yours").err().unwrap();
    assert_eq!(spanned(&broken, e.span_in(&broken, "yours.json").unwrap()), ",", "{e}");
    let text = case1().replace("\"formula\": \"B[H] in(C1)\"", "\"formula\": \"B[H] in(C1 &\"");
    let e = load_case(&text, "yours.json", "yours").err().unwrap();
    let s = e.span_in(&text, "yours.json").unwrap();
    assert_eq!((s.line, s.end_line, s.end_column - s.column), (s.line, s.line, 1), "{e}: one character");
    let missing = "{\"worlds\": [{\"name\": \"w\"}]}";
    let e = load_model(missing, "m.json").err().unwrap();
    assert_eq!(spanned(missing, e.span_in(missing, "m.json").unwrap()), "{\"name\": \"w\"}");
    assert!(e.span_in(missing, "other.json").is_none());
}

#[test]
fn columns_count_utf16_units_as_javascript_does() {
    let text = "{\"😀é\": [1,\n  \"x\"]}";
    let s = TextSpan::of_path(text, "😀é[1]");
    assert_eq!((s.line, s.column, s.end_line, s.end_column), (2, 3, 2, 6));
    let s = TextSpan::of_path(text, "😀é");
    assert_eq!((s.line, s.column), (1, 9), "eight units before the value: the emoji is two, é one");
    assert_eq!(spanned(text, s), "[1,\n  \"x\"]");
    let s = TextSpan::of_path(text, "nothing");
    assert_eq!((s.line, s.column, s.end_column), (1, 1, 2), "a missing path: the deepest part there, one character");
}

#[test]
fn each_check_of_a_case_says_where_its_entry_is() {
    let text = case1();
    let mut case = load_case(&text, "case1.json", "breakfast/case1").unwrap();
    let summary = CaseSummary::of_text(&mut case, &text);
    assert!(summary.checks.len() >= 2);
    let mut last_line = 0;
    for check in &summary.checks {
        let span = check.span.expect("a summary of the text places every check");
        let entry = spanned(&text, span);
        assert!(entry.starts_with('{') && entry.ends_with('}'), "{entry}");
        let formula = serde_json::to_string(&check.formula).unwrap();
        assert!(entry.contains(&formula), "check {} is at its entry: {entry}", check.formula);
        assert!(span.line > last_line, "checks in order");
        last_line = span.line;
    }
    let json = serde_json::to_value(&summary.checks[0]).unwrap();
    assert_eq!(json["line"].as_u64(), Some(summary.checks[0].span.unwrap().line as u64), "flattened for the page");
    assert!(CaseSummary::of(&mut case).checks.iter().all(|c| c.span.is_none()), "no text, no places");
}
