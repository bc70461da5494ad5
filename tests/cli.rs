//! The `epike` binary: exit codes 0 (ok), 1 (a formula false or an
//! expectation failed) and 2 (bad input, with the location on stderr), the
//! key lines of each command's output, and `--help` everywhere.
#![cfg(not(target_arch = "wasm32"))]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn models(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/models").join(name).display().to_string()
}

/// Run `epike` with `args` and optional standard input.
fn epike(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_epike"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run epike");
    let mut input = child.stdin.take().expect("stdin");
    if let Some(text) = stdin {
        input.write_all(text.as_bytes()).expect("write stdin");
    }
    drop(input);
    child.wait_with_output().expect("epike output")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A file in the test's temporary directory.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{}-{name}", std::process::id()));
    std::fs::write(&path, text).expect("write temp file");
    path
}

#[test]
fn cli_eval_case1_file_formulas_hold() {
    let o = epike(&["eval", &models("breakfast_case1.json")], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    assert!(out.contains("worlds: w1 (designated), w2"), "{out}");
    assert!(out.contains("[1] B[R] in((mug & coffee) | (glass & juice))"), "{out}");
    assert!(out.contains("    at worlds: w1 true, w2 false\n    at the state (w1): true (expected true: ok)"), "{out}");
    assert!(out.contains("result: ok — 4 formulas, 4 true at the state; expectations: 4 held, 0 failed"), "{out}");
}

#[test]
fn cli_eval_every_model_file_exits_0() {
    for m in ["breakfast_case1.json", "breakfast_case2.json", "figure1.json"] {
        let o = epike(&["eval", &models(m)], None);
        assert_eq!(o.status.code(), Some(0), "{m}: {}{}", stdout(&o), stderr(&o));
    }
}

#[test]
fn cli_eval_formula_arguments_and_a_false_one_exits_1() {
    let o = epike(&["eval", &models("breakfast_case1.json"), "B[R] in(C1)", "B[H] in(C1)"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("[2] B[H] in(C1)\n    at worlds: w1 false, w2 false\n    at the state (w1): false"), "{out}");
    assert!(out.contains("result: FAILED — 2 formulas, 1 true at the state"), "{out}");
}

#[test]
fn cli_eval_failed_expectation_exits_1() {
    let text = include_str!("../domains/models/figure1.json").replacen("\"expect\": true", "\"expect\": false", 1);
    let path = temp_file("figure1-wrong.json", &text);
    let o = epike(&["eval", path.to_str().unwrap()], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("at the state (w1): true (expected false: FAILED)"), "{out}");
    assert!(out.contains("expectations: 2 held, 1 failed"), "{out}");
}

#[test]
fn cli_eval_expected_false_that_is_false_exits_0() {
    let text = include_str!("../domains/models/figure1.json").replacen("B[a] in(P)", "B[b] in(P)", 1).replacen(
        "\"expect\": true",
        "\"expect\": false",
        1,
    );
    let path = temp_file("figure1-false.json", &text);
    let o = epike(&["eval", path.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    assert!(stdout(&o).contains("at the state (w1): false (expected false: ok)"));
}

#[test]
fn cli_eval_bad_formula_argument_exits_2_with_caret() {
    let o = epike(&["eval", &models("breakfast_case1.json"), "B[R] in(C1) &"], None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("formula argument 1: parse error at character 14"), "{err}");
    assert!(err.contains("B[R] in(C1) &\n             ^"), "{err}");
    assert!(stdout(&o).is_empty());
}

#[test]
fn cli_eval_bad_model_file_exits_2_naming_the_json_path() {
    let text = include_str!("../domains/models/breakfast_case1.json")
        .replace(r#"{"name": "w2", "kb": []}"#, r#"{"name": "w2", "kb": ["C7"]}"#);
    let path = temp_file("case1-bad-kb.json", &text);
    let o = epike(&["eval", path.to_str().unwrap()], None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&format!("{}: worlds[1].kb[0]: unknown constraint name \"C7\"", path.display())), "{err}");
}

#[test]
fn cli_eval_bad_formula_in_file_exits_2_with_caret() {
    let text = include_str!("../domains/models/figure1.json").replace("B[a] B[b] !in(P)", "B[a] B[c] !in(P)");
    let path = temp_file("figure1-bad-formula.json", &text);
    let o = epike(&["eval", path.to_str().unwrap()], None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("formulas[2].formula: parse error at character 8: unknown agent 'c'"), "{err}");
    assert!(err.contains("B[a] B[c] !in(P)\n       ^"), "{err}");
}

#[test]
fn cli_malformed_json_and_missing_file_exit_2() {
    let path = temp_file("broken.json", "{\"agents\": [\"R\"\n \"H\"]}");
    let o = epike(&["show", path.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("agents: expected `,` or `]` at line 2 column 2"), "{}", stderr(&o));
    let o = epike(&["eval", "/nonexistent/model.json"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/model.json: cannot open"), "{}", stderr(&o));
}

#[test]
fn cli_show_text_json_and_dot() {
    let case1 = models("breakfast_case1.json");
    let o = epike(&["show", &case1], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0));
    assert!(out.contains("  * w1  {C1}\n    w2  {}\n"), "{out}");
    assert!(out.contains("  R: {w1} {w2}\n  H: {w2 < w1}\n"), "{out}");

    let o = epike(&["show", &case1, "--json"], None);
    assert_eq!(o.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("show --json is JSON");
    assert_eq!(json["designated"], serde_json::json!(["w1"]));
    assert_eq!(json["plausibility"]["H"], serde_json::json!([[["w2"], ["w1"]]]));

    let o = epike(&["show", &case1, "--dot"], None);
    let out = stdout(&o);
    assert!(out.starts_with("digraph model {"), "{out}");
    assert!(out.contains("w0 -> w1 [label=\"H\""), "{out}");
    assert!(out.contains("style=bold"), "{out}");

    let o = epike(&["show", &case1, "--dot", "--json"], None);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn cli_update_explanation_text_and_dot() {
    let o = epike(&["update", &models("breakfast_case1.json"), &models("explain_c1.json")], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.starts_with("applied: R explains in(C1)\n"), "{out}");
    assert!(out.contains("  * w1  {C1}\nplausibility"), "{out}");
    let o = epike(&["update", &models("breakfast_case2.json"), &models("ask_coffee.json"), "--dot"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("w1.yes"), "{}", stdout(&o));
}

#[test]
fn cli_update_json_pipes_into_eval() {
    let o = epike(&["update", &models("breakfast_case1.json"), &models("intent_coffee.json"), "--json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json = stdout(&o);
    assert!(json.contains(r#"{"name": "w2", "kb": ["drink=coffee"]}"#), "{json}");
    assert!(!json.contains("\"expect\""), "{json}");
    let o = epike(&["eval", "-", "B[H] in(drink=coffee)", "B[R] entailed(mug)"], Some(&json));
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("result: ok — 2 formulas, 2 true at the state"), "{}", stdout(&o));
}

#[test]
fn cli_update_not_applicable_exits_2() {
    let path = temp_file("explain-h.json", r#"{"explanation": {"agent": "H", "formula": "in(C1)"}}"#);
    let o = epike(&["update", &models("breakfast_case1.json"), path.to_str().unwrap()], None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("{}: explanation: action not applicable: H explains in(C1)", path.display())),
        "{err}"
    );
}

#[test]
fn cli_update_bad_action_file_exits_2_naming_the_path() {
    let path = temp_file(
        "bad-seq.json",
        r#"[{"noop": {"agent": "H"}}, {"intent": {"agent": "R", "constraint": "drink=tea"}}]"#,
    );
    let o = epike(&["update", &models("breakfast_case1.json"), path.to_str().unwrap()], None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("[1].intent.constraint: parse error at character 7"), "{err}");
    assert!(err.contains("drink=tea\n      ^"), "{err}");
}

#[test]
fn cli_bench_reports_rates() {
    let o = epike(&["bench", "--rounds", "20"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    for key in [
        "bench: domains/models/breakfast_case1.json (built in), 20 rounds, seed 1",
        "queries: ",
        "SAT calls: ",
        "cache hit rate: ",
        "wall time: ",
    ] {
        assert!(out.contains(key), "{key} missing in {out}");
    }
    let o = epike(&["bench", &models("figure1.json"), "--rounds=5", "--seed", "7"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = epike(&["bench", "--rounds", "zero"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--rounds takes a whole number"), "{}", stderr(&o));
}

#[test]
fn cli_help_everywhere_and_usage_errors_exit_2() {
    for args in
        [&["--help"][..], &["-h"], &[], &["eval", "--help"], &["show", "-h"], &["update", "--help"], &["bench", "-h"]]
    {
        let o = epike(args, None);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(stdout(&o).contains("Usage:"), "{args:?}: {}", stdout(&o));
    }
    for args in [
        &["frobnicate"][..],
        &["eval"],
        &["eval", "--bogus", "x.json"],
        &["update", "a.json"],
        &["show", "a.json", "b.json"],
    ] {
        let o = epike(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("--help"), "{args:?}: {}", stderr(&o));
    }
    let o = epike(&["--version"], None);
    assert_eq!(stdout(&o), format!("epike {}\n", env!("CARGO_PKG_VERSION")));
}
