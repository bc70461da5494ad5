//! The plan library's encoding (paper, "Encoding in Knowledge Base"): the
//! ordering nogoods against brute force, validation, feasible subplans.

use epike::kb::Reasoner;
use epike::logic::{AgentId, Expr, Language, TimePointId, VarId, Vocabulary};
use epike::plan::{feasible_subplans, OrderingConstraint, PlanLibrary};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Is the graph of the orderings active under `g` acyclic? (Kahn's algorithm.)
fn acyclic(n: usize, orderings: &[OrderingConstraint], g: &[u32]) -> bool {
    let active: Vec<&OrderingConstraint> =
        orderings.iter().filter(|o| o.guard.iter().all(|&(v, d)| g[v.index()] == d)).collect();
    let mut indegree = vec![0; n];
    for o in &active {
        indegree[o.after.index()] += 1;
    }
    let mut ready: Vec<usize> = (0..n).filter(|&i| indegree[i] == 0).collect();
    let mut seen = 0;
    while let Some(i) = ready.pop() {
        seen += 1;
        for o in active.iter().filter(|o| o.before.index() == i) {
            let j = o.after.index();
            indegree[j] -= 1;
            if indegree[j] == 0 {
                ready.push(j);
            }
        }
    }
    seen == n
}

fn all_assignments(domains: &[usize]) -> Vec<Vec<u32>> {
    let mut out = vec![vec![]];
    for &d in domains {
        out = out.into_iter().flat_map(|p| (0..d as u32).map(move |x| [p.clone(), vec![x]].concat())).collect();
    }
    out
}

#[test]
fn nogoods_forbid_exactly_the_cyclic_subplans() {
    let mut rng = StdRng::seed_from_u64(7);
    for _ in 0..150 {
        let mut voc = Vocabulary::new();
        let nv = rng.random_range(1..=3);
        let domains: Vec<usize> = (0..nv).map(|_| rng.random_range(2..=3)).collect();
        for (i, &d) in domains.iter().enumerate() {
            let values: Vec<String> = (0..d).map(|k| format!("v{i}_{k}")).collect();
            let refs: Vec<&str> = values.iter().map(String::as_str).collect();
            voc.add_variable(&format!("x{i}"), &refs).unwrap();
        }
        let ne = rng.random_range(2..=5);
        let mut guards = Vec::new();
        for e in 0..ne {
            // A guard of zero or one assignment.
            let guard: Vec<(VarId, u32)> = if rng.random_bool(0.6) {
                let v = rng.random_range(0..nv);
                vec![(VarId::new(v as u32), rng.random_range(0..domains[v] as u32))]
            } else {
                vec![]
            };
            voc.add_time_point(&format!("e{e}"), guard.clone()).unwrap();
            guards.push(guard);
        }
        let mut orderings = Vec::new();
        for _ in 0..rng.random_range(0..=7) {
            let a = rng.random_range(0..ne);
            let b = rng.random_range(0..ne);
            if a == b {
                continue;
            }
            // The guard implies both time points' guards, plus maybe one more assignment.
            let mut guard = [guards[a].clone(), guards[b].clone()].concat();
            if rng.random_bool(0.5) {
                let v = rng.random_range(0..nv);
                guard.push((VarId::new(v as u32), rng.random_range(0..domains[v] as u32)));
            }
            guard.sort();
            guard.dedup();
            let conflict = guard.iter().any(|&(v, d)| guard.iter().any(|&(w, e)| v == w && d != e));
            if conflict {
                continue;
            }
            orderings.push(OrderingConstraint {
                before: TimePointId::new(a as u32),
                after: TimePointId::new(b as u32),
                guard,
            });
        }
        let mut lang = Language::new(voc, &["P", "Q"]).unwrap();
        let owners = (0..ne).map(|i| AgentId::new((i % 2) as u8)).collect();
        let lib = PlanLibrary::new(&mut lang, owners, orderings.clone()).unwrap();
        let mut reasoner = Reasoner::new(&lang);
        let kb = reasoner.kb(lib.encoding().iter().copied());
        let feasible = feasible_subplans(&lang, &mut reasoner, kb).unwrap();
        for g in all_assignments(&domains) {
            assert_eq!(feasible.contains(&g), acyclic(ne, &orderings, &g), "assignment {g:?}, orderings {orderings:?}");
        }
    }
}

fn breakfast() -> Language {
    let mut voc = Vocabulary::new();
    let c = voc.add_variable("container", &["mug", "glass"]).unwrap();
    let d = voc.add_variable("drink", &["coffee", "juice"]).unwrap();
    voc.add_time_point("e_mug", vec![(c, 0)]).unwrap();
    voc.add_time_point("e_glass", vec![(c, 1)]).unwrap();
    voc.add_time_point("e_coffee", vec![(d, 0)]).unwrap();
    voc.add_time_point("e_juice", vec![(d, 1)]).unwrap();
    Language::new(voc, &["R", "H"]).unwrap()
}

#[test]
fn an_ordering_guard_must_imply_both_time_points_guards() {
    let mut lang = breakfast();
    let owners = vec![AgentId::new(0), AgentId::new(0), AgentId::new(1), AgentId::new(1)];
    let bad =
        OrderingConstraint { before: TimePointId::new(0), after: TimePointId::new(2), guard: vec![(VarId::new(0), 0)] };
    let err = PlanLibrary::new(&mut lang, owners.clone(), vec![bad]).unwrap_err();
    assert_eq!(err.location, "orderings[0]");
    assert!(err.to_string().contains("lacks drink=coffee"), "{err}");
    let err = PlanLibrary::new(&mut lang, owners[..3].to_vec(), vec![]).unwrap_err();
    assert!(err.to_string().contains("owners"), "{err}");
}

#[test]
fn breakfast_encoding_keeps_every_subplan_and_the_guards_bind_execution() {
    let mut lang = breakfast();
    let owners = vec![AgentId::new(0), AgentId::new(0), AgentId::new(1), AgentId::new(1)];
    let lib = PlanLibrary::new(&mut lang, owners, vec![]).unwrap();
    assert_eq!(lib.encoding().len(), 4);
    assert_eq!(lib.nogood_count(), 0);
    let mut r = Reasoner::new(&lang);
    let kb = r.kb(lib.encoding().iter().copied());
    assert_eq!(feasible_subplans(&lang, &mut r, kb).unwrap().len(), 4);
    // Executing e_mug leaves only the subplans with the mug.
    let mug = lang.intern(&Expr::Time(TimePointId::new(0)), epike::logic::ConstraintKind::Execution).unwrap();
    let kb = r.edit(kb, mug, true);
    assert_eq!(feasible_subplans(&lang, &mut r, kb).unwrap(), vec![vec![0, 0], vec![0, 1]]);
}
