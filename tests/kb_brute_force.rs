//! The SAT layer against brute-force truth tables (`docs/algorithm.md`,
//! "The KB query engine"): on random small vocabularies and random
//! constraints, `Reasoner::consistent`, `entails`, `satisfiable`, `executed`
//! and `success` agree with an enumeration of all assignments using
//! `Expr::eval` on the constraints as generated (before normalisation), for
//! every query engine (`docs/algorithm.md`, "The KB query engine").

mod common;

use common::{random_expr, random_vocabulary, TruthTable};
use epike::kb::{Engine, KbId, Query, Reasoner, ReasonerStats};
use epike::logic::{ConstraintId, ConstraintKind, Expr, Language, TimePointId};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::collections::BTreeSet;

/// A KB under test: its id and its constraints as generated.
struct Case {
    kb: KbId,
    exprs: Vec<Expr>,
}

/// Ask a query twice: the second answer must come from the cache, without the solver.
fn ask_twice(reasoner: &mut Reasoner, lang: &Language, kb: KbId, q: Query) -> bool {
    let first = reasoner.ask(lang, kb, q);
    let before = reasoner.stats();
    let second = reasoner.ask(lang, kb, q);
    let after = reasoner.stats();
    assert_eq!(first, second, "{q:?} answered differently the second time");
    assert_eq!(after.cache_hits, before.cache_hits + 1, "{q:?}: the repeated query was not a cache hit");
    assert_eq!(after.queries, before.queries + 1);
    assert_eq!(after.sat_calls, before.sat_calls, "{q:?}: the repeated query called the solver");
    first
}

fn describe(lang: &Language, exprs: &[Expr]) -> String {
    exprs.iter().map(|e| e.display(lang.vocabulary()).to_string()).collect::<Vec<_>>().join(" ; ")
}

/// Check every kind of query on `case` against the truth table.
fn check_case(rng: &mut StdRng, lang: &mut Language, reasoner: &mut Reasoner, table: &TruthTable, case: &Case) {
    let kb: Vec<&Expr> = case.exprs.iter().collect();
    let what = describe(lang, &case.exprs);
    let consistent = table.consistent(&kb);
    assert_eq!(ask_twice(reasoner, lang, case.kb, Query::Consistent), consistent, "consistent: {what}");
    assert_eq!(reasoner.consistent(lang, case.kb), consistent);
    for _ in 0..3 {
        let depth = rng.random_range(1..=4);
        let c = random_expr(rng, lang.vocabulary(), depth, false);
        let id = lang.intern(&c, ConstraintKind::Query).unwrap();
        let not_id = lang.intern(&c.clone().not(), ConstraintKind::Query).unwrap();
        let text = c.display(lang.vocabulary()).to_string();
        let entails = table.entails(&kb, &c);
        let satisfiable = table.satisfiable(&kb, &c);
        assert_eq!(ask_twice(reasoner, lang, case.kb, Query::Entails(id)), entails, "{what} |= {text}");
        assert_eq!(ask_twice(reasoner, lang, case.kb, Query::Satisfiable(id)), satisfiable, "sat({text}) in {what}");
        assert_eq!(reasoner.entails(lang, case.kb, id), entails);
        assert_eq!(reasoner.satisfiable(lang, case.kb, id), satisfiable);
        // The paper's definition sat(c) := ¬entailed(¬c).
        assert_eq!(reasoner.entails(lang, case.kb, not_id), !satisfiable, "entailed(!({text})) in {what}");
    }
    for e in 0..lang.vocabulary().time_points().len() {
        let executed = table.executed(&kb, e);
        let q = Query::Executed(TimePointId::new(e as u32));
        assert_eq!(ask_twice(reasoner, lang, case.kb, q), executed, "executed e{e} in {what}");
        assert_eq!(reasoner.executed(lang, case.kb, TimePointId::new(e as u32)), executed);
    }
    let success = table.success(&kb);
    assert_eq!(ask_twice(reasoner, lang, case.kb, Query::Success), success, "suc in {what}");
    assert_eq!(reasoner.success(lang, case.kb), success);
    // entailed(false) is failure.
    let f = lang.intern(&Expr::False, ConstraintKind::Query).unwrap();
    assert_eq!(reasoner.entails(lang, case.kb, f), !consistent);
}

/// The engines under test, each forced (never `Auto`).
const ENGINES: [Engine; 3] = [Engine::Sat, Engine::Witness, Engine::Exact];

/// What each engine must show over a whole test: the exact engine never calls
/// the solver; the witness engine answers some misses without it; the SAT engine
/// answers every miss with it.
fn check_engine_totals(engine: Engine, total: &ReasonerStats) {
    let settled = total.witness_answers + total.core_answers + total.syntactic_answers;
    match engine {
        Engine::Exact => {
            assert_eq!(total.sat_calls, 0, "the exact engine called the solver");
            assert!(total.exact_answers > 0);
        }
        Engine::Witness => {
            assert!(total.witness_answers > 0 && total.core_answers > 0 && total.syntactic_answers > 0, "{total:?}");
            assert!(total.sat_calls > 0 && settled > 0);
        }
        _ => {
            assert_eq!(settled + total.exact_answers, 0, "the SAT engine took a shortcut: {total:?}");
            assert!(total.sat_calls > 0);
        }
    }
}

fn add_stats(total: &mut ReasonerStats, s: ReasonerStats) {
    total.sat_calls += s.sat_calls;
    total.witness_answers += s.witness_answers;
    total.core_answers += s.core_answers;
    total.syntactic_answers += s.syntactic_answers;
    total.exact_answers += s.exact_answers;
}

#[test]
fn kb_queries_match_truth_tables() {
    for engine in ENGINES {
        kb_queries_match_truth_tables_with(engine);
    }
}

fn kb_queries_match_truth_tables_with(engine: Engine) {
    eprintln!("engine {engine}");
    let mut rng = StdRng::seed_from_u64(0x5eed_0001);
    let mut kbs_checked = 0;
    let mut total = ReasonerStats::default();
    for _ in 0..150 {
        let voc = random_vocabulary(&mut rng);
        let mut lang = Language::new(voc, &["R", "H"]).unwrap();
        let table = TruthTable::new(lang.vocabulary());
        let mut reasoner = Reasoner::with_engine(&lang, engine).unwrap();
        assert_eq!(reasoner.engine(), engine);
        // Several KBs on one reasoner, over constraints interned after it was made.
        let mut cases = Vec::new();
        for _ in 0..rng.random_range(2..=5) {
            let k = rng.random_range(0..=4);
            let exprs: Vec<Expr> = (0..k)
                .map(|_| {
                    let depth = rng.random_range(1..=4);
                    random_expr(&mut rng, lang.vocabulary(), depth, false)
                })
                .collect();
            let ids: Vec<ConstraintId> = exprs.iter().map(|e| lang.intern(e, ConstraintKind::Task).unwrap()).collect();
            let kb = reasoner.kb(ids);
            cases.push(Case { kb, exprs });
        }
        // Queries in random order over the KBs, each KB visited several times.
        for _ in 0..2 * cases.len() {
            let i = rng.random_range(0..cases.len());
            check_case(&mut rng, &mut lang, &mut reasoner, &table, &cases[i]);
            kbs_checked += 1;
        }
        add_stats(&mut total, reasoner.stats());
    }
    assert!(kbs_checked >= 500);
    check_engine_totals(engine, &total);
}

#[test]
fn kbs_built_by_edits_match_truth_tables() {
    for engine in ENGINES {
        kbs_built_by_edits_match_truth_tables_with(engine);
    }
}

fn kbs_built_by_edits_match_truth_tables_with(engine: Engine) {
    // A walk of add/remove edits: each KB is the set of constraints so far.
    let mut rng = StdRng::seed_from_u64(0x5eed_0002);
    let mut total = ReasonerStats::default();
    for _ in 0..60 {
        let voc = random_vocabulary(&mut rng);
        let mut lang = Language::new(voc, &["A"]).unwrap();
        let table = TruthTable::new(lang.vocabulary());
        let mut reasoner = Reasoner::with_engine(&lang, engine).unwrap();
        let pool: Vec<Expr> = (0..5).map(|_| random_expr(&mut rng, lang.vocabulary(), 3, false)).collect();
        let ids: Vec<ConstraintId> = pool.iter().map(|e| lang.intern(e, ConstraintKind::Task).unwrap()).collect();
        let mut kb = reasoner.empty_kb();
        let mut members: BTreeSet<usize> = BTreeSet::new();
        for _ in 0..12 {
            let j = rng.random_range(0..pool.len());
            let add = rng.random_bool(0.6);
            kb = reasoner.edit(kb, ids[j], add);
            // Two pool entries may normalise to the same constraint.
            if add {
                members.extend((0..pool.len()).filter(|&i| ids[i] == ids[j]));
            } else {
                members.retain(|&i| ids[i] != ids[j]);
            }
            let want: BTreeSet<ConstraintId> = members.iter().map(|&i| ids[i]).collect();
            let got: BTreeSet<ConstraintId> = reasoner.constraints(kb).iter().copied().collect();
            assert_eq!(got, want);
            assert_eq!(reasoner.kb(want.iter().copied()), kb, "edit and kb() intern the same set");
            for &i in &members {
                assert!(reasoner.contains(kb, ids[i]));
            }
            let exprs: Vec<Expr> = members.iter().map(|&i| pool[i].clone()).collect();
            check_case(&mut rng, &mut lang, &mut reasoner, &table, &Case { kb, exprs });
        }
        add_stats(&mut total, reasoner.stats());
    }
    check_engine_totals(engine, &total);
}

#[test]
fn kb_interning_ignores_order_and_duplicates() {
    let mut rng = StdRng::seed_from_u64(0x5eed_0003);
    let voc = random_vocabulary(&mut rng);
    let mut lang = Language::new(voc, &["A"]).unwrap();
    let mut reasoner = Reasoner::new(&lang);
    let ids: Vec<ConstraintId> = (0..20)
        .map(|_| {
            let e = random_expr(&mut rng, lang.vocabulary(), 3, false);
            lang.intern(&e, ConstraintKind::Task).unwrap()
        })
        .collect();
    for _ in 0..100 {
        let mut pick: Vec<ConstraintId> = ids.iter().copied().filter(|_| rng.random_bool(0.3)).collect();
        let kb = reasoner.kb(pick.iter().copied());
        pick.reverse();
        pick.extend(pick.clone());
        assert_eq!(reasoner.kb(pick.iter().copied()), kb);
        let set: BTreeSet<ConstraintId> = pick.iter().copied().collect();
        assert_eq!(reasoner.constraints(kb).iter().copied().collect::<BTreeSet<_>>(), set);
        for &c in &ids {
            assert_eq!(reasoner.contains(kb, c), set.contains(&c));
        }
    }
    assert_eq!(reasoner.kb([]), reasoner.empty_kb());
}

#[test]
fn normalisation_preserves_meaning_and_is_idempotent() {
    let mut rng = StdRng::seed_from_u64(0x5eed_0004);
    for _ in 0..200 {
        let voc = random_vocabulary(&mut rng);
        let table = TruthTable::new(&voc);
        let e = random_expr(&mut rng, &voc, 5, false);
        let n = e.normalized();
        assert_eq!(n.normalized(), n);
        for (vs, ts) in &table.rows {
            assert_eq!(e.eval(vs, ts), n.eval(vs, ts), "{}", e.display(&voc));
        }
    }
}
