//! The case-file schema `domains/case.schema.json` against the loader
//! (`src/cases/case_file.rs`; format: `domains/README.md`).
//!
//! Every registered case file and every complete example of the README
//! matches the schema; and on thousands of small mutations of those
//! documents the schema and the loader agree: a document the loader accepts
//! matches the schema (the schema is not too strict), and a document serde
//! rejects — unknown field, missing field, wrong type, unknown variant — does
//! not (the schema is not too lax). Documents that deserialize but fail a
//! later check (an unknown name, an empty text) may go either way: a schema
//! cannot know the case's names. Finally every property the schema declares
//! is used by some document that loads, so every field was exercised.
//!
//! A JSON Schema crate would be a heavy dependency for this; [`Checker`]
//! implements the subset of draft 2020-12 the schema uses and refuses every
//! other keyword, so the schema cannot rely on a keyword nobody checks.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use epike::cases::{load_case, Case, CaseIndex};
use epike::error::ErrorKind;
use epike::logic::ConstraintKind;
use serde_json::{json, Value};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

// ---------------------------------------------------------------------------
// A checker for the subset of JSON Schema the case schema uses.

/// Keywords the checker understands; annotations first.
const KEYWORDS: &[&str] = &[
    "$schema",
    "$id",
    "title",
    "description",
    "$defs",
    "$ref",
    "type",
    "enum",
    "required",
    "properties",
    "additionalProperties",
    "items",
    "minItems",
    "maxItems",
    "minLength",
    "minProperties",
    "maxProperties",
    "oneOf",
    "anyOf",
];

struct Checker {
    schema: Value,
}

fn has_type(v: &Value, t: &str) -> bool {
    match t {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64(),
        other => panic!("unknown type {other:?} in the schema"),
    }
}

fn count(k: &str, v: &Value) -> Option<usize> {
    match (k, v) {
        ("minItems" | "maxItems", Value::Array(a)) => Some(a.len()),
        ("minLength", Value::String(s)) => Some(s.chars().count()),
        ("minProperties" | "maxProperties", Value::Object(o)) => Some(o.len()),
        _ => None,
    }
}

impl Checker {
    fn load() -> Self {
        let text = std::fs::read_to_string(root().join("domains/case.schema.json")).unwrap();
        Checker { schema: serde_json::from_str(&text).expect("the schema is JSON") }
    }

    /// The errors of document `v` (at JSON path `path`) against the schema
    /// `s` found at pointer `at`; `used` gets the pointers of the schema
    /// properties that `v` has.
    fn check(&self, s: &Value, at: &str, v: &Value, path: &str, used: &mut BTreeSet<String>) -> Vec<String> {
        let s = match s {
            Value::Bool(true) => return vec![],
            Value::Bool(false) => return vec![format!("{path}: not allowed")],
            Value::Object(s) => s,
            _ => panic!("{at}: a schema is an object or a boolean"),
        };
        let mut errors = Vec::new();
        for (k, arg) in s {
            match k.as_str() {
                "$schema" | "$id" | "title" | "description" | "$defs" => {}
                "$ref" => {
                    let r = arg.as_str().unwrap();
                    let target = r.strip_prefix('#').and_then(|p| self.schema.pointer(p));
                    let target = target.unwrap_or_else(|| panic!("{at}: unresolved reference {r}"));
                    errors.extend(self.check(target, r, v, path, used));
                }
                "type" => {
                    let types: Vec<&str> = match arg {
                        Value::String(t) => vec![t.as_str()],
                        Value::Array(ts) => ts.iter().map(|t| t.as_str().unwrap()).collect(),
                        _ => panic!("{at}: bad type"),
                    };
                    if !types.iter().any(|t| has_type(v, t)) {
                        errors.push(format!("{path}: expected {}, found {v}", types.join(" or ")));
                    }
                }
                "enum" => {
                    if !arg.as_array().unwrap().contains(v) {
                        errors.push(format!("{path}: {v} is not one of {arg}"));
                    }
                }
                "required" => {
                    if let Value::Object(o) = v {
                        for r in arg.as_array().unwrap() {
                            if !o.contains_key(r.as_str().unwrap()) {
                                errors.push(format!("{path}: missing {r}"));
                            }
                        }
                    }
                }
                "properties" => {
                    if let Value::Object(o) = v {
                        for (name, sub) in arg.as_object().unwrap() {
                            if let Some(x) = o.get(name) {
                                let here = format!("{at}/properties/{name}");
                                errors.extend(self.check(sub, &here, x, &format!("{path}.{name}"), used));
                                used.insert(here);
                            }
                        }
                    }
                }
                "additionalProperties" => {
                    if let Value::Object(o) = v {
                        let declared = s.get("properties").and_then(Value::as_object);
                        for (name, x) in o {
                            if !declared.is_some_and(|d| d.contains_key(name)) {
                                let here = format!("{at}/additionalProperties");
                                errors.extend(self.check(arg, &here, x, &format!("{path}.{name}"), used));
                            }
                        }
                    }
                }
                "items" => {
                    if let Value::Array(xs) = v {
                        for (i, x) in xs.iter().enumerate() {
                            errors.extend(self.check(arg, &format!("{at}/items"), x, &format!("{path}[{i}]"), used));
                        }
                    }
                }
                "minItems" | "maxItems" | "minLength" | "minProperties" | "maxProperties" => {
                    let bound = arg.as_u64().unwrap() as usize;
                    if let Some(n) = count(k, v) {
                        let ok = if k.starts_with("min") { n >= bound } else { n <= bound };
                        if !ok {
                            errors.push(format!("{path}: {k} {bound}, found {n}"));
                        }
                    }
                }
                "oneOf" | "anyOf" => {
                    let mut passing = Vec::new();
                    let mut why = Vec::new();
                    for (i, branch) in arg.as_array().unwrap().iter().enumerate() {
                        let mut u = BTreeSet::new();
                        let e = self.check(branch, &format!("{at}/{k}/{i}"), v, path, &mut u);
                        if e.is_empty() {
                            passing.push(u);
                        } else {
                            why.push(format!("[{i}] {}", e.join(", ")));
                        }
                    }
                    let ok = if k == "oneOf" { passing.len() == 1 } else { !passing.is_empty() };
                    if ok {
                        passing.into_iter().for_each(|u| used.extend(u));
                    } else {
                        errors.push(format!(
                            "{path}: {} branches of {at}/{k} match ({})",
                            passing.len(),
                            why.join("; ")
                        ));
                    }
                }
                other => panic!("{at}: keyword {other:?} is outside the checked subset"),
            }
        }
        errors
    }

    /// Errors of a whole document, and the schema properties it uses.
    fn validate(&self, doc: &Value) -> (Vec<String>, BTreeSet<String>) {
        let mut used = BTreeSet::new();
        let errors = self.check(&self.schema, "#", doc, "$", &mut used);
        (errors, used)
    }
}

/// Every subschema of `s` at pointer `at`: its keywords must be known; the
/// pointers of declared properties go to `declared`.
fn walk_schema(s: &Value, at: &str, declared: &mut BTreeSet<String>) {
    let Value::Object(o) = s else { return };
    for (k, arg) in o {
        assert!(KEYWORDS.contains(&k.as_str()), "{at}: keyword {k:?} is outside the checked subset");
        match k.as_str() {
            "$defs" | "properties" => {
                for (name, sub) in arg.as_object().unwrap() {
                    let here = format!("{at}/{k}/{name}");
                    if k == "properties" {
                        declared.insert(here.clone());
                    }
                    walk_schema(sub, &here, declared);
                }
            }
            "additionalProperties" | "items" => walk_schema(arg, &format!("{at}/{k}"), declared),
            "oneOf" | "anyOf" => {
                for (i, sub) in arg.as_array().unwrap().iter().enumerate() {
                    walk_schema(sub, &format!("{at}/{k}/{i}"), declared);
                }
            }
            _ => {}
        }
    }
}

// ---------------------------------------------------------------------------
// The documents: registered case files, the README's examples, and two
// documents that use every optional field.

/// Registered case files: (id, text).
fn case_files() -> Vec<(String, String)> {
    let index_path = root().join("domains/index.json");
    let index = CaseIndex::read(&index_path).unwrap();
    index
        .cases
        .iter()
        .map(|e| (e.id.clone(), std::fs::read_to_string(CaseIndex::path_of(&index_path, e)).unwrap()))
        .collect()
}

/// The ```json blocks of domains/README.md, as written and parsed; every one
/// must be JSON (a fragment such as `"history": [...]` is read as an object member).
fn readme_blocks() -> Vec<(String, Value)> {
    let text = std::fs::read_to_string(root().join("domains/README.md")).unwrap();
    let mut out = Vec::new();
    let mut block: Option<String> = None;
    for line in text.lines() {
        match (&mut block, line.trim()) {
            (None, "```json") => block = Some(String::new()),
            (Some(b), "```") => {
                let b = std::mem::take(b);
                let v = serde_json::from_str(&b).or_else(|_| serde_json::from_str(&format!("{{{b}}}")));
                out.push((
                    b.clone(),
                    v.unwrap_or_else(|e| panic!("a json block of domains/README.md is not JSON: {e}\n{b}")),
                ));
                block = None;
            }
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            (None, _) => {}
        }
    }
    out
}

/// The README's complete examples (blocks with a `name` and a `family`), as written.
fn readme_cases() -> Vec<(String, String)> {
    readme_blocks()
        .into_iter()
        .filter(|(_, v)| v.get("name").is_some() && v.get("family").is_some())
        .map(|(text, v)| (format!("README: {}", v["name"]), text))
        .collect()
}

/// Every optional field of the compact belief description and of the history.
const EVERY_BELIEF_FIELD: &str = r#"{
  "$schema": "../case.schema.json",
  "name": "Every optional field (beliefs)",
  "family": "breakfast",
  "description": ["A document that uses every field of the format."],
  "expected_behaviour": null,
  "agents": {"R": "Robot", "H": "Human"},
  "ego": "R",
  "variables": {
    "container": {"label": "container", "values": {"mug": "the mug", "glass": "the glass"}},
    "drink": {"label": null, "values": {"coffee": "coffee", "juice": "orange juice", "tea": "tea"}}
  },
  "time_points": {
    "e_mug": {"owner": "R", "guard": "container=mug", "label": "pick up the mug"},
    "e_glass": {"owner": "R", "guard": "container=glass", "label": "pick up the glass"},
    "e_coffee": {"owner": "H", "guard": "drink=coffee", "label": "brew the coffee"},
    "e_tea": {"owner": "H", "guard": "drink=tea", "label": "make the tea"},
    "e_juice": {"owner": "H", "guard": "drink=juice", "label": "take the orange juice"}
  },
  "orderings": [{"before": "e_mug", "after": "e_tea", "guard": "mug & tea"}],
  "constraints": {
    "C1": {"constraint": "(mug & (coffee | tea)) | (glass & juice)", "label": "Hot drinks go in the mug."},
    "C2": {"constraint": "!glass", "label": "The robot cannot reach the glass."}
  },
  "beliefs": [
    {"private": {"constraint": "C1", "holds": true, "knowers": ["R"], "others_believe": "absent",
                 "knowers_think_others_believe": "unsure", "distrusted_by": ["H"]}},
    {"shared": {"constraint": "C2", "holds": false}},
    {"choice": {"variable": "drink", "chosen": "coffee", "candidates": ["coffee", "tea"], "choosers": ["H"],
                "others_believe": "tea"}}
  ],
  "history": [
    {"explain": {"agent": "R", "formula": "in(C1)"}},
    {"intent": {"agent": "H", "constraint": "drink=coffee"}},
    {"execute": "e_mug"}
  ],
  "checks": [
    {"formula": "entailed(drink=coffee) & entailed(container=mug)", "expect": true, "why": "H announced coffee; R took the mug."},
    {"formula": "B[R] in(C1) & !in(C2)", "expect": true, "why": null}
  ]
}"#;

/// The explicit model with both forms of KB entry.
const EVERY_MODEL_FIELD: &str = r#"{
  "name": "Every optional field (model)",
  "family": "breakfast",
  "description": ["A document with an explicit model."],
  "beliefs": null,
  "agents": {"R": "Robot", "H": "Human"},
  "ego": "H",
  "variables": {"drink": {"values": {"coffee": "coffee", "juice": "orange juice"}}},
  "time_points": {"e_coffee": {"owner": "H", "guard": "drink=coffee", "label": "brew the coffee"}},
  "model": {
    "worlds": [
      {"name": "w1", "kb": [{"constraint": "drink=coffee", "kind": "intent"}]},
      {"name": "w2", "kb": ["drink=juice"]}
    ],
    "plausibility": {"R": [[["w1", "w2"]]], "H": [[["w1"]], [["w2"]]]},
    "truth": "w1"
  },
  "checks": [{"formula": "B[H] in(drink=coffee) & !B[R] in(drink=coffee)", "expect": true}]
}"#;

/// Every document that loads: (name, text); the two that use every field first.
fn corpus() -> Vec<(String, String)> {
    let mut docs = vec![
        ("every belief field".to_string(), EVERY_BELIEF_FIELD.to_string()),
        ("every model field".to_string(), EVERY_MODEL_FIELD.to_string()),
    ];
    docs.extend(readme_cases());
    docs.extend(case_files());
    docs
}

/// The documents the mutation test starts from: Case 1 and Case 3 (with a
/// history) as real files, and every further document of the corpus that
/// uses a schema property the ones before did not (so the test stays small
/// as cases are added, and still mutates every property).
fn mutation_corpus(c: &Checker) -> Vec<(String, String)> {
    let mut used = BTreeSet::new();
    let mut out = Vec::new();
    for (name, text) in corpus() {
        let (_, u) = c.validate(&serde_json::from_str(&text).unwrap());
        let always = name == "breakfast/case1" || name == "breakfast/case3";
        if always || !u.is_subset(&used) {
            used.extend(u);
            out.push((name, text));
        }
    }
    out
}

// ---------------------------------------------------------------------------
// The loader's verdict.

enum Verdict {
    Accepted,
    /// serde rejected the document's shape (its messages carry line and column).
    Malformed(String),
    /// The shape is right; a later check failed.
    Invalid(String),
}

impl Verdict {
    fn describe(&self) -> String {
        match self {
            Verdict::Accepted => "accepts it".to_string(),
            Verdict::Malformed(m) => format!("finds it malformed: {m}"),
            Verdict::Invalid(m) => format!("finds it invalid: {m}"),
        }
    }
}

fn loader(text: &str) -> Verdict {
    match load_case(text, "case.json", "case") {
        Ok(_) => Verdict::Accepted,
        Err(e) => match &e.kind {
            ErrorKind::Invalid(m) if m.contains(" at line ") => Verdict::Malformed(e.to_string()),
            _ => Verdict::Invalid(e.to_string()),
        },
    }
}

// ---------------------------------------------------------------------------
// Mutations.

fn pointers(v: &Value, at: &str, out: &mut Vec<String>) {
    out.push(at.to_string());
    match v {
        Value::Object(o) => {
            for (k, x) in o {
                pointers(x, &format!("{at}/{}", k.replace('~', "~0").replace('/', "~1")), out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                pointers(x, &format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

/// Small changes of a document: every node replaced by a value of each JSON
/// type, every object with an unknown member and without each member, every
/// array with a copy of its first element and without it.
fn mutations(doc: &Value) -> Vec<(String, Value)> {
    let fillers =
        [json!(null), json!(42), json!(true), json!("text"), json!(""), json!([]), json!({}), json!(["text"])];
    let mut all = Vec::new();
    pointers(doc, "", &mut all);
    let mut out = Vec::new();
    for p in &all {
        let node = doc.pointer(p).unwrap().clone();
        if !p.is_empty() {
            for f in &fillers {
                if *f != node {
                    let mut m = doc.clone();
                    *m.pointer_mut(p).unwrap() = f.clone();
                    out.push((format!("{p} = {f}"), m));
                }
            }
        }
        match &node {
            Value::Object(o) => {
                let mut m = doc.clone();
                m.pointer_mut(p).unwrap().as_object_mut().unwrap().insert("zz_unknown".into(), json!("text"));
                out.push((format!("{p} + zz_unknown"), m));
                for k in o.keys() {
                    let mut m = doc.clone();
                    m.pointer_mut(p).unwrap().as_object_mut().unwrap().remove(k);
                    out.push((format!("{p} - {k}"), m));
                }
            }
            Value::Array(a) if !a.is_empty() => {
                let mut m = doc.clone();
                m.pointer_mut(p).unwrap().as_array_mut().unwrap().push(a[0].clone());
                out.push((format!("{p} + copy of [0]"), m));
                let mut m = doc.clone();
                m.pointer_mut(p).unwrap().as_array_mut().unwrap().remove(0);
                out.push((format!("{p} - [0]"), m));
            }
            _ => {}
        }
    }
    out
}

// ---------------------------------------------------------------------------
// Tests.

#[test]
fn schema_is_draft_2020_12_within_the_checked_subset() {
    let c = Checker::load();
    assert_eq!(c.schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
    let mut declared = BTreeSet::new();
    walk_schema(&c.schema, "#", &mut declared);
    // The top level lists exactly the fields of the case document.
    let top: BTreeSet<&str> = c.schema["properties"].as_object().unwrap().keys().map(String::as_str).collect();
    let fields = [
        "$schema",
        "name",
        "family",
        "description",
        "expected_behaviour",
        "agents",
        "ego",
        "variables",
        "time_points",
        "orderings",
        "constraints",
        "beliefs",
        "model",
        "history",
        "checks",
    ];
    assert_eq!(top, fields.into_iter().collect::<BTreeSet<_>>());
    assert_eq!(c.schema["additionalProperties"], false);
}

#[test]
fn every_case_file_and_readme_example_matches_the_schema_and_loads() {
    let c = Checker::load();
    let mut failures = Vec::new();
    let mut docs = case_files();
    let examples = readme_cases();
    assert!(examples.len() >= 2, "domains/README.md should have complete examples");
    docs.extend(examples);
    for (name, text) in &docs {
        let doc: Value = serde_json::from_str(text).unwrap();
        let (errors, _) = c.validate(&doc);
        if !errors.is_empty() {
            failures.push(format!("{name}: {}", errors.join("; ")));
        }
        match load_case(text, name, "example") {
            Ok(mut case) => {
                for r in case.run_checks() {
                    if r.actual != r.expect {
                        failures.push(format!("{name}: check {} expected {} got {}", r.formula, r.expect, r.actual));
                    }
                }
            }
            Err(e) => failures.push(e.report()),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn readme_belief_snippets_match_the_schema() {
    // Single pieces and history entries shown on the page match their definitions.
    let c = Checker::load();
    let belief = c.schema["$defs"]["belief"].clone();
    let history = c.schema["$defs"]["historyEntry"].clone();
    let mut pieces = 0;
    for (_, block) in readme_blocks() {
        let mut used = BTreeSet::new();
        if ["shared", "private", "choice"].iter().any(|k| block.get(k).is_some()) {
            let errors = c.check(&belief, "#/$defs/belief", &block, "$", &mut used);
            assert!(errors.is_empty(), "{block}: {errors:?}");
            pieces += 1;
        }
        if let Some(Value::Array(entries)) = block.get("history") {
            for e in entries {
                let errors = c.check(&history, "#/$defs/historyEntry", e, "$", &mut used);
                assert!(errors.is_empty(), "{e}: {errors:?}");
                pieces += 1;
            }
        }
    }
    assert!(pieces >= 6, "the README shows each kind of piece and of history entry");
}

#[test]
fn schema_and_loader_agree_on_mutated_documents() {
    let c = Checker::load();
    let mut disagreements = Vec::new();
    let (mut accepted, mut malformed, mut invalid) = (0, 0, 0);
    let docs = mutation_corpus(&c);
    assert!(docs.len() >= 4 && docs.iter().any(|(n, _)| n == "breakfast/case3"));
    for (name, text) in docs {
        // Mutations go through serde_json::Value, which sorts object keys:
        // the order of agents and variables changes, their meaning does not.
        let doc: Value = serde_json::from_str(&text).unwrap();
        for (what, m) in mutations(&doc) {
            let (errors, _) = c.validate(&m);
            let verdict = loader(&serde_json::to_string(&m).unwrap());
            let bad = match &verdict {
                Verdict::Accepted => {
                    accepted += 1;
                    !errors.is_empty()
                }
                Verdict::Malformed(_) => {
                    malformed += 1;
                    errors.is_empty()
                }
                Verdict::Invalid(_) => {
                    invalid += 1;
                    false
                }
            };
            if bad {
                disagreements.push(format!("{name}: {what}: schema {errors:?}, the loader {}", verdict.describe()));
            }
        }
    }
    let n = disagreements.len();
    disagreements.truncate(20);
    assert!(n == 0, "{n} disagreements, e.g.\n{}", disagreements.join("\n"));
    // The mutations reach every verdict, often.
    assert!(accepted > 200 && malformed > 1000 && invalid > 200, "{accepted} {malformed} {invalid}");
}

#[test]
fn every_schema_property_is_used_by_a_document_that_loads() {
    let c = Checker::load();
    let mut declared = BTreeSet::new();
    walk_schema(&c.schema, "#", &mut declared);
    let mut used = BTreeSet::new();
    for (name, text) in corpus() {
        let verdict = loader(&text);
        assert!(matches!(verdict, Verdict::Accepted), "{name}: the loader {}", verdict.describe());
        let (errors, u) = c.validate(&serde_json::from_str(&text).unwrap());
        assert!(errors.is_empty(), "{name}: {errors:?}");
        used.extend(u);
    }
    let unused: Vec<&String> = declared.difference(&used).collect();
    assert!(unused.is_empty(), "properties no loading document uses: {unused:?}");
}

#[test]
fn schema_checker_can_fail() {
    // The checker itself rejects what it should (so the agreement above means something).
    let c = Checker::load();
    let (_, case1) = case_files().into_iter().find(|(id, _)| id == "breakfast/case1").unwrap();
    let mut doc: Value = serde_json::from_str(&case1).unwrap();
    assert!(c.validate(&doc).0.is_empty());
    doc["time_points"]["e_mug"]["lable"] = json!("pick up the mug");
    doc["beliefs"][0]["private"]["others_believe"] = json!("maybe");
    doc["model"] = json!({"worlds": [], "plausibility": {}, "truth": "w1"});
    let (errors, _) = c.validate(&doc);
    let text = errors.join("\n");
    assert!(text.contains("$.time_points.e_mug.lable: not allowed"), "{text}");
    assert!(text.contains("$.beliefs[0]: 0 branches of #/$defs/belief/oneOf match"), "{text}");
    assert!(text.contains("\"maybe\" is not one of"), "{text}");
    assert!(text.contains("$: 2 branches of #/oneOf match"), "{text}");
    assert!(text.contains("$.model.worlds: minItems 1, found 0"), "{text}");
}

/// The task constraints and intents of world `name`'s KB, by name or text.
fn task_kb(case: &Case, name: &str) -> BTreeSet<String> {
    let m = case.initial.model();
    let w = m.world(name).unwrap_or_else(|| panic!("no world {name}"));
    case.reasoner
        .constraints(m.kb(w))
        .iter()
        .filter(|&&c| matches!(case.language.constraint(c).kind, ConstraintKind::Task | ConstraintKind::Intent))
        .map(|&c| case.language.constraint(c).name.clone().unwrap_or_else(|| case.language.constraint_text(c)))
        .collect()
}

#[test]
fn readme_complete_example_expands_as_the_readme_says() {
    // "w1 {C1, drink=coffee}, w2 {C1, drink=juice} (the truth), w3 {drink=coffee},
    // w4 {drink=juice}. R's classes are {w1 = w2} and {w3 = w4}; H's are {w3 < w1} and {w4 < w2}."
    let (_, text) = readme_cases().into_iter().find(|(n, _)| n.contains("doubts C1")).unwrap();
    let case = load_case(&text, "example.json", "example").unwrap();
    let m = case.initial.model();
    assert_eq!(m.len(), 4);
    let set = |xs: &[&str]| xs.iter().map(|s| s.to_string()).collect::<BTreeSet<_>>();
    assert_eq!(task_kb(&case, "w1"), set(&["C1", "drink=coffee"]));
    assert_eq!(task_kb(&case, "w2"), set(&["C1", "drink=juice"]));
    assert_eq!(task_kb(&case, "w3"), set(&["drink=coffee"]));
    assert_eq!(task_kb(&case, "w4"), set(&["drink=juice"]));
    let [w1, w2, w3, w4] = ["w1", "w2", "w3", "w4"].map(|n| m.world(n).unwrap());
    assert_eq!(case.initial.designated(), [w2]);
    let (r, h) = (case.language.agent("R").unwrap().index(), case.language.agent("H").unwrap().index());
    let o = m.order();
    let classes = |a: usize| {
        let mut cs: Vec<Vec<usize>> = Vec::new();
        for w in [w1, w2, w3, w4] {
            let mut c: Vec<usize> = o.cc(a, w).collect();
            c.sort_unstable();
            if !cs.contains(&c) {
                cs.push(c);
            }
        }
        cs.sort();
        cs
    };
    let sorted = |mut v: Vec<Vec<usize>>| {
        v.iter_mut().for_each(|c| c.sort_unstable());
        v.sort();
        v
    };
    assert_eq!(classes(r), sorted(vec![vec![w1, w2], vec![w3, w4]]));
    assert_eq!(o.rank(r, w1), o.rank(r, w2));
    assert_eq!(classes(h), sorted(vec![vec![w1, w3], vec![w2, w4]]));
    assert!(o.rank(h, w3) < o.rank(h, w1) && o.rank(h, w4) < o.rank(h, w2));
}
