//! Interned formulas and the truth cache keyed by formula id
//! (`docs/algorithm.md`, "Performance Optimization — the workspace"): equal formulas built apart get one
//! id and distinct formulas distinct ids; truth evaluated by id — with one
//! memo shared by many models, and through a workspace's cache — equals the
//! paper's semantics as `common::Oracle` evaluates it.

mod common;

use common::{breakfast, constraint_pool, random_formula, random_state, Oracle};
use epike::kb::Reasoner;
use epike::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, FormulaTable};
use epike::model::{extension_by_id, ExtensionMemo, State, Truth};
use epike::plan::PlanLibrary;
use epike::search::Workspace;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const AGENTS: usize = 2;

/// The Breakfast language with constraints for world KBs (`pool`) and for
/// formulas to mention (`atoms`).
fn setup() -> (epike::logic::Language, Vec<ConstraintId>, Vec<ConstraintId>) {
    let mut b = breakfast();
    let pool = constraint_pool(&mut b);
    let mut atoms = pool.clone();
    for e in [Expr::False, Expr::Time(b.e_coffee)] {
        atoms.push(b.lang.intern(&e, ConstraintKind::Query).unwrap());
    }
    (b.lang, pool, atoms)
}

#[test]
fn equal_formulas_get_one_id_and_distinct_formulas_distinct_ids() {
    let (_, _, atoms) = setup();
    let mut table = FormulaTable::new();
    let mut seen: Vec<(Formula, epike::logic::FormulaId)> = Vec::new();
    for seed in 0..300u64 {
        // The same formula built twice from the same seed, apart.
        let f = random_formula(&mut StdRng::seed_from_u64(seed), &atoms, AGENTS, 4);
        let g = random_formula(&mut StdRng::seed_from_u64(seed), &atoms, AGENTS, 4);
        let id = table.intern(&f);
        let size = table.len();
        assert_eq!(table.intern(&g), id, "seed {seed}");
        assert_eq!(table.len(), size, "an equal formula adds no node");
        assert_eq!(table.formula(id), f, "the id gives the formula back");
        seen.push((f, id));
    }
    // Ids are equal exactly when the formulas are.
    for (i, (f, a)) in seen.iter().enumerate() {
        for (g, b) in &seen[i + 1..] {
            assert_eq!(f == g, a == b, "{f:?} / {g:?}");
        }
    }
}

#[test]
fn truth_by_id_with_one_memo_for_many_models_matches_the_paper_semantics() {
    let (lang, pool, atoms) = setup();
    let mut rng = StdRng::seed_from_u64(0xf0_12);
    let mut r = Reasoner::new(&lang);
    let mut oracle = Oracle::new(&lang);
    let states: Vec<State> =
        [1, 2, 3, 5, 8, 13, 64, 65, 130].iter().map(|&n| random_state(&mut rng, &mut r, &pool, AGENTS, n)).collect();
    let formulas: Vec<Formula> = (0..40)
        .map(|_| {
            let depth = rng.random_range(1..=4);
            random_formula(&mut rng, &atoms, AGENTS, depth)
        })
        .collect();
    let mut table = FormulaTable::new();
    let mut memo = ExtensionMemo::default();
    // Interleaved, twice: the second round answers from the memo.
    for round in 0..2 {
        for (k, f) in formulas.iter().enumerate() {
            let id = table.intern(f);
            for (slot, s) in states.iter().enumerate() {
                let m = s.model();
                let ext = extension_by_id(m, slot as u32, &table, &lang, &mut r, &mut memo, id).clone();
                assert_eq!(ext.universe(), m.len());
                for w in 0..m.len() {
                    let want = oracle.holds(&lang, &r, m, w, f);
                    assert_eq!(ext.contains(w), want, "round {round}, formula {k} at world {w} of model {slot}");
                }
                assert_eq!(ext, Truth::new(m).extension(&lang, &mut r, f), "the standalone evaluator agrees");
            }
        }
    }
}

#[test]
fn workspace_truth_by_formula_and_by_id_matches_the_paper_semantics() {
    let (mut lang, pool, atoms) = setup();
    let owners = vec![AgentId::new(0), AgentId::new(1), AgentId::new(0), AgentId::new(1)];
    let library = PlanLibrary::new(&mut lang, owners, vec![]).unwrap();
    let reasoner = Reasoner::new(&lang);
    let mut ws = Workspace::new(lang, reasoner, library).unwrap();
    let mut rng = StdRng::seed_from_u64(0x5eed);
    let mut oracle = Oracle::new(&ws.language);
    let mut ids = Vec::new();
    for n in [1, 3, 6, 10, 70] {
        let s = random_state(&mut rng, &mut ws.reasoner, &pool, AGENTS, n);
        let id = ws.intern(&s);
        ids.push(id);
        // The same model pointed elsewhere shares the model's cache entries.
        let len = ws.state(id).model().len();
        ids.push(ws.repoint(id, vec![rng.random_range(0..len)]));
    }
    let formulas: Vec<Formula> = (0..30)
        .map(|_| {
            let depth = rng.random_range(1..=4);
            random_formula(&mut rng, &atoms, AGENTS, depth)
        })
        .collect();
    for round in 0..2 {
        for (k, f) in formulas.iter().enumerate() {
            for &id in &ids {
                let want = oracle.satisfies(&ws.language, &ws.reasoner, ws.state(id), f);
                assert_eq!(ws.holds(id, f), want, "round {round}, formula {k}");
                let fid = ws.intern_formula(f);
                assert_eq!(ws.holds_id(id, fid), want);
                let ext = ws.extension(id, f);
                assert_eq!(&ext, ws.extension_id(id, fid));
                let state = ws.state(id).clone();
                for w in 0..state.model().len() {
                    let at = oracle.holds(&ws.language, &ws.reasoner, state.model(), w, f);
                    assert_eq!(ext.contains(w), at);
                    assert_eq!(ws.holds_at(id, f, w), at);
                }
                assert_eq!(state.satisfies(&ws.language, &mut ws.reasoner, f), want);
            }
        }
    }
}
