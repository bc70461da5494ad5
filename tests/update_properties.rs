//! Properties of the action-priority update and of contraction on random
//! models and random action models (`docs/algorithm.md`, "Background —
//! plausibility models" and "Dynamic Model of Evolution — updates"; paper,
//! "Background" and "Dynamic Model of Evolution").
//!
//! Expectations come from the definitions, evaluated independently by
//! `common::Oracle` (truth from the paper's semantics with truth tables for
//! the KB atoms) and by the explicit product construction below.

mod common;

use common::{
    breakfast, cc_by_leq, constraint_pool, kb_set, min_by_leq, random_formula, random_order, random_state,
    random_subset, strictly_less, Breakfast, Oracle, TruthTable, COFFEE, GLASS, JUICE, MUG,
};
use epike::error::ErrorKind;
use epike::kb::Reasoner;
use epike::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula};
use epike::model::{Plausibility, PlausibilityModel, State};
use epike::update::{actions, ActionKind, ActionModel, Event, PostLiteral, Predecessor};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::collections::BTreeSet;
use std::rc::Rc;

const AGENTS: usize = 2;

/// The Breakfast language with a pool of named constraints for world KBs and
/// a few more constraints for formulas to talk about.
struct Setup {
    b: Breakfast,
    /// Constraints that world KBs are made of.
    pool: Vec<ConstraintId>,
    /// Constraints formulas mention (the pool and some queries).
    atoms: Vec<ConstraintId>,
}

fn setup() -> Setup {
    let mut b = breakfast();
    let pool = constraint_pool(&mut b);
    let mut atoms = pool.clone();
    for e in [
        Expr::And(vec![Expr::Assign(b.container, MUG), Expr::Assign(b.drink, JUICE)]),
        Expr::False,
        Expr::Time(b.e_coffee),
    ] {
        atoms.push(b.lang.intern(&e, ConstraintKind::Query).unwrap());
    }
    Setup { b, pool, atoms }
}

/// A random action model: 1–3 events with random preconditions (often `true`),
/// random postconditions over distinct pool constraints, random plausibility
/// and random designated events; one in four seen only by a random non-empty
/// set of observers (`actions::unobserved`: its events plus `skip`;
/// `docs/algorithm.md`, "Partially observable execution (beyond the paper)").
fn random_action(rng: &mut StdRng, s: &Setup) -> ActionModel {
    let act = random_public_action(rng, s);
    if !rng.random_bool(0.25) {
        return act;
    }
    let observers = random_observers(rng);
    actions::unobserved(&act, &observers).unwrap()
}

/// A random non-empty set of observers, in agent order.
fn random_observers(rng: &mut StdRng) -> Vec<AgentId> {
    loop {
        let set: Vec<AgentId> = (0..AGENTS as u8).filter(|_| rng.random_bool(0.5)).map(AgentId::new).collect();
        if !set.is_empty() {
            return set;
        }
    }
}

/// [`random_action`] before observers are chosen: everyone sees it.
fn random_public_action(rng: &mut StdRng, s: &Setup) -> ActionModel {
    let n = rng.random_range(1..=3);
    let events = (0..n)
        .map(|i| {
            let precondition = if rng.random_bool(0.3) {
                Formula::True
            } else {
                let depth = rng.random_range(1..=3);
                random_formula(rng, &s.atoms, AGENTS, depth)
            };
            let mut used = BTreeSet::new();
            let mut postcondition = Vec::new();
            for _ in 0..rng.random_range(0..=2) {
                let c = s.pool[rng.random_range(0..s.pool.len())];
                if used.insert(c) {
                    postcondition.push(PostLiteral { constraint: c, add: rng.random_bool(0.7) });
                }
            }
            Event { name: format!("s{i}"), precondition, postcondition }
        })
        .collect();
    let order = random_order(rng, AGENTS, n);
    let designated = random_subset(rng, n, 0.6);
    ActionModel::new(ActionKind::Custom, events, order, designated).unwrap()
}

fn random_world_state(rng: &mut StdRng, s: &Setup, r: &mut Reasoner) -> State {
    let n = rng.random_range(2..=5);
    random_state(rng, r, &s.pool, AGENTS, n)
}

/// `small` states of 2 to 5 worlds, then one state of each size in `sizes`.
fn small_and_sized_states(rng: &mut StdRng, s: &Setup, r: &mut Reasoner, small: usize, sizes: &[usize]) -> Vec<State> {
    let mut states: Vec<State> = (0..small).map(|_| random_world_state(rng, s, r)).collect();
    for &n in sizes {
        states.push(random_state(rng, r, &s.pool, AGENTS, n));
    }
    states
}

// ---------------------------------------------------------------------------
// Plausibility axioms (paper, "Background").

fn check_axioms(order: &Plausibility) {
    let n = order.len();
    for a in 0..order.agents() {
        for w in 0..n {
            assert!(order.leq(a, w, w), "not reflexive at {w}");
            for v in 0..n {
                for u in 0..n {
                    if order.leq(a, w, v) && order.leq(a, v, u) {
                        assert!(order.leq(a, w, u), "not transitive: {w} <= {v} <= {u}");
                    }
                }
            }
            let cc = cc_by_leq(order, a, w);
            for &v in &cc {
                assert!(order.leq(a, v, w) || order.leq(a, w, v), "not locally connected: {v} in cc({w})");
            }
            // The library's cc and comparability are the closure of ≤ ∪ ≥.
            assert_eq!(order.cc(a, w).collect::<Vec<_>>(), cc);
            for v in 0..n {
                assert_eq!(order.comparable(a, w, v), cc.contains(&v));
            }
        }
        // Well-founded: min of every non-empty subset of a class is non-empty,
        // and the library's min is the paper's.
        let mut classes: Vec<Vec<usize>> = (0..n).map(|w| cc_by_leq(order, a, w)).collect();
        classes.sort();
        classes.dedup();
        for class in classes {
            // Every subset of a small class; random subsets of a large one.
            let k = class.len();
            let mut pick = StdRng::seed_from_u64(k as u64);
            let masks: Vec<u64> =
                if k <= 10 { (1..1u64 << k).collect() } else { (0..1000).map(|_| pick.random::<u64>() | 1).collect() };
            for mask in masks {
                let subset: Vec<usize> = (0..k).filter(|&i| mask >> (i % 64) & 1 == 1).map(|i| class[i]).collect();
                let min = min_by_leq(order, a, &subset);
                assert!(!min.is_empty(), "min of {subset:?} is empty");
                assert_eq!(order.min(a, subset.iter().copied()), min, "min of {subset:?}");
            }
            // Ranks are dense inside each class (`docs/algorithm.md`: re-densified).
            let ranks: BTreeSet<u32> = class.iter().map(|&w| order.rank(a, w)).collect();
            assert_eq!(ranks, (0..ranks.len() as u32).collect());
        }
    }
    check_axioms_sampled(order);
}

#[test]
fn plausibility_axioms_hold_after_every_update_and_sequences_of_updates() {
    let mut rng = StdRng::seed_from_u64(0xa1_0001);
    let s = setup();
    let mut r = Reasoner::new(&s.b.lang);
    let mut updates = 0;
    for _ in 0..150 {
        let mut state = random_world_state(&mut rng, &s, &mut r);
        check_axioms(state.model().order());
        for _ in 0..4 {
            let act = random_action(&mut rng, &s);
            check_axioms(act.order());
            match state.product(&s.b.lang, &mut r, &act) {
                Ok(p) => check_axioms(p.model().order()),
                Err(e) => assert!(matches!(e.kind, ErrorKind::NotApplicable(_)), "{e}"),
            }
            match state.update(&s.b.lang, &mut r, &act) {
                Ok(next) => {
                    check_axioms(next.model().order());
                    state = next;
                    updates += 1;
                }
                Err(e) => assert!(matches!(e.kind, ErrorKind::NotApplicable(_)), "{e}"),
            }
        }
    }
    assert!(updates > 200, "too few applicable updates: {updates}");
}

// ---------------------------------------------------------------------------
// The product against its definition.

/// `x ~_a y` from `≤_a`.
fn related(order: &Plausibility, a: usize, x: usize, y: usize) -> bool {
    order.leq(a, x, y) || order.leq(a, y, x)
}

/// `docs/algorithm.md`: `(w,σ) ≤_a (w',σ')` iff `w ~_a w'`, `σ ~_a σ'`, and
/// `σ <_a σ'` or (`σ ≃_a σ'` and `w ≤_a w'`).
fn expected_leq(wo: &Plausibility, eo: &Plausibility, a: usize, p: (usize, usize), q: (usize, usize)) -> bool {
    let ((w, s), (v, t)) = (p, q);
    related(wo, a, w, v)
        && related(eo, a, s, t)
        && (strictly_less(eo, a, s, t) || (eo.leq(a, s, t) && eo.leq(a, t, s) && wo.leq(a, w, v)))
}

struct ExpectedWorld {
    pair: (usize, usize),
    kb: BTreeSet<ConstraintId>,
    designated: bool,
}

/// A search for a bijection from the expected pairs to the product's worlds
/// that preserves KBs, designation and every agent's order (backtracking).
struct Iso<'a> {
    expected: &'a [ExpectedWorld],
    leq: &'a dyn Fn(usize, usize, usize) -> bool,
    model: &'a PlausibilityModel,
    kbs: Vec<BTreeSet<ConstraintId>>,
    designated: Vec<bool>,
}

impl Iso<'_> {
    fn extend(&self, map: &mut Vec<usize>, used: &mut [bool]) -> bool {
        let i = map.len();
        if i == self.expected.len() {
            return true;
        }
        let m = self.model;
        for j in 0..m.len() {
            if used[j] || self.kbs[j] != self.expected[i].kb || self.designated[j] != self.expected[i].designated {
                continue;
            }
            let fits = (0..m.agents()).all(|a| {
                (0..=i).all(|k| {
                    let jk = if k == i { j } else { map[k] };
                    m.order().leq(a, j, jk) == (self.leq)(a, i, k) && m.order().leq(a, jk, j) == (self.leq)(a, k, i)
                })
            });
            if fits {
                used[j] = true;
                map.push(j);
                if self.extend(map, used) {
                    return true;
                }
                map.pop();
                used[j] = false;
            }
        }
        false
    }
}

fn isomorphic(
    expected: &[ExpectedWorld],
    leq: &dyn Fn(usize, usize, usize) -> bool,
    got: &State,
    r: &Reasoner,
) -> bool {
    let model = got.model();
    if model.len() != expected.len() {
        return false;
    }
    let kbs = (0..model.len()).map(|w| kb_set(r, model.kb(w))).collect();
    let designated = (0..model.len()).map(|w| got.designated().contains(&w)).collect();
    let iso = Iso { expected, leq, model, kbs, designated };
    iso.extend(&mut Vec::new(), &mut vec![false; model.len()])
}

#[test]
fn product_matches_its_definition() {
    let mut rng = StdRng::seed_from_u64(0xa1_0002);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    let (mut applicable, mut refused) = (0, 0);
    for _ in 0..300 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let act = random_action(&mut rng, &s);
        let m = state.model();
        let mut expected = Vec::new();
        for w in 0..m.len() {
            for (k, ev) in act.events().iter().enumerate() {
                if !oracle.holds(lang, &r, m, w, &ev.precondition) {
                    continue;
                }
                let mut kb = kb_set(&r, m.kb(w));
                for lit in &ev.postcondition {
                    if lit.add {
                        kb.insert(lit.constraint);
                    } else {
                        kb.remove(&lit.constraint);
                    }
                }
                let designated = state.designated().contains(&w) && act.designated().contains(&k);
                expected.push(ExpectedWorld { pair: (w, k), kb, designated });
            }
        }
        let result = state.product(lang, &mut r, &act);
        if !expected.iter().any(|x| x.designated) {
            let e = result.expect_err("no designated pair survives: not applicable");
            assert!(matches!(e.kind, ErrorKind::NotApplicable(_)), "{e}");
            refused += 1;
            continue;
        }
        let got = result.expect("a designated pair survives");
        let (wo, eo) = (m.order(), act.order());
        let leq = |a: usize, i: usize, j: usize| expected_leq(wo, eo, a, expected[i].pair, expected[j].pair);
        assert!(isomorphic(&expected, &leq, &got, &r), "the product differs from its definition");
        // The contracted update agrees with the product on the designated worlds' KBs.
        let updated = state.update(lang, &mut r, &act).unwrap();
        let kbs = |s: &State| s.designated().iter().map(|&w| s.model().kb(w)).collect::<BTreeSet<_>>();
        assert_eq!(kbs(&updated), kbs(&got));
        applicable += 1;
    }
    assert!(applicable > 100 && refused > 10, "applicable {applicable}, refused {refused}");
}

#[test]
fn execution_adds_the_time_point_and_the_unmet_ordering_guards() {
    // Paper, "Execution Action": post adds e ∧ ¬guard(o) for every ordering
    // constraint o = ⟨e_j, e, guard(o)⟩ with ¬entailed(e_j); pre B_a sat(e).
    // The preconditions are exclusive, so the model does not grow.
    let mut rng = StdRng::seed_from_u64(0xa1_0003);
    let mut s = setup();
    let mut r = Reasoner::new(&s.b.lang);
    let mut oracle = Oracle::new(&s.b.lang);
    let table = TruthTable::new(s.b.lang.vocabulary());
    let b = &s.b;
    let points = [b.e_mug, b.e_glass, b.e_coffee, b.e_juice];
    let (container, drink, e_mug, e_glass) = (b.container, b.drink, b.e_mug, b.e_glass);
    let mut checked = 0;
    for _ in 0..200 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let k = rng.random_range(0..points.len());
        let e = points[k];
        let preds: Vec<Predecessor> = if k >= 2 {
            let d = if k == 2 { COFFEE } else { JUICE };
            [(e_mug, MUG), (e_glass, GLASS)]
                .into_iter()
                .filter(|_| rng.random_bool(0.7))
                .map(|(p, c)| Predecessor {
                    time_point: p,
                    guard: Expr::And(vec![Expr::Assign(container, c), Expr::Assign(drink, d)]),
                })
                .collect()
        } else {
            Vec::new()
        };
        let agent = AgentId::new(rng.random_range(0..AGENTS as u8));
        let act = actions::execution(&mut s.b.lang, agent, e, &preds).unwrap();
        assert_eq!(act.events().len(), 1 << preds.len());
        let lang = &s.b.lang;
        if let Ok(p) = state.product(lang, &mut r, &act) {
            assert!(p.model().len() <= state.model().len(), "the execution grew the model");
        }
        let can = Formula::Sat(lang.find(&Expr::Time(e)).unwrap()).believed_by(agent);
        for w in 0..state.model().len() {
            let at_w = state.pointed_at(vec![w]).unwrap();
            let result = at_w.update(lang, &mut r, &act);
            if !oracle.holds(lang, &r, state.model(), w, &can) {
                assert!(matches!(result.unwrap_err().kind, ErrorKind::NotApplicable(_)));
                continue;
            }
            let next = result.unwrap();
            assert_eq!(next.designated().len(), 1);
            let old = kb_set(&r, state.model().kb(w));
            let new = kb_set(&r, next.model().kb(next.designated()[0]));
            let old_exprs: Vec<&Expr> = old.iter().map(|&c| &lang.constraint(c).expr).collect();
            let mut record = vec![Expr::Time(e)];
            for p in &preds {
                if !table.entails(&old_exprs, &Expr::Time(p.time_point)) {
                    record.push(p.guard.clone().not());
                }
            }
            let record = Expr::And(record);
            assert!(old.is_subset(&new));
            let added: Vec<ConstraintId> = new.difference(&old).copied().collect();
            assert!(added.len() <= 1, "more than one constraint added");
            let equivalent = |c: ConstraintId| {
                let x = &lang.constraint(c).expr;
                table.rows.iter().all(|(vs, ts)| x.eval(vs, ts) == record.eval(vs, ts))
            };
            match added.first() {
                Some(&c) => assert!(equivalent(c), "wrong execution record {}", lang.constraint_text(c)),
                None => assert!(old.iter().any(|&c| equivalent(c)), "no execution record"),
            }
            checked += 1;
        }
    }
    assert!(checked > 100);
}

// ---------------------------------------------------------------------------
// Public announcements.

#[test]
fn public_announcement_of_a_true_formula_keeps_the_designated_world() {
    let mut rng = StdRng::seed_from_u64(0xa1_0004);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    let (mut kept, mut refused) = (0, 0);
    for _ in 0..300 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let w = state.designated()[0];
        let global = state.pointed_at(vec![w]).unwrap();
        let depth = rng.random_range(1..=4);
        let phi = random_formula(&mut rng, &s.atoms, AGENTS, depth);
        let post = if rng.random_bool(0.3) {
            vec![PostLiteral { constraint: s.pool[rng.random_range(0..s.pool.len())], add: true }]
        } else {
            vec![]
        };
        let event = Event { name: "announce".into(), precondition: phi.clone(), postcondition: post.clone() };
        let act = ActionModel::public(ActionKind::Custom, AGENTS, event);
        let result = global.update(lang, &mut r, &act);
        if oracle.holds(lang, &r, state.model(), w, &phi) {
            let next = result.expect("announcing a true formula is applicable");
            assert!(next.is_global());
            let mut kb = kb_set(&r, state.model().kb(w));
            kb.extend(post.iter().map(|l| l.constraint));
            assert_eq!(kb_set(&r, next.model().kb(next.designated()[0])), kb);
            kept += 1;
        } else {
            assert!(matches!(result.unwrap_err().kind, ErrorKind::NotApplicable(_)));
            refused += 1;
        }
    }
    assert!(kept > 50 && refused > 50, "kept {kept}, refused {refused}");
}

/// A random formula of the explainable fragment `φ ::= ¬φ | B_a φ | in(c)`.
fn random_explainable(rng: &mut StdRng, pool: &[ConstraintId], depth: usize) -> Formula {
    if depth <= 1 || rng.random_bool(0.3) {
        return Formula::In(pool[rng.random_range(0..pool.len())]);
    }
    let sub = random_explainable(rng, pool, depth - 1);
    if rng.random_bool(0.4) {
        sub.not()
    } else {
        sub.believed_by(AgentId::new(rng.random_range(0..AGENTS as u8)))
    }
}

#[test]
fn explanation_is_applicable_exactly_when_the_explainer_believes_it() {
    let mut rng = StdRng::seed_from_u64(0xa1_0005);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    let (mut kept, mut refused) = (0, 0);
    for _ in 0..300 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let w = state.designated()[0];
        let global = state.pointed_at(vec![w]).unwrap();
        let depth = rng.random_range(1..=4);
        let phi = random_explainable(&mut rng, &s.pool, depth);
        let agent = AgentId::new(rng.random_range(0..AGENTS as u8));
        let act = actions::explanation(lang, agent, phi.clone()).unwrap();
        let result = global.update(lang, &mut r, &act);
        if oracle.holds(lang, &r, state.model(), w, &phi.clone().believed_by(agent)) {
            let next = result.expect("explaining a belief one holds is applicable");
            assert!(next.is_global());
            assert_eq!(next.model().kb(next.designated()[0]), state.model().kb(w));
            // Every surviving world satisfies the precondition: the explainer
            // believes φ everywhere, so the explainer believes φ after it too
            // whenever φ is about KB membership only.
            if let Formula::In(_) = phi {
                assert!(next.satisfies(lang, &mut r, &phi.clone().believed_by(agent)));
            }
            kept += 1;
        } else {
            assert!(matches!(result.unwrap_err().kind, ErrorKind::NotApplicable(_)));
            refused += 1;
        }
    }
    assert!(kept > 50 && refused > 50, "kept {kept}, refused {refused}");
}

// ---------------------------------------------------------------------------
// Truth and contraction.

#[test]
fn library_truth_matches_the_paper_semantics() {
    let mut rng = StdRng::seed_from_u64(0xa1_0006);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    for _ in 0..200 {
        let state = random_world_state(&mut rng, &s, &mut r);
        for _ in 0..10 {
            let depth = rng.random_range(1..=5);
            let f = random_formula(&mut rng, &s.atoms, AGENTS, depth);
            assert_eq!(
                state.satisfies(lang, &mut r, &f),
                oracle.satisfies(lang, &r, &state, &f),
                "{}",
                f.display(lang)
            );
        }
    }
}

/// `B_a φ` (the evaluator's unconditional path: rank-0 worlds of the classes
/// asked) and `B_a^⊤ φ` (its general conditional path) have the same
/// extension, on small states and on models past 64 and 128 worlds.
#[test]
fn unconditional_belief_equals_belief_conditioned_on_true() {
    let mut rng = StdRng::seed_from_u64(0xa1_0011);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let states = small_and_sized_states(&mut rng, &s, &mut r, 60, &[65, 129, 200]);
    for state in &states {
        for _ in 0..8 {
            let depth = rng.random_range(1..=4);
            let body = random_formula(&mut rng, &s.atoms, AGENTS, depth);
            let agent = AgentId::new(rng.random_range(0..AGENTS as u8));
            let plain = Formula::Believes { agent, condition: None, body: Box::new(body.clone()) };
            let on_true = Formula::Believes { agent, condition: Some(Box::new(Formula::True)), body: Box::new(body) };
            let a = epike::model::Truth::new(state.model()).extension(lang, &mut r, &plain);
            let b = epike::model::Truth::new(state.model()).extension(lang, &mut r, &on_true);
            assert_eq!(a, b, "{}", plain.display(lang));
        }
    }
}

/// Truth with one machine word a set of worlds (`TruthPath::Words`, on
/// models of at most 64 worlds) and with `WorldSet`s (`TruthPath::Sets`)
/// agree, on random states and models of 63 to 200 worlds; each evaluator
/// answers a run of formulas, so that later ones meet subformulas known at
/// some worlds only.
#[test]
fn truth_on_words_equals_truth_on_world_sets() {
    use epike::model::{Truth, TruthPath};
    let mut rng = StdRng::seed_from_u64(0xa1_0012);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let states = small_and_sized_states(&mut rng, &s, &mut r, 80, &[3, 17, 63, 64, 65, 129, 200]);
    let mut small = 0;
    for state in &states {
        small += usize::from(state.model().len() <= 64);
        let mut words = Truth::on_path(state.model(), TruthPath::Words);
        let mut sets = Truth::on_path(state.model(), TruthPath::Sets);
        for _ in 0..10 {
            let depth = rng.random_range(1..=5);
            let f = random_formula(&mut rng, &s.atoms, AGENTS, depth);
            let a = words.extension(lang, &mut r, &f);
            let b = sets.extension(lang, &mut r, &f);
            assert_eq!(a, b, "{} on {} worlds", f.display(lang), state.model().len());
        }
    }
    assert!(small >= 80, "the word path is exercised");
}

/// Truth at each world of `state` equals truth at its image in the contraction.
fn check_contraction_preserves_truth(
    rng: &mut StdRng,
    s: &Setup,
    r: &mut Reasoner,
    oracle: &mut Oracle,
    state: &State,
) {
    let lang = &s.b.lang;
    let contracted = state.contracted();
    assert!(contracted.model().len() <= state.model().len());
    let formulas: Vec<Formula> = (0..12)
        .map(|_| {
            let depth = rng.random_range(2..=5);
            random_formula(rng, &s.atoms, AGENTS, depth)
        })
        .collect();
    for w in 0..state.model().len() {
        let image = state.pointed_at(vec![w]).unwrap().contracted();
        assert!(image.is_global());
        // Contraction does not depend on the designated worlds.
        assert!(image.model().kbs() == contracted.model().kbs() && image.model().order() == contracted.model().order());
        let v = image.designated()[0];
        assert_eq!(image.model().kb(v), state.model().kb(w));
        for f in &formulas {
            let before = oracle.holds(lang, r, state.model(), w, f);
            let after = oracle.holds(lang, r, image.model(), v, f);
            assert_eq!(before, after, "{} at {}", f.display(lang), state.model().name(w));
            assert_eq!(image.satisfies(lang, r, f), after);
        }
    }
    for f in &formulas {
        assert_eq!(contracted.satisfies(lang, r, f), state.satisfies(lang, r, f));
    }
}

#[test]
fn contraction_preserves_truth_on_random_states_and_products() {
    let mut rng = StdRng::seed_from_u64(0xa1_0007);
    let s = setup();
    let mut r = Reasoner::new(&s.b.lang);
    let mut oracle = Oracle::new(&s.b.lang);
    let mut shrunk = 0;
    for _ in 0..120 {
        let state = random_world_state(&mut rng, &s, &mut r);
        check_contraction_preserves_truth(&mut rng, &s, &mut r, &mut oracle, &state);
        // Products have many bisimilar worlds.
        let act = random_action(&mut rng, &s);
        if let Ok(p) = state.product(&s.b.lang, &mut r, &act) {
            check_contraction_preserves_truth(&mut rng, &s, &mut r, &mut oracle, &p);
            shrunk += usize::from(p.contracted().model().len() < p.model().len());
        }
    }
    assert!(shrunk > 10, "contraction rarely merged anything: {shrunk}");
}

/// The same state with its worlds renumbered by `perm` (world `i` becomes `perm[i]`).
fn permuted(state: &State, perm: &[usize]) -> State {
    let m = state.model();
    let n = m.len();
    let mut kbs = vec![m.kb(0); n];
    let mut names = vec![String::new(); n];
    let mut class = vec![vec![0; n]; m.agents()];
    let mut rank = vec![vec![0; n]; m.agents()];
    for i in 0..n {
        kbs[perm[i]] = m.kb(i);
        names[perm[i]] = m.name(i).to_string();
        for a in 0..m.agents() {
            class[a][perm[i]] = m.order().class(a, i);
            rank[a][perm[i]] = m.order().rank(a, i);
        }
    }
    let order = Plausibility::new(m.agents(), n, class, rank).unwrap();
    let model = PlausibilityModel::new(kbs, names, order).unwrap();
    State::new(Rc::new(model), state.designated().iter().map(|&w| perm[w]).collect()).unwrap()
}

/// The state with a copy of world `w` (same KB, class and rank for every agent).
fn with_duplicate(state: &State, w: usize) -> State {
    let m = state.model();
    let mut kbs = m.kbs().to_vec();
    kbs.push(m.kb(w));
    let mut names: Vec<String> = m.names().iter().map(|n| n.to_string()).collect();
    names.push(format!("{}'", m.name(w)));
    let class: Vec<Vec<u32>> = (0..m.agents())
        .map(|a| (0..m.len()).map(|v| m.order().class(a, v)).chain([m.order().class(a, w)]).collect())
        .collect();
    let rank: Vec<Vec<u32>> = (0..m.agents())
        .map(|a| (0..m.len()).map(|v| m.order().rank(a, v)).chain([m.order().rank(a, w)]).collect())
        .collect();
    let order = Plausibility::new(m.agents(), m.len() + 1, class, rank).unwrap();
    let model = PlausibilityModel::new(kbs, names, order).unwrap();
    State::new(Rc::new(model), state.designated().to_vec()).unwrap()
}

#[test]
fn contraction_is_canonical_under_permutation_duplication_and_repetition() {
    let mut rng = StdRng::seed_from_u64(0xa1_0008);
    let s = setup();
    let mut r = Reasoner::new(&s.b.lang);
    for _ in 0..300 {
        let mut state = random_world_state(&mut rng, &s, &mut r);
        if rng.random_bool(0.5) {
            let act = random_action(&mut rng, &s);
            if let Ok(p) = state.product(&s.b.lang, &mut r, &act) {
                state = p;
            }
        }
        let c = state.contracted();
        let n = state.model().len();
        let mut perm: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            perm.swap(i, rng.random_range(0..=i));
        }
        let cp = permuted(&state, &perm).contracted();
        assert!(cp.same_as(&c), "permuting the worlds changed the contraction");
        assert_eq!(cp.canonical_hash(), c.canonical_hash());
        let cc = c.contracted();
        assert!(cc.same_as(&c), "contracting twice changed the state");
        assert_eq!(cc.canonical_hash(), c.canonical_hash());
        let w = rng.random_range(0..n);
        let cd = with_duplicate(&state, w).contracted();
        assert!(cd.same_as(&c), "a duplicated world survived contraction");
        assert_eq!(cd.canonical_hash(), c.canonical_hash());
    }
}

#[test]
fn same_contraction_means_same_truth() {
    // Small states over two constraints collide often; whenever two contract
    // to the same state, no formula tells them apart.
    let mut rng = StdRng::seed_from_u64(0xa1_0009);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    let pool = [s.pool[0], s.pool[2]];
    let states: Vec<State> = (0..150)
        .map(|_| {
            let n = rng.random_range(1..=4);
            random_state(&mut rng, &mut r, &pool, AGENTS, n)
        })
        .collect();
    let contracted: Vec<State> = states.iter().map(State::contracted).collect();
    let formulas: Vec<Formula> = (0..40)
        .map(|_| {
            let depth = rng.random_range(2..=4);
            random_formula(&mut rng, &[pool[0], pool[1], s.atoms[7]], AGENTS, depth)
        })
        .collect();
    let mut pairs = 0;
    for i in 0..states.len() {
        for j in i + 1..states.len() {
            if !contracted[i].same_as(&contracted[j]) {
                continue;
            }
            assert_eq!(contracted[i].canonical_hash(), contracted[j].canonical_hash());
            pairs += 1;
            for f in &formulas {
                assert_eq!(
                    oracle.satisfies(lang, &r, &states[i], f),
                    oracle.satisfies(lang, &r, &states[j], f),
                    "{}",
                    f.display(lang)
                );
            }
        }
    }
    assert!(pairs > 20, "too few equal contractions: {pairs}");
}

// ---------------------------------------------------------------------------
// Perspectives (paper, "Background": `min_a(cc_a(w))` is agent a's local view).

#[test]
fn perspectives_match_their_definitions() {
    let mut rng = StdRng::seed_from_u64(0xa1_000a);
    let s = setup();
    let mut r = Reasoner::new(&s.b.lang);
    for _ in 0..200 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let order = state.model().order();
        for a in 0..AGENTS {
            let agent = AgentId::new(a as u8);
            let cc: BTreeSet<usize> = state.designated().iter().flat_map(|&w| cc_by_leq(order, a, w)).collect();
            let best: BTreeSet<usize> =
                state.designated().iter().flat_map(|&w| min_by_leq(order, a, &cc_by_leq(order, a, w))).collect();
            let believed: BTreeSet<usize> = min_by_leq(order, a, state.designated()).into_iter().collect();
            let set = |s: State| s.designated().iter().copied().collect::<BTreeSet<usize>>();
            assert_eq!(set(state.local(agent)), cc, "local");
            assert_eq!(set(state.perspective(agent)), best, "perspective");
            assert_eq!(set(state.believed_by(agent)), believed, "believed_by");
        }
        let split: Vec<Vec<usize>> = state.split().iter().map(|s| s.designated().to_vec()).collect();
        assert_eq!(split, state.designated().iter().map(|&w| vec![w]).collect::<Vec<_>>());
        assert_eq!(state.is_global(), state.designated().len() == 1);
    }
}

// ---------------------------------------------------------------------------
// Large models: world sets past 64 worlds, and the size limit of updates.

#[test]
fn truth_on_models_with_more_than_64_worlds_matches_the_paper_semantics() {
    let mut rng = StdRng::seed_from_u64(0xa1_000b);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    for n in [63, 64, 65, 127, 128, 129] {
        let state = random_state(&mut rng, &mut r, &s.pool, AGENTS, n);
        for _ in 0..8 {
            let depth = rng.random_range(2..=3);
            let f = random_formula(&mut rng, &s.atoms, AGENTS, depth);
            let ext = epike::model::Truth::new(state.model()).extension(lang, &mut r, &f);
            assert_eq!(ext.universe(), n);
            let mut count = 0;
            for w in 0..n {
                let want = oracle.holds(lang, &r, state.model(), w, &f);
                assert_eq!(ext.contains(w), want, "{} at world {w} of {n}", f.display(lang));
                count += usize::from(want);
            }
            assert_eq!(ext.count(), count);
            assert_eq!(ext.complement().count(), n - count);
        }
        check_axioms_sampled(state.model().order());
    }
}

/// The axioms on a large order, with min checked on random subsets of all worlds.
fn check_axioms_sampled(order: &Plausibility) {
    let mut rng = StdRng::seed_from_u64(order.len() as u64);
    for a in 0..order.agents() {
        for _ in 0..200 {
            let set = random_subset(&mut rng, order.len(), 0.2);
            let min = min_by_leq(order, a, &set);
            assert!(!min.is_empty());
            assert_eq!(order.min(a, set.iter().copied()), min);
        }
    }
}

#[test]
fn oversized_product_is_a_limit_error() {
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let n = epike::model::MAX_WORLDS;
    let kb = r.kb([s.pool[0]]);
    let model = PlausibilityModel::new(vec![kb; n], vec![String::new(); n], Plausibility::discrete(AGENTS, n)).unwrap();
    let state = State::new(Rc::new(model), vec![0]).unwrap();
    let event = |name: &str| Event { name: name.into(), precondition: Formula::True, postcondition: vec![] };
    let act =
        ActionModel::new(ActionKind::Custom, vec![event("a"), event("b")], Plausibility::discrete(AGENTS, 2), vec![0])
            .unwrap();
    let e = state.update(lang, &mut r, &act).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::Limit(_)), "{e}");
}

#[test]
fn updating_a_contracted_state_gives_the_same_state() {
    // Bisimilar states have bisimilar updates (Baltag & Smets), so with
    // canonical contraction s ⊗ A and contract(s) ⊗ A are the same state.
    let mut rng = StdRng::seed_from_u64(0xa1_000c);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut same = 0;
    for _ in 0..300 {
        let mut state = random_world_state(&mut rng, &s, &mut r);
        // Start from an uncontracted product now and then: it has bisimilar worlds.
        let act = random_action(&mut rng, &s);
        if let Ok(p) = state.product(lang, &mut r, &act) {
            state = p;
        }
        let act = random_action(&mut rng, &s);
        let direct = state.update(lang, &mut r, &act);
        let via = state.contracted().update(lang, &mut r, &act);
        match (direct, via) {
            (Ok(a), Ok(b)) => {
                assert!(a.same_as(&b), "updating the contraction gave another state");
                assert_eq!(a.canonical_hash(), b.canonical_hash());
                same += 1;
            }
            (Err(a), Err(b)) => assert_eq!(a.kind, b.kind),
            (a, b) => panic!("applicability differs: {:?} vs {:?}", a.map(|_| ()), b.map(|_| ())),
        }
    }
    assert!(same > 100);
}

// ---------------------------------------------------------------------------
// The paper's communication actions on random states.

#[test]
fn question_about_membership_tells_the_asker_the_answer() {
    // The three answers are told apart by everyone, and B_b in(c) is the same
    // throughout b's class, so afterwards the asker believes which answer b gave.
    let mut rng = StdRng::seed_from_u64(0xa1_000d);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    for _ in 0..200 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let from = rng.random_range(0..AGENTS as u8);
        let (from, to) = (AgentId::new(from), AgentId::new(1 - from));
        let phi = Formula::In(s.pool[rng.random_range(0..s.pool.len())]);
        let q = actions::question(lang, from, to, phi.clone()).unwrap();
        let next = state.update(lang, &mut r, &q).expect("some answer is always possible");
        let yes = phi.clone().believed_by(to);
        let no = phi.clone().not().believed_by(to);
        let unsure = Formula::And(vec![yes.clone().not(), no.clone().not()]);
        let knows = Formula::Or(vec![yes.believed_by(from), no.believed_by(from), unsure.believed_by(from)]);
        for w in 0..next.model().len() {
            assert!(oracle.holds(lang, &r, next.model(), w, &knows), "the asker does not know the answer");
        }
        // The asked agent's answer is unchanged by being asked.
        let answer = phi.clone().believed_by(to);
        for &w in state.designated() {
            let before = oracle.holds(lang, &r, state.model(), w, &answer);
            let image = state.pointed_at(vec![w]).unwrap().update(lang, &mut r, &q).unwrap();
            assert_eq!(oracle.satisfies(lang, &r, &image, &answer), before);
        }
    }
}

#[test]
fn intent_is_applicable_iff_believed_satisfiable_and_adds_the_intent_everywhere() {
    let mut rng = StdRng::seed_from_u64(0xa1_000e);
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let mut oracle = Oracle::new(lang);
    let (mut applied, mut refused) = (0, 0);
    for _ in 0..300 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let agent = AgentId::new(rng.random_range(0..AGENTS as u8));
        let c = s.atoms[rng.random_range(0..s.atoms.len())];
        let act = actions::intent_of(lang, agent, c);
        let pre = Formula::Sat(c).believed_by(agent);
        let applicable = state.designated().iter().any(|&w| oracle.holds(lang, &r, state.model(), w, &pre));
        match state.update(lang, &mut r, &act) {
            Ok(next) => {
                assert!(applicable, "an intent the agent believes unsatisfiable was applied");
                for w in 0..next.model().len() {
                    assert!(r.contains(next.model().kb(w), c));
                }
                assert!(next.satisfies(
                    lang,
                    &mut r,
                    &Formula::In(c).believed_by(AgentId::new(0)).believed_by(AgentId::new(1))
                ));
                applied += 1;
            }
            Err(e) => {
                assert!(!applicable, "{e}");
                assert!(matches!(e.kind, ErrorKind::NotApplicable(_)));
                refused += 1;
            }
        }
    }
    assert!(applied > 50 && refused > 20, "applied {applied}, refused {refused}");
}

#[test]
fn malformed_models_and_actions_are_errors_not_panics() {
    let s = setup();
    let lang = &s.b.lang;
    let mut r = Reasoner::new(lang);
    let event = Event { name: "e".into(), precondition: Formula::True, postcondition: vec![] };
    let two = Plausibility::uniform(AGENTS, 2);
    assert!(ActionModel::new(ActionKind::Custom, vec![], Plausibility::uniform(AGENTS, 0), vec![0]).is_err());
    assert!(ActionModel::new(ActionKind::Custom, vec![event.clone()], two.clone(), vec![0]).is_err());
    assert!(
        ActionModel::new(ActionKind::Custom, vec![event.clone()], Plausibility::uniform(AGENTS, 1), vec![1]).is_err()
    );
    assert!(
        ActionModel::new(ActionKind::Custom, vec![event.clone()], Plausibility::uniform(AGENTS, 1), vec![]).is_err()
    );
    assert!(Plausibility::new(AGENTS, 2, vec![vec![0, 0]], vec![vec![0, 0]]).is_err());
    assert!(Plausibility::new(1, 2, vec![vec![0]], vec![vec![0, 0]]).is_err());
    assert!(Plausibility::from_levels(2, &[vec![vec![vec![0]]]]).is_err(), "world 1 in no class");
    assert!(Plausibility::from_levels(2, &[vec![vec![vec![0, 1], vec![1]]]]).is_err(), "world 1 twice");
    assert!(Plausibility::from_levels(2, &[vec![vec![vec![0, 2]], vec![vec![1]]]]).is_err(), "no world 2");
    assert!(Plausibility::from_levels(1, &[vec![vec![vec![0], vec![]]]]).is_err(), "empty level");
    let kb = r.empty_kb();
    assert!(PlausibilityModel::new(vec![], vec![], Plausibility::uniform(AGENTS, 0)).is_err());
    assert!(PlausibilityModel::new(vec![kb], vec!["w".into()], two.clone()).is_err());
    let model = Rc::new(PlausibilityModel::new(vec![kb, kb], vec!["a".into(), "b".into()], two).unwrap());
    assert!(State::new(model.clone(), vec![]).is_err());
    assert!(State::new(model.clone(), vec![2]).is_err());
    let state = State::new(model, vec![0]).unwrap();
    let three_agents = ActionModel::public(ActionKind::Custom, 3, event);
    assert!(matches!(state.update(lang, &mut r, &three_agents).unwrap_err().kind, ErrorKind::Invalid(_)));
}

#[test]
fn restricting_an_order_keeps_the_order_among_the_kept_worlds() {
    let mut rng = StdRng::seed_from_u64(0xa1_000f);
    for _ in 0..300 {
        let n = rng.random_range(1..=8);
        let order = random_order(&mut rng, AGENTS, n);
        let keep = random_subset(&mut rng, n, 0.6);
        let sub = order.restrict(&keep);
        assert_eq!(sub.len(), keep.len());
        for a in 0..AGENTS {
            for i in 0..keep.len() {
                for j in 0..keep.len() {
                    assert_eq!(sub.leq(a, i, j), order.leq(a, keep[i], keep[j]));
                }
            }
        }
        check_axioms(&sub);
    }
}

// ---------------------------------------------------------------------------
// Unobserved executions (`docs/algorithm.md`, "Partially observable execution
// (beyond the paper)").

#[test]
fn an_unobserved_execution_changes_nothing_a_non_observer_believes_and_observers_see_it() {
    let mut rng = StdRng::seed_from_u64(0xa1_0014);
    let mut s = setup();
    let mut r = Reasoner::new(&s.b.lang);
    let points = [s.b.e_mug, s.b.e_glass, s.b.e_coffee, s.b.e_juice];
    let (mut checked, mut private) = (0, 0);
    for _ in 0..300 {
        let state = random_world_state(&mut rng, &s, &mut r);
        let e = points[rng.random_range(0..points.len())];
        let actor = AgentId::new(rng.random_range(0..AGENTS as u8));
        let mut observers = random_observers(&mut rng);
        if !observers.contains(&actor) {
            observers.push(actor);
            observers.sort();
        }
        let public = actions::public_execution(&mut s.b.lang, actor, e, &[]).unwrap();
        let act = actions::execution_seen_by(&mut s.b.lang, actor, e, &[], Some(&observers)).unwrap();
        let lang = &s.b.lang;
        if observers.len() == AGENTS {
            // Everyone observes: exactly the public execution.
            assert_eq!(act, public);
            continue;
        }
        private += 1;
        assert_eq!(act.events().len(), public.events().len() + 1);
        check_axioms(act.order());
        let done = Formula::Entailed(lang.find(&Expr::Time(e)).unwrap());
        for w in 0..state.model().len() {
            let at_w = state.pointed_at(vec![w]).unwrap();
            let Ok(next) = at_w.update(lang, &mut r, &act) else {
                assert!(at_w.update(lang, &mut r, &public).is_err(), "applicable exactly when the public one is");
                continue;
            };
            let seen = at_w.update(lang, &mut r, &public).unwrap();
            // The designated world is the public execution's.
            assert_eq!(next.satisfies(lang, &mut r, &done), seen.satisfies(lang, &mut r, &done));
            for a in (0..AGENTS as u8).map(AgentId::new) {
                if observers.contains(&a) {
                    assert!(next.satisfies(lang, &mut r, &done.clone().believed_by(a)), "an observer sees it");
                    continue;
                }
                // A non-observer believes about the KBs what it believed before.
                for &c in s.atoms.iter().chain([&lang.find(&Expr::Time(e)).unwrap()]) {
                    for f in [Formula::In(c), Formula::Entailed(c), Formula::Sat(c)] {
                        let f = f.believed_by(a);
                        assert_eq!(
                            next.satisfies(lang, &mut r, &f),
                            at_w.satisfies(lang, &mut r, &f),
                            "{} changed for a non-observer",
                            f.display(lang)
                        );
                    }
                }
                // It can revise: given that it happened, it believes it happened.
                let given = Formula::Believes {
                    agent: a,
                    condition: Some(Box::new(done.clone())),
                    body: Box::new(done.clone()),
                };
                assert!(next.satisfies(lang, &mut r, &given));
            }
            checked += 1;
        }
    }
    assert!(private > 60 && checked > 120, "private {private}, checked {checked}");
}
