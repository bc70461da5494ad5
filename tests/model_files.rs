//! Model and action files: every file in `domains/models/` loads and its
//! expectations hold, actions do what the paper says, states round-trip
//! through the file format, and bad input is refused with an error that
//! names the file and the JSON path (and the character, with a caret).
#![cfg(not(target_arch = "wasm32"))]

use epike::error::ErrorKind;
use epike::files::{apply_actions, load_actions, load_actions_file, load_model, load_model_file, LoadedModel};
use epike::logic::parse_formula;
use std::path::{Path, PathBuf};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/models")
}

fn model(name: &str) -> LoadedModel {
    load_model_file(&models_dir().join(name)).unwrap_or_else(|e| panic!("{}", e.report()))
}

/// Action files: (file, the model it applies to, formulas true at the state afterwards).
const ACTION_FILES: &[(&str, &str, &[&str])] = &[
    ("explain_c1.json", "breakfast_case1.json", &["B[H] in(C1)", "B[R] B[H] in(C1)", "!B[H] sat(mug & juice)"]),
    (
        "intent_coffee.json",
        "breakfast_case1.json",
        &["B[H] in(drink=coffee)", "B[R] in(drink=coffee)", "B[R] entailed(mug)", "B[R] B[H] !entailed(mug)"],
    ),
    (
        "ask_coffee.json",
        "breakfast_case2.json",
        &["B[R] in(drink=coffee)", "B[R] entailed(mug)", "B[R] B[H] in(drink=coffee)"],
    ),
    (
        "explain_c1_then_coffee.json",
        "breakfast_case1.json",
        &["B[H] in(C1)", "B[H] entailed(e_mug)", "B[H] entailed(coffee)", "!suc"],
    ),
];

fn check_expectations(m: &mut LoadedModel, file: &str) {
    assert!(!m.formulas.is_empty(), "{file}: no formulas");
    for f in &m.formulas {
        let got = m.state.satisfies(&m.language, &mut m.reasoner, &f.formula);
        if let Some(want) = f.expect {
            assert_eq!(got, want, "{file}: {}", f.text);
        }
    }
}

#[test]
fn model_files_every_file_loads_and_its_expectations_hold() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(models_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "{files:?}");
    for path in files {
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if name == "index.json" {
            continue; // the page's list of these files, checked below
        }
        if let Some((_, on, after)) = ACTION_FILES.iter().find(|(f, _, _)| *f == name) {
            let mut m = model(on);
            let actions = load_actions_file(&path, &mut m.language).unwrap_or_else(|e| panic!("{}", e.report()));
            m.state = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions)
                .unwrap_or_else(|e| panic!("{name} on {on}: {}", e.report()));
            for text in *after {
                let f = parse_formula(text, &mut m.language).unwrap();
                assert!(m.state.satisfies(&m.language, &mut m.reasoner, &f), "{name} on {on}: {text}");
            }
        } else {
            let mut m = load_model_file(&path).unwrap_or_else(|e| {
                panic!("{name} is neither a model file nor listed in ACTION_FILES: {}", e.report())
            });
            check_expectations(&mut m, &name);
        }
    }
}

#[test]
fn model_files_index_lists_the_models_and_the_actions() {
    let text = std::fs::read_to_string(models_dir().join("index.json")).unwrap();
    let index: serde_json::Value = serde_json::from_str(&text).unwrap();
    let files = |key: &str| -> Vec<String> {
        index[key].as_array().unwrap().iter().map(|e| e["file"].as_str().unwrap().to_string()).collect()
    };
    for file in files("models") {
        assert!(load_model_file(&models_dir().join(&file)).is_ok(), "{file} is listed as a model");
    }
    let mut actions = files("actions");
    actions.sort();
    let mut known: Vec<String> = ACTION_FILES.iter().map(|(f, _, _)| f.to_string()).collect();
    known.sort();
    assert_eq!(actions, known, "index.json's actions and this test's ACTION_FILES differ");
}

#[test]
fn model_files_case1_has_the_papers_four_statements() {
    let m = model("breakfast_case1.json");
    let texts: Vec<&str> = m.formulas.iter().map(|f| f.text.as_str()).collect();
    assert_eq!(
        texts,
        [
            "B[R] in((mug & coffee) | (glass & juice))",
            "B[R] B[H] !in((mug & coffee) | (glass & juice))",
            "!B[R] entailed(mug & coffee)",
            "B[R] !sat(mug & juice) & B[R] B[H] sat(mug & juice)",
        ]
    );
}

#[test]
fn model_files_explanation_leaves_one_world() {
    let mut m = model("breakfast_case1.json");
    let actions =
        load_actions(r#"{"explanation": {"agent": "R", "formula": "in(C1)"}}"#, "x.json", &mut m.language).unwrap();
    assert_eq!(actions[0].summary, "R explains in(C1)");
    assert_eq!(actions[0].location, "explanation");
    let s = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions).unwrap();
    assert_eq!(s.model().len(), 1);
}

#[test]
fn model_files_answer_and_action_model_forms() {
    let mut m = model("breakfast_case2.json");
    let text = r#"[
        {"answer": {"agent": "H", "formula": "in(drink=coffee)", "reply": "yes"}},
        {"action_model": {
            "events": [
                {"name": "drop", "precondition": "in(C1)", "postcondition": ["!in(C1)", "in(container=mug)"]},
                {"name": "keep"}
            ],
            "plausibility": {"R": [[["drop"]], [["keep"]]], "H": [[["keep"], ["drop"]]]},
            "designated": ["drop"]
        }},
        {"noop": {"agent": "R"}}
    ]"#;
    let actions = load_actions(text, "seq.json", &mut m.language).unwrap();
    let locations: Vec<&str> = actions.iter().map(|a| a.location.as_str()).collect();
    assert_eq!(locations, ["[0].answer", "[1].action_model", "[2].noop"]);
    let s = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions).unwrap();
    for (text, want) in [
        ("B[R] in(drink=coffee)", true),
        ("B[R] !in(C1)", true),
        ("B[R] in(container=mug)", true),
        ("B[H] in(C1)", true),
        ("B[R] B[H] in(C1)", true),
    ] {
        let f = parse_formula(text, &mut m.language).unwrap();
        assert_eq!(s.satisfies(&m.language, &mut m.reasoner, &f), want, "{text}");
    }
}

#[test]
fn model_files_round_trip_every_model_and_every_update() {
    let mut pairs: Vec<(&str, Option<&str>)> =
        vec![("breakfast_case1.json", None), ("breakfast_case2.json", None), ("figure1.json", None)];
    pairs.extend(ACTION_FILES.iter().map(|(a, m, _)| (*m, Some(*a))));
    for (file, action) in pairs {
        let mut m = model(file);
        if let Some(a) = action {
            let actions = load_actions_file(&models_dir().join(a), &mut m.language).unwrap();
            m.state = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions).unwrap();
        }
        let text = m.to_json();
        let mut back =
            load_model(&text, "back.json").unwrap_or_else(|e| panic!("{file} {action:?}: {}\n{text}", e.report()));
        assert_eq!(back.to_json(), text, "{file} {action:?}");
        assert_eq!(back.state.designated(), m.state.designated());
        assert_eq!(back.state.model().order(), m.state.model().order());
        assert_eq!(back.state.model().names(), m.state.model().names());
        // The same formulas have the same truth at every world.
        for (f, g) in m.formulas.iter().zip(&back.formulas) {
            let mut ta = epike::model::Truth::new(m.state.model());
            let mut tb = epike::model::Truth::new(back.state.model());
            assert_eq!(
                ta.extension(&m.language, &mut m.reasoner, &f.formula),
                tb.extension(&back.language, &mut back.reasoner, &g.formula),
                "{file} {action:?}: {}",
                f.text
            );
        }
    }
}

// --- Bad input -------------------------------------------------------------

const CASE1: &str = include_str!("../domains/models/breakfast_case1.json");

/// Case 1 with one JSON edit applied (`path` = value), as text.
fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(CASE1).unwrap();
    edit(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

fn model_error(text: &str) -> epike::error::Error {
    match load_model(text, "bad.json") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

macro_rules! bad_model {
    ($name:ident, $edit:expr, $location:expr, $message:expr) => {
        #[test]
        fn $name() {
            let e = model_error(&edited($edit));
            assert_eq!(e.location, format!("bad.json: {}", $location), "{}", e.report());
            assert!(e.report().contains($message), "{}", e.report());
        }
    };
}

bad_model!(
    bad_model_unknown_constraint_name,
    |v| v["worlds"][1]["kb"] = serde_json::json!(["C9"]),
    "worlds[1].kb[0]",
    "unknown constraint name \"C9\""
);
bad_model!(
    bad_model_kb_constraint_does_not_parse,
    |v| v["worlds"][1]["kb"] = serde_json::json!(["C1", "mug &"]),
    "worlds[1].kb[1]",
    "mug &\n     ^"
);
bad_model!(
    bad_model_same_constraint_twice_in_a_kb,
    |v| v["worlds"][0]["kb"] = serde_json::json!(["C1", "(glass & juice) | (coffee & mug)"]),
    "worlds[0].kb[1]",
    "the same constraint as worlds[0].kb[0]"
);
bad_model!(
    bad_model_unknown_agent_in_plausibility,
    |v| v["plausibility"]["X"] = serde_json::json!([[["w1", "w2"]]]),
    "plausibility.X",
    "unknown agent \"X\""
);
bad_model!(
    bad_model_missing_agent_in_plausibility,
    |v| {
        v["plausibility"].as_object_mut().unwrap().remove("H");
    },
    "plausibility",
    "no plausibility order for agent H"
);
bad_model!(
    bad_model_duplicate_agent,
    |v| v["agents"] = serde_json::json!(["R", "H", "R"]),
    "agents[2]",
    "duplicate agent R"
);
bad_model!(
    bad_model_unknown_value_in_guard,
    |v| v["time_points"]["e_mug"] = serde_json::json!("container=cup"),
    "time_points.e_mug",
    "'cup' is not a value of container"
);
bad_model!(
    bad_model_unknown_variable_in_guard,
    |v| v["time_points"]["e_mug"] = serde_json::json!("colour=red"),
    "time_points.e_mug",
    "unknown decision variable 'colour'"
);
bad_model!(
    bad_model_guard_not_a_conjunction,
    |v| v["time_points"]["e_mug"] = serde_json::json!("mug | glass"),
    "time_points.e_mug",
    "conjunction of var=value"
);
bad_model!(
    bad_model_duplicate_value,
    |v| v["variables"]["drink"] = serde_json::json!(["coffee", "coffee"]),
    "variables.drink[1]",
    "value coffee is given twice"
);
bad_model!(
    bad_model_value_not_an_identifier,
    |v| v["variables"]["drink"] = serde_json::json!(["coffee", "orange juice"]),
    "variables.drink[1]",
    "not an identifier"
);
bad_model!(
    bad_model_constraint_name_clashes_with_a_variable,
    |v| v["constraints"]["drink"] = serde_json::json!({"constraint": "coffee"}),
    "constraints.drink",
    "duplicate name drink"
);
bad_model!(
    bad_model_two_names_for_one_constraint,
    |v| v["constraints"]["C2"] = serde_json::json!({"constraint": "(glass & juice) | (mug & coffee)"}),
    "constraints.C2",
    "the same constraint as C1"
);
bad_model!(
    bad_model_constraint_does_not_parse,
    |v| v["constraints"]["C1"]["constraint"] = serde_json::json!("(mug & tea)"),
    "constraints.C1.constraint",
    "unknown name 'tea'"
);
bad_model!(
    bad_model_duplicate_world,
    |v| v["worlds"][1]["name"] = serde_json::json!("w1"),
    "worlds[1].name",
    "already worlds[0]"
);
bad_model!(
    bad_model_world_in_two_classes,
    |v| v["plausibility"]["R"] = serde_json::json!([[["w1"]], [["w2", "w1"]]]),
    "plausibility.R[1][0][1]",
    "already at plausibility.R[0][0][0]"
);
bad_model!(
    bad_model_world_in_no_class,
    |v| v["plausibility"]["H"] = serde_json::json!([[["w2"]]]),
    "plausibility.H",
    "world w1 is in no class of H"
);
bad_model!(
    bad_model_empty_level,
    |v| v["plausibility"]["H"] = serde_json::json!([[["w2"], [], ["w1"]]]),
    "plausibility.H[0][1]",
    "a rank level cannot be empty"
);
bad_model!(
    bad_model_empty_class,
    |v| v["plausibility"]["H"] = serde_json::json!([[["w2", "w1"]], []]),
    "plausibility.H[1]",
    "a class needs at least one rank level"
);
bad_model!(
    bad_model_unknown_world_in_plausibility,
    |v| v["plausibility"]["H"] = serde_json::json!([[["w2"], ["w3"]]]),
    "plausibility.H[0][1][0]",
    "unknown world \"w3\""
);
bad_model!(
    bad_model_formula_does_not_parse,
    |v| v["formulas"][2]["formula"] = serde_json::json!("B[R] & in(C1)"),
    "formulas[2].formula",
    "parse error at character 6: expected a formula, found '&'\nB[R] & in(C1)\n     ^"
);
bad_model!(
    bad_model_formula_unknown_agent,
    |v| v["formulas"][0]["formula"] = serde_json::json!("B[Q] in(C1)"),
    "formulas[0].formula",
    "unknown agent 'Q'"
);
bad_model!(
    bad_model_formula_too_deep,
    |v| v["formulas"][0]["formula"] = serde_json::json!(format!("{}in(C1)", "!".repeat(200))),
    "formulas[0].formula",
    "nested deeper than"
);
bad_model!(
    bad_model_empty_designated,
    |v| v["designated"] = serde_json::json!([]),
    "designated",
    "at least one designated world"
);
bad_model!(
    bad_model_unknown_designated,
    |v| v["designated"] = serde_json::json!(["w7"]),
    "designated[0]",
    "unknown world \"w7\""
);
bad_model!(bad_model_no_worlds, |v| v["worlds"] = serde_json::json!([]), "worlds", "at least one world");
bad_model!(
    bad_model_unknown_field,
    |v| v["worlds"][0]["colour"] = serde_json::json!("red"),
    "worlds[0].colour",
    "unknown field `colour`"
);
bad_model!(
    bad_model_wrong_type,
    |v| v["plausibility"]["H"] = serde_json::json!("w2 < w1"),
    "plausibility.H",
    "invalid type: string"
);
bad_model!(
    bad_model_unknown_kind,
    |v| v["worlds"][0]["kb"] = serde_json::json!([{"constraint": "e_mug", "kind": "done"}]),
    "worlds[0].kb[0].kind",
    "unknown variant `done`"
);
bad_model!(
    bad_model_too_many_worlds,
    |v| {
        let worlds: Vec<serde_json::Value> =
            (0..epike::model::MAX_WORLDS + 1).map(|i| serde_json::json!({"name": format!("w{i}"), "kb": []})).collect();
        v["worlds"] = serde_json::Value::Array(worlds);
    },
    "worlds",
    "limit exceeded"
);

#[test]
fn bad_model_malformed_json_names_line_and_column() {
    let e = model_error("{\n  \"agents\": [\"R\",\n  \"H\"\n  \"x\"]\n}");
    assert_eq!(e.location, "bad.json: agents");
    assert!(e.to_string().contains("line 4 column 3"), "{e}");
}

#[test]
fn bad_model_empty_text_and_wrong_top_level() {
    assert!(model_error("").to_string().contains("EOF"));
    let e = model_error(r#"[{"noop": {"agent": "H"}}]"#);
    assert_eq!(e.location, "bad.json");
    assert!(e.to_string().contains("invalid type: sequence"), "{e}");
}

#[test]
fn bad_model_file_too_large_or_missing() {
    let big = format!("{{\"description\": \"{}\"}}", "x".repeat(epike::files::MAX_FILE_BYTES));
    assert!(matches!(model_error(&big).kind, ErrorKind::Limit(_)));
    let e = load_model_file(Path::new("/nonexistent/model.json")).err().unwrap();
    assert_eq!(e.location, "/nonexistent/model.json");
    assert!(matches!(e.kind, ErrorKind::Io(_)));
}

fn action_error(text: &str) -> epike::error::Error {
    let mut m = load_model(CASE1, "case1.json").unwrap();
    let actions = match load_actions(text, "act.json", &mut m.language) {
        Ok(a) => a,
        Err(e) => return e,
    };
    match apply_actions(&m.state, &m.language, &mut m.reasoner, &actions) {
        Ok(_) => panic!("accepted: {text}"),
        Err(mut e) => {
            e.location = format!("act.json: {}", e.location);
            e
        }
    }
}

macro_rules! bad_action {
    ($name:ident, $text:expr, $location:expr, $message:expr) => {
        #[test]
        fn $name() {
            let e = action_error($text);
            assert_eq!(e.location, $location, "{}", e.report());
            assert!(e.report().contains($message), "{}", e.report());
        }
    };
}

bad_action!(
    bad_action_unknown_agent,
    r#"{"explanation": {"agent": "Q", "formula": "in(C1)"}}"#,
    "act.json: explanation.agent",
    "unknown agent \"Q\""
);
bad_action!(
    bad_action_formula_in_a_sequence,
    r#"[{"noop": {"agent": "H"}}, {"explanation": {"agent": "R", "formula": "in(C1) &"}}]"#,
    "act.json: [1].explanation.formula",
    "in(C1) &\n        ^"
);
bad_action!(
    bad_action_not_explainable,
    r#"{"explanation": {"agent": "R", "formula": "sat(C1)"}}"#,
    "act.json: explanation.formula",
    "must be of the form"
);
bad_action!(
    bad_action_unknown_kind,
    r#"{"explain": {"agent": "R"}}"#,
    "act.json",
    "unknown variant `explain`, expected one of `explanation`"
);
bad_action!(
    bad_action_two_kinds_in_one_object,
    r#"{"noop": {"agent": "H"}, "intent": {"agent": "R", "constraint": "coffee"}}"#,
    "act.json",
    "exactly one key"
);
bad_action!(
    bad_action_unknown_field,
    r#"{"noop": {"agent": "H", "extra": 1}}"#,
    "act.json: noop.extra",
    "unknown field `extra`"
);
bad_action!(
    bad_action_ask_oneself,
    r#"{"question": {"from": "R", "to": "R", "formula": "in(C1)"}}"#,
    "act.json: question.to",
    "cannot ask itself"
);
bad_action!(
    bad_action_unknown_time_point,
    r#"{"execution": {"agent": "R", "time_point": "e_cup"}}"#,
    "act.json: execution.time_point",
    "unknown time point \"e_cup\""
);
bad_action!(
    bad_action_predecessor_guard,
    r#"{"execution": {"agent": "R", "time_point": "e_mug", "predecessors": [{"time_point": "e_coffee", "guard": "mug &"}]}}"#,
    "act.json: execution.predecessors[0].guard",
    "expected a constraint"
);
bad_action!(
    bad_action_intent_does_not_parse,
    r#"{"intent": {"agent": "R", "constraint": "drink=tea"}}"#,
    "act.json: intent.constraint",
    "'tea' is not a value of drink"
);
bad_action!(
    bad_action_bad_reply,
    r#"{"answer": {"agent": "H", "formula": "in(C1)", "reply": "maybe"}}"#,
    "act.json: answer.reply",
    "unknown variant `maybe`"
);
bad_action!(
    bad_action_postcondition_not_a_literal,
    r#"{"action_model": {"events": [{"name": "e", "postcondition": ["sat(C1)"]}]}}"#,
    "act.json: action_model.events[0].postcondition[0]",
    "in(c) or !in(c)"
);
bad_action!(
    bad_action_several_events_need_an_order,
    r#"{"action_model": {"events": [{"name": "a"}, {"name": "b"}]}}"#,
    "act.json: action_model.plausibility",
    "needs a plausibility order"
);
bad_action!(
    bad_action_unknown_event,
    r#"{"action_model": {"events": [{"name": "a"}, {"name": "b"}], "plausibility": {"R": [[["a"]], [["c"]]], "H": [[["a", "b"]]]}}}"#,
    "act.json: action_model.plausibility.R[1][0][0]",
    "unknown event \"c\""
);
bad_action!(
    bad_action_duplicate_event,
    r#"{"action_model": {"events": [{"name": "a"}, {"name": "a"}]}}"#,
    "act.json: action_model.events[1].name",
    "already events[0]"
);
bad_action!(
    bad_action_unknown_designated_event,
    r#"{"action_model": {"events": [{"name": "a"}], "designated": ["b"]}}"#,
    "act.json: action_model.designated[0]",
    "unknown event \"b\""
);
bad_action!(bad_action_empty_sequence, "[]", "act.json", "lists no action");
bad_action!(
    bad_action_not_applicable,
    r#"[{"noop": {"agent": "H"}}, {"explanation": {"agent": "H", "formula": "in(C1)"}}]"#,
    "act.json: [1].explanation",
    "action not applicable: H explains in(C1)"
);
