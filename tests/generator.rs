//! The random sequential task generator (paper, "Experiment Results";
//! `docs/generator.md`): deterministic text, the requested counts, a
//! feasible subplan at the true world, common knowledge at Diff = 0, and
//! cases that load, pass their checks and run.

use epike::agents::{run_team, AgentKind, Outcome, RunOptions};
use epike::cases::{
    load_case, Case, Knower, RandomTask, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, MAX_RANDOM_DOMAIN,
    MAX_RANDOM_VARIABLES,
};
use epike::error::ErrorKind;
use epike::logic::parse_formula;
use epike::plan::feasible_subplans;

fn task(variables: u32, domain: u32, orderings: u32, constraints: u32, diff: u32, seed: u64) -> RandomTask {
    RandomTask { variables, domain, orderings, constraints, diff, seed, knower: Knower::Random }
}

/// A spread of parameter settings, including the extremes of each range.
fn grid() -> Vec<RandomTask> {
    let mut out = Vec::new();
    for (v, d) in [(2, 2), (3, 2), (3, 3), (4, 2), (5, 3), (6, 2), (8, 4)] {
        let max_o = (v - 1) * d * d;
        for (o, c, diff) in [(0, 0, 0), (v - 1, 2, 0), (max_o / 2, 3, 1), (max_o, 3, 2), (max_o / 3, 3, 3)] {
            for seed in 0..3 {
                out.push(task(v, d, o, c, diff, seed));
            }
        }
    }
    out
}

fn holds(case: &mut Case, formula: &str) -> bool {
    let f = parse_formula(formula, &mut case.language).unwrap_or_else(|e| panic!("{formula}: {e}"));
    case.initial.satisfies(&case.language, &mut case.reasoner, &f)
}

#[test]
fn generator_same_seed_gives_identical_text() {
    for t in grid() {
        let a = t.generate().unwrap_or_else(|e| panic!("{t:?}: {}", e.report()));
        let b = t.generate().unwrap();
        assert_eq!(a, b, "{t:?}");
    }
}

#[test]
fn generator_different_seeds_give_different_tasks() {
    let texts: std::collections::BTreeSet<String> =
        (0..10).map(|seed| task(4, 2, 6, 3, 2, seed).generate().unwrap()).collect();
    assert!(texts.len() >= 8, "only {} distinct tasks from 10 seeds", texts.len());
}

#[test]
fn generator_case_has_the_requested_counts() {
    for t in grid() {
        let mut case = t.load().unwrap_or_else(|e| panic!("{t:?}: {}", e.report()));
        let voc = case.language.vocabulary().clone();
        assert_eq!(voc.variables().len() as u32, t.variables, "{t:?}");
        assert!(voc.variables().iter().all(|v| v.values.len() as u32 == t.domain), "{t:?}");
        assert_eq!(voc.time_points().len() as u32, t.variables * t.domain, "{t:?}");
        assert_eq!(case.library.orderings().len() as u32, t.orderings, "{t:?}");
        for k in 1..=t.constraints {
            assert!(case.language.constraint_by_name(&format!("C{k}")).is_some(), "{t:?}: no C{k}");
        }
        assert!(case.language.constraint_by_name(&format!("C{}", t.constraints + 1)).is_none(), "{t:?}");
        // A constraint the agents differ on is one that R and H do not both believe (or both disbelieve).
        let differ = (1..=t.constraints)
            .filter(|k| !holds(&mut case, &format!("B[R] in(C{k}) <-> B[H] in(C{k})")))
            .count() as u32;
        assert_eq!(differ, t.diff, "{t:?}");
        assert_eq!(case.family, "random");
        assert_eq!(case.id, t.id());
        assert!(case.name.contains(&format!("seed {}", t.seed)), "{}", case.name);
        assert!(case.description[0].contains(&format!("Diff={}", t.diff)), "{}", case.description[0]);
    }
}

#[test]
fn generator_steps_alternate_and_orderings_join_consecutive_steps() {
    let t = task(5, 3, 20, 2, 1, 4);
    let case = t.load().unwrap();
    let voc = case.language.vocabulary();
    for (e, tp) in voc.time_points().iter().enumerate() {
        let step = tp.guard[0].0.index() as u32;
        let owner = case.library.owner(epike::logic::TimePointId::new(e as u32));
        assert_eq!(owner.index() as u32, step % 2, "{}", tp.name);
    }
    for o in case.library.orderings() {
        let before = voc.time_point(o.before).guard[0].0.index() as u32;
        let after = voc.time_point(o.after).guard[0].0.index() as u32;
        assert_eq!(after, before + 1);
    }
}

#[test]
fn generator_true_world_has_a_feasible_subplan_and_no_world_is_inconsistent() {
    for t in grid() {
        let mut case = t.load().unwrap();
        let truth = case.initial.designated()[0];
        let kb = case.initial.model().kb(truth);
        match feasible_subplans(&case.language, &mut case.reasoner, kb) {
            Ok(plans) => assert!(!plans.is_empty(), "{t:?}: no feasible subplan at the true world"),
            // More subplans than the enumeration lists: certainly not none.
            Err(e) => assert!(matches!(e.kind, ErrorKind::Limit(_)), "{t:?}: {}", e.report()),
        }
        for &kb in case.initial.model().kbs() {
            assert!(case.reasoner.consistent(&case.language, kb), "{t:?}: an inconsistent world");
        }
    }
}

#[test]
fn generator_checks_pass() {
    for t in grid() {
        let mut case = t.load().unwrap();
        assert!(case.checks.len() as u32 >= 2 + t.constraints);
        for r in case.run_checks() {
            assert_eq!(r.actual, r.expect, "{t:?}: {}", r.formula);
        }
    }
}

#[test]
fn generator_diff_zero_is_common_knowledge() {
    for seed in 0..10 {
        let t = task(4, 3, 9, 5, 0, seed);
        let mut case = t.load().unwrap();
        assert_eq!(case.initial.model().len(), 1, "{t:?}: one world, known to all");
        for k in 1..=t.constraints {
            let f = format!("B[R] in(C{k}) & B[H] in(C{k}) & B[R] B[H] in(C{k}) & B[H] B[R] in(C{k})");
            assert!(holds(&mut case, &f), "{t:?}: {f}");
            assert!(holds(&mut case, &format!("B[R] in(C{k}) <-> B[H] in(C{k})")));
        }
    }
}

#[test]
fn generator_private_constraints_differ_one_way_or_the_other() {
    let mut seen = [false; 2];
    for seed in 0..20 {
        let t = task(3, 2, 2, 3, 3, seed);
        let mut case = t.load().unwrap();
        for k in 1..=3 {
            let true_here = holds(&mut case, &format!("in(C{k})"));
            seen[usize::from(true_here)] = true;
            let knower_right =
                holds(&mut case, &format!("(B[R] in(C{k}) & B[H] !in(C{k})) | (B[H] in(C{k}) & B[R] !in(C{k}))"));
            assert!(knower_right, "{t:?}: C{k}");
        }
    }
    assert!(seen[0] && seen[1], "both constraints that hold and constraints that do not are drawn");
}

#[test]
fn generator_output_round_trips_through_load_case() {
    for t in [task(3, 2, 4, 3, 1, 11), task(6, 3, 12, 6, 3, 5)] {
        let text = t.generate().unwrap();
        let mut a = load_case(&text, "random.json", "a").unwrap();
        let mut b = t.load().unwrap();
        assert_eq!(a.name, b.name);
        assert_eq!(a.description, b.description);
        assert_eq!(a.initial.model().len(), b.initial.model().len());
        assert_eq!(a.run_checks(), b.run_checks());
        // The text parses as JSON with the fields of a case file, in order.
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["family"], "random");
        assert_eq!(v["constraints"].as_object().unwrap().len() as u32, t.constraints);
        assert_eq!(v["orderings"].as_array().unwrap().len() as u32, t.orderings);
    }
}

#[test]
fn generator_rejects_parameters_out_of_range() {
    let ok = task(3, 2, 4, 3, 1, 0);
    let cases = [
        (RandomTask { variables: 1, ..ok }, "variables"),
        (RandomTask { variables: MAX_RANDOM_VARIABLES + 1, ..ok }, "variables"),
        (RandomTask { domain: 1, ..ok }, "domain"),
        (RandomTask { domain: MAX_RANDOM_DOMAIN + 1, ..ok }, "domain"),
        (RandomTask { orderings: 2 * 2 * 2 + 1, ..ok }, "orderings"),
        (RandomTask { constraints: 99, ..ok }, "constraints"),
        (RandomTask { diff: 4, ..ok }, "diff"),
        (RandomTask { constraints: 8, diff: MAX_RANDOM_DIFF + 1, ..ok }, "diff"),
    ];
    for (t, field) in cases {
        let e = t.generate().expect_err(field);
        assert_eq!(e.location, field, "{t:?}: {}", e.report());
        assert!(matches!(e.kind, ErrorKind::Invalid(_)), "{t:?}");
        assert!(e.to_string().contains("between"), "{}", e);
    }
}

#[test]
fn generator_reports_when_the_constraints_cannot_all_be_drawn() {
    // Two steps of two options have four subplans; each constraint rules out one, and one must remain.
    let e = task(2, 2, 0, 4, 0, 0).generate().expect_err("four constraints cannot fit");
    assert_eq!(e.location, "constraints");
    assert!(e.to_string().contains("fewer constraints"), "{e}");
    assert!(task(2, 2, 0, 3, 0, 0).generate().is_ok());
}

#[test]
fn generator_cases_run_for_both_teams() {
    for (t, seed) in [(task(3, 2, 4, 2, 0, 1), 0), (task(3, 2, 4, 3, 2, 2), 1)] {
        for team in [[AgentKind::Epike, AgentKind::Epike], [AgentKind::Pike, AgentKind::Pike]] {
            let r =
                run_team(t.load().unwrap(), &team, RunOptions { iterations: 200, seed, ..Default::default() }).unwrap();
            assert!(!r.transcript.is_empty());
            if t.diff == 0 {
                assert_eq!(r.outcome, Outcome::Success, "{t:?} {team:?}: common knowledge should succeed");
            }
        }
    }
}

#[test]
fn generator_example_of_the_docs_is_stable() {
    // docs/generator.md, "Example": the draws of seed 7 must not change between versions or platforms.
    let text = task(3, 2, 4, 3, 2, 7).generate().unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let constraints: Vec<&str> =
        ["C1", "C2", "C3"].iter().map(|c| v["constraints"][c]["constraint"].as_str().unwrap()).collect();
    assert_eq!(constraints, ["x1=b -> x2=b", "!(x1=b & x3=b)", "x1=a -> x3=a"]);
    assert_eq!(v["orderings"][0]["guard"], "x1=a & x2=b");
    assert_eq!(v["beliefs"][0]["private"]["knowers"][0], "H");
    assert_eq!(v["beliefs"][1]["shared"]["constraint"], "C2");
    assert_eq!(v["beliefs"][2]["private"]["knowers"][0], "R");
}

#[test]
fn generator_id_round_trips_through_from_id() {
    let mut tasks = grid();
    tasks.push(task(MAX_RANDOM_VARIABLES, MAX_RANDOM_DOMAIN, 464, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, u64::MAX));
    tasks.push(task(8, 3, 14, 8, 3, 0));
    for t in tasks {
        let id = t.id();
        assert_eq!(RandomTask::from_id(&id), Ok(t), "{id}");
        assert_eq!(RandomTask::from_id(&id).unwrap().id(), id);
    }
    assert_eq!(RandomTask::from_id("random/v8-d3-o14-c8-diff3-s0").unwrap(), task(8, 3, 14, 8, 3, 0));
}

#[test]
fn generator_from_id_names_the_bad_part_and_the_range() {
    let cases = [
        ("random/v99-d3-o14-c8-diff3-s0", ["\"v99\"", "variables", "between 2 and 30"]),
        ("random/v1-d3-o14-c8-diff3-s0", ["\"v1\"", "variables", "between 2 and 30"]),
        ("random/v8-d5-o14-c8-diff3-s0", ["\"d5\"", "domain", "between 2 and 4"]),
        ("random/v8-d3-o64-c8-diff3-s0", ["\"o64\"", "orderings", "between 0 and 63"]),
        ("random/v8-d3-o14-c33-diff3-s0", ["\"c33\"", "constraints", "between 0 and 32"]),
        ("random/v8-d3-o14-c2-diff3-s0", ["\"diff3\"", "diff", "between 0 and 2"]),
        ("random/v8-d3-o14-c8-diff7-s0", ["\"diff7\"", "diff", "between 0 and 6"]),
        ("random/v08-d3-o14-c8-diff3-s0", ["\"v08\"", "variables", "whole number"]),
        ("random/v8-d3-o14-c8-diff3-s+1", ["\"s+1\"", "seed", "whole number"]),
        ("random/v8-d3-o14-c8-diff3-s18446744073709551616", ["\"s18446744073709551616\"", "seed", "whole number"]),
        ("random/v8-d3-o-c8-diff3-s0", ["\"o\"", "orderings", "whole number"]),
        ("random/v8-d3-o14-c8-d3-s0", ["part 5", "\"d3\"", "diff"]),
        ("random/v8-d3-o14-c8-diff3", ["6 parts", "not 5", "random/v{V}"]),
        ("random/v8-d3-o14-c8-diff3-s0-x", ["6 parts", "not 7", "random/v{V}"]),
        ("breakfast/case1", ["starts with \"random/\"", "random/v{V}", "-s{seed}"]),
    ];
    for (id, words) in cases {
        let e = RandomTask::from_id(id).expect_err(id);
        assert_eq!(e.location, id);
        assert!(matches!(e.kind, ErrorKind::Invalid(_)), "{id}: {e}");
        for w in words {
            assert!(e.to_string().contains(w), "{id}: {w:?} not in {e}");
        }
    }
}

/// Tasks at the raised limits (V up to 30, C up to 32), as in docs/generator.md, "What each costs".
fn large() -> Vec<RandomTask> {
    vec![
        task(16, 3, 30, 16, 3, 0),
        task(20, 3, 40, 20, 3, 1),
        task(30, 4, 100, 32, 5, 0),
        task(MAX_RANDOM_VARIABLES, MAX_RANDOM_DOMAIN, 29 * 16, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, 2),
    ]
}

#[test]
fn generator_at_the_new_limits_is_deterministic_loads_and_passes_its_checks() {
    assert_eq!((MAX_RANDOM_VARIABLES, MAX_RANDOM_DOMAIN, MAX_RANDOM_CONSTRAINTS), (30, 4, 32));
    for t in large() {
        let text = t.generate().unwrap_or_else(|e| panic!("{t:?}: {}", e.report()));
        assert_eq!(text, t.generate().unwrap(), "{t:?}");
        let mut case = t.load().unwrap_or_else(|e| panic!("{t:?}: {}", e.report()));
        assert_eq!(
            case.initial.model().len(),
            1 << t.diff,
            "{t:?}: one world per combination of the private constraints"
        );
        assert_eq!(case.language.vocabulary().time_points().len() as u32, t.variables * t.domain);
        assert_eq!(case.library.orderings().len() as u32, t.orderings);
        assert_eq!(case.library.nogood_count(), 0, "{t:?}: orderings join consecutive steps only");
        for &kb in case.initial.model().kbs() {
            assert!(case.reasoner.consistent(&case.language, kb), "{t:?}: an inconsistent world");
        }
        let results = case.run_checks();
        assert_eq!(results.len() as u32, 2 + t.constraints);
        for r in results {
            assert_eq!(r.actual, r.expect, "{t:?}: {}", r.formula);
        }
    }
}

#[test]
fn generator_at_the_new_limits_different_seeds_differ() {
    let texts: std::collections::BTreeSet<String> =
        (0..4).map(|seed| task(30, 4, 100, 32, 5, seed).generate().unwrap()).collect();
    assert_eq!(texts.len(), 4);
}

#[test]
fn generator_knower_default_keeps_the_old_ids_and_text() {
    // An id without a knower part is the knower `random`, the first procedure.
    let t = RandomTask::from_id("random/v8-d3-o14-c8-diff3-s0").unwrap();
    assert_eq!(t.knower, Knower::Random);
    assert_eq!(t.id(), "random/v8-d3-o14-c8-diff3-s0");
    assert!(!t.name().contains("knower"));
    assert!(!t.generate().unwrap().contains("(knower "));
}

#[test]
fn generator_knower_ego_and_other_fix_who_knows_and_nothing_else() {
    for seed in 0..4 {
        let base = task(6, 3, 10, 6, 3, seed);
        let ego = RandomTask { knower: Knower::Ego, ..base };
        let other = RandomTask { knower: Knower::Other, ..base };
        assert_eq!(ego.id(), format!("random/v6-d3-o10-c6-diff3-kego-s{seed}"));
        assert_eq!(other.id(), format!("random/v6-d3-o10-c6-diff3-kother-s{seed}"));
        for t in [ego, other] {
            assert_eq!(RandomTask::from_id(&t.id()), Ok(t));
            let text = t.generate().unwrap();
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            let knower = if t.knower == Knower::Ego { "R" } else { "H" };
            let mut private = 0;
            for b in v["beliefs"].as_array().unwrap() {
                if let Some(p) = b.get("private") {
                    private += 1;
                    assert_eq!(p["knowers"], serde_json::json!([knower]), "{}", t.id());
                }
            }
            assert_eq!(private, 3);
            // The same constraints and orderings as the random reading of the seed.
            let r: serde_json::Value = serde_json::from_str(&base.generate().unwrap()).unwrap();
            assert_eq!(v["constraints"], r["constraints"]);
            assert_eq!(v["orderings"], r["orderings"]);
            let holds = |x: &serde_json::Value| -> Vec<bool> {
                x["beliefs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter_map(|b| b.get("private"))
                    .map(|p| p["holds"].as_bool().unwrap())
                    .collect()
            };
            assert_eq!(holds(&v), holds(&r));
            // Its checks (who believes what) hold.
            let mut case = t.load().unwrap();
            for r in case.run_checks() {
                assert_eq!(r.actual, r.expect, "{}: {}", t.id(), r.formula);
            }
        }
    }
}

#[test]
fn generator_knower_bad_parts_name_the_knower() {
    for (id, needle) in [
        ("random/v8-d3-o14-c8-diff3-krandom-s0", "knower random is the default"),
        ("random/v8-d3-o14-c8-diff3-kboth-s0", "kego or kother"),
        ("random/v8-d3-o14-c8-diff3-s0-kego", "7 with a knower"),
    ] {
        let e = RandomTask::from_id(id).expect_err(id);
        assert!(e.to_string().contains(needle), "{id}: {e}");
    }
}
