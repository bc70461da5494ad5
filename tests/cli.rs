//! The `epike` binary: exit codes 0 (ok), 1 (a formula or check false, an
//! expectation failed, a run not successful) and 2 (bad input, with the
//! location on stderr), the key lines of each command's output, and `--help`
//! everywhere. Commands run in the package root, so registry ids resolve.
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
        .current_dir(env!("CARGO_MANIFEST_DIR"))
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
    let o = epike(&["bench", "--only", "kb", "--rounds", "20"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    for key in [
        "KB queries: domains/models/breakfast_case1.json (built in), 20 rounds, seed 1",
        "queries: ",
        "SAT calls: ",
        "cache hit rate: ",
        "wall time: ",
    ] {
        assert!(out.contains(key), "{key} missing in {out}");
    }
    assert!(!out.contains("Decisions:") && !out.contains("Sweep:"), "{out}");
    let o = epike(&["bench", &models("figure1.json"), "--only=kb", "--rounds=5", "--seed", "7"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = epike(&["bench", "--rounds", "zero"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--rounds takes a whole number"), "{}", stderr(&o));
}

#[test]
fn cli_help_everywhere_and_usage_errors_exit_2() {
    for args in [
        &["--help"][..],
        &["-h"],
        &[],
        &["eval", "--help"],
        &["show", "-h"],
        &["update", "--help"],
        &["bench", "-h"],
        &["check", "--help"],
        &["run", "--help"],
        &["tree", "-h"],
        &["generate", "--help"],
    ] {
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
        &["check"],
        &["check", "--all", "breakfast/case1"],
        &["run"],
        &["tree", "breakfast/case1"],
        &["bench", "--only", "everything"],
        &["bench", "--iterations", "0"],
        &["generate"],
        &["generate", "random/v3-d2-o4-c3-diff1-s0", "random/v3-d2-o4-c3-diff1-s1"],
        &["generate", "random/v3-d2-o4-c3-diff1-s0", "--bogus"],
    ] {
        let o = epike(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("--help"), "{args:?}: {}", stderr(&o));
    }
    let o = epike(&["--version"], None);
    assert_eq!(stdout(&o), format!("epike {}\n", env!("CARGO_PKG_VERSION")));
}

fn cases(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("domains").join(name).display().to_string()
}

fn json_of(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}{}", stdout(o), stderr(o)))
}

#[test]
fn cli_show_case1_is_the_papers_figure_two_worlds_h_prefers_no_c1() {
    let o = epike(&["show", "breakfast/case1", "--json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_of(&o);
    assert_eq!(j["id"], "breakfast/case1");
    let worlds = j["model"]["worlds"].as_array().expect("worlds");
    assert_eq!(worlds.len(), 2, "{j}");
    let has_c1 =
        |w: &serde_json::Value| w["constraints"].as_array().expect("constraints").iter().any(|c| c["name"] == "C1");
    assert!(worlds[0]["designated"].as_bool().unwrap() && has_c1(&worlds[0]));
    assert!(!worlds[1]["designated"].as_bool().unwrap() && !has_c1(&worlds[1]));
    // H: one class, the world without C1 first; R tells them apart.
    assert_eq!(j["model"]["agents"], serde_json::json!(["R", "H"]));
    assert_eq!(j["model"]["orders"][1], serde_json::json!([[[1], [0]]]));
    assert_eq!(j["model"]["orders"][0], serde_json::json!([[[0]], [[1]]]));
    assert_eq!(j["true_world"], "w1");
    assert_eq!(
        j["perspectives"][1],
        serde_json::json!({"agent": "H", "most_plausible": ["w2"], "considers": ["w1", "w2"]})
    );
    assert_eq!(
        j["feasible_subplans"],
        serde_json::json!([["container=mug", "drink=coffee"], ["container=glass", "drink=juice"]])
    );
    assert_eq!(j["encoding"]["guards"], 4);
    assert_eq!(j["encoding"]["nogoods"], 0);
    // The case's summary, in the shape the page's case_info gives (CaseSummary).
    assert_eq!(j["agents"][0]["name"], "R");
    assert_eq!(j["agents"][0]["label"], "Robot");
    assert_eq!(j["agents"][0]["ego"], true);
    assert_eq!(j["agents"][1]["ego"], false);
    assert!(j["agents"][1]["colour"].as_str().unwrap().starts_with('#'));
    assert_eq!(j["ego"], "R");
    assert_eq!(j["constraints"][0]["name"], "C1");
    assert_eq!(j["constraints"][0]["kind"], "task");
    assert_eq!(j["constraints"][0]["text"], "container=mug & drink=coffee | container=glass & drink=juice");
    let checks = j["checks"].as_array().unwrap();
    assert!(!checks.is_empty() && checks.iter().all(|c| c["actual"] == c["expect"]), "{j}");

    let o = epike(&["show", &cases("breakfast/case1.json"), "--dot"], None);
    let dot = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dot.starts_with("digraph model {"), "{dot}");
    assert!(dot.contains("w0 -> w1 [label=\"H\""), "{dot}");
    assert!(!dot.contains("label=\"R\""), "{dot}");
    assert!(dot.contains("style=bold"), "{dot}");

    let o = epike(&["show", "breakfast/case1"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for key in [
        "Plan library",
        "e_mug     owner R · guard container=mug · \"pick up the mug\"",
        "orderings: none",
        "encoding (in every world's KB): 4 constraints — 4 guards e -> guard(e), 0 ordering nogoods",
        "Feasible subplans of the true world's KB (w1): 2 of 4",
        "  * w1  {C1} + 4 encoding constraints\n    w2  {} + 4 encoding constraints\n",
        "  H: {w2 < w1}",
        "H (Human): believes w2",
    ] {
        assert!(out.contains(key), "{key:?} missing in {out}");
    }
}

#[test]
fn cli_show_case_with_orderings_lists_them() {
    let o = epike(&["show", "breakfast/case1_container_first", "--json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_of(&o);
    assert_eq!(j["orderings"].as_array().unwrap().len(), 4, "{j}");
    assert_eq!(
        j["orderings"][0],
        serde_json::json!({"before": "e_mug", "after": "e_coffee", "guard": "container=mug & drink=coffee"})
    );
    // The orderings have no cycle, so no nogoods.
    assert_eq!(j["encoding"]["nogoods"], 0, "{j}");
    let o = epike(&["show", "breakfast/case1_container_first"], None);
    assert!(stdout(&o).contains("    e_mug before e_coffee when container=mug & drink=coffee\n"), "{}", stdout(&o));
}

#[test]
fn cli_unknown_case_id_suggests_close_ids() {
    let o = epike(&["show", "breakfast/cas1"], None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("breakfast/cas1: no such file, and no case with this id in domains/index.json"), "{err}");
    assert!(err.contains("did you mean breakfast/case1"), "{err}");
    let o = epike(&["run", "breakfast/case1", "--index", "/nonexistent/index.json"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no case registry at /nonexistent/index.json"), "{}", stderr(&o));
}

#[test]
fn cli_check_breakfast_cases_pass() {
    let mut files: Vec<String> = std::fs::read_dir(cases("breakfast"))
        .expect("domains/breakfast")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| p.display().to_string())
        .collect();
    files.sort();
    assert!(files.len() >= 8);
    let args: Vec<&str> = std::iter::once("check").chain(files.iter().map(String::as_str)).collect();
    let o = epike(&args, None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    assert!(out.contains("breakfast/case1 ("), "{out}");
    assert!(out.contains("  ok      B[H] in(C1)  — The human does not believe C1."), "{out}");
    assert!(out.contains(&format!("result: ok — {} cases, ", files.len())), "{out}");
    assert!(!out.contains("FAILED"), "{out}");

    let o = epike(&["check", "--all", "--json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_of(&o);
    assert_eq!(j["ok"], true);
    assert_eq!(j["failed"], 0);
}

#[test]
fn cli_check_failed_and_broken_cases() {
    let text = include_str!("../domains/breakfast/case1.json");
    let wrong = text.replacen(
        r#""formula": "B[H] in(C1)",
      "expect": false"#,
        r#""formula": "B[H] in(C1)",
      "expect": true"#,
        1,
    );
    assert_ne!(wrong, text, "the check to flip is in case1.json");
    let wrong = temp_file("case1-wrong.json", &wrong);
    let o = epike(&["check", wrong.to_str().unwrap(), "breakfast/case2"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}{}", stderr(&o));
    assert!(out.contains("  FAILED  B[H] in(C1): expected true, but it is false"), "{out}");
    assert!(out.contains("breakfast/case2 ("), "{out}");

    let broken = temp_file("case1-broken.json", &text.replace(r#""knowers": ["#, r#""knowerz": ["#));
    let o = epike(&["check", broken.to_str().unwrap(), "breakfast/case1"], None);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stderr(&o).contains(&format!("{}: beliefs[0]", broken.display())), "{}", stderr(&o));
    assert!(stdout(&o).contains("breakfast/case1 ("), "{}", stdout(&o));

    let o = epike(&["check", &models("breakfast_case1.json")], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a case file"), "{}", stderr(&o));
}

#[test]
fn cli_eval_on_a_case() {
    let o = epike(&["eval", "breakfast/case1", "B[H] in(C1)", "B[R] B[H] !in(C1)"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}{}", stderr(&o));
    assert!(out.starts_with("case: breakfast/case1 ("), "{out}");
    assert!(out.contains("[1] B[H] in(C1)\n    at worlds: w1 false, w2 false\n    at w* (w1): false"), "{out}");
    assert!(out.contains("[2] B[R] B[H] !in(C1)\n    at worlds: w1 true, w2 true\n    at w* (w1): true"), "{out}");
    // Without formulas: the case's checks, with their expectations.
    let o = epike(&["eval", &cases("breakfast/case1.json")], None);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    assert!(stdout(&o).contains("expectations: 8 held, 0 failed"), "{}", stdout(&o));
}

#[test]
fn cli_run_prints_a_transcript_and_is_reproducible() {
    let o = epike(&["run", "breakfast/case1", "--team", "epike,epike", "--seed", "1", "--iterations", "300"], None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    assert!(out.contains("Team: R (Robot) EPike, H (Human) EPike · 300 iterations per decision · seed 1"), "{out}");
    assert!(out.contains("\n1. "), "{out}");
    assert!(out.contains("Outcome: Success."), "{out}");
    assert!(out.contains("#0 Robot: SearchAction → "), "{out}");

    let args = ["run", "breakfast/case1_container_first", "--seed", "3", "--iterations", "300", "--json"];
    let (a, b) = (epike(&args, None), epike(&args, None));
    assert_eq!(a.status.code(), b.status.code());
    assert_eq!(stdout(&a), stdout(&b));
    let j = json_of(&a);
    assert_eq!(j["team"], serde_json::json!(["epike", "epike"]));
    assert_eq!(j["options"]["seed"], 3);
    let d0 = &j["decisions"][0];
    assert!(!d0["root"].as_array().expect("root actions").is_empty(), "{d0}");
    assert!(d0["root"][0]["score"].is_number() && d0["root"][0]["visits"].is_number(), "{d0}");
    assert!(j["transcript"].as_array().unwrap().last().unwrap().as_str().unwrap().starts_with("Outcome:"));
}

#[test]
fn cli_run_pike_team_fails_on_case3_with_exit_1() {
    let o = epike(&["run", "breakfast/case3", "--team", "pike,pike", "--iterations", "100"], None);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("Outcome: Failure."), "{}", stdout(&o));
}

#[test]
fn cli_run_bad_options_exit_2_with_a_message() {
    for (args, message) in [
        (&["--team", "epike"][..], "--team names 1 agent but case breakfast/case1 has 2 (R, H)"),
        (&["--team", "epike,robot"], "--team: \"robot\" is not an agent kind (use epike or pike)"),
        (&["--team", "epike,pike,pike"], "--team names 3 agents"),
        (&["--seed", "x"], "--seed takes a whole number from 0 to 18446744073709551615"),
        (&["--iterations", "0"], "--iterations takes a whole number from 1 to 1000000"),
        (&["--max-steps", "100000"], "--max-steps takes a whole number from 1 to 1000"),
        (&["--timeout-ms", "-5"], "--timeout-ms takes a whole number"),
    ] {
        let all: Vec<&str> = ["run", "breakfast/case1"].into_iter().chain(args.iter().copied()).collect();
        let o = epike(&all, None);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        assert!(stderr(&o).contains(message), "{all:?}: {}", stderr(&o));
        assert!(stdout(&o).is_empty());
    }
    let o = epike(&["run", &models("breakfast_case1.json")], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a case file"), "{}", stderr(&o));
}

#[test]
fn cli_run_with_a_deadline_stops_searches() {
    let args =
        ["run", "breakfast/case1", "--iterations", "1000000", "--timeout-ms", "30", "--max-steps", "3", "--json"];
    let o = epike(&args, None);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let j = json_of(&o);
    let d0 = &j["decisions"][0];
    assert_eq!(d0["stop"], "deadline", "{d0}");
    assert!(d0["iterations"].as_u64().unwrap() < 1_000_000, "{d0}");
}

#[test]
fn cli_tree_json_dot_and_text() {
    let base = ["tree", "breakfast/case1", "--step", "0", "--seed", "1", "--iterations", "200"];
    let args: Vec<&str> = base.iter().copied().chain(["--json", "--max-nodes", "50"]).collect();
    let o = epike(&args, None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_of(&o);
    let nodes = j["nodes"].as_array().expect("nodes");
    assert!(!nodes.is_empty() && nodes.len() <= 50, "{j}");
    assert_eq!(nodes[0]["kind"], "root_decision");
    assert_eq!(nodes[0]["perspective"], serde_json::json!(["R"]));
    assert!(nodes.iter().any(|n| n["kind"] == "split"), "{j}");
    assert_eq!(j["decision"]["index"], 0);
    assert!(!j["decision"]["root"].as_array().unwrap().is_empty());
    assert!(j["tree_nodes"].as_u64().unwrap() >= nodes.len() as u64);
    // Same seed, same tree.
    assert_eq!(stdout(&epike(&args, None)), stdout(&o));

    let args: Vec<&str> = base.iter().copied().chain(["--dot"]).collect();
    let o = epike(&args, None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("digraph search_tree {"), "{}", stdout(&o));
    assert!(stdout(&o).contains("shape=circle, style=bold"), "{}", stdout(&o));

    let o = epike(&base, None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("#0 root decision R"), "{}", stdout(&o));

    let o = epike(&["tree", "breakfast/case1", "--step", "99", "--iterations", "100"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--step 99 is out of range: this run made "), "{}", stderr(&o));
}

#[test]
fn cli_bench_tiny_runs_every_part_and_writes_the_trace() {
    let trace = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{}-trace.txt", std::process::id()));
    let args = [
        "bench",
        "--iterations",
        "20",
        "--seeds",
        "2",
        "--sweep-seeds",
        "2",
        "--rounds",
        "5",
        "--cases",
        "breakfast/case1",
        "--trace",
        trace.to_str().unwrap(),
    ];
    let o = epike(&args, None);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    for key in [
        "KB queries: ",
        "Decisions: ",
        "breakfast/case1     20",
        "totals: 2 decisions",
        "Sweep: 2 seeds × 1 cases",
        "peak memory (VmHWM): ",
        "KB query trace: ",
        "replay of the traced queries on the query engine alone: ",
        "every answer as traced",
    ] {
        assert!(out.contains(key), "{key:?} missing in {out}");
    }
    let text = std::fs::read_to_string(&trace).expect("trace written");
    assert!(text.starts_with("# epike KB query trace, format 1"), "{text}");
    assert!(text.contains("\nsection 2 decision breakfast/case1 iterations=20 seed=0\n"), "{text}");
    assert!(text.contains("\nvar container mug glass\n"), "{text}");
    assert!(text.contains("\nconstraint c0 task C1 container=mug & drink=coffee | container=glass & drink=juice\n"));
    assert!(text.lines().any(|l| l.starts_with("query kb=") && l.contains(" answer=")), "{text}");

    let mut json_args = args[..11].to_vec();
    json_args.extend(["--only", "decisions,sweep", "--json"]);
    let o = epike(&json_args, None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_of(&o);
    assert!(j.get("kb").is_none());
    assert_eq!(j["decisions"]["rows"][0]["case"], "breakfast/case1");
    assert_eq!(
        j["sweep"]["rows"][0]["epike"]["success"].as_u64().unwrap()
            + j["sweep"]["rows"][0]["epike"]["failure"].as_u64().unwrap()
            + j["sweep"]["rows"][0]["epike"]["hang"].as_u64().unwrap(),
        2
    );
}

#[test]
fn cli_bench_replays_the_traced_queries_on_the_engine_with_the_same_answers() {
    // A random task (the witness engine: witnesses, cores, repairs and the
    // solver) and Breakfast (the exact engine): the replay of each decision's
    // traced queries on a fresh reasoner gives every traced answer.
    for (case, engine) in [("random/v6-d2-o10-c6-diff2-s1", "witness"), ("breakfast/case1", "exact")] {
        let trace = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "cli-{}-replay-{}.txt",
            std::process::id(),
            case.replace('/', "-")
        ));
        let o = epike(
            &[
                "bench",
                "--only",
                "decisions",
                "--cases",
                case,
                "--iterations",
                "40",
                "--seeds",
                "2",
                "--trace",
                trace.to_str().unwrap(),
                "--json",
            ],
            None,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let j = json_of(&o);
        assert_eq!(j["decisions"]["rows"][0]["resolved_engine"], engine);
        let text = std::fs::read_to_string(&trace).expect("trace written");
        let traced = text.lines().filter(|l| l.starts_with("query kb=")).count() as u64;
        let replay = &j["decisions"]["replay"];
        assert!(traced > 0, "{text}");
        assert_eq!(replay["queries"].as_u64(), Some(traced), "{replay}");
        assert_eq!(replay["disagreements"].as_u64(), Some(0), "{replay}");
        assert!(j["decisions"]["rows"][0]["median_replay_ms"].is_number());
        let _ = std::fs::remove_file(&trace);
    }
    // Without a trace there is no replay.
    let o = epike(
        &["bench", "--only", "decisions", "--cases", "breakfast/case1", "--iterations", "20", "--seeds", "1", "--json"],
        None,
    );
    let j = json_of(&o);
    assert!(j["decisions"].get("replay").is_none());
    assert!(j["decisions"]["rows"][0].get("median_replay_ms").is_none());
}

#[test]
fn cli_experiment_quick_writes_csv_plots_and_tables() {
    let out = std::env::temp_dir().join(format!("epike-experiment-{}", std::process::id()));
    let dir = out.to_str().unwrap();
    let o = epike(&["experiment", "success", "--quick", "--fresh", "--out", dir, "--threads", "2"], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("| breakfast/case1 |"), "{text}");
    assert!(text.contains("Random tasks"), "{text}");
    let csv = std::fs::read_to_string(out.join("success.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert!(rows > 50, "{rows} rows");
    for svg in ["success_handcrafted.svg", "success_random.svg"] {
        let s = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(s.starts_with("<svg") && s.contains("EPike"), "{svg}");
    }
    // Resuming runs nothing new and gives the same tables.
    let again = epike(&["experiment", "success", "--quick", "--out", dir], None);
    assert!(stderr(&again).contains(&format!("({rows} already in")), "{}", stderr(&again));
    let first: Vec<&str> = text.lines().filter(|l| l.starts_with('|')).collect();
    let second = stdout(&again);
    let second: Vec<&str> = second.lines().filter(|l| l.starts_with('|')).collect();
    assert_eq!(first, second);
    let o = epike(&["experiment", "runtime", "--quick", "--fresh", "--out", dir], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("| Diff | EPike CPU ms (wall) | Pike CPU ms (wall) |"));
    assert!(std::fs::read_to_string(out.join("runtime.svg")).unwrap().contains("Runtime vs Diff"));
    let bad = epike(&["experiment", "sideways"], None);
    assert_eq!(bad.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn cli_experiment_shards_merge_to_the_unsharded_tables_and_plots() {
    let root = std::env::temp_dir().join(format!("epike-shards-{}", std::process::id()));
    let dir = |name: &str| root.join(name).to_str().unwrap().to_string();
    // The tiny grid, two readings of who knows; iteration budgets only, so every run is reproducible.
    let grid = |extra: &[&str], out: &str| {
        let mut args = vec!["experiment", "grid", "--smoke", "--knower", "ego,other", "--fresh", "--out", out];
        args.extend_from_slice(extra);
        let o = epike(&args, None);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    let whole = dir("whole");
    grid(&["--threads", "2"], &whole);
    let parts: Vec<String> = (1..=3).map(|k| dir(&format!("part{k}"))).collect();
    for (k, part) in parts.iter().enumerate() {
        grid(&["--threads", "1", "--shard", &format!("{}/3", k + 1)], part);
    }
    let merged = dir("merged");
    let mut args = vec!["experiment", "merge"];
    args.extend(parts.iter().map(String::as_str));
    args.extend(["--out", merged.as_str()]);
    let o = epike(&args, None);
    assert!(o.status.success(), "{}", stderr(&o));
    // The parts are disjoint and together hold every run, with the same outcomes.
    let runs = |d: &str| -> Vec<String> {
        let text = std::fs::read_to_string(Path::new(d).join("grid.csv")).unwrap();
        let mut rows: Vec<String> =
            text.lines().skip(1).map(|l| l.split(',').take(21).collect::<Vec<_>>().join(",")).collect();
        rows.sort();
        rows
    };
    let all = runs(&whole);
    assert_eq!(all.len(), 2 * 2 * 2 * 2 * 2 * 2, "runs of the tiny grid: knowers, V, Diff, budgets, tasks, teams");
    let sizes: Vec<usize> = parts.iter().map(|p| runs(p).len()).collect();
    assert_eq!(sizes.iter().sum::<usize>(), all.len(), "{sizes:?}");
    assert!(sizes.iter().all(|&n| n > 0), "{sizes:?}");
    assert_eq!(runs(&merged), all);
    // The tables and the plots are the unsharded run's, byte for byte.
    for file in ["grid.md", "grid_ego.svg", "grid_other.svg"] {
        let a = std::fs::read_to_string(Path::new(&whole).join(file)).unwrap();
        let b = std::fs::read_to_string(Path::new(&merged).join(file)).unwrap();
        assert_eq!(a, b, "{file}");
    }
    let md = std::fs::read_to_string(Path::new(&merged).join("grid.md")).unwrap();
    assert!(md.contains("| knower ego, no patience |") && md.contains("| knower other, no patience |"), "{md}");
    // Bad input names the option.
    for (args, needle) in [
        (vec!["experiment", "grid", "--smoke", "--shard", "4/3"], "--shard"),
        (vec!["experiment", "grid", "--smoke", "--shard", "x"], "--shard"),
        (vec!["experiment", "grid", "--smoke", "--knower", "both"], "--knower"),
        (vec!["experiment", "grid", "--smoke", "--patience", "0"], "--patience"),
        (vec!["experiment", "success", "--knower", "ego"], "--knower"),
        (vec!["experiment", "merge", "/nonexistent-epike-dir"], "merge"),
    ] {
        let o = epike(&args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    let _ = std::fs::remove_dir_all(&root);
}

const RANDOM_ID: &str = "random/v8-d3-o14-c8-diff3-s0";

#[test]
fn cli_generate_writes_the_generators_text_to_stdout_and_to_a_file() {
    let task = epike::cases::RandomTask::from_id(RANDOM_ID).expect("a valid id");
    let expected = task.generate().expect("generates");
    let o = epike(&["generate", RANDOM_ID], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), expected);
    let case = epike::cases::load_case(&stdout(&o), "generated.json", "generated").expect("the output loads as a case");
    assert_eq!(case.family, "random");
    assert_eq!(case.name, task.name());

    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{}-generated.json", std::process::id()));
    let _ = std::fs::remove_file(&path);
    for flag in ["-o", "--output"] {
        let o = epike(&["generate", RANDOM_ID, flag, path.to_str().unwrap()], None);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stdout(&o).contains(&format!("{RANDOM_ID}: wrote ")), "{}", stdout(&o));
        assert_eq!(std::fs::read_to_string(&path).expect("-o writes the file"), expected);
        std::fs::remove_file(&path).expect("remove");
    }
    let o = epike(&["generate", RANDOM_ID, "-o", "-"], None);
    assert_eq!(stdout(&o), expected, "-o - is standard output");
    // The file is a case like any other.
    let file = temp_file("generated-check.json", &expected);
    let o = epike(&["check", file.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
}

#[test]
fn cli_generate_bad_ids_exit_2_naming_the_part() {
    for (id, words) in [
        (
            "random/v99-d3-o14-c8-diff3-s0",
            &["random/v99-d3-o14-c8-diff3-s0: ", "\"v99\"", "variables", "between 2 and 30"][..],
        ),
        ("random/v8-d9-o14-c8-diff3-s0", &["\"d9\"", "domain", "between 2 and 4"]),
        ("random/v8-d3-o14-c8-diffx-s0", &["\"diffx\"", "diff", "whole number"]),
        ("random/v8-d3-o14-c8", &["6 parts"]),
        ("breakfast/case1", &["starts with \"random/\""]),
        // In range, but four constraints do not fit two steps of two options.
        ("random/v2-d2-o0-c4-diff0-s0", &["constraints", "fewer constraints"]),
    ] {
        let o = epike(&["generate", id], None);
        assert_eq!(o.status.code(), Some(2), "{id}: {}", stdout(&o));
        assert!(o.stdout.is_empty(), "{id}");
        for w in words {
            assert!(stderr(&o).contains(w), "{id}: {w:?} not in {}", stderr(&o));
        }
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    }
    let o = epike(&["generate", RANDOM_ID, "-o", "/nonexistent-dir/x.json"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent-dir/x.json: cannot write"), "{}", stderr(&o));
}

#[test]
fn cli_random_ids_work_where_registry_ids_do() {
    let o = epike(&["show", RANDOM_ID, "--json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_of(&o);
    assert_eq!(j["id"], RANDOM_ID);
    assert_eq!(j["family"], "random");
    assert_eq!(j["model"]["worlds"].as_array().expect("worlds").len(), 8);

    let o = epike(&["check", RANDOM_ID, "random/v3-d2-o4-c3-diff1-s5"], None);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains(&format!("{RANDOM_ID} ({RANDOM_ID}): 10 checks")), "{}", stdout(&o));
    assert!(stdout(&o).contains("result: ok — 2 cases"), "{}", stdout(&o));

    let o = epike(&["eval", "random/v3-d2-o4-c3-diff1-s5", "B[R] in(C1) | !B[R] in(C1)"], None);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));

    let o = epike(&["run", "random/v3-d2-o4-c2-diff0-s1", "--iterations", "100", "--json"], None);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    assert_eq!(json_of(&o)["case"], "random/v3-d2-o4-c2-diff0-s1");

    let o = epike(&["tree", "random/v3-d2-o4-c2-diff0-s1", "--step", "0", "--iterations", "50", "--json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(json_of(&o)["nodes"].as_array().is_some_and(|n| !n.is_empty()));

    let o = epike(
        &[
            "bench",
            "--only",
            "decisions",
            "--cases",
            "random/v3-d2-o4-c2-diff1-s1",
            "--iterations",
            "20",
            "--seeds",
            "1",
            "--json",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(json_of(&o)["decisions"]["rows"][0]["case"], "random/v3-d2-o4-c2-diff1-s1");

    // A bad random id is refused by every command, naming the part; no registry is consulted.
    for cmd in ["show", "check", "run", "eval"] {
        let o = epike(&[cmd, "random/v8-d3-o14-c99-diff3-s0", "--index", "/nonexistent/index.json"], None);
        assert_eq!(o.status.code(), Some(2), "{cmd}");
        assert!(stderr(&o).contains("\"c99\": constraints must be between 0 and 32"), "{cmd}: {}", stderr(&o));
    }
}

#[test]
fn cli_show_a_large_random_task_without_listing_its_subplans() {
    let o = epike(&["show", "random/v12-d3-o20-c12-diff3-s0"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("): more than 10000 of 531441 (not listed)"), "{}", stdout(&o));
    let o = epike(&["show", "random/v12-d3-o20-c12-diff3-s0", "--json"], None);
    let j = json_of(&o);
    assert_eq!(j["feasible_subplans_more_than"], 10000);
    assert_eq!(j["feasible_subplans"], serde_json::json!([]));
    let o = epike(&["show", "breakfast/case1", "--json"], None);
    assert_eq!(json_of(&o)["feasible_subplans_more_than"], serde_json::Value::Null);
}
