//! Hostile inputs: every one is generated here (no large files are kept),
//! and each test pins the message a person gets — the file, the JSON path,
//! what clashes with what, the candidates — and, for the command line, the
//! exit code (`docs/formats.md`, "Errors" and "Limits"; `docs/cli.md`).
//!
//! Loaders must be linear in their input with every limit checked before the
//! work it bounds. That is shown without a clock: an input over a limit that
//! also holds a duplicate must get the limit error (so the limit came first),
//! and inputs that a quadratic loader would not finish (250 000 values,
//! 230 000 variables) must be refused with the limit error.
#![cfg(not(target_arch = "wasm32"))]

use epike::cases::load_case;
use epike::error::{Error, ErrorKind};
use epike::files::{apply_actions, load_actions, load_model, MAX_FILE_BYTES};
use epike::logic::{parse_constraint, parse_formula, MAX_FORMULA_DEPTH, MAX_TEXT_LEN};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const CASE1: &str = include_str!("../domains/breakfast/case1.json");
const MODEL1: &str = include_str!("../domains/models/breakfast_case1.json");

fn case1() -> Value {
    serde_json::from_str(CASE1).expect("case1 is JSON")
}

fn model1() -> Value {
    serde_json::from_str(MODEL1).expect("the model is JSON")
}

fn case_error(text: &str) -> Error {
    match load_case(text, "case.json", "case") {
        Ok(_) => panic!("accepted a hostile case"),
        Err(e) => e,
    }
}

fn model_error(text: &str) -> Error {
    match load_model(text, "model.json") {
        Ok(_) => panic!("accepted a hostile model"),
        Err(e) => e,
    }
}

fn is_limit(e: &Error) -> bool {
    matches!(e.kind, ErrorKind::Limit(_))
}

/// Run `epike` in the package root.
fn epike(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_epike"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run epike")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A file in the test's temporary directory.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("hostile-{}-{name}", std::process::id()));
    std::fs::write(&path, text).expect("write temp file");
    path
}

/// A case file with one variable `v` whose values are `values`, written by hand (fast for huge lists).
fn case_with_values(values: impl Iterator<Item = String>) -> String {
    let values: Vec<String> = values.map(|v| format!("\"{v}\": \"v\"")).collect();
    format!(
        r#"{{"name": "hostile", "family": "test", "description": ["Hostile."], "agents": {{"R": "Robot"}}, "ego": "R",
"variables": {{"v": {{"values": {{{}}}}}}}, "time_points": {{}}, "beliefs": []}}"#,
        values.join(", ")
    )
}

/// A model file whose `variables` are `names`, each with one value.
fn model_with_variables(names: impl Iterator<Item = String>) -> String {
    let vars: Vec<String> = names.map(|n| format!("\"{n}\": [\"a\"]")).collect();
    format!(
        r#"{{"variables": {{{}}}, "agents": ["R"], "worlds": [{{"name": "w", "kb": []}}], "plausibility": {{"R": [[["w"]]]}}, "designated": ["w"]}}"#,
        vars.join(", ")
    )
}

// ---------------------------------------------------------------------------
// Loaders: limits first, then linear work.

#[test]
fn a_quarter_million_values_are_refused_with_the_limit_error() {
    // 250 000 values (about 3.4 MB, under the file limit), and the first one again at the end.
    let text = case_with_values((0..250_000).map(|i| format!("x{i}")).chain(["x0".to_string()]));
    assert!(text.len() > 3_000_000 && text.len() < MAX_FILE_BYTES, "{}", text.len());
    let e = case_error(&text);
    assert_eq!(e.location, "case.json: variables.v.values");
    assert!(is_limit(&e), "{e}");
    assert!(e.to_string().contains("250001 values (at most 64)"), "{e}");
}

#[test]
fn the_value_limit_is_checked_before_duplicates() {
    // 65 values, the last a duplicate: the limit is reported, not the duplicate.
    let e = case_error(&case_with_values((0..64).map(|i| format!("x{i}")).chain(["x0".to_string()])));
    assert!(is_limit(&e), "{e}");
    assert!(e.to_string().contains("65 values (at most 64)"), "{e}");
    // Within the limit, the duplicate is found, at its key.
    let e = case_error(&case_with_values((0..63).map(|i| format!("x{i}")).chain(["x5".to_string()])));
    assert!(!is_limit(&e), "{e}");
    assert_eq!(e.location, "case.json: variables.v.values.x5");
    assert!(e.to_string().contains("value x5 is given twice"), "{e}");
}

#[test]
fn a_model_with_230000_variables_is_refused_with_the_limit_error() {
    let text = model_with_variables((0..230_000).map(|i| format!("v{i}")).chain(["v0".to_string()]));
    assert!(text.len() < MAX_FILE_BYTES);
    let e = model_error(&text);
    assert_eq!(e.location, "model.json: variables");
    assert!(is_limit(&e), "{e}");
    assert!(e.to_string().contains("230001 decision variables (at most 256)"), "{e}");
    // 257 with a duplicate: still the limit.
    let e = model_error(&model_with_variables((0..256).map(|i| format!("v{i}")).chain(["v7".to_string()])));
    assert!(e.to_string().contains("257 decision variables (at most 256)"), "{e}");
    // 256 with a duplicate at the end: the duplicate, found by its name.
    let e = model_error(&model_with_variables((0..255).map(|i| format!("v{i}")).chain(["v7".to_string()])));
    assert_eq!(e.location, "model.json: variables.v7");
    assert!(e.to_string().contains("variable v7 is given twice"), "{e}");
}

#[test]
fn long_lists_of_worlds_kb_members_and_designated_worlds_are_checked_by_name() {
    // 4096 worlds whose last repeats the first; a KB of many distinct
    // constraints whose last repeats the first; too many designated worlds.
    let mut v = model1();
    let mut worlds: Vec<Value> = (0..4095).map(|i| json!({"name": format!("w{i}"), "kb": []})).collect();
    worlds.push(json!({"name": "w0", "kb": []}));
    v["worlds"] = json!(worlds);
    let e = model_error(&v.to_string());
    assert_eq!(e.location, "model.json: worlds[4095].name");
    assert!(e.to_string().contains("world w0 is already worlds[0]"), "{e}");

    let mut v = model1();
    let mut kb: Vec<Value> = Vec::new();
    // Distinct constraints: disjunctions of ever more time points and values.
    let atoms = ["e_mug", "e_glass", "e_coffee", "e_juice", "mug", "glass", "coffee", "juice"];
    for mask in 1u32..256 {
        let parts: Vec<&str> = (0..8).filter(|b| mask & (1 << b) != 0).map(|b| atoms[b]).collect();
        kb.push(json!(parts.join(" | ")));
    }
    kb.push(json!("e_mug"));
    v["worlds"][0]["kb"] = json!(kb);
    let e = model_error(&v.to_string());
    assert_eq!(e.location, "model.json: worlds[0].kb[255]");
    assert!(e.to_string().contains("the same constraint as worlds[0].kb[0]"), "{e}");

    let mut v = model1();
    v["designated"] = json!(vec!["w1"; 5000]);
    let e = model_error(&v.to_string());
    assert!(is_limit(&e), "{e}");
    assert_eq!(e.location, "model.json: designated");
}

#[test]
fn named_constraints_are_limited_and_many_shared_ones_load() {
    // Ten two-valued variables; every non-empty disjunction of `c{i}=a{i}`
    // is a distinct constraint: 1023 of them, and one more.
    let mut v = case1();
    let mut variables = serde_json::Map::new();
    for i in 0..10 {
        variables.insert(format!("c{i}"), json!({"values": {format!("a{i}"): "a", format!("b{i}"): "b"}}));
    }
    v["variables"] = Value::Object(variables);
    v["time_points"] = json!({});
    v["beliefs"] = json!([]);
    v["checks"] = json!([]);
    let mut constraints = serde_json::Map::new();
    for mask in 1u32..1024 {
        let atoms: Vec<String> = (0..10).filter(|b| mask & (1 << b) != 0).map(|b| format!("c{b}=a{b}")).collect();
        constraints.insert(format!("K{mask}"), json!({"constraint": atoms.join(" | "), "label": "A constraint."}));
    }
    constraints.insert("K0".into(), json!({"constraint": "c0=b0", "label": "One more."}));
    assert_eq!(constraints.len(), 1024);
    v["constraints"] = Value::Object(constraints.clone());
    // All of them common knowledge: one world whose KB holds all 1024.
    let case = load_case(&v.to_string(), "case.json", "case").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(case.initial.model().len(), 1);
    let members = case.reasoner.constraints(case.initial.model().kb(0)).len();
    assert!(members >= 1024, "{members}");
    // One more is over the limit, reported before the names are looked at (the new one clashes too).
    constraints.insert("c0".into(), json!({"constraint": "c1=a1", "label": "Clashes with a variable."}));
    v["constraints"] = Value::Object(constraints);
    let e = case_error(&v.to_string());
    assert!(is_limit(&e), "{e}");
    assert_eq!(e.location, "case.json: constraints");
    assert!(e.to_string().contains("1025 named constraints (at most 1024)"), "{e}");
}

#[test]
fn names_are_at_most_64_characters() {
    let mut v = model1();
    v["variables"][&"d".repeat(64)] = json!(["x"]);
    assert!(load_model(&v.to_string(), "model.json").is_ok());
    let long = "d".repeat(65);
    v["variables"][&long] = json!(["x"]);
    let e = model_error(&v.to_string());
    assert_eq!(e.location, format!("model.json: variables.{long}"));
    assert!(e.to_string().contains("at most 64 characters"), "{e}");
}

#[test]
fn a_belief_description_is_refused_at_the_entry_that_passes_the_world_limit() {
    // 20 two-valued variables, each chosen by R: 2^12 = 4096 worlds, the 13th entry is too many.
    let mut v = case1();
    let mut variables = serde_json::Map::new();
    for i in 0..20 {
        variables.insert(format!("c{i}"), json!({"values": {format!("a{i}"): "a", format!("b{i}"): "b"}}));
    }
    v["variables"] = Value::Object(variables);
    v["time_points"] = json!({});
    v["constraints"] = json!({});
    v["checks"] = json!([]);
    let choices: Vec<Value> = (0..20)
        .map(|i| json!({"choice": {"variable": format!("c{i}"), "chosen": format!("a{i}"), "choosers": ["R"]}}))
        .collect();
    v["beliefs"] = json!(choices);
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: beliefs[12]");
    assert!(e.to_string().contains("more than 4096 worlds"), "{e}");
    // The same variable chosen twice is refused where it is repeated.
    v["beliefs"] = json!([choices[0], choices[1], choices[0]]);
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: beliefs[2].choice.variable");
    assert!(e.to_string().contains("described twice (first at beliefs[0].choice.variable)"), "{e}");
}

// ---------------------------------------------------------------------------
// `show` on a legal case with too many feasible subplans.

#[test]
fn show_a_case_with_256_two_valued_variables() {
    let mut v = case1();
    let mut variables = serde_json::Map::new();
    for i in 0..256 {
        variables.insert(format!("v{i}"), json!({"values": {format!("x{i}"): "x", format!("y{i}"): "y"}}));
    }
    v["variables"] = Value::Object(variables);
    v["time_points"] = json!({"e0": {"owner": "R", "guard": "v0=x0", "label": "do it"}});
    v["constraints"] = json!({});
    v["beliefs"] = json!([]);
    v["checks"] = json!([{"formula": "!entailed(false)", "expect": true}]);
    let path = temp_file("vars256.json", &v.to_string());
    let path = path.to_str().unwrap();
    let o = epike(&["show", path]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        out.contains("Feasible subplans of the true world's KB (w1): more than 10000 of about 10^77 (not listed)"),
        "{out}"
    );
    assert!(out.contains("Initial model (M, w*): 1 world;"), "{out}");
    let o = epike(&["show", "--json", path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("\"feasible_subplans_more_than\": 10000"));
    let o = epike(&["check", path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

// ---------------------------------------------------------------------------
// Syntax errors are syntax errors, whatever kind of file it was meant to be.

#[test]
fn a_trailing_comma_is_a_syntax_error_with_line_and_column() {
    let text = serde_json::to_string_pretty(&case1()).unwrap();
    let broken = format!("{},\n}}", text.trim_end().trim_end_matches('}').trim_end());
    let lines = broken.lines().count();
    let path = temp_file("trailing.json", &broken);
    for command in ["show", "eval", "check"] {
        let o = epike(&[command, path.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{command}: {err}");
        assert!(
            err.contains(&format!("trailing comma at line {lines} column 1 (the file is not valid JSON)")),
            "{command}: {err}"
        );
        assert!(err.contains(path.to_str().unwrap()), "{err}");
        assert!(!err.contains("unknown field"), "{command}: {err}");
    }
    // The library says the same, for cases and for models.
    let e = case_error(&broken);
    assert!(e.to_string().contains("trailing comma at line"), "{e}");
    let e = model_error(&broken);
    assert!(e.to_string().contains("trailing comma at line"), "{e}");
}

#[test]
fn deep_json_is_refused_at_the_nesting_limit() {
    let deep = format!("{{\"ego\": {}{}}}", "[".repeat(100_000), "]".repeat(100_000));
    let path = temp_file("deep.json", &deep);
    for command in ["show", "eval"] {
        let o = epike(&[command, path.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("nested deeper than 64 levels at line 1 column 72"), "{command}: {err}");
        assert!(!err.contains("unknown field"), "{command}: {err}");
    }
    // A legal file one level under the limit is read; one over it is not.
    let nest = |n: usize| format!("{{\"description\": {}0{}}}", "[".repeat(n), "]".repeat(n));
    assert!(!model_error(&nest(63)).to_string().contains("nested deeper"));
    let e = model_error(&nest(64));
    assert!(is_limit(&e) && e.to_string().contains("nested deeper than 64 levels at line 1 column 80"), "{e}");
}

// ---------------------------------------------------------------------------
// Messages.

#[test]
fn a_non_ascii_agent_id_is_reported_once_at_its_key() {
    let mut v = case1();
    v["agents"] = json!({"Rö": "Robot", "H": "Human"});
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: agents.Rö");
    assert!(e.to_string().contains("agent name \"Rö\" is not an identifier"), "{e}");
    let path = temp_file("nonascii.json", &v.to_string());
    let o = epike(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(": agents.Rö: agent name"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("agents.agents"), "{}", stderr(&o));
}

#[test]
fn a_long_formula_is_echoed_around_the_position_only() {
    let mut v = case1();
    let long = "in(C1) & ".repeat(2000) + "B[Q] suc";
    assert!(long.chars().count() <= MAX_TEXT_LEN);
    v["checks"] = json!([{"formula": long, "expect": true}]);
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: checks[0].formula");
    let report = e.report();
    assert!(report.len() < 400, "{} bytes:\n{report}", report.len());
    assert!(report.contains(&format!("parse error at character {}: unknown agent 'Q'", long.len() - 5)), "{report}");
    // The caret line: the text around the position, cut with …, and the caret under the Q.
    let lines: Vec<&str> = report.lines().collect();
    assert_eq!(lines.len(), 3, "{report}");
    assert!(lines[1].starts_with('…') && lines[1].ends_with("B[Q] suc"), "{report}");
    let q = lines[1].chars().position(|c| c == 'Q').unwrap();
    assert_eq!(lines[2], format!("{}^", " ".repeat(q)));
    // Over the length limit: refused, and still echoed in part.
    v["checks"] = json!([{"formula": "in(C1) & ".repeat(2300) + "suc", "expect": true}]);
    let e = case_error(&v.to_string());
    assert!(e.report().contains("text longer than 20000 characters"), "{}", e.report());
    assert!(e.report().len() < 400, "{}", e.report().len());
    // A huge unknown name is cut in the message.
    let name = "zz".repeat(5000);
    let mut v = model1();
    v["formulas"] = json!([{"formula": format!("in({name})")}]);
    let e = model_error(&v.to_string());
    assert!(e.report().len() < 400, "{}", e.report());
    assert!(e.report().contains("unknown name 'zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz…'"), "{}", e.report());
}

#[test]
fn an_unknown_name_in_a_formula_mentions_constraints_and_candidates() {
    let mut v = case1();
    v["checks"] = json!([{"formula": "in(C9)", "expect": true}]);
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: checks[0].formula");
    assert!(
        e.to_string().contains("unknown name 'C9': not a constraint, time point, variable or value (did you mean C1?)"),
        "{e}"
    );
    // Nothing close: the first constraint names.
    v["checks"] = json!([{"formula": "sat(Zebra)", "expect": true}]);
    let e = case_error(&v.to_string());
    assert!(
        e.to_string()
            .contains("unknown name 'Zebra': not a constraint, time point, variable or value (constraints: C1)"),
        "{e}"
    );
    // Close to a value: suggested too.
    v["checks"] = json!([{"formula": "entailed(muug)", "expect": true}]);
    let e = case_error(&v.to_string());
    assert!(e.to_string().contains("(did you mean mug?)"), "{e}");
    // From the command line.
    let o = epike(&["eval", "breakfast/case1", "in(C9)"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("did you mean C1?"), "{}", stderr(&o));
}

#[test]
fn an_agent_named_like_a_constraint_says_what_it_clashes_with() {
    let mut v = case1();
    v["agents"] = json!({"R": "Robot", "H": "Human", "C1": "Someone"});
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: agents.C1");
    assert!(e.to_string().contains("agent 'C1' clashes with constraint 'C1' at constraints.C1"), "{e}");
    // In a model file, with the list index.
    let mut v = model1();
    v["agents"] = json!(["R", "H", "C1"]);
    let e = model_error(&v.to_string());
    assert_eq!(e.location, "model.json: agents[2]");
    assert!(e.to_string().contains("agent 'C1' clashes with constraint 'C1' at constraints.C1"), "{e}");
    // A constraint named like a value, a time point like a variable.
    let mut v = model1();
    v["constraints"]["mug"] = json!({"constraint": "coffee"});
    let e = model_error(&v.to_string());
    assert_eq!(e.location, "model.json: constraints.mug");
    assert!(e.to_string().contains("constraint 'mug' clashes with value 'mug' at variables.container[0]"), "{e}");
    let mut v = case1();
    v["time_points"]["drink"] = json!({"owner": "H", "guard": "true", "label": "drink"});
    let e = case_error(&v.to_string());
    assert_eq!(e.location, "case.json: time_points.drink");
    assert!(e.to_string().contains("time point 'drink' clashes with variable 'drink' at variables.drink"), "{e}");
    let path = temp_file("clash.json", &{
        let mut v = case1();
        v["agents"] = json!({"R": "Robot", "H": "Human", "C1": "Someone"});
        v.to_string()
    });
    let o = epike(&["show", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("agents.C1: duplicate name C1: agent 'C1' clashes with constraint 'C1' at constraints.C1")
    );
}

#[test]
fn every_kind_of_nesting_has_the_same_limit() {
    let mut v = case1();
    let mut check = |formula: String| {
        v["checks"] = json!([{"formula": formula, "expect": true}]);
        load_case(&v.to_string(), "case.json", "case").err().map(|e| e.to_string())
    };
    let n = MAX_FORMULA_DEPTH;
    // Negations: n - 1 over an atom fit (depth n), n do not.
    assert_eq!(check(format!("{}in(C1)", "!".repeat(n - 1))), None);
    let e = check(format!("{}in(C1)", "!".repeat(70))).unwrap();
    assert!(e.contains("nested deeper than 64 levels"), "{e}");
    // Parentheses: n pairs fit, n + 1 (or 130) do not.
    assert_eq!(check(format!("{}in(C1){}", "(".repeat(n), ")".repeat(n))), None);
    let e = check(format!("{}in(C1){}", "(".repeat(n + 1), ")".repeat(n + 1))).unwrap();
    assert!(
        e.contains(&format!("parse error at character {}: parentheses nested deeper than 64 levels", n + 1)),
        "{e}"
    );
    let e = check(format!("{}in(C1){}", "(".repeat(130), ")".repeat(130))).unwrap();
    assert!(e.contains("parentheses nested deeper than 64 levels"), "{e}");
    // Brackets of conditional beliefs count as parentheses.
    let conditional = |k: usize| format!("{}suc{}", "B[R | ".repeat(k), "] suc".repeat(k));
    assert_eq!(check(conditional(20)), None);
    let e = check(conditional(65)).unwrap();
    assert!(e.contains("nested deeper than 64 levels"), "{e}");
    // Implications nest on the right.
    let e = check(format!("{}suc", "suc -> ".repeat(100))).unwrap();
    assert!(e.contains("nested deeper than 64 levels"), "{e}");
    // Constraints, on their own and inside in(…): the same limit.
    let case = load_case(CASE1, "case1.json", "case1").unwrap();
    let voc = case.language.vocabulary();
    assert!(parse_constraint(&format!("{}mug{}", "(".repeat(n), ")".repeat(n)), voc).is_ok());
    let e = parse_constraint(&format!("{}mug{}", "(".repeat(n + 1), ")".repeat(n + 1)), voc).unwrap_err();
    assert!(e.message.contains("nested deeper than 64 levels"), "{e}");
    let mut language = case.language.clone();
    let inner = format!("in({}mug{})", "(".repeat(n), ")".repeat(n));
    assert!(parse_formula(&format!("{}{inner}{}", "(".repeat(n), ")".repeat(n)), &mut language).is_ok());
    let e = parse_formula(&format!("in({}mug{})", "(".repeat(n + 1), ")".repeat(n + 1)), &mut language).unwrap_err();
    assert!(e.message.contains("nested deeper than 64 levels"), "{e}");
}

#[test]
fn postconditions_are_literals_about_different_constraints() {
    let mut model = load_model(MODEL1, "model.json").unwrap();
    let mut language = model.language.clone();
    // The same constraint added and removed: refused, naming both literals.
    let act = r#"{"action_model": {"events": [{"name": "e", "postcondition": ["in(C1)", "!in(C1)"]}]}}"#;
    let e = load_actions(act, "act.json", &mut language).unwrap_err();
    assert_eq!(e.location, "act.json: action_model.events[0].postcondition[1]");
    assert!(e.to_string().contains("!in(C1) contradicts in(C1) (postcondition[0])"), "{e}");
    // The same literal twice, written differently: refused too.
    let act = r#"{"action_model": {"events": [{"name": "e", "postcondition": ["in(C1)", "in((glass & juice) | (coffee & mug))"]}]}}"#;
    let e = load_actions(act, "act.json", &mut language).unwrap_err();
    assert!(e.to_string().contains("repeats in(C1)"), "{e}");
    // Two literals about different constraints: both applied, in every world.
    let act = r#"{"action_model": {"events": [{"name": "e", "postcondition": ["!in(C1)", "in(drink=coffee)"]}]}}"#;
    let actions = load_actions(act, "act.json", &mut model.language).unwrap();
    let after = apply_actions(&model.state, &model.language, &mut model.reasoner, &actions).unwrap();
    let c1 = model.language.constraint_by_name("C1").unwrap();
    let coffee = parse_constraint("drink=coffee", model.language.vocabulary()).unwrap();
    let coffee_id = model.language.find(&coffee).expect("the intent is interned");
    for w in 0..after.model().len() {
        let members = model.reasoner.constraints(after.model().kb(w)).to_vec();
        assert!(!members.contains(&c1), "world {w} kept C1");
        assert!(members.contains(&coffee_id), "world {w} lacks drink=coffee");
    }
    // More literals than the limit: the limit, before any is read (the first is not even a literal).
    let mut lits = vec!["sat(C1)".to_string()];
    lits.extend((0..64).map(|_| "in(C1)".to_string()));
    let act = json!({"action_model": {"events": [{"name": "e", "postcondition": lits}]}}).to_string();
    let e = load_actions(&act, "act.json", &mut language).unwrap_err();
    assert!(is_limit(&e), "{e}");
    assert!(e.to_string().contains("65 literals (at most 64)"), "{e}");
    // From the command line: exit 2 with the path.
    let path = temp_file(
        "post2.json",
        r#"{"action_model": {"events": [{"name": "e", "postcondition": ["in(C1)", "!in(C1)"]}]}}"#,
    );
    let o = epike(&["update", "domains/models/breakfast_case1.json", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("action_model.events[0].postcondition[1]: !in(C1) contradicts in(C1)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_valued_option_given_twice_is_an_error_naming_it() {
    let o = epike(&["run", "breakfast/case1", "--seed", "1", "--seed", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("epike run: --seed is given twice (\"1\" and \"2\"): give it once"), "{}", stderr(&o));
    let o = epike(&["show", "breakfast/case1", "--index", "domains/index.json", "--index=x.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--index is given twice"), "{}", stderr(&o));
    // A boolean flag may be repeated.
    let o = epike(&["show", "breakfast/case1", "--json", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn the_dot_picture_of_4096_worlds_is_linear() {
    // H finds the first 2048 worlds strictly more plausible than the other 2048:
    // 4 194 304 arrows if drawn one by one.
    let names: Vec<String> = (0..4096).map(|i| format!("w{i}")).collect();
    let worlds: Vec<Value> = names.iter().map(|n| json!({"name": n, "kb": []})).collect();
    let model = json!({
        "agents": ["R", "H"],
        "worlds": worlds,
        "plausibility": {"R": [[names]], "H": [[&names[..2048], &names[2048..]]]},
        "designated": ["w0"],
    });
    let path = temp_file("worlds4096.json", &model.to_string());
    let o = epike(&["show", "--dot", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let dot = stdout(&o);
    assert!(dot.len() < 2_000_000, "{} bytes of DOT", dot.len());
    assert!(dot.starts_with("digraph model {\n") && dot.trim_end().ends_with('}'));
    // Every world is drawn; H's arrows go through one dot: 2048 lines in, 2048 arrows out.
    assert_eq!(dot.lines().filter(|l| l.contains("[label=\"w")).count(), 4096);
    assert!(dot.contains("  j1_0_1 [shape=point"), "no junction");
    assert_eq!(dot.lines().filter(|l| l.contains("-> j1_0_1 ")).count(), 2048);
    assert_eq!(dot.lines().filter(|l| l.starts_with("  j1_0_1 -> w")).count(), 2048);
    assert!(dot.contains("Arrows through a dot"), "the legend explains the dot");
    // Small pictures are drawn arrow by arrow, as before.
    let o = epike(&["show", "--dot", "domains/models/figure1.json"]);
    assert!(!stdout(&o).contains("shape=point"));
}
