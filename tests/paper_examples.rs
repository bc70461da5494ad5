//! The paper's worked examples (Zhang & Williams, ICAPS 2023): Figure 1 of
//! "Background", the four statements about Case 1 in "Conditional Doxastic
//! Logic on Knowledge Bases", the encoding example of "Encoding in Knowledge
//! Base", and the actions of "Dynamic Model of Evolution" on Cases 1–3.

mod common;

use common::{breakfast, formula, kb_set, sat, state, Breakfast, COFFEE, GLASS, JUICE, MUG};
use epike::error::ErrorKind;
use epike::kb::{KbId, Reasoner};
use epike::logic::{ConstraintKind, Expr, Language, Vocabulary};
use epike::model::{State, Truth};
use epike::update::{actions, Predecessor};
use std::collections::BTreeSet;

/// The robot's explanation of the formula `text`.
fn explain(b: &mut Breakfast, text: &str) -> epike::error::Result<epike::update::ActionModel> {
    let f = formula(&mut b.lang, text);
    actions::explanation(&b.lang, b.r, f)
}

fn assert_holds(s: &State, lang: &mut Language, r: &mut Reasoner, text: &str, want: bool) {
    assert_eq!(sat(s, lang, r, text), want, "{text} should be {want}");
}

// ---------------------------------------------------------------------------
// Figure 1: (M, w1), w1 ⊨ p, w2 ⊨ ¬p; a tells the worlds apart; b finds w2
// strictly more plausible than w1. The atom p is the constraint P being in the KB.

fn figure1(b_equal: bool) -> (Language, Reasoner, State) {
    let mut voc = Vocabulary::new();
    let x = voc.add_variable("x", &["yes", "no"]).unwrap();
    let mut lang = Language::new(voc, &["a", "b"]).unwrap();
    let p = lang.add_named("P", &Expr::Assign(x, 0), Some("p holds"), ConstraintKind::Task).unwrap();
    let mut r = Reasoner::new(&lang);
    let kbs = vec![r.kb([p]), r.kb([])];
    let b_levels = if b_equal { vec![vec![vec![0, 1]]] } else { vec![vec![vec![1], vec![0]]] };
    let s = state(kbs, &[vec![vec![vec![0]], vec![vec![1]]], b_levels], vec![0]);
    (lang, r, s)
}

#[test]
fn figure1_a_believes_p_and_b_believes_not_p() {
    let (mut lang, mut r, s) = figure1(false);
    assert_holds(&s, &mut lang, &mut r, "in(P)", true);
    assert_holds(&s, &mut lang, &mut r, "B[a] in(P)", true);
    assert_holds(&s, &mut lang, &mut r, "B[b] !in(P)", true);
    assert_holds(&s, &mut lang, &mut r, "B[a] B[b] !in(P)", true);
    assert_holds(&s, &mut lang, &mut r, "B[b] in(P)", false);
    assert_holds(&s, &mut lang, &mut r, "B[a] !in(P)", false);
    // At w2 (b's most plausible world) a believes ¬p, so b believes a believes ¬p.
    assert_holds(&s, &mut lang, &mut r, "B[b] B[a] in(P)", false);
    assert_holds(&s, &mut lang, &mut r, "B[b] B[a] !in(P)", true);
    // Given p, b's most plausible p-world is w1.
    assert_holds(&s, &mut lang, &mut r, "B[b | in(P)] in(P)", true);
    assert_holds(&s, &mut lang, &mut r, "B[b | in(P)] B[a] in(P)", true);
}

#[test]
fn figure1_extension_of_b_believes_not_p_is_both_worlds() {
    // The paper: [B_b ¬p]_M = {w1, w2}.
    let (mut lang, mut r, s) = figure1(false);
    let f = formula(&mut lang, "B[b] !in(P)");
    let ext = Truth::new(s.model()).extension(&lang, &mut r, &f);
    assert!(ext.contains(0) && ext.contains(1));
    assert_eq!(ext.count(), 2);
    let f = formula(&mut lang, "B[a] in(P)");
    let ext = Truth::new(s.model()).extension(&lang, &mut r, &f);
    assert!(ext.contains(0) && !ext.contains(1));
}

#[test]
fn figure1_equally_plausible_worlds_leave_b_undecided() {
    // With a double-headed arrow b considers both worlds equally plausible.
    let (mut lang, mut r, s) = figure1(true);
    assert_holds(&s, &mut lang, &mut r, "B[b] in(P)", false);
    assert_holds(&s, &mut lang, &mut r, "B[b] !in(P)", false);
    assert_holds(&s, &mut lang, &mut r, "B[a] in(P)", true);
    assert_holds(&s, &mut lang, &mut r, "B[a] (!B[b] in(P) & !B[b] !in(P))", true);
}

// ---------------------------------------------------------------------------
// Case 1 (Figure "Plausibility model for nested beliefs on plans"): w1 has C1,
// w2 does not; R tells them apart; H finds w2 strictly more plausible; w1 is
// the true world. Both KBs hold the guard encoding `e → guard(e)`.

/// Levels of an agent who tells two worlds apart.
fn apart() -> Vec<Vec<Vec<usize>>> {
    vec![vec![vec![0]], vec![vec![1]]]
}

fn case1(b: &Breakfast, r: &mut Reasoner) -> State {
    let kbs = vec![b.kb_with(r, &[b.c1]), b.kb_with(r, &[])];
    state(kbs, &[apart(), vec![vec![vec![1], vec![0]]]], vec![0])
}

#[test]
fn case1_robot_believes_c1() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    assert_holds(
        &s,
        &mut b.lang,
        &mut r,
        "B[R] in((container=mug & drink=coffee) | (container=glass & drink=juice))",
        true,
    );
    assert_holds(&s, &mut b.lang, &mut r, "B[R] in(C1)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] !in(C1)", false);
}

#[test]
fn case1_robot_believes_human_does_not_believe_c1() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] B[H] !in((mug & coffee) | (glass & juice))", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[H] in(C1)", false);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] B[H] in(C1)", false);
}

#[test]
fn case1_robot_does_not_believe_mug_and_coffee_is_entailed() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    assert_holds(&s, &mut b.lang, &mut r, "!B[R] entailed(mug & coffee)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] entailed(mug & coffee)", false);
    // C1 does entail that the pairing is one of the two.
    assert_holds(&s, &mut b.lang, &mut r, "B[R] entailed((mug & coffee) | (glass & juice))", true);
}

#[test]
fn case1_robot_believes_mug_with_juice_infeasible_and_human_believes_it_feasible() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] !sat(mug & juice) & B[R] B[H] sat(mug & juice)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] sat(mug & juice)", false);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] B[H] !sat(mug & juice)", false);
}

#[test]
fn case1_human_given_c1_believes_c1() {
    // Conditional belief pre-encodes the revision: given in(C1), H's best world is w1.
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    assert_holds(&s, &mut b.lang, &mut r, "B[H | in(C1)] in(C1)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[H | in(C1)] !sat(mug & juice)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[H | !in(C1)] in(C1)", false);
}

// ---------------------------------------------------------------------------
// The encoding example of "Encoding in Knowledge Base".

fn one_world(kb: KbId) -> State {
    state(vec![kb], &[vec![vec![vec![0]]], vec![vec![vec![0]]]], vec![0])
}

fn only_kb(s: &State) -> KbId {
    assert_eq!(s.designated().len(), 1);
    s.model().kb(s.designated()[0])
}

#[test]
fn encoding_picking_up_mug_entails_coffee_and_rules_out_juice() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let kb = b.kb_with(&mut r, &[b.c1]);
    let coffee = b.lang.intern(&Expr::Assign(b.drink, COFFEE), ConstraintKind::Query).unwrap();
    let mug = b.lang.intern(&Expr::Assign(b.container, MUG), ConstraintKind::Query).unwrap();
    let e_mug = b.lang.intern(&Expr::Time(b.e_mug), ConstraintKind::Query).unwrap();
    let e_juice = b.lang.intern(&Expr::Time(b.e_juice), ConstraintKind::Query).unwrap();
    // Before: nothing is decided and juice is possible.
    assert!(!r.entails(&b.lang, kb, coffee));
    assert!(r.satisfiable(&b.lang, kb, e_juice));
    // Adding (e_mug = T): KB ⊨ mug (guard), so KB ⊨ coffee (C1), and KB ∧ e_juice ⊨ ⊥.
    let after = r.edit(kb, e_mug, true);
    assert!(r.consistent(&b.lang, after));
    assert!(r.entails(&b.lang, after, mug));
    assert!(r.entails(&b.lang, after, coffee));
    assert!(!r.satisfiable(&b.lang, after, e_juice));
    let with_juice = r.edit(after, e_juice, true);
    assert!(!r.consistent(&b.lang, with_juice));

    // The same through the robot's execution action of e_mug (no predecessors).
    let s = one_world(kb);
    let act = actions::execution(&mut b.lang, b.r, b.e_mug, &[]).unwrap();
    let s = s.update(&b.lang, &mut r, &act).unwrap();
    assert_holds(&s, &mut b.lang, &mut r, "entailed(drink=coffee) & !sat(e_juice) & entailed(e_mug)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[H] entailed(coffee) & B[R] B[H] !sat(e_juice)", true);
}

/// The ordering constraints "the container before the drink":
/// ⟨e_mug, e_coffee, mug ∧ coffee⟩, ⟨e_glass, e_coffee, glass ∧ coffee⟩,
/// ⟨e_mug, e_juice, mug ∧ juice⟩, ⟨e_glass, e_juice, glass ∧ juice⟩.
/// The container time points have no predecessors; these are the ones of a drink.
fn container_first(b: &Breakfast, drink: u32) -> Vec<Predecessor> {
    [(b.e_mug, MUG), (b.e_glass, GLASS)]
        .into_iter()
        .map(|(e, c)| Predecessor {
            time_point: e,
            guard: Expr::And(vec![Expr::Assign(b.container, c), Expr::Assign(b.drink, drink)]),
        })
        .collect()
}

#[test]
fn encoding_coffee_before_any_container_makes_kb_inconsistent() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = one_world(b.kb_with(&mut r, &[b.c1]));
    let preds = container_first(&b, COFFEE);
    let act = actions::execution(&mut b.lang, b.h, b.e_coffee, &preds).unwrap();
    // The paper's cross product over the two predecessors: 2^2 events.
    assert_eq!(act.events().len(), 4);
    let s = s.update(&b.lang, &mut r, &act).unwrap();
    // (e_coffee = T) ∧ ¬(mug ∧ coffee) ∧ ¬(glass ∧ coffee) was added: failure.
    assert!(!r.consistent(&b.lang, only_kb(&s)));
    assert_holds(&s, &mut b.lang, &mut r, "entailed(false)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] entailed(false) & B[H] entailed(false)", true);
    assert_holds(&s, &mut b.lang, &mut r, "suc", false);
}

#[test]
fn encoding_mug_then_coffee_stays_consistent_and_succeeds() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = one_world(b.kb_with(&mut r, &[b.c1]));
    let act = actions::execution(&mut b.lang, b.r, b.e_mug, &[]).unwrap();
    let s = s.update(&b.lang, &mut r, &act).unwrap();
    assert!(r.consistent(&b.lang, only_kb(&s)));
    // Only the mug is taken: the drink's time point is still to come.
    assert_holds(&s, &mut b.lang, &mut r, "suc", false);
    let preds = container_first(&b, COFFEE);
    let act = actions::execution(&mut b.lang, b.h, b.e_coffee, &preds).unwrap();
    let s = s.update(&b.lang, &mut r, &act).unwrap();
    assert!(r.consistent(&b.lang, only_kb(&s)));
    assert_holds(&s, &mut b.lang, &mut r, "!entailed(false) & suc & entailed(mug & coffee)", true);
    assert!(r.success(&b.lang, only_kb(&s)));
    // The record added for e_coffee: e_coffee ∧ ¬(glass ∧ coffee), e_glass not executed.
    let kb = kb_set(&r, only_kb(&s));
    let texts: Vec<String> = kb.iter().map(|&c| b.lang.constraint_text(c)).collect();
    let expected = Expr::And(vec![
        Expr::Time(b.e_coffee),
        Expr::Not(Box::new(Expr::And(vec![Expr::Assign(b.container, GLASS), Expr::Assign(b.drink, COFFEE)]))),
    ]);
    let id = b.lang.find(&expected).expect("the execution record is interned");
    assert!(kb.contains(&id), "KB {texts:?} lacks the execution record");
}

#[test]
fn encoding_glass_then_juice_succeeds_but_glass_then_coffee_fails() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s0 = one_world(b.kb_with(&mut r, &[b.c1]));
    let act = actions::execution(&mut b.lang, b.r, b.e_glass, &[]).unwrap();
    let s = s0.update(&b.lang, &mut r, &act).unwrap();
    let preds = container_first(&b, JUICE);
    let juice = actions::execution(&mut b.lang, b.h, b.e_juice, &preds).unwrap();
    let ok = s.update(&b.lang, &mut r, &juice).unwrap();
    assert_holds(&ok, &mut b.lang, &mut r, "suc & !entailed(false)", true);
    // After the glass, coffee is infeasible by C1: H does not believe sat(e_coffee),
    // so H executing coffee is not applicable.
    let preds = container_first(&b, COFFEE);
    let coffee = actions::execution(&mut b.lang, b.h, b.e_coffee, &preds).unwrap();
    let err = s.update(&b.lang, &mut r, &coffee).unwrap_err();
    assert!(matches!(err.kind, ErrorKind::NotApplicable(_)), "{err}");
}

// ---------------------------------------------------------------------------
// Dynamic Model of Evolution: explanation, intent, question, noop on Cases 1–3.

#[test]
fn case1_explanation_of_c1_by_robot_makes_human_believe_c1() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    let phi = formula(&mut b.lang, "in(C1)");
    let act = actions::explanation(&b.lang, b.r, phi).unwrap();
    let s2 = s.update(&b.lang, &mut r, &act).unwrap();
    // w2 does not satisfy B_R in(C1) and is eliminated; H is left with w1.
    assert_eq!(s2.model().len(), 1);
    assert!(r.contains(only_kb(&s2), b.c1));
    assert_holds(&s2, &mut b.lang, &mut r, "B[H] in(C1)", true);
    assert_holds(&s2, &mut b.lang, &mut r, "B[R] B[H] in(C1)", true);
    assert_holds(&s2, &mut b.lang, &mut r, "B[H] !sat(mug & juice)", true);
}

/// Case 1 with a human who does not trust the robot: w3 (no C1) is a world
/// where R wrongly believes C1 (R's class {w1, w3}, w1 more plausible), and
/// H ranks w2 < w3 < w1.
fn case1_distrust(b: &Breakfast, r: &mut Reasoner) -> State {
    let kbs = vec![b.kb_with(r, &[b.c1]), b.kb_with(r, &[]), b.kb_with(r, &[])];
    let levels = [vec![vec![vec![0], vec![2]], vec![vec![1]]], vec![vec![vec![1], vec![2], vec![0]]]];
    state(kbs, &levels, vec![0])
}

#[test]
fn case1_distrustful_human_keeps_not_c1_after_explanation() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1_distrust(&b, &mut r);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] in(C1) & B[H] !in(C1)", true);
    // Given that R believes C1, H's most plausible world is w3, where C1 is absent.
    assert_holds(&s, &mut b.lang, &mut r, "B[H | B[R] in(C1)] !in(C1)", true);
    let act = explain(&mut b, "in(C1)").unwrap();
    let s2 = s.update(&b.lang, &mut r, &act).expect("the explanation is applicable at w1");
    assert_holds(&s2, &mut b.lang, &mut r, "B[H] !in(C1)", true);
    assert_holds(&s2, &mut b.lang, &mut r, "B[H] in(C1)", false);
    // The truth is still w1 and the robot still believes C1.
    assert!(r.contains(only_kb(&s2), b.c1));
    assert_holds(&s2, &mut b.lang, &mut r, "B[R] in(C1) & B[H] B[R] in(C1)", true);
    // w2 (where R does not believe C1) is gone: H now believes R believes C1.
    assert_eq!(s2.model().len(), 2);
}

#[test]
fn case1_intent_of_coffee_by_robot_adds_coffee_to_every_world() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    let coffee = Expr::Assign(b.drink, COFFEE);
    let act = actions::intent(&mut b.lang, b.r, &coffee).unwrap();
    let s2 = s.update(&b.lang, &mut r, &act).unwrap();
    let id = b.lang.find(&coffee).unwrap();
    assert_eq!(s2.model().len(), 2, "no world fails B_R sat(coffee)");
    for w in 0..s2.model().len() {
        assert!(r.contains(s2.model().kb(w), id), "world {} lacks the intent", s2.model().name(w));
    }
    assert_holds(&s2, &mut b.lang, &mut r, "B[H] in(drink=coffee)", true);
    assert_holds(&s2, &mut b.lang, &mut r, "B[R] in(drink=coffee)", true);
    assert_holds(&s2, &mut b.lang, &mut r, "B[R] B[H] in(drink=coffee)", true);
    // The robot now knows it must fetch the mug; the human, without C1, does not.
    assert_holds(&s2, &mut b.lang, &mut r, "B[R] entailed(container=mug)", true);
    assert_holds(&s2, &mut b.lang, &mut r, "B[R] B[H] !entailed(container=mug)", true);
}

#[test]
fn case1_robot_adapts_after_human_takes_juice() {
    // "the robot can adapt to the human by waiting for the human to take the
    // drink first, then fetch the corresponding container".
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    let juice = actions::execution(&mut b.lang, b.h, b.e_juice, &[]).unwrap();
    let s = s.update(&b.lang, &mut r, &juice).unwrap();
    assert_holds(&s, &mut b.lang, &mut r, "B[R] entailed(container=glass) & B[R] !sat(e_mug)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[R] B[H] sat(e_mug)", true);
    let glass = actions::execution(&mut b.lang, b.r, b.e_glass, &[]).unwrap();
    let s = s.update(&b.lang, &mut r, &glass).unwrap();
    assert_holds(&s, &mut b.lang, &mut r, "suc & B[R] suc & B[H] suc", true);
    // Fetching the mug instead is not applicable: R does not believe it feasible.
    let s_juice = case1(&b, &mut r).update(&b.lang, &mut r, &juice).unwrap();
    let mug = actions::execution(&mut b.lang, b.r, b.e_mug, &[]).unwrap();
    assert!(matches!(s_juice.update(&b.lang, &mut r, &mug).unwrap_err().kind, ErrorKind::NotApplicable(_)));
}

#[test]
fn case3_robot_explains_unreachable_glass_and_human_learns_failure() {
    // Case 3: the human took the juice, not knowing the robot cannot reach the glass.
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let no_glass = Expr::Not(Box::new(Expr::Assign(b.container, GLASS)));
    let c3 = b.lang.add_named("C3", &no_glass, Some("The robot cannot reach the glass"), ConstraintKind::Task).unwrap();
    let kbs = vec![b.kb_with(&mut r, &[b.c1, c3]), b.kb_with(&mut r, &[b.c1])];
    let s = state(kbs, &[apart(), vec![vec![vec![1], vec![0]]]], vec![0]);
    let juice = actions::execution(&mut b.lang, b.h, b.e_juice, &[]).unwrap();
    let s = s.update(&b.lang, &mut r, &juice).unwrap();
    assert_holds(&s, &mut b.lang, &mut r, "entailed(false) & B[R] entailed(false)", true);
    assert_holds(&s, &mut b.lang, &mut r, "B[H] !entailed(false) & B[R] B[H] !entailed(false)", true);
    let act = explain(&mut b, "in(C3)").unwrap();
    let s = s.update(&b.lang, &mut r, &act).unwrap();
    assert_holds(&s, &mut b.lang, &mut r, "B[H] entailed(false) & B[H] in(C3)", true);
}

/// Case 2 (Figure "the robot is uncertain about the human's choice"): w1 has
/// C1 and the intent coffee, w2 has C1 and the intent juice; H tells them
/// apart; R finds them equally plausible.
fn case2(b: &mut Breakfast, r: &mut Reasoner, designated: Vec<usize>) -> State {
    let coffee = b.lang.intern(&Expr::Assign(b.drink, COFFEE), ConstraintKind::Intent).unwrap();
    let juice = b.lang.intern(&Expr::Assign(b.drink, JUICE), ConstraintKind::Intent).unwrap();
    let kbs = vec![b.kb_with(r, &[b.c1, coffee]), b.kb_with(r, &[b.c1, juice])];
    state(kbs, &[vec![vec![vec![0, 1]]], vec![vec![vec![0]], vec![vec![1]]]], designated)
}

#[test]
fn case2_robot_is_uncertain_about_human_intent() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    for designated in [vec![0], vec![1], vec![0, 1]] {
        let s = case2(&mut b, &mut r, designated);
        assert_holds(&s, &mut b.lang, &mut r, "B[R] in(drink=coffee)", false);
        assert_holds(&s, &mut b.lang, &mut r, "B[R] !in(drink=coffee)", false);
        // R does know that H knows.
        assert_holds(&s, &mut b.lang, &mut r, "B[R] (B[H] in(drink=coffee) | B[H] !in(drink=coffee))", true);
    }
}

#[test]
fn case2_question_removes_robot_uncertainty() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    for designated in [vec![0, 1], vec![0], vec![1]] {
        let s = case2(&mut b, &mut r, designated.clone());
        let phi = formula(&mut b.lang, "in(drink=coffee)");
        let q = actions::question(&b.lang, b.r, b.h, phi).unwrap();
        let s2 = s.update(&b.lang, &mut r, &q).unwrap();
        assert_eq!(s2.designated().len(), designated.len());
        let decided = formula(&mut b.lang, "B[R] in(drink=coffee) | B[R] !in(drink=coffee)");
        for w in s2.split() {
            assert!(w.satisfies(&b.lang, &mut r, &decided), "R still unsure at {}", w.model().name(w.designated()[0]));
        }
        // The "unsure" answer is impossible here: H knows its own intent.
        assert_holds(&s2, &mut b.lang, &mut r, "B[R] in(C1)", true);
    }
}

#[test]
fn case2_answer_for_true_world_gives_robot_the_right_belief() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let phi = formula(&mut b.lang, "in(drink=coffee)");
    for (truth, answer, belief) in [(0, 0, "B[R] in(drink=coffee)"), (1, 1, "B[R] !in(drink=coffee)")] {
        let s = case2(&mut b, &mut r, vec![truth]);
        let wrong = actions::answer(&b.lang, b.h, &phi, 1 - answer).unwrap();
        let err = s.update(&b.lang, &mut r, &wrong).unwrap_err();
        assert!(matches!(err.kind, ErrorKind::NotApplicable(_)), "{err}");
        let unsure = actions::answer(&b.lang, b.h, &phi, 2).unwrap();
        assert!(s.update(&b.lang, &mut r, &unsure).is_err());
        let a = actions::answer(&b.lang, b.h, &phi, answer).unwrap();
        let s2 = s.update(&b.lang, &mut r, &a).unwrap();
        assert_holds(&s2, &mut b.lang, &mut r, belief, true);
        // And with C1, the robot now knows which container to fetch.
        let container = if truth == 0 { "B[R] entailed(container=mug)" } else { "B[R] entailed(container=glass)" };
        assert_holds(&s2, &mut b.lang, &mut r, container, true);
        // From R's own state (both worlds designated) the answer also settles it.
        let local = case2(&mut b, &mut r, vec![0, 1]);
        let s3 = local.update(&b.lang, &mut r, &a).unwrap();
        assert_holds(&s3, &mut b.lang, &mut r, belief, true);
    }
}

#[test]
fn noop_changes_nothing() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let states = [case1(&b, &mut r), case1_distrust(&b, &mut r), case2(&mut b, &mut r, vec![0, 1])];
    for s in states {
        for agent in [b.r, b.h] {
            let s2 = s.update(&b.lang, &mut r, &actions::noop(&b.lang, agent)).unwrap();
            let c = s.contracted();
            assert!(s2.same_as(&c));
            assert_eq!(s2.canonical_hash(), c.canonical_hash());
            // Every world survives with its KB: the same set of KBs, at the designated worlds too.
            let kbs = |s: &State, ws: Vec<usize>| ws.into_iter().map(|w| s.model().kb(w)).collect::<BTreeSet<_>>();
            assert_eq!(kbs(&s, (0..s.model().len()).collect()), kbs(&s2, (0..s2.model().len()).collect()));
            assert_eq!(kbs(&s, s.designated().to_vec()), kbs(&s2, s2.designated().to_vec()));
        }
    }
}

#[test]
fn explaining_a_belief_the_robot_lacks_is_not_applicable() {
    let mut b = breakfast();
    let mut r = Reasoner::new(&b.lang);
    let s = case1(&b, &mut r);
    for text in ["!in(C1)", "B[H] in(C1)", "!B[H] !in(C1)"] {
        let act = explain(&mut b, text).unwrap();
        match s.update(&b.lang, &mut r, &act) {
            Err(e) => assert!(matches!(e.kind, ErrorKind::NotApplicable(_)), "{text}: {e}"),
            Ok(_) => panic!("R explaining {text} in Case 1 should not be applicable"),
        }
    }
    // An intent the robot believes infeasible is not applicable either.
    let act = actions::intent(&mut b.lang, b.r, &Expr::False).unwrap();
    assert!(matches!(s.update(&b.lang, &mut r, &act).unwrap_err().kind, ErrorKind::NotApplicable(_)));
}

#[test]
fn explanation_outside_the_explainable_fragment_is_rejected() {
    let mut b = breakfast();
    for text in ["sat(mug)", "entailed(mug)", "in(C1) & in(C1)", "B[H | in(C1)] in(C1)", "suc"] {
        let f = formula(&mut b.lang, text);
        assert!(actions::explanation(&b.lang, b.r, f.clone()).is_err(), "{text}");
        assert!(actions::question(&b.lang, b.r, b.h, f).is_err(), "{text}");
    }
    let f = formula(&mut b.lang, "in(C1)");
    assert!(actions::question(&b.lang, b.r, b.r, f).is_err(), "an agent cannot ask itself");
}
