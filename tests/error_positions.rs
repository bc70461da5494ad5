//! The line and column of an error in its file's text (`Error::position_in`):
//! JSON syntax errors, field errors of the case and model loaders, and
//! formulas that do not parse, on the shipped example files.

use epike::cases::load_case;
use epike::files::{load_model, TextPosition};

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
