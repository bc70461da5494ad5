//! Every case in the registry loads and passes its checks: the examples are
//! the test corpus (`docs/algorithm.md`, "Cases").

use epike::cases::{load_case_file, CaseIndex};
use std::path::Path;

#[test]
fn every_registered_case_loads_and_passes_its_checks() {
    let index_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/index.json");
    let index = CaseIndex::read(&index_path).unwrap();
    assert!(index.cases.len() >= 8);
    let mut failures = Vec::new();
    for entry in &index.cases {
        let mut case = load_case_file(&CaseIndex::path_of(&index_path, entry))
            .unwrap_or_else(|e| panic!("{}: {}", entry.id, e.report()));
        assert_eq!(case.family, entry.family, "{}", entry.id);
        assert!(case.checks.len() >= 2, "{} pins too few beliefs", entry.id);
        for r in case.run_checks() {
            if r.actual != r.expect {
                failures.push(format!("{}: {} expected {} got {}", entry.id, r.formula, r.expect, r.actual));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_case_file_in_domains_is_registered() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains");
    let index = CaseIndex::read(&root.join("index.json")).unwrap();
    for family in &index.families {
        let dir = root.join(&family.id);
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for f in entries.flatten() {
            let name = f.file_name().to_string_lossy().to_string();
            if let Some(stem) = name.strip_suffix(".json") {
                let id = format!("{}/{stem}", family.id);
                assert!(index.find(&id).is_some(), "{id} is not in domains/index.json");
            }
        }
    }
}

#[test]
fn the_registry_groups_each_familys_cases_under_subheadings() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains");
    let index = CaseIndex::read(&root.join("index.json")).unwrap();
    let group_of = |id: &str| index.find(id).and_then(|c| c.group.clone());
    assert_eq!(group_of("breakfast/case1").as_deref(), Some("The paper's cases"));
    assert_eq!(group_of("breakfast/unseen_mug").as_deref(), Some("Unobserved actions (beyond the paper)"));
    for c in index.cases.iter().filter(|c| c.id.contains("/unseen_")) {
        assert_eq!(c.group.as_deref(), Some("Unobserved actions (beyond the paper)"), "{}", c.id);
    }
    // The group goes through to the page's case index; a case without one has none.
    let json = serde_json::to_value(&index).unwrap();
    assert_eq!(json["cases"][0]["group"], "The paper's cases");
    let text = r#"{"families": [{"id": "f", "name": "F", "description": "d"}],
                   "cases": [{"id": "f/a", "family": "f", "file": "f/a.json"}]}"#;
    let plain = CaseIndex::parse(text, "i.json").unwrap();
    assert_eq!(plain.cases[0].group, None);
    assert!(serde_json::to_value(&plain).unwrap()["cases"][0].get("group").is_none());
    // A family's cases of one group are listed together (the chooser keeps the registry's order).
    let split = r#"{"families": [{"id": "f", "name": "F", "description": "d"}, {"id": "g", "name": "G", "description": "d"}],
                    "cases": [{"id": "f/a", "family": "f", "file": "f/a.json", "group": "One"},
                              {"id": "g/x", "family": "g", "file": "g/x.json", "group": "Two"},
                              {"id": "f/b", "family": "f", "file": "f/b.json", "group": "One"},
                              {"id": "f/c", "family": "f", "file": "f/c.json"},
                              {"id": "f/d", "family": "f", "file": "f/d.json", "group": "One"}]}"#;
    let e = CaseIndex::parse(split, "i.json").unwrap_err();
    assert!(e.to_string().contains("cases[4].group") && e.to_string().contains("not listed together"), "{e}");
    let together = split.replace(r#", "group": "One"}]}"#, r#"}]}"#);
    assert!(CaseIndex::parse(&together, "i.json").is_ok(), "another family between a group's cases is fine");
    // A group is a short subheading.
    for bad in ["\"\"", "\" x\"", &format!("\"{}\"", "x".repeat(61))] {
        let text = text.replace(r#""file": "f/a.json""#, &format!(r#""file": "f/a.json", "group": {bad}"#));
        let e = CaseIndex::parse(&text, "i.json").unwrap_err();
        assert!(e.to_string().contains("cases[0].group"), "{bad}: {e}");
    }
}
