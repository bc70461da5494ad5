//! Tests of the wasm-bindgen API in `epike::wasm`, as the page's worker calls it.
//!
//! The tests of the bindings are compiled only for wasm32; run them with
//! `cargo test --target wasm32-unknown-unknown` (the runner in
//! `.cargo/config.toml`, `wasm-bindgen-test-runner`, runs them headless in
//! Node). There is no `wasm_bindgen_test_configure!(run_in_browser)`, so
//! Node is used. The values are read back with serde, as plain JSON — the
//! shape the page sees.
//!
//! Natively, [`native::the_pages_loop_gives_the_clis_records`] checks that
//! the loop the page drives (a `RunSession`, one step at a time or to the
//! end) gives, for every registry case, both teams and a few seeds, the same
//! record as `run_team` and byte for byte the JSON `epike run --json` prints;
//! `tests/browser/determinism.test.mjs` checks the wasm build against the
//! command line in the same way.

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use epike::agents::{run_team, AgentKind, KeptTrees, RunOptions, RunSession};
    use epike::cases::{load_case, CaseIndex};
    use std::path::PathBuf;
    use std::process::Command;

    /// Iterations per decision of the reference runs.
    pub const ITERATIONS: u32 = 300;
    /// Seeds of the reference runs.
    pub const SEEDS: [u64; 2] = [0, 1];

    #[test]
    fn the_pages_loop_gives_the_clis_records() {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let index_path = root.join("domains/index.json");
        let index = CaseIndex::read(&index_path).unwrap();
        let mut compared = 0;
        for (n, entry) in index.cases.iter().enumerate() {
            let path = CaseIndex::path_of(&index_path, entry);
            let text = std::fs::read_to_string(&path).unwrap();
            let load = || load_case(&text, &entry.file, &entry.id).unwrap();
            let agents = load().language.agents().len();
            for kind in [AgentKind::Epike, AgentKind::Pike] {
                let team = vec![kind; agents];
                for seed in SEEDS {
                    let options = RunOptions { iterations: ITERATIONS, seed, ..RunOptions::default() };
                    let expected = run_team(load(), &team, options).unwrap();
                    let json = serde_json::to_string_pretty(&expected).unwrap() + "\n";
                    // The page's way: one step at a time, every tree kept; the same record but for the switch.
                    let page = RunOptions { keep_tree: KeptTrees::All, ..options };
                    let mut stepwise = RunSession::new(load(), &team, page).unwrap();
                    while !stepwise.sim().is_done() {
                        stepwise.advance(&mut |_| false).unwrap();
                    }
                    assert!(!stepwise.trees().is_empty() || stepwise.sim().trees_let_go(), "{}: trees kept", entry.id);
                    let mut record = stepwise.into_record();
                    assert_eq!(
                        serde_json::to_string_pretty(&record).unwrap() + "\n",
                        json,
                        "{} {kind:?} seed {seed}",
                        entry.id
                    );
                    record.options.keep_tree = KeptTrees::None;
                    assert_eq!(record, expected, "{} {kind:?} seed {seed}: stepwise", entry.id);
                    let mut to_end = RunSession::new(load(), &team, page).unwrap();
                    to_end.advance_to_end(&mut |_| false).unwrap();
                    assert_eq!(serde_json::to_string_pretty(&to_end.into_record()).unwrap() + "\n", json);
                    // The command line, for every third case (it is the same loop; this checks the printing).
                    if n % 3 == 0 {
                        let team_arg = vec![kind.wire_name(); agents].join(",");
                        let out = Command::new(env!("CARGO_BIN_EXE_epike"))
                            .current_dir(&root)
                            .args(["run", &entry.id, "--team", &team_arg, "--seed", &seed.to_string()])
                            .args(["--iterations", &ITERATIONS.to_string(), "--json"])
                            .output()
                            .unwrap();
                        assert_eq!(String::from_utf8_lossy(&out.stdout), json, "{} {team_arg} seed {seed}", entry.id);
                    }
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 4 * index.cases.len());
    }

    /// What the page's bindings keep and send, natively: an [`OpenRun`] from
    /// a case's text replies with its data, steps, rewinds and opens states;
    /// its record is `run_team`'s and a state opens as a model of its own.
    #[test]
    fn an_open_run_gives_the_pages_replies_from_the_core() {
        use epike::agents::{file_and_id, OpenRun, Reply, RunRequest, StateSpec};
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("domains/breakfast/case1.json")).unwrap();
        let (file, id) = file_and_id(Some("case1.json".into()), Some("breakfast/case1".into()), "case.json");
        let request: RunRequest = serde_json::from_value(
            serde_json::json!({"team": ["epike", "epike"], "iterations": ITERATIONS, "seed": "1"}),
        )
        .unwrap();
        let mut run = OpenRun::open(text.clone(), file.clone(), &id, &request, &[], &mut |_| false).unwrap();
        let first = serde_json::to_value(run.data()).unwrap();
        assert_eq!((first["status"].as_str(), first["steps"].as_u64()), (Some("ready"), Some(0)));
        assert_eq!((first["seed"].as_str(), first["case"]["id"].as_str()), (Some("1"), Some("breakfast/case1")));
        run.advance(true, &mut |_| false).unwrap();
        let last = serde_json::to_value(run.data()).unwrap();
        assert_eq!(last["done"], true);
        let steps = last["steps"].as_u64().unwrap() as usize;
        assert_eq!(last["change"]["steps"].as_array().map(Vec::len), Some(steps), "the change since the first reply");
        assert!(!last["trees"].as_array().unwrap().is_empty(), "the page's run keeps trees");
        let options = RunOptions { iterations: ITERATIONS, seed: 1, ..RunOptions::default() };
        let expected = run_team(load_case(&text, &file, &id).unwrap(), &[AgentKind::Epike; 2], options).unwrap();
        assert_eq!(run.record_json(), serde_json::to_string_pretty(&expected).unwrap());
        let spec = StateSpec { of: "truth".into(), step: Some(1), ..StateSpec::default() };
        let (mut model, data) = run.state(&spec).unwrap();
        let data = serde_json::to_value(Reply::of(&Ok::<_, epike::agents::ErrorData>(data))).unwrap();
        assert_eq!(
            (data["ok"].as_bool(), data["of"].as_str(), data["step"].as_u64()),
            (Some(true), Some("truth"), Some(1))
        );
        assert!(data["view"]["true_world"].is_number(), "the truth marks its true world");
        assert!(model.view(vec!["R".into()]).is_ok());
        // An agent's state shares the truth's worlds here: it names the true
        // world, unless asked without it (a person playing without seeing the truth).
        for (without_truth, named) in [(false, true), (true, false)] {
            let spec = StateSpec {
                of: "agent".into(),
                agent: Some("H".into()),
                step: Some(0),
                without_truth,
                ..StateSpec::default()
            };
            let (mut model, data) = run.state(&spec).unwrap();
            let data = serde_json::to_value(Reply::of(&Ok::<_, epike::agents::ErrorData>(data))).unwrap();
            assert_eq!(data["view"]["true_world"].is_number(), named, "without_truth {without_truth}");
            let dot = data["view"]["picture_dot"].as_str().unwrap().to_string();
            assert_eq!(dot.contains("the true world"), named, "without_truth {without_truth}: {dot}");
            assert_eq!(model.view(vec!["H".into()]).unwrap().true_world.is_some(), named, "later views too");
        }
        let truth_without = StateSpec { of: "truth".into(), without_truth: true, ..StateSpec::default() };
        assert_eq!(run.state(&truth_without).err().map(|e| e.location), Some("without_truth".to_string()));
        let bad = StateSpec { of: "dream".into(), ..StateSpec::default() };
        assert_eq!(run.state(&bad).err().map(|e| e.location), Some("of".to_string()));
        run.truncate(1, &mut |_| false).unwrap();
        let back = serde_json::to_value(run.data()).unwrap();
        assert_eq!((back["steps"].as_u64(), back["change"]["steps_from"].as_u64()), (Some(1), Some(1)));
        assert_eq!(run.session().sim().record().steps[..], expected.steps[..1]);
        let wrong = RunRequest { team: vec!["epike".into()], ..request };
        assert_eq!(
            OpenRun::open(text, file, &id, &wrong, &[], &mut |_| false).err().map(|e| e.location),
            Some("team".into())
        );
    }
}

#[cfg(target_arch = "wasm32")]
mod wasm_tests {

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
        for ((text, file), formulas) in
            [(CASE1, "case1"), (CASE2, "case2"), (FIGURE1, "figure1")].into_iter().zip(formulas)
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

    // ------------------------------------------------------------------ runs --

    const RUN_CASE1: &str = include_str!("../domains/breakfast/case1.json");
    const RUN_CASE1_FIRST: &str = include_str!("../domains/breakfast/case1_container_first.json");

    /// A JSON value as the page sends it (plain objects, not `Map`s).
    fn jsv(v: &Value) -> JsValue {
        use serde::Serialize;
        v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).unwrap()
    }

    fn config(team: &[&str], seed: u64) -> JsValue {
        jsv(&json!({"team": team, "iterations": 300, "seed": seed.to_string(), "max_steps": 40}))
    }

    /// Open a run that must open; returns its data.
    fn open(text: &str, id: &str, team: &[&str], seed: u64, events: JsValue) -> Value {
        let r = js(wasm::open_run(
            text.to_string(),
            Some(format!("{id}.json")),
            Some(id.to_string()),
            config(team, seed),
            events,
            JsValue::UNDEFINED,
        ));
        assert_eq!(r["ok"], json!(true), "{id} should open: {r}");
        r
    }

    fn handle(r: &Value) -> u32 {
        r["handle"].as_u64().unwrap() as u32
    }

    /// The whole record of a run, as `epike run --json` prints it.
    fn record_json(h: u32) -> String {
        let text = wasm::run_record_json(h);
        assert!(!text.is_empty(), "run {h} is open");
        text
    }

    fn record(r: &Value) -> Value {
        serde_json::from_str(&record_json(handle(r))).unwrap()
    }

    /// What a page keeps of a run: the lists rebuilt from every reply's `change`.
    #[derive(Default)]
    struct Follower {
        lists: std::collections::BTreeMap<&'static str, Vec<Value>>,
        outcome: Value,
    }

    impl Follower {
        /// Take a run reply's change; the reply, for chaining.
        fn take(&mut self, r: Value) -> Value {
            assert_eq!(r["ok"], json!(true), "{r}");
            let c = &r["change"];
            for key in ["steps", "decisions", "transcript", "events"] {
                let from = c[format!("{key}_from")].as_u64().expect("a _from index") as usize;
                let list = self.lists.entry(key).or_default();
                assert!(from <= list.len(), "{key}: the change starts past what was sent");
                list.truncate(from);
                list.extend(c[key].as_array().expect("a list").iter().cloned());
            }
            self.outcome = c["outcome"].clone();
            r
        }

        /// The kept lists equal the run's whole record (numbers compared as
        /// numbers: JavaScript has no `0.0` apart from `0`).
        fn matches(&self, h: u32) {
            fn numbers(v: &Value) -> Value {
                match v {
                    Value::Number(n) => json!(n.as_f64()),
                    Value::Array(a) => Value::Array(a.iter().map(numbers).collect()),
                    Value::Object(o) => Value::Object(o.iter().map(|(k, x)| (k.clone(), numbers(x))).collect()),
                    other => other.clone(),
                }
            }
            let rec: Value = serde_json::from_str(&record_json(h)).unwrap();
            for key in ["steps", "decisions", "transcript"] {
                let copy = numbers(&json!(self.lists[key]));
                assert_eq!(copy, numbers(&rec[key]), "{key}: the page's copy differs from the record");
            }
            assert_eq!(self.outcome, rec["outcome"]);
        }

        fn events(&self) -> Value {
            json!(self.lists["events"])
        }
    }

    fn to_end(h: u32) -> Value {
        let r = js(wasm::run_advance(h, true, JsValue::UNDEFINED));
        assert_eq!(r["ok"], json!(true), "{r}");
        r
    }

    #[wasm_bindgen_test]
    fn a_run_of_epike_on_case1_succeeds_and_its_record_is_the_clis() {
        let r = open(RUN_CASE1, "breakfast/case1", &["epike", "epike"], 0, JsValue::UNDEFINED);
        assert_eq!(r["status"], json!("ready"));
        assert_eq!(r["case"]["name"].as_str().unwrap().starts_with("Breakfast, Case 1"), true);
        assert_eq!(r["case"]["agents"][0]["label"], json!("Robot"));
        assert!(r["case"]["checks"].as_array().unwrap().iter().all(|c| c["expect"] == c["actual"]));
        let h = handle(&r);
        let end = to_end(h);
        assert_eq!(end["status"], json!("done"));
        assert_eq!(end["done"], json!(true));
        let rec = record(&end);
        assert_eq!(rec["outcome"], json!("success"), "{rec}");
        assert_eq!(rec["case"], json!("breakfast/case1"));
        assert_eq!(end["change"]["outcome_label"], json!("Success"));
        // The open reply and this one carry the whole run between them.
        let mut page = Follower::default();
        page.take(r.clone());
        page.take(end.clone());
        page.matches(h);
        assert!(rec["transcript"].as_array().unwrap().len() > 1);
        // Nothing new: an empty change.
        let again = js(wasm::run_data_of(h));
        assert_eq!(again["change"]["steps"], json!([]));
        assert_eq!(again["change"]["steps_from"], end["steps"]);
        // One position per step and one at the start; every decision is at one position.
        let positions = end["positions"].as_array().unwrap();
        assert_eq!(positions.len(), end["steps"].as_u64().unwrap() as usize + 1);
        let listed: usize = positions.iter().map(|p| p.as_array().unwrap().len()).sum();
        assert_eq!(listed, rec["decisions"].as_array().unwrap().len());
        // Every decision that searched has its tree.
        let searched: Vec<u64> = rec["decisions"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d["iterations"].as_u64().unwrap() > 0)
            .map(|d| d["index"].as_u64().unwrap())
            .collect();
        assert_eq!(end["trees"], json!(searched));
        assert!(wasm::close_run(h));
    }

    #[wasm_bindgen_test]
    fn step_by_step_replayed_and_truncated_runs_are_the_same_run() {
        let whole =
            open(RUN_CASE1_FIRST, "breakfast/case1_container_first", &["epike", "epike"], 3, JsValue::UNDEFINED);
        let whole_end = to_end(handle(&whole));
        let expected = record_json(handle(&whole));
        assert!(whole_end["steps"].as_u64().unwrap() >= 2, "{expected}");

        // One step at a time, with pictures and formulas asked for in between: the same record.
        let r = open(RUN_CASE1_FIRST, "breakfast/case1_container_first", &["epike", "epike"], 3, JsValue::UNDEFINED);
        let h = handle(&r);
        let mut page = Follower::default();
        let mut last = page.take(r);
        while last["done"] != json!(true) {
            last = page.take(js(wasm::run_advance(h, false, JsValue::UNDEFINED)));
            let s = js(wasm::run_state(h, jsv(&json!({"of": "truth"}))));
            assert_eq!(s["ok"], json!(true), "{s}");
            let m = s["handle"].as_u64().unwrap() as u32;
            assert_eq!(eval(m, "B[R] in(mug & coffee) | sat(glass & juice)", JsValue::UNDEFINED)["ok"], json!(true));
            wasm::drop_model(m);
        }
        assert_eq!(record_json(h), expected);
        page.matches(h);

        // Replayed from its events in a fresh run: the same record.
        let events = jsv(&page.events());
        let again = open(RUN_CASE1_FIRST, "breakfast/case1_container_first", &["epike", "epike"], 3, events);
        assert_eq!(record_json(handle(&again)), expected);
        assert_eq!(again["change"]["events"], page.events());

        // Back to step 1 for good, then on to the end: the same record again.
        let t = page.take(js(wasm::run_truncate(h, 1, JsValue::UNDEFINED)));
        assert_eq!(t["steps"], json!(1));
        assert_eq!(t["done"], json!(false));
        assert_eq!(t["change"]["steps_from"], json!(1), "the page keeps step 1 and drops the rest");
        assert_eq!(record(&t)["steps"].as_array().unwrap().len(), 1);
        page.matches(h);
        page.take(to_end(h));
        assert_eq!(record_json(h), expected);
        page.matches(h);
        for x in [&whole, &again] {
            wasm::close_run(handle(x));
        }
        wasm::close_run(h);
    }

    #[wasm_bindgen_test]
    fn the_explanation_of_c1_is_in_the_transcript_and_the_tree_has_the_papers_nodes() {
        let r = open(RUN_CASE1_FIRST, "breakfast/case1_container_first", &["epike", "epike"], 0, JsValue::UNDEFINED);
        let h = handle(&r);
        let end = to_end(h);
        let rec = record(&end);
        let transcript = rec["transcript"].as_array().unwrap().iter().map(|l| l.as_str().unwrap()).collect::<Vec<_>>();
        assert!(transcript.iter().any(|l| l.contains("Robot: The mug has to go with the coffee")), "{transcript:?}");
        assert_eq!(rec["outcome"], json!("success"));

        let d = end["positions"][0][0].as_u64().unwrap() as u32;
        let t = js(wasm::run_tree(h, d, 500, 1));
        assert_eq!(t["ok"], json!(true), "{t}");
        let nodes = t["nodes"].as_array().unwrap();
        assert_eq!(nodes[0]["kind"], json!("root_decision"));
        assert_eq!(nodes[0]["perspective"], json!(["R"]));
        assert_eq!(nodes[0]["chain_words"], json!("Robot thinks"));
        assert!(t["total_nodes"].as_u64().unwrap() as usize >= nodes.len());
        let kinds: std::collections::BTreeSet<&str> = nodes.iter().map(|n| n["kind"].as_str().unwrap()).collect();
        assert!(kinds.contains("split") && kinds.contains("predict") && kinds.contains("decision"), "{kinds:?}");
        // Children are listed most visited first.
        for n in nodes {
            let visits: Vec<u64> = n["children"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| nodes.iter().find(|m| m["id"] == *c).unwrap()["visits"].as_u64().unwrap())
                .collect();
            assert!(visits.windows(2).all(|w| w[0] >= w[1]), "{visits:?}");
        }
        // A node deeper down with a subjective edge from the human: the chain says so.
        let deep =
            nodes.iter().find(|n| n["chain"] == json!(["R", "H"])).expect("a node seen from a nested perspective");
        let spec = json!({"of": "node", "decision": d, "node": deep["id"]});
        let s = js(wasm::run_state(h, jsv(&spec)));
        assert_eq!(s["ok"], json!(true), "{s}");
        assert_eq!(s["chain"], json!(["R", "H"]));
        assert!(s["node"]["chain_words"].as_str().unwrap().starts_with("Robot thinks Human thinks"), "{s}");
        let m = s["handle"].as_u64().unwrap() as u32;
        assert!(s["view"]["picture_dot"].as_str().unwrap().contains("<TABLE"));
        wasm::drop_model(m);

        let dot = wasm::run_tree_dot(h, d, 50, 1);
        assert!(dot.starts_with("digraph search_tree") && dot.contains("shape=diamond"), "{dot}");
        assert_eq!(wasm::run_tree_dot(h, 999, 50, 1), "");
        let bad = js(wasm::run_tree(h, 999, 50, 1));
        assert_eq!(bad["error"]["location"], json!("decision"));
        wasm::close_run(h);
    }

    #[wasm_bindgen_test]
    fn the_truth_and_each_agents_state_in_the_cases_words() {
        let r = open(RUN_CASE1, "breakfast/case1", &["epike", "epike"], 0, JsValue::UNDEFINED);
        let h = handle(&r);
        let s = js(wasm::run_state(h, jsv(&json!({"of": "truth", "step": 0}))));
        assert_eq!(s["ok"], json!(true), "{s}");
        assert_eq!(s["view"]["true_world"], json!(0));
        assert_eq!(s["agents"][1]["label"], json!("Human"));
        let dot = s["view"]["picture_dot"].as_str().unwrap();
        assert!(dot.contains("the true world"), "{dot}");
        assert!(dot.contains("C1: The mug has to go with"), "{dot}");
        assert!(dot.contains("BGCOLOR=\"#fff0b3\""), "C1 differs between the worlds: {dot}");
        let m = s["handle"].as_u64().unwrap() as u32;
        assert_eq!(eval(m, "B[R] in(C1) & B[R] B[H] !in(C1)", JsValue::UNDEFINED)["holds"], json!(true));
        // Feasible subplans of the world with C1: mug with coffee and glass with juice.
        let p = js(wasm::world_subplans(m, 0));
        assert_eq!(p["ok"], json!(true), "{p}");
        assert_eq!(p["variables"], json!(["container", "drink"]));
        assert_eq!(p["plans"], json!([["the mug", "coffee"], ["the glass", "orange juice"]]));
        assert_eq!(p["count"], json!(2));
        assert_eq!(js(wasm::world_subplans(m, 1))["count"], json!(4));
        assert_eq!(js(wasm::world_subplans(m, 9))["error"]["location"], json!("world"));
        assert!(wasm::model_file(m).contains("\"worlds\""));
        wasm::drop_model(m);

        let a = js(wasm::run_state(h, jsv(&json!({"of": "agent", "agent": "H"}))));
        assert_eq!(a["ok"], json!(true), "{a}");
        assert_eq!(a["suggested_perspective"], json!(["H"]));
        wasm::drop_model(a["handle"].as_u64().unwrap() as u32);

        for (spec, at) in [
            (json!({"of": "agent", "agent": "X"}), "agent"),
            (json!({"of": "truth", "step": 7}), "step"),
            (json!({"of": "world"}), "of"),
            (json!({"of": "node", "decision": 0}), "node"),
        ] {
            let e = js(wasm::run_state(h, jsv(&spec)));
            assert_eq!(e["error"]["location"], json!(at), "{spec}: {e}");
        }
        wasm::close_run(h);
    }

    #[wasm_bindgen_test]
    fn a_person_plays_the_human_and_answers_questions() {
        let r = open(RUN_CASE1, "breakfast/case1", &["epike", "me"], 0, JsValue::UNDEFINED);
        let h = handle(&r);
        assert_eq!(r["team"], json!(["epike", "human"]));
        let turn = js(wasm::run_advance(h, true, JsValue::UNDEFINED));
        assert_eq!(turn["status"], json!("human_turn"), "{turn}");
        let people = turn["people"].as_array().unwrap();
        assert_eq!(people[0]["agent"], json!("H"));
        let options = people[0]["options"].as_array().unwrap();
        let coffee = options.iter().find(|o| o["action"] == json!("execute e_coffee")).expect("brew the coffee");
        assert_eq!(coffee["words"], json!("Human: Brew the coffee."));
        assert_eq!(coffee["kind"], json!("execution"));
        // Advancing is refused at a person's turn; an unknown action too.
        assert_eq!(js(wasm::run_advance(h, false, JsValue::UNDEFINED))["ok"], json!(false));
        let bad = js(wasm::run_act(h, "H".into(), Some("execute e_nothing".into())));
        assert_eq!(bad["error"]["location"], json!("action"));
        let acted = js(wasm::run_act(h, "H".into(), Some("execute e_coffee".into())));
        assert_eq!(acted["ok"], json!(true), "{acted}");
        assert_eq!(acted["steps"], json!(1));
        let end = to_end(h);
        let rec = record(&end);
        assert!(rec["transcript"].as_array().unwrap().iter().any(|l| l.as_str().unwrap().contains("Pick up the mug")));
        // The events replay the person's moves (the open reply carries them all).
        let mut page = Follower::default();
        for reply in [&r, &turn, &acted, &end] {
            page.take(reply.clone());
        }
        page.matches(h);
        let again = open(RUN_CASE1, "breakfast/case1", &["epike", "me"], 0, jsv(&page.events()));
        assert_eq!(record_json(handle(&again)), record_json(h));
        // Waiting ends the run.
        let w = open(RUN_CASE1, "breakfast/case1", &["epike", "me"], 0, JsValue::UNDEFINED);
        let wh = handle(&w);
        to_end(wh);
        let waited = js(wasm::run_act(wh, "H".into(), None));
        assert_eq!(waited["status"], json!("done"), "{waited}");
        assert_eq!(record(&waited)["outcome"], json!("hang"));
        assert_eq!(js(wasm::run_answer(wh, 0))["error"]["location"], json!("answer"));
        for x in [h, handle(&again), wh] {
            wasm::close_run(x);
        }
    }

    #[wasm_bindgen_test]
    fn bad_runs_and_broken_cases_are_errors_naming_the_field() {
        let broken = RUN_CASE1.replace("\"ego\": \"R\"", "\"ego\": \"Q\"");
        let r = js(wasm::case_info(broken.clone(), Some("mine.json".into()), None));
        assert_eq!(r["ok"], json!(false));
        assert_eq!(r["error"]["location"], json!("mine.json: ego"), "{r}");
        // The error's range in the text sent: the value "Q", on the ego's line.
        let line = broken.lines().position(|l| l.contains("\"ego\": \"Q\"")).unwrap() + 1;
        let col = broken.lines().nth(line - 1).unwrap().find("\"Q\"").unwrap() + 1;
        let e = &r["error"];
        assert_eq!((e["line"].as_u64(), e["column"].as_u64()), (Some(line as u64), Some(col as u64)), "{r}");
        assert_eq!(
            (e["end_line"].as_u64(), e["end_column"].as_u64()),
            (Some(line as u64), Some(col as u64 + 3)),
            "{r}"
        );
        // A case that loads: each check says where its entry is.
        let ok = js(wasm::case_info(RUN_CASE1.into(), Some("case1.json".into()), None));
        let checks = ok["checks"].as_array().unwrap();
        assert!(!checks.is_empty());
        for c in checks {
            let (l, end) = (c["line"].as_u64().unwrap() as usize, c["end_line"].as_u64().unwrap() as usize);
            let entry: Vec<&str> = RUN_CASE1.lines().skip(l - 1).take(end - l + 1).collect();
            assert!(entry.join("\n").contains(&serde_json::to_string(&c["formula"]).unwrap()), "{c}");
        }
        let o = js(wasm::open_run(
            broken,
            Some("mine.json".into()),
            None,
            config(&["epike", "epike"], 0),
            JsValue::UNDEFINED,
            JsValue::UNDEFINED,
        ));
        assert_eq!(o["error"]["location"], json!("mine.json: ego"), "{o}");
        for (cfg, at) in [
            (json!({"team": ["epike"]}), "team"),
            (json!({"team": ["epike", "nobody"]}), "team[1]"),
            (json!({"team": ["epike", "pike"], "seed": "x"}), "seed"),
            (json!({"team": ["epike", "pike"], "iterations": 0}), "iterations"),
            (json!({"team": ["epike", "pike"], "max_steps": 100000}), "max_steps"),
        ] {
            let e = js(wasm::open_run(RUN_CASE1.into(), None, None, jsv(&cfg), JsValue::UNDEFINED, JsValue::UNDEFINED));
            assert_eq!(e["ok"], json!(false), "{cfg}");
            assert_eq!(e["error"]["location"], json!(at), "{cfg}: {e}");
        }
        // Events that do not fit the run are refused.
        let events = jsv(&json!([{"event": "answer", "answer": 0, "steps": 1}]));
        let e = js(wasm::open_run(
            RUN_CASE1.into(),
            None,
            None,
            config(&["epike", "epike"], 0),
            events,
            JsValue::UNDEFINED,
        ));
        assert_eq!(e["ok"], json!(false));
        let big = jsv(&json!({"team": ["epike", "pike"], "seed": "18446744073709551615"}));
        let ok = js(wasm::open_run(RUN_CASE1.into(), None, None, big, JsValue::UNDEFINED, JsValue::UNDEFINED));
        assert_eq!(ok["seed"], json!("18446744073709551615"), "{ok}");
        wasm::close_run(handle(&ok));
        assert_eq!(js(wasm::run_data_of(424_242))["error"]["location"], json!("handle"));
        let idx = js(wasm::case_index(include_str!("../domains/index.json").into(), None));
        assert_eq!(idx["ok"], json!(true));
        assert!(idx["cases"].as_array().unwrap().iter().any(|c| c["id"] == json!("breakfast/case1")));
    }

    #[wasm_bindgen_test]
    fn decide_makes_the_egos_first_decision_the_same_every_time() {
        let once = |seed: u64| {
            let cfg = jsv(&json!({"iterations": 300, "seed": seed.to_string()}));
            let d = js(wasm::decide(RUN_CASE1.into(), Some("case1.json".into()), Some("breakfast/case1".into()), cfg));
            assert_eq!(d["ok"], json!(true), "{d}");
            d
        };
        let d = once(0);
        assert_eq!(d["agent"], json!("Robot"));
        assert_eq!(d["subroutine"], json!("SearchAction"), "{d}");
        assert_eq!((d["iterations"].clone(), d["stop"].clone()), (json!(300), json!("iterations")), "{d}");
        let root = d["root"].as_array().unwrap();
        assert!(root.len() >= 2, "{d}");
        let visits: u64 = root.iter().map(|r| r["visits"].as_u64().unwrap()).sum();
        assert!(visits > 0 && visits <= 300, "{d}");
        // The choice is one of the best scored root actions (waiting is `noop`).
        let best = root.iter().map(|r| r["score"].as_f64().unwrap()).fold(f64::NEG_INFINITY, f64::max);
        let chosen = d["action"].as_str().unwrap_or("noop");
        assert!(root.iter().any(|r| r["action"] == json!(chosen) && r["score"].as_f64() == Some(best)), "{d}");
        assert!(d["tree_nodes"].as_u64().unwrap() > root.len() as u64, "{d}");
        assert!(d["queries"].as_u64().unwrap() >= d["cache_hits"].as_u64().unwrap(), "{d}");
        assert!(d["ms"].as_f64().is_some_and(|ms| ms >= 0.0), "Node has performance.now(): {d}");
        // The same seed gives the same decision (all but the time it took).
        let strip = |mut v: Value| {
            v.as_object_mut().unwrap().remove("ms");
            v
        };
        assert_eq!(strip(once(0)), strip(d.clone()));
        // Bad configs and cases are errors naming the field.
        for (cfg, at) in [
            (json!({"iterations": 0}), "iterations"),
            (json!({"seed": "x"}), "seed"),
            (json!({"iterations": "many"}), "config"),
        ] {
            let e = js(wasm::decide(RUN_CASE1.into(), None, None, jsv(&cfg)));
            assert_eq!(e["ok"], json!(false), "{cfg}");
            assert_eq!(e["error"]["location"], json!(at), "{cfg}: {e}");
        }
        let broken = RUN_CASE1.replace("\"ego\": \"R\"", "\"ego\": \"Q\"");
        let e = js(wasm::decide(broken, Some("mine.json".into()), None, JsValue::UNDEFINED));
        assert_eq!(e["error"]["location"], json!("mine.json: ego"), "{e}");
    }

    #[wasm_bindgen_test]
    fn limits_and_labels_come_from_the_core() {
        let l = js(wasm::limits());
        assert_eq!(l["ok"], json!(true));
        assert_eq!(l["run"]["defaults"]["iterations"], json!(1000));
        assert_eq!(l["run"]["max_steps"][1], json!(1000));
        assert_eq!(l["random"]["knowers"][0], json!("random"));
        assert_eq!(l["labels"]["outcome"]["hang"], json!("Nobody acts: unfinished"));
        assert_eq!(l["labels"]["goal"]["SearchAction"], json!("looking for the best next action"));
        assert_eq!(l["labels"]["act_kind"]["explanation"], json!("Tell"));
        let p = js(wasm::random_task_of_id("random/v8-d3-o14-c8-diff3-kego-s18446744073709551615".into()));
        assert_eq!(p["ok"], json!(true), "{p}");
        assert_eq!((p["variables"].clone(), p["knower"].clone()), (json!(8), json!("ego")));
        assert_eq!(p["seed"], json!("18446744073709551615"));
        let bad = js(wasm::random_task_of_id("random/v99-d3-o14-c8-diff3-s0".into()));
        assert_eq!(bad["ok"], json!(false));
        assert!(bad["error"]["message"].as_str().unwrap().contains("v99"), "{bad}");
    }

    #[wasm_bindgen_test]
    fn random_tasks_are_generated_the_same_every_time_and_run() {
        let limits = js(wasm::random_limits());
        assert_eq!(limits["ok"], json!(true));
        let params = json!({"variables": 3, "domain": 2, "orderings": 2, "constraints": 2, "diff": 1, "seed": "5"});
        let a = js(wasm::generate_case(jsv(&params)));
        assert_eq!(a["ok"], json!(true), "{a}");
        assert_eq!(a["id"], json!("random/v3-d2-o2-c2-diff1-s5"));
        let b = js(wasm::generate_case(jsv(&params)));
        assert_eq!(a["text"], b["text"], "same parameters, same case");
        let ego = json!({"variables": 3, "domain": 2, "orderings": 2, "constraints": 2, "diff": 1, "seed": "5", "knower": "ego"});
        let e = js(wasm::generate_case(jsv(&ego)));
        assert_eq!(e["id"], json!("random/v3-d2-o2-c2-diff1-kego-s5"), "{e}");
        let bad = json!({"variables": 3, "domain": 2, "orderings": 2, "constraints": 2, "diff": 1, "knower": "both"});
        let e = js(wasm::generate_case(jsv(&bad)));
        assert_eq!(e["ok"], json!(false));
        assert!(e["error"]["location"].as_str().unwrap_or("").contains("knower"), "{e}");
        let id = a["id"].as_str().unwrap();
        let r = open(a["text"].as_str().unwrap(), id, &["epike", "epike"], 0, JsValue::UNDEFINED);
        let end = to_end(handle(&r));
        assert_eq!(end["done"], json!(true));
        wasm::close_run(handle(&r));
        let bad = js(wasm::generate_case(jsv(
            &json!({"variables": 99, "domain": 2, "orderings": 0, "constraints": 0, "diff": 0}),
        )));
        assert_eq!(bad["error"]["location"], json!("variables"), "{bad}");
    }
}
