//! Shared helpers for the integration tests: the Breakfast vocabulary of the
//! paper's motivating example, small model builders, a brute-force
//! truth-table semantics of knowledge bases, an independent evaluator of
//! `L_KB` formulas written from the paper's definitions, and random
//! generators of constraints, formulas and models.
//!
//! Every test file includes this module, and each uses only part of it.
#![allow(dead_code)]

use epike::kb::{KbId, Reasoner};
use epike::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, Language, TimePointId, VarId, Vocabulary};
use epike::model::{Plausibility, PlausibilityModel, State};
use rand::rngs::StdRng;
use rand::RngExt;
use std::collections::{BTreeSet, HashMap};
use std::rc::Rc;

/// Constraints for the worlds of random Breakfast models: C1, the guard of
/// `e_mug`, and the named `Mug`, `Coffee`, `Juice`, `TookMug`, `NoGlass`.
pub fn constraint_pool(b: &mut Breakfast) -> Vec<ConstraintId> {
    let lang = &mut b.lang;
    let mut named = |name: &str, e: Expr| lang.add_named(name, &e, None, ConstraintKind::Task).unwrap();
    let mug = named("Mug", Expr::Assign(b.container, MUG));
    let coffee = named("Coffee", Expr::Assign(b.drink, COFFEE));
    let juice = named("Juice", Expr::Assign(b.drink, JUICE));
    let took_mug = named("TookMug", Expr::Time(b.e_mug));
    let no_glass = named("NoGlass", Expr::Not(Box::new(Expr::Assign(b.container, GLASS))));
    vec![b.c1, b.guards[0], mug, coffee, juice, took_mug, no_glass]
}

/// The paper's Breakfast task (section "Motivating Example" and the encoding
/// example of "Encoding in Knowledge Base"): `container ∈ {mug, glass}`,
/// `drink ∈ {coffee, juice}`, time points `e_mug`, `e_glass`, `e_coffee`,
/// `e_juice` guarded by their item, agents R (robot) and H (human), the task
/// constraint C1 and the guard constraints `e → guard(e)`.
pub struct Breakfast {
    pub lang: Language,
    pub container: VarId,
    pub drink: VarId,
    pub e_mug: TimePointId,
    pub e_glass: TimePointId,
    pub e_coffee: TimePointId,
    pub e_juice: TimePointId,
    /// C1: `(mug ∧ coffee) ∨ (glass ∧ juice)`.
    pub c1: ConstraintId,
    /// `e → guard(e)` for the four time points, in the order above.
    pub guards: Vec<ConstraintId>,
    pub r: AgentId,
    pub h: AgentId,
}

pub const MUG: u32 = 0;
pub const GLASS: u32 = 1;
pub const COFFEE: u32 = 0;
pub const JUICE: u32 = 1;

pub fn breakfast() -> Breakfast {
    let mut voc = Vocabulary::new();
    let container = voc.add_variable("container", &["mug", "glass"]).unwrap();
    let drink = voc.add_variable("drink", &["coffee", "juice"]).unwrap();
    let e_mug = voc.add_time_point("e_mug", vec![(container, MUG)]).unwrap();
    let e_glass = voc.add_time_point("e_glass", vec![(container, GLASS)]).unwrap();
    let e_coffee = voc.add_time_point("e_coffee", vec![(drink, COFFEE)]).unwrap();
    let e_juice = voc.add_time_point("e_juice", vec![(drink, JUICE)]).unwrap();
    let mut lang = Language::new(voc, &["R", "H"]).unwrap();
    let c1 = Expr::Or(vec![
        Expr::And(vec![Expr::Assign(container, MUG), Expr::Assign(drink, COFFEE)]),
        Expr::And(vec![Expr::Assign(container, GLASS), Expr::Assign(drink, JUICE)]),
    ]);
    let c1 = lang.add_named("C1", &c1, Some("The mug has to go with the coffee"), ConstraintKind::Task).unwrap();
    let mut guards = Vec::new();
    for (e, (v, d), name) in [
        (e_mug, (container, MUG), "G_mug"),
        (e_glass, (container, GLASS), "G_glass"),
        (e_coffee, (drink, COFFEE), "G_coffee"),
        (e_juice, (drink, JUICE), "G_juice"),
    ] {
        let g = Expr::Implies(Box::new(Expr::Time(e)), Box::new(Expr::Assign(v, d)));
        guards.push(lang.add_named(name, &g, None, ConstraintKind::Encoding).unwrap());
    }
    let r = lang.agent("R").unwrap();
    let h = lang.agent("H").unwrap();
    Breakfast { lang, container, drink, e_mug, e_glass, e_coffee, e_juice, c1, guards, r, h }
}

impl Breakfast {
    /// The constraints in a world's KB: the given ones plus the guard encoding.
    pub fn kb_with(&self, reasoner: &mut Reasoner, extra: &[ConstraintId]) -> KbId {
        reasoner.kb(self.guards.iter().chain(extra).copied())
    }
}

/// A state from world KBs, plausibility levels (as in `Plausibility::from_levels`)
/// and designated worlds; worlds are called `w1`, `w2`, …
pub fn state(kbs: Vec<KbId>, levels: &[Vec<Vec<Vec<usize>>>], designated: Vec<usize>) -> State {
    let n = kbs.len();
    let order = Plausibility::from_levels(n, levels).unwrap();
    let names = (1..=n).map(|i| format!("w{i}")).collect();
    State::new(Rc::new(PlausibilityModel::new(kbs, names, order).unwrap()), designated).unwrap()
}

/// Parse a formula, failing the test with the parse error.
pub fn formula(lang: &mut Language, text: &str) -> Formula {
    epike::logic::parse_formula(text, lang).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// Does the state satisfy the formula (per the library)?
pub fn sat(s: &State, lang: &mut Language, reasoner: &mut Reasoner, text: &str) -> bool {
    let f = formula(lang, text);
    s.satisfies(lang, reasoner, &f)
}

/// The constraints of a KB as a set.
pub fn kb_set(reasoner: &Reasoner, kb: KbId) -> BTreeSet<ConstraintId> {
    reasoner.constraints(kb).iter().copied().collect()
}

// ---------------------------------------------------------------------------
// Brute-force semantics of knowledge bases.

/// Every total assignment of a vocabulary: decision values and time points.
pub struct TruthTable {
    pub rows: Vec<(Vec<u32>, Vec<bool>)>,
    guards: Vec<Expr>,
}

impl TruthTable {
    pub fn new(voc: &Vocabulary) -> Self {
        let mut rows: Vec<(Vec<u32>, Vec<bool>)> = vec![(Vec::new(), Vec::new())];
        for var in voc.variables() {
            rows = rows
                .into_iter()
                .flat_map(|(vs, ts)| {
                    (0..var.values.len() as u32).map(move |d| {
                        let mut vs = vs.clone();
                        vs.push(d);
                        (vs, ts.clone())
                    })
                })
                .collect();
        }
        for _ in voc.time_points() {
            rows = rows
                .into_iter()
                .flat_map(|(vs, ts)| {
                    [false, true].into_iter().map(move |b| {
                        let mut ts = ts.clone();
                        ts.push(b);
                        (vs.clone(), ts)
                    })
                })
                .collect();
        }
        let guards = voc.time_points().iter().map(|tp| Expr::guard(&tp.guard)).collect();
        TruthTable { rows, guards }
    }

    /// Indices of the rows satisfying every constraint of the KB.
    pub fn models(&self, kb: &[&Expr]) -> Vec<usize> {
        (0..self.rows.len())
            .filter(|&i| {
                let (vs, ts) = &self.rows[i];
                kb.iter().all(|c| c.eval(vs, ts))
            })
            .collect()
    }

    pub fn consistent(&self, kb: &[&Expr]) -> bool {
        !self.models(kb).is_empty()
    }

    pub fn entails(&self, kb: &[&Expr], c: &Expr) -> bool {
        self.models(kb).into_iter().all(|i| c.eval(&self.rows[i].0, &self.rows[i].1))
    }

    pub fn satisfiable(&self, kb: &[&Expr], c: &Expr) -> bool {
        self.models(kb).into_iter().any(|i| c.eval(&self.rows[i].0, &self.rows[i].1))
    }

    pub fn executed(&self, kb: &[&Expr], e: usize) -> bool {
        self.models(kb).into_iter().all(|i| self.rows[i].1[e])
    }

    /// The paper's success condition ("Encoding in Knowledge Base"): there is
    /// a full assignment `g` of V with `KB ∧ g` consistent such that every time
    /// point activated by `g` (its guard holds under `g`) is entailed.
    pub fn success(&self, kb: &[&Expr]) -> bool {
        let executed: Vec<bool> = (0..self.guards.len()).map(|e| self.executed(kb, e)).collect();
        self.models(kb).into_iter().any(|i| {
            let (vs, ts) = &self.rows[i];
            self.guards.iter().enumerate().all(|(e, g)| !g.eval(vs, ts) || executed[e])
        })
    }
}

// ---------------------------------------------------------------------------
// An independent evaluator of L_KB formulas, written from the paper's
// definitions ("Background", "Conditional Doxastic Logic on Knowledge Bases"):
// cc_a(w) is the transitive closure of ≤_a ∪ ≥_a, min_a(S) is
// {w ∈ S | ∀v ∈ S: ¬(v <_a w)}, and the KB atoms are decided by truth tables.
// It uses only `Plausibility::leq` of the library's order.

pub struct Oracle {
    table: TruthTable,
    atoms: HashMap<(KbId, Formula), bool>,
}

impl Oracle {
    pub fn new(lang: &Language) -> Self {
        Oracle { table: TruthTable::new(lang.vocabulary()), atoms: HashMap::new() }
    }

    fn kb_atom(&mut self, lang: &Language, reasoner: &Reasoner, kb: KbId, f: &Formula) -> bool {
        if let Some(&b) = self.atoms.get(&(kb, f.clone())) {
            return b;
        }
        let exprs: Vec<&Expr> = reasoner.constraints(kb).iter().map(|&c| &lang.constraint(c).expr).collect();
        let b = match f {
            Formula::In(c) => reasoner.constraints(kb).contains(c),
            Formula::Entailed(c) => self.table.entails(&exprs, &lang.constraint(*c).expr),
            Formula::Sat(c) => self.table.satisfiable(&exprs, &lang.constraint(*c).expr),
            Formula::Suc => self.table.success(&exprs),
            _ => unreachable!("not a KB atom"),
        };
        self.atoms.insert((kb, f.clone()), b);
        b
    }

    /// `(M, w) ⊨ φ`.
    pub fn holds(
        &mut self,
        lang: &Language,
        reasoner: &Reasoner,
        m: &PlausibilityModel,
        w: usize,
        f: &Formula,
    ) -> bool {
        match f {
            Formula::True => true,
            Formula::False => false,
            Formula::In(_) | Formula::Entailed(_) | Formula::Sat(_) | Formula::Suc => {
                self.kb_atom(lang, reasoner, m.kb(w), f)
            }
            Formula::Not(g) => !self.holds(lang, reasoner, m, w, g),
            Formula::And(gs) => gs.iter().all(|g| self.holds(lang, reasoner, m, w, g)),
            Formula::Or(gs) => gs.iter().any(|g| self.holds(lang, reasoner, m, w, g)),
            Formula::Implies(a, b) => !self.holds(lang, reasoner, m, w, a) || self.holds(lang, reasoner, m, w, b),
            Formula::Iff(a, b) => self.holds(lang, reasoner, m, w, a) == self.holds(lang, reasoner, m, w, b),
            Formula::Believes { agent, condition, body } => {
                let a = agent.index();
                let cc = cc_by_leq(m.order(), a, w);
                let cond: Vec<usize> = cc
                    .into_iter()
                    .filter(|&v| condition.as_ref().is_none_or(|c| self.holds(lang, reasoner, m, v, c)))
                    .collect();
                min_by_leq(m.order(), a, &cond).into_iter().all(|v| self.holds(lang, reasoner, m, v, body))
            }
        }
    }

    /// `s ⊨ φ`: at every designated world.
    pub fn satisfies(&mut self, lang: &Language, reasoner: &Reasoner, s: &State, f: &Formula) -> bool {
        s.designated().iter().all(|&w| self.holds(lang, reasoner, s.model(), w, f))
    }
}

/// `cc_a(w)`: the transitive closure of `≤_a ∪ ≥_a` from `w`, by search over `leq`.
pub fn cc_by_leq(order: &Plausibility, a: usize, w: usize) -> Vec<usize> {
    let n = order.len();
    let mut seen = vec![false; n];
    let mut stack = vec![w];
    seen[w] = true;
    while let Some(u) = stack.pop() {
        for (v, seen_v) in seen.iter_mut().enumerate() {
            if !*seen_v && (order.leq(a, u, v) || order.leq(a, v, u)) {
                *seen_v = true;
                stack.push(v);
            }
        }
    }
    (0..n).filter(|&v| seen[v]).collect()
}

/// `v <_a w`.
pub fn strictly_less(order: &Plausibility, a: usize, v: usize, w: usize) -> bool {
    order.leq(a, v, w) && !order.leq(a, w, v)
}

/// `min_a(S) = {w ∈ S | ∀v ∈ S: ¬(v <_a w)}`.
pub fn min_by_leq(order: &Plausibility, a: usize, set: &[usize]) -> Vec<usize> {
    set.iter().copied().filter(|&w| set.iter().all(|&v| !strictly_less(order, a, v, w))).collect()
}

// ---------------------------------------------------------------------------
// Random generators.

/// A random vocabulary: 1–3 variables with 2–3 values, 0–3 time points with
/// random guards (conjunctions of 0–2 assignments to distinct variables).
pub fn random_vocabulary(rng: &mut StdRng) -> Vocabulary {
    let mut voc = Vocabulary::new();
    let nv = rng.random_range(1..=3usize);
    let mut ids = Vec::new();
    for i in 0..nv {
        let k = rng.random_range(2..=3usize);
        let values: Vec<String> = (0..k).map(|j| format!("d{j}")).collect();
        let refs: Vec<&str> = values.iter().map(String::as_str).collect();
        ids.push(voc.add_variable(&format!("v{i}"), &refs).unwrap());
    }
    for i in 0..rng.random_range(0..=3usize) {
        let mut guard = Vec::new();
        for &v in &ids {
            if rng.random_bool(0.4) && guard.len() < 2 {
                let d = rng.random_range(0..voc.variable(v).values.len() as u32);
                guard.push((v, d));
            }
        }
        voc.add_time_point(&format!("e{i}"), guard).unwrap();
    }
    voc
}

fn random_atom(rng: &mut StdRng, voc: &Vocabulary) -> Expr {
    let has_times = !voc.time_points().is_empty();
    match rng.random_range(0..10u32) {
        0 => Expr::True,
        1 => Expr::False,
        2..=4 if has_times => Expr::Time(TimePointId::new(rng.random_range(0..voc.time_points().len() as u32))),
        _ => {
            let v = rng.random_range(0..voc.variables().len() as u32);
            let d = rng.random_range(0..voc.variable(VarId::new(v)).values.len() as u32);
            Expr::Assign(VarId::new(v), d)
        }
    }
}

/// A random constraint of depth at most `depth` using every operator.
/// With `printable`, `&`/`|` always have at least two operands (a one-operand
/// or empty conjunction has no text of its own); otherwise 0–3 operands.
pub fn random_expr(rng: &mut StdRng, voc: &Vocabulary, depth: usize, printable: bool) -> Expr {
    if depth <= 1 || rng.random_bool(0.25) {
        return random_atom(rng, voc);
    }
    let sub = |rng: &mut StdRng| random_expr(rng, voc, depth - 1, printable);
    match rng.random_range(0..5u32) {
        0 => Expr::Not(Box::new(sub(rng))),
        k @ (1 | 2) => {
            let lo = if printable { 2 } else { 0 };
            let parts = (0..rng.random_range(lo..=3usize)).map(|_| sub(rng)).collect();
            if k == 1 {
                Expr::And(parts)
            } else {
                Expr::Or(parts)
            }
        }
        3 => Expr::Implies(Box::new(sub(rng)), Box::new(sub(rng))),
        _ => Expr::Iff(Box::new(sub(rng)), Box::new(sub(rng))),
    }
}

/// A random formula of depth at most `depth` over the given constraints and
/// agents: KB atoms, every connective, plain and conditional beliefs.
pub fn random_formula(rng: &mut StdRng, constraints: &[ConstraintId], agents: usize, depth: usize) -> Formula {
    if depth <= 1 || rng.random_bool(0.2) {
        let c = constraints[rng.random_range(0..constraints.len())];
        return match rng.random_range(0..12u32) {
            0 => Formula::True,
            1 => Formula::False,
            2 => Formula::Suc,
            3..=5 => Formula::Entailed(c),
            6..=7 => Formula::Sat(c),
            _ => Formula::In(c),
        };
    }
    let sub = |rng: &mut StdRng| random_formula(rng, constraints, agents, depth - 1);
    match rng.random_range(0..8u32) {
        0 => Formula::Not(Box::new(sub(rng))),
        1 => Formula::And((0..rng.random_range(2..=3usize)).map(|_| sub(rng)).collect()),
        2 => Formula::Or((0..rng.random_range(2..=3usize)).map(|_| sub(rng)).collect()),
        3 => Formula::Implies(Box::new(sub(rng)), Box::new(sub(rng))),
        4 => Formula::Iff(Box::new(sub(rng)), Box::new(sub(rng))),
        k => {
            let agent = AgentId::new(rng.random_range(0..agents as u8));
            let condition = if k == 7 { Some(Box::new(sub(rng))) } else { None };
            Formula::Believes { agent, condition, body: Box::new(sub(rng)) }
        }
    }
}

/// A random plausibility order: for each agent, random class labels and ranks
/// (`Plausibility::new` renumbers and densifies them).
pub fn random_order(rng: &mut StdRng, agents: usize, n: usize) -> Plausibility {
    let classes = rng.random_range(1..=n);
    let class = (0..agents).map(|_| (0..n).map(|_| rng.random_range(0..classes as u32)).collect()).collect();
    let rank = (0..agents).map(|_| (0..n).map(|_| rng.random_range(0..3u32)).collect()).collect();
    Plausibility::new(agents, n, class, rank).unwrap()
}

/// A random non-empty subset of `0..n`.
pub fn random_subset(rng: &mut StdRng, n: usize, p: f64) -> Vec<usize> {
    let mut s: Vec<usize> = (0..n).filter(|_| rng.random_bool(p)).collect();
    if s.is_empty() {
        s.push(rng.random_range(0..n));
    }
    s
}

/// A random state: `n` worlds whose KBs are random subsets of `pool`, a random
/// order for `agents` agents, and random designated worlds.
pub fn random_state(
    rng: &mut StdRng,
    reasoner: &mut Reasoner,
    pool: &[ConstraintId],
    agents: usize,
    n: usize,
) -> State {
    let kbs = (0..n).map(|_| reasoner.kb(pool.iter().copied().filter(|_| rng.random_bool(0.5)))).collect();
    let order = random_order(rng, agents, n);
    let names = (0..n).map(|i| format!("w{i}")).collect();
    let model = PlausibilityModel::new(kbs, names, order).unwrap();
    let designated = random_subset(rng, n, 0.3);
    State::new(Rc::new(model), designated).unwrap()
}
