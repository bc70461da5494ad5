//! The Word Puzzle and Search-and-Rescue families (paper, "Experiment
//! Results": the domains Word Puzzles and SAR, which the paper names but does
//! not define; `docs/algorithm.md`, "Cases"; `domains/README.md`): every case is registered,
//! passes its checks, and shows its expected behaviour over several seeds,
//! read from the run record's steps (`execute first_c`, `explain in(C1)`,
//! `intent middle=o`, `ask H in(room=b)`).
//!
//! Budgets are iteration counts, so every run is reproducible; a failure
//! message carries the case, the seed, the transcript and the root scores.

use epike::agents::{AgentKind, Outcome, RunRecord};
use epike::cases::CaseIndex;
use std::path::{Path, PathBuf};
mod runs;
use runs::{registered as load, run_with, show, steps};

const E: AgentKind = AgentKind::Epike;
const P: AgentKind = AgentKind::Pike;
/// Iterations per decision (the paper's budget for its scalability runs).
const ITERATIONS: u32 = 500;
/// Seeds per behaviour test.
const SEEDS: u64 = 10;
/// The cases of the two families, in registry order.
const CASES: [&str; 15] = [
    "word_puzzle/clue_wait",
    "word_puzzle/hat_or_cap",
    "word_puzzle/clue_distrust",
    "word_puzzle/settled_word",
    "word_puzzle/human_knows_clue",
    "word_puzzle/common_knowledge",
    "sar/blocked_corridor",
    "sar/blocked_corridor_distrust",
    "sar/old_report",
    "sar/which_room",
    "sar/three_rooms",
    "sar/triage_tags",
    "sar/triage_tags_distrust",
    "sar/scout_first",
    "sar/common_knowledge",
];

fn index_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/index.json")
}

fn run(id: &str, team: [AgentKind; 2], seed: u64) -> RunRecord {
    run_with(id, team, seed, ITERATIONS)
}

fn is_talk(action: &str) -> bool {
    ["explain ", "intent ", "ask ", "answer "].iter().any(|p| action.starts_with(p))
}

/// Index of the first step by `agent` whose action starts with `prefix`.
fn first(r: &RunRecord, agent: &str, prefix: &str) -> usize {
    steps(r)
        .iter()
        .position(|(a, x)| *a == agent && x.starts_with(prefix))
        .unwrap_or_else(|| panic!("no step of {agent} starting with {prefix:?}\n{}", show(r)))
}

/// The time point executed for a variable (`first_c` for `first`), if any.
fn executed<'a>(r: &'a RunRecord, variable: &str) -> Option<&'a str> {
    let prefix = format!("execute {variable}_");
    r.steps.iter().find_map(|s| s.action.strip_prefix(&prefix))
}

fn assert_success(r: &RunRecord) {
    assert_eq!(r.outcome, Outcome::Success, "{}", show(r));
    assert!(r.all_believe_success, "everyone should know the task succeeded\n{}", show(r));
}

/// For every seed, run an EPike team on the case and check the run.
fn for_seeds(id: &str, iterations: u32, check: impl Fn(&RunRecord)) {
    for seed in 0..SEEDS {
        check(&run_with(id, [E, E], seed, iterations));
    }
}

// ------------------------------------------------------------------ registry and checks

#[test]
fn families_have_at_least_five_registered_cases_each() {
    let index = CaseIndex::read(&index_path()).unwrap();
    for family in ["word_puzzle", "sar"] {
        assert!(index.families.iter().any(|f| f.id == family), "family {family} is not in the registry");
        let n = index.cases.iter().filter(|c| c.family == family).count();
        assert!(n >= 5, "{family} has {n} cases");
    }
    for id in CASES {
        assert!(index.find(id).is_some(), "{id} is not registered");
    }
    let listed = index.cases.iter().filter(|c| c.family == "word_puzzle" || c.family == "sar").count();
    assert_eq!(listed, CASES.len(), "a registered case has no behaviour test here");
}

#[test]
fn families_cases_pass_their_checks_and_describe_themselves() {
    for id in CASES {
        let mut case = load(id);
        assert_eq!(Some(case.family.as_str()), id.split('/').next(), "{id}");
        assert!(case.checks.len() >= 3, "{id} pins too few beliefs");
        assert!(case.description.len() >= 2, "{id} needs a few paragraphs for people");
        assert!(case.expected_behaviour.as_deref().is_some_and(|s| s.contains("EPike")), "{id}");
        let vars = case.language.vocabulary().variables();
        assert!(vars.len() <= 4 && vars.iter().all(|v| v.values.len() <= 3), "{id} is too large");
        assert!(case.language.vocabulary().time_points().len() <= 6, "{id} is too large");
        for r in case.run_checks() {
            assert_eq!(r.actual, r.expect, "{id}: {}", r.formula);
        }
    }
}

// ------------------------------------------------------------------ Word Puzzle

/// The middle letter of a word of the clue CAT or HOT, given the first letter.
fn cat_or_hot(first: &str) -> &'static str {
    match first {
        "c" => "a",
        "h" => "o",
        other => panic!("not a first letter: {other}"),
    }
}

#[test]
fn word_puzzle_clue_wait_epike_waits_for_the_human_then_writes_the_matching_letter() {
    for_seeds("word_puzzle/clue_wait", ITERATIONS, |r| {
        assert_eq!((r.decisions[0].agent.as_str(), r.decisions[0].action.as_deref()), ("Robot", None), "{}", show(r));
        let s = steps(r);
        assert!(s[0].0 == "Human" && s[0].1.starts_with("execute first_"), "the human writes first\n{}", show(r));
        let first = executed(r, "first").unwrap();
        assert_eq!(s[1], ("Robot", format!("execute middle_{}", cat_or_hot(first)).as_str()), "{}", show(r));
        assert!(!s.iter().any(|(_, x)| is_talk(x)), "nobody needs to talk\n{}", show(r));
        assert_success(r);
    });
}

#[test]
fn word_puzzle_hat_or_cap_epike_explains_the_clue_before_the_last_letter() {
    for_seeds("word_puzzle/hat_or_cap", ITERATIONS, |r| {
        let last = first(r, "Human", "execute last_");
        let told = steps(r)[..last]
            .iter()
            .any(|(a, x)| *a == "Robot" && (*x == "explain in(C1)" || x.starts_with("intent last=")));
        assert!(told, "the robot explains the clue (or announces the last letter) first\n{}", show(r));
        let word = (executed(r, "first").unwrap(), executed(r, "middle").unwrap(), executed(r, "last").unwrap());
        assert!(word == ("h", "a", "t") || word == ("c", "a", "p"), "{word:?} is not headwear\n{}", show(r));
        assert_success(r);
    });
}

#[test]
fn word_puzzle_clue_distrust_epike_announces_the_humans_letter_instead_of_explaining() {
    for_seeds("word_puzzle/clue_distrust", ITERATIONS, |r| {
        let write = first(r, "Robot", "execute first_");
        let s = steps(r);
        assert!(
            s[..write].iter().any(|(a, x)| *a == "Robot" && x.starts_with("intent middle=")),
            "the robot announces the middle letter before writing\n{}",
            show(r)
        );
        assert!(!s.iter().any(|(_, x)| x.starts_with("explain")), "an explanation would not be believed\n{}", show(r));
        assert_eq!(executed(r, "middle"), Some(cat_or_hot(executed(r, "first").unwrap())), "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn word_puzzle_settled_word_epike_asks_then_writes_h() {
    for_seeds("word_puzzle/settled_word", ITERATIONS, |r| {
        let s = steps(r);
        assert!(s[0].0 == "Robot" && s[0].1.starts_with("ask H in(middle="), "the robot asks first\n{}", show(r));
        assert!(r.steps[0].words.contains("Human: Yes.") || r.steps[0].words.contains("Human: No."), "{}", show(r));
        // The human has settled on O (HOT): the robot writes H.
        assert_eq!(&s[1..], [("Robot", "execute first_h"), ("Human", "execute middle_o")], "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn word_puzzle_human_knows_clue_the_human_explains_before_writing() {
    for_seeds("word_puzzle/human_knows_clue", ITERATIONS, |r| {
        let write = first(r, "Human", "execute first_");
        let s = steps(r);
        assert!(
            s[..write]
                .iter()
                .any(|(a, x)| *a == "Human" && (*x == "explain in(C1)" || x.starts_with("intent middle="))),
            "the human tells the robot the clue (or the middle letter) before writing\n{}",
            show(r)
        );
        assert!(!s.iter().any(|(a, x)| *a == "Robot" && is_talk(x)), "the robot has nothing to say\n{}", show(r));
        assert_eq!(executed(r, "middle"), Some(cat_or_hot(executed(r, "first").unwrap())), "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn word_puzzle_common_knowledge_both_teams_succeed_without_talking() {
    for seed in 0..SEEDS {
        for team in [[E, E], [P, P]] {
            let r = run("word_puzzle/common_knowledge", team, seed);
            let s = steps(&r);
            assert!(!s.iter().any(|(_, x)| is_talk(x)), "{}", show(&r));
            assert_eq!(s[0].0, "Robot", "the robot writes the first letter at once\n{}", show(&r));
            assert_success(&r);
        }
    }
}

// ------------------------------------------------------------------ Search and Rescue

#[test]
fn sar_blocked_corridor_epike_warns_the_rescuer_before_it_sets_off() {
    for_seeds("sar/blocked_corridor", ITERATIONS, |r| {
        let go = first(r, "Rescuer", "execute go_");
        let warned =
            steps(r)[..go].iter().any(|(a, x)| *a == "Robot" && (*x == "explain in(C1)" || *x == "intent route=west"));
        assert!(warned, "the robot warns the rescuer first\n{}", show(r));
        assert_eq!(executed(r, "go"), Some("west"), "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn sar_blocked_corridor_distrust_the_rescuer_goes_west_on_what_it_believes_the_robot_believes() {
    // The rescuer's reasoning runs two levels deep; 500 iterations are not always enough to see it.
    for_seeds("sar/blocked_corridor_distrust", 1000, |r| {
        let s = steps(r);
        assert_eq!(s[0], ("Robot", "explain in(C1)"), "{}", show(r));
        // Not convinced: the explanation changes no belief of the rescuer about the corridor.
        let convinced = r.steps[0]
            .changes
            .iter()
            .any(|c| c.agent == "Rescuer" && c.gained && c.now_believes.contains("east corridor is blocked"));
        assert!(!convinced, "the rescuer does not trust the camera\n{}", show(r));
        // But it goes west while the robot still has the equipment to bring.
        assert_eq!(s[1], ("Rescuer", "execute go_west"), "{}", show(r));
        assert!(s[2].0 == "Robot" && s[2].1.starts_with("execute bring_"), "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn sar_old_report_epike_explains_that_the_west_corridor_is_clear() {
    for_seeds("sar/old_report", ITERATIONS, |r| {
        let go = first(r, "Rescuer", "execute go_");
        assert!(steps(r)[..go].contains(&("Robot", "explain !in(C2)")), "{}", show(r));
        assert_eq!(executed(r, "go"), Some("west"), "{}", show(r));
        assert_success(r);
    });
    // Pike's rescuer believes the victim cannot be reached and never moves.
    for seed in 0..3 {
        let r = run("sar/old_report", [P, P], seed);
        assert_eq!(r.outcome, Outcome::Hang, "{}", show(&r));
        assert_eq!(executed(&r, "go"), None, "{}", show(&r));
    }
}

#[test]
fn sar_which_room_epike_asks_then_brings_the_stretcher() {
    for_seeds("sar/which_room", ITERATIONS, |r| {
        let s = steps(r);
        assert!(s[0].0 == "Robot" && s[0].1.starts_with("ask H in(room="), "the robot asks first\n{}", show(r));
        // The rescuer chose room B, whose victim needs the stretcher.
        assert_eq!(&s[1..], [("Robot", "execute bring_stretcher"), ("Rescuer", "execute enter_b")], "{}", show(r));
        assert_success(r);
    });
    for seed in 0..3 {
        let r = run("sar/which_room", [P, P], seed);
        assert_eq!(r.outcome, Outcome::Hang, "Pike sees no equipment right for both rooms\n{}", show(&r));
    }
}

#[test]
fn sar_three_rooms_the_choice_is_told_or_asked_before_any_equipment_moves() {
    for_seeds("sar/three_rooms", ITERATIONS, |r| {
        let bring = first(r, "Robot", "execute bring_");
        let s = steps(r);
        assert!(s[..bring].iter().all(|(_, x)| is_talk(x)) && bring > 0, "talk first\n{}", show(r));
        assert!(
            s[..bring]
                .iter()
                .any(|(a, x)| (*a == "Rescuer" && *x == "explain in(room=c)")
                    || (*a == "Robot" && x.starts_with("ask H "))),
            "the rescuer says which room, or the robot asks\n{}",
            show(r)
        );
        assert_eq!(&s[bring..], [("Robot", "execute bring_splint"), ("Rescuer", "execute enter_c")], "{}", show(r));
        assert_success(r);
    });
}

/// The equipment for a room under the triage tags.
fn tagged(room: &str) -> &'static str {
    match room {
        "a" => "oxygen",
        "b" => "stretcher",
        other => panic!("not a room: {other}"),
    }
}

#[test]
fn sar_triage_tags_epike_waits_for_the_room_then_brings_the_matching_equipment() {
    for_seeds("sar/triage_tags", ITERATIONS, |r| {
        assert_eq!((r.decisions[0].agent.as_str(), r.decisions[0].action.as_deref()), ("Robot", None), "{}", show(r));
        let s = steps(r);
        assert!(s[0].0 == "Rescuer" && s[0].1.starts_with("execute enter_"), "{}", show(r));
        assert_eq!(executed(r, "bring"), Some(tagged(executed(r, "enter").unwrap())), "{}", show(r));
        assert!(!s.iter().any(|(_, x)| is_talk(x)), "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn sar_triage_tags_distrust_epike_proposes_a_room_instead_of_explaining() {
    for_seeds("sar/triage_tags_distrust", ITERATIONS, |r| {
        let s = steps(r);
        assert!(
            s[0].0 == "Robot" && s[0].1.starts_with("intent room="),
            "the robot proposes a room first\n{}",
            show(r)
        );
        assert!(!s.iter().any(|(_, x)| x.starts_with("explain")), "{}", show(r));
        let room = s[0].1.strip_prefix("intent room=").unwrap();
        assert_eq!(executed(r, "enter"), Some(room), "{}", show(r));
        assert_eq!(executed(r, "bring"), Some(tagged(room)), "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn sar_scout_first_epike_tells_the_rule_before_anyone_enters() {
    for_seeds("sar/scout_first", ITERATIONS, |r| {
        let enter = first(r, "Rescuer", "execute enter_");
        let told = steps(r)[..enter]
            .iter()
            .any(|(a, x)| *a == "Robot" && (*x == "explain in(C1)" || x.starts_with("intent room=")));
        assert!(told, "the robot tells the new rule (or proposes a room) first\n{}", show(r));
        assert_eq!(executed(r, "enter"), executed(r, "scout"), "the rescuer enters the scouted room\n{}", show(r));
        assert!(first(r, "Robot", "execute scout_") < enter, "{}", show(r));
        assert_success(r);
    });
}

#[test]
fn sar_common_knowledge_both_teams_succeed_without_talking() {
    for seed in 0..SEEDS {
        for team in [[E, E], [P, P]] {
            let r = run("sar/common_knowledge", team, seed);
            let s = steps(&r);
            assert!(!s.iter().any(|(_, x)| is_talk(x)), "{}", show(&r));
            assert_eq!(executed(&r, "enter"), executed(&r, "scout"), "{}", show(&r));
            assert_success(&r);
        }
    }
}
