//! Tests of the wasm-bindgen API in `epike::wasm`, as the page's worker calls it.
//!
//! Compiled only for wasm32; run with `cargo test --target
//! wasm32-unknown-unknown` (the runner in `.cargo/config.toml`,
//! `wasm-bindgen-test-runner`, runs them headless in Node). There is no
//! `wasm_bindgen_test_configure!(run_in_browser)`, so Node is used. The
//! values are read back with serde, as plain JSON — the shape the page sees.
#![cfg(target_arch = "wasm32")]

use epike::wasm;
use serde_json::{json, Value};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

const CASE1: &str = include_str!("../domains/models/breakfast_case1.json");
const CASE2: &str = include_str!("../domains/models/breakfast_case2.json");
const FIGURE1: &str = include_str!("../domains/models/figure1.json");

/// A JSON-shaped JS value as serde_json's `Value`.
fn js(v: JsValue) -> Value {
    serde_wasm_bindgen::from_value(v).expect("the bindings return JSON-shaped values")
}

fn chain(agents: &[&str]) -> JsValue {
    serde_wasm_bindgen::to_value(agents).unwrap()
}

/// Load a model that must load; returns the reply and the handle.
fn load_ok(text: &str, file: &str) -> (Value, u32) {
    let r = js(wasm::load_model(text.to_string(), Some(file.to_string())));
    assert_eq!(r["ok"], json!(true), "{file} should load: {r}");
    let handle = r["handle"].as_u64().expect("a numeric handle") as u32;
    (r, handle)
}

fn eval(handle: u32, formula: &str, perspective: JsValue) -> Value {
    js(wasm::evaluate(handle, formula.to_string(), perspective))
}

#[wasm_bindgen_test]
fn version_is_the_crate_version() {
    let v = wasm::version();
    assert!(!v.is_empty());
    assert_eq!(v, env!("CARGO_PKG_VERSION"));
}

#[wasm_bindgen_test]
fn load_model_case1_returns_view_and_formulas() {
    let (r, h) = load_ok(CASE1, "breakfast_case1.json");
    assert!(r["description"].as_str().unwrap().starts_with("Breakfast, Case 1"));
    let agents: Vec<&str> = r["agents"].as_array().unwrap().iter().map(|a| a["name"].as_str().unwrap()).collect();
    assert_eq!(agents, ["R", "H"]);
    assert!(r["agents"][0]["colour"].as_str().unwrap().starts_with('#'));
    assert_ne!(r["agents"][0]["colour"], r["agents"][1]["colour"], "one colour per agent");

    let view = &r["view"];
    assert_eq!(view["perspective"], json!([]));
    assert_eq!(view["designated"], json!([0]));
    assert_eq!(view["considered"], json!([0, 1]));
    let worlds = view["graph"]["worlds"].as_array().unwrap();
    let names: Vec<&str> = worlds.iter().map(|w| w["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["w1", "w2"]);
    assert_eq!(worlds[0]["designated"], json!(true));
    assert_eq!(worlds[1]["designated"], json!(false));
    assert_eq!(worlds[0]["constraints"][0]["name"], json!("C1"));
    let dot = view["dot"].as_str().unwrap();
    assert!(dot.starts_with("digraph"));
    assert!(dot.contains("strictly more plausible"), "the DOT has the legend");
    let picture = view["picture_dot"].as_str().unwrap();
    assert!(picture.starts_with("digraph") && !picture.contains("strictly more plausible"), "{picture}");
    assert!(!view["graph"]["legend"].as_array().unwrap().is_empty(), "the data keeps the legend");
    assert_eq!(wasm::model_dot(h, JsValue::UNDEFINED), view["dot"].as_str().unwrap());

    // The paper's four statements about Case 1, as listed in the file, all hold.
    let formulas = r["formulas"].as_array().unwrap();
    assert_eq!(formulas.len(), 4);
    for f in formulas {
        assert_eq!(f["expect"], json!(true), "{f}");
        assert_eq!(f["holds"], json!(true), "{f}");
        assert!(!f["display"].as_str().unwrap().is_empty());
    }
    assert!(wasm::drop_model(h));
    assert!(!wasm::drop_model(h), "a handle is dropped once");
}

#[wasm_bindgen_test]
fn evaluate_the_papers_four_statements_on_case1() {
    let (_, h) = load_ok(CASE1, "breakfast_case1.json");
    // Paper, Case 1: R believes C1; R believes H does not believe C1; R does
    // not believe the plan is settled; R believes mug & juice is infeasible
    // while H believes it feasible. By name and by the constraint's text.
    for formula in [
        "B[R] in(C1)",
        "B[R] B[H] !in(C1)",
        "!B[R] entailed(mug & coffee)",
        "B[R] !sat(mug & juice) & B[R] B[H] sat(mug & juice)",
        "B[R] in((mug & coffee) | (glass & juice))",
    ] {
        let r = eval(h, formula, JsValue::UNDEFINED);
        assert_eq!(r["ok"], json!(true), "{formula}: {r}");
        assert_eq!(r["holds"], json!(true), "{formula}: {r}");
        assert_eq!(r["designated"], json!([0]));
        assert_eq!(r["worlds"].as_array().unwrap().len(), 2);
    }
    let r = eval(h, "in(C1)", JsValue::UNDEFINED);
    assert_eq!(r["matching"], json!([0]), "C1 is only in w1's knowledge base");
    assert_eq!(r["worlds"][1], json!({"index": 1, "name": "w2", "holds": false}));
    wasm::drop_model(h);
}

#[wasm_bindgen_test]
fn perspectives_are_chains_of_beliefs() {
    let (_, h) = load_ok(CASE1, "breakfast_case1.json");
    // R tells the worlds apart; H finds w2 (without C1) more plausible.
    let r = js(wasm::model_view(h, chain(&["R"])));
    assert_eq!((r["designated"].clone(), r["considered"].clone()), (json!([0]), json!([0])));
    let h_view = js(wasm::model_view(h, chain(&["H"])));
    assert_eq!((h_view["designated"].clone(), h_view["considered"].clone()), (json!([1]), json!([0, 1])));
    assert_eq!(h_view["graph"]["worlds"][1]["designated"], json!(true), "the picture bolds the view's worlds");
    let rh = js(wasm::model_view(h, chain(&["R", "H"])));
    assert_eq!(rh["designated"], json!([1]));
    // Truth at a view's designated worlds is the truth of the nested belief.
    assert_eq!(eval(h, "in(C1)", chain(&["R"]))["holds"], json!(true));
    assert_eq!(eval(h, "!in(C1)", chain(&["R", "H"]))["holds"], json!(true));
    assert_eq!(eval(h, "B[R] B[H] !in(C1)", JsValue::UNDEFINED)["holds"], json!(true));
    assert_eq!(wasm::model_dot(h, chain(&["H"])), h_view["dot"].as_str().unwrap());

    let r = eval(h, "in(C1)", chain(&["R", "H"]));
    assert_eq!(r["reading"], json!("B[R] B[H] in(C1)"));
    assert_eq!(eval(h, "in(C1)", JsValue::UNDEFINED)["reading"], json!("in(C1)"));

    let bad = js(wasm::model_view(h, chain(&["R", "Q"])));
    assert_eq!(bad["ok"], json!(false));
    assert_eq!(bad["error"]["location"], json!("perspective[1]"));
    assert!(bad["error"]["message"].as_str().unwrap().contains("unknown agent"));
    let not_a_list = js(wasm::model_view(h, JsValue::from_f64(3.0)));
    assert_eq!(not_a_list["error"]["location"], json!("perspective"));
    assert_eq!(wasm::model_dot(h, chain(&["Q"])), "");
    wasm::drop_model(h);
}

#[wasm_bindgen_test]
fn a_formula_that_does_not_parse_gives_position_and_caret() {
    let (_, h) = load_ok(CASE1, "breakfast_case1.json");
    let r = eval(h, "B[R] in(C1) &", JsValue::UNDEFINED);
    assert_eq!(r["ok"], json!(false), "{r}");
    let e = &r["error"];
    assert_eq!(e["kind"], json!("parse"));
    assert_eq!(e["location"], json!("formula"));
    let position = e["position"].as_u64().unwrap() as usize;
    assert!(position >= 12, "the error is at the end: {e}");
    let caret = e["caret"].as_str().unwrap();
    let lines: Vec<&str> = caret.lines().collect();
    assert_eq!(lines[0], "B[R] in(C1) &");
    assert_eq!(lines[1], format!("{}^", " ".repeat(position)));
    assert!(!e["message"].as_str().unwrap().is_empty());

    let unknown = eval(h, "B[Q] in(C1)", JsValue::UNDEFINED);
    assert_eq!(unknown["ok"], json!(false));
    assert!(unknown["error"]["caret"].is_string(), "{unknown}");
    wasm::drop_model(h);
}

#[wasm_bindgen_test]
fn a_broken_model_file_gives_ok_false_with_a_location() {
    let open = wasm::open_models();
    // A world that names a constraint that does not exist.
    let broken = CASE1.replace(r#""kb": ["C1"]"#, r#""kb": ["C9"]"#);
    let r = js(wasm::load_model(broken, Some("broken.json".to_string())));
    assert_eq!(r["ok"], json!(false), "{r}");
    assert_eq!(r["error"]["location"], json!("broken.json: worlds[0].kb[0]"));
    assert!(r["error"]["message"].as_str().unwrap().contains("C9"));

    // Not JSON at all: the location is the file.
    let r = js(wasm::load_model("{ not json".to_string(), None));
    assert_eq!(r["ok"], json!(false));
    assert!(r["error"]["location"].as_str().unwrap().starts_with("model.json"), "{r}");

    // A constraint that does not parse: caret under the position.
    let bad_constraint =
        CASE1.replace("(mug & coffee) | (glass & juice)\", \"label\"", "(mug & coffee) | \", \"label\"");
    let r = js(wasm::load_model(bad_constraint, Some("c.json".to_string())));
    assert_eq!(r["error"]["kind"], json!("parse"), "{r}");
    assert_eq!(r["error"]["location"], json!("c.json: constraints.C1.constraint"));
    assert!(r["error"]["caret"].as_str().unwrap().ends_with('^'));
    assert_eq!(wasm::open_models(), open, "failed loads keep nothing open");
}

#[wasm_bindgen_test]
fn unknown_handles_are_errors_not_panics() {
    let r = eval(987_654, "true", JsValue::UNDEFINED);
    assert_eq!(r["ok"], json!(false));
    assert_eq!(r["error"]["location"], json!("handle"));
    assert_eq!(js(wasm::model_view(987_654, JsValue::NULL))["ok"], json!(false));
    assert_eq!(wasm::model_dot(987_654, JsValue::UNDEFINED), "");
}

#[wasm_bindgen_test]
fn the_other_example_models_load_and_meet_their_expectations() {
    for (text, file) in [(CASE2, "breakfast_case2.json"), (FIGURE1, "figure1.json")] {
        let (r, h) = load_ok(text, file);
        for f in r["formulas"].as_array().unwrap() {
            if let Some(e) = f["expect"].as_bool() {
                assert_eq!(f["holds"], json!(e), "{file}: {f}");
            }
        }
        wasm::drop_model(h);
    }
}

#[wasm_bindgen_test]
fn the_registry_has_a_limit() {
    let before = wasm::open_models();
    let mut handles = Vec::new();
    let mut refused = None;
    for _ in before..=wasm::MAX_OPEN_MODELS {
        let r = js(wasm::load_model(CASE1.to_string(), None));
        if r["ok"] == json!(true) {
            handles.push(r["handle"].as_u64().unwrap() as u32);
        } else {
            refused = Some(r);
            break;
        }
    }
    let refused = refused.expect("the registry refuses past its limit");
    assert_eq!(refused["error"]["kind"], json!("limit"));
    for h in handles {
        assert!(wasm::drop_model(h));
    }
    assert_eq!(wasm::open_models(), before);
}

/// Truth at a view's designated worlds is truth of the nested belief at the
/// state, for every chain of up to three agents, on every example model.
#[wasm_bindgen_test]
fn a_view_is_the_nested_belief_it_reads_as() {
    let formulas: [&[&str]; 3] = [
        &[
            "in(C1)",
            "!in(C1)",
            "sat(mug & juice)",
            "entailed(mug & coffee)",
            "suc",
            "B[H] in(C1)",
            "B[R | in(C1)] in(C1)",
        ],
        &["in(C1)", "!in(C1)", "in(drink=coffee)", "sat(glass)", "B[H] in(drink=coffee)"],
        &["in(P)", "!in(P)", "B[a] in(P)", "B[b] !in(P)"],
    ];
    for ((text, file), formulas) in [(CASE1, "case1"), (CASE2, "case2"), (FIGURE1, "figure1")].into_iter().zip(formulas)
    {
        let (r, h) = load_ok(text, file);
        let agents: Vec<String> =
            r["agents"].as_array().unwrap().iter().map(|a| a["name"].as_str().unwrap().to_string()).collect();
        let mut chains: Vec<Vec<&str>> = vec![vec![]];
        for _ in 0..3 {
            let longer: Vec<Vec<&str>> = chains
                .iter()
                .filter(|c| c.len() == chains.last().map_or(0, Vec::len))
                .flat_map(|c| agents.iter().map(move |a| [c.clone(), vec![a.as_str()]].concat()))
                .collect();
            chains.extend(longer);
        }
        for c in &chains {
            for f in formulas {
                let in_view = eval(h, f, chain(c));
                assert_eq!(in_view["ok"], json!(true), "{file} {c:?} {f}: {in_view}");
                let reading = in_view["reading"].as_str().unwrap();
                let at_state = eval(h, reading, JsValue::UNDEFINED);
                assert_eq!(at_state["ok"], json!(true), "{file}: {reading} parses: {at_state}");
                assert_eq!(in_view["holds"], at_state["holds"], "{file} {c:?}: {f} in the view vs {reading}");
            }
        }
        wasm::drop_model(h);
    }
}
