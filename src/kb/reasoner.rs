//! Knowledge bases and the queries on them, answered by one incremental
//! varisat solver under assumptions and cached by (KB, query) — what the
//! paper calls incremental checking and caching ("Performance Optimization").
//! Before the solver, the configured [`Engine`] tries what needs no call:
//! kept witnesses and cores, syntactic shortcuts, or exact truth tables
//! (`docs/algorithm.md`, "The KB query engine").

use super::cores::{Core, Cores};
use super::encoding::Encoding;
use super::engine::Engine;
use super::exact::{self, Exact};
use super::hash::FastMap;
use super::witnesses::{Force, Witnesses};
use crate::error::Result;
use crate::logic::{ConstraintId, Expr, Language, TimePointId, VarId};
use varisat::{Lit, Solver};

/// Most distinct knowledge bases one reasoner keeps.
pub const MAX_KBS: usize = 1 << 22;

/// A knowledge base: an interned set of constraints. Copying it is free.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KbId(u32);

impl KbId {
    /// The id of a knowledge base from its number.
    pub const fn new(number: u32) -> KbId {
        KbId(number)
    }

    /// Its number, as an index into the tables that hold a knowledge base.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for KbId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "kb{}", self.0)
    }
}

/// A question about one knowledge base.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Query {
    /// Is the KB consistent?
    Consistent,
    /// `KB ⊨ c`?
    Entails(ConstraintId),
    /// Is `KB ∧ c` satisfiable?
    Satisfiable(ConstraintId),
    /// `KB ⊨ e` for a time point?
    Executed(TimePointId),
    /// `KB ⊨ suc_(V,E)`?
    Success,
}

/// Counters of the reasoner's work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ReasonerStats {
    /// Queries asked.
    pub queries: u64,
    /// Queries answered from the cache.
    pub cache_hits: u64,
    /// Calls to the SAT solver.
    pub sat_calls: u64,
    /// Cache misses settled by a kept witness (a satisfying assignment).
    pub witness_answers: u64,
    /// Cache misses settled by a kept unsatisfiable core.
    pub core_answers: u64,
    /// Cache misses settled syntactically (a member is entailed; a time point
    /// asserted by a member is executed).
    pub syntactic_answers: u64,
    /// Cache misses settled by the exact engine's truth tables.
    pub exact_answers: u64,
    /// Nanoseconds inside the solver, when a clock was given ([`Reasoner::set_clock`]).
    pub solver_nanos: u64,
    /// Distinct knowledge bases.
    pub kbs: usize,
    /// Clauses in the solver.
    pub clauses: usize,
}

/// A query in the trace: one of [`Query`], or the uncached satisfiability
/// test under extra assignments used to enumerate subplans.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TracedQuery {
    /// A cached query.
    Query(Query),
    /// `KB ∧ ⋀ assignments` satisfiable? ([`Reasoner::satisfiable_with`]).
    SatisfiableWith(Vec<(VarId, u32)>),
}

/// One query the reasoner answered itself (a cache miss), in the order answered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TraceEntry {
    /// The knowledge base.
    pub kb: KbId,
    /// The query.
    pub query: TracedQuery,
    /// The answer.
    pub answer: bool,
}

/// The cached answers about one KB: consistency, success, per time point
/// whether it was executed, and `entailed(c)` / `sat(c)` per constraint.
/// Kept next to each other per KB (no global hash table to grow and miss in).
#[derive(Clone, Default)]
struct KbFacts {
    consistent: Option<bool>,
    success: Option<bool>,
    /// Two bits per time point: known, executed.
    executed: Box<[u64]>,
    /// `(c << 1 | sat, answer)`, sorted by the key.
    answers: Vec<(u32, bool)>,
}

impl KbFacts {
    fn key(c: ConstraintId, sat: bool) -> u32 {
        ((c.index() as u32) << 1) | u32::from(sat)
    }

    fn answer(&self, c: ConstraintId, sat: bool) -> Option<bool> {
        let k = Self::key(c, sat);
        self.answers.binary_search_by_key(&k, |p| p.0).ok().map(|i| self.answers[i].1)
    }

    fn set_answer(&mut self, c: ConstraintId, sat: bool, answer: bool) {
        let k = Self::key(c, sat);
        if let Err(i) = self.answers.binary_search_by_key(&k, |p| p.0) {
            if self.answers.capacity() == 0 {
                // A KB asked one question is asked several: spare the first doublings.
                self.answers.reserve(FIRST_ANSWERS);
            }
            self.answers.insert(i, (k, answer));
        }
    }

    fn executed(&self, e: TimePointId) -> Option<bool> {
        let i = 2 * e.index();
        let word = *self.executed.get(i / 64)?;
        ((word >> (i % 64)) & 1 == 1).then_some((word >> (i % 64 + 1)) & 1 == 1)
    }

    fn set_executed(&mut self, e: TimePointId, answer: bool, time_points: usize) {
        if self.executed.is_empty() {
            self.executed = vec![0; (2 * time_points).div_ceil(64).max(1)].into_boxed_slice();
        }
        let i = 2 * e.index();
        self.executed[i / 64] |= (1 | (u64::from(answer) << 1)) << (i % 64);
    }
}

/// Room for answers a KB's facts first get.
const FIRST_ANSWERS: usize = 8;

/// Literals whose truth makes `expr` take the value `positive` (`v = d`,
/// `v ≠ d`, `e`, `¬e`, through `¬`, and through `∧` when true, `∨` and `→`
/// when false), to force into a witness, written into `out` (cleared first);
/// false when the constraint is not of that shape.
fn forcing(expr: &Expr, positive: bool, out: &mut Vec<Force>) -> bool {
    fn go(e: &Expr, positive: bool, out: &mut Vec<Force>) -> bool {
        match (e, positive) {
            (Expr::Assign(v, d), true) => out.push(Force::Value(*v, *d)),
            (Expr::Assign(v, d), false) => out.push(Force::NotValue(*v, *d)),
            (Expr::Time(t), p) => out.push(Force::Time(*t, p)),
            (Expr::Not(inner), p) => return go(inner, !p, out),
            (Expr::And(parts), true) | (Expr::Or(parts), false) => return parts.iter().all(|x| go(x, positive, out)),
            (Expr::Implies(a, b), false) => return go(a, true, out) && go(b, false, out),
            _ => return false,
        }
        true
    }
    out.clear();
    go(expr, positive, out)
}

/// A clock in nanoseconds, given by the caller to measure time inside the solver.
pub type Clock = Box<dyn FnMut() -> u64 + Send>;

/// One solver for all knowledge bases of a task, with their query cache.
pub struct Reasoner {
    solver: Solver<'static>,
    encoding: Encoding,
    engine: Engine,
    witnesses: Witnesses,
    cores: Cores,
    exact: Option<Exact>,
    /// Per constraint: is it a time point atom, and which (computed on first use)?
    time_atoms: Vec<Option<Option<TimePointId>>>,
    /// Time points each constraint asserts as a top-level conjunct (computed on first use).
    asserted: Vec<Option<Box<[TimePointId]>>>,
    model_values: Vec<u32>,
    /// The time point of each extra literal of the current `suc` call.
    unexecuted_of_extra: Vec<TimePointId>,
    model_times: Vec<bool>,
    clock: Option<Clock>,
    kbs: Vec<Box<[ConstraintId]>>,
    /// The [`super::cores::signature`] of each KB's constraints, by KB id.
    kb_sigs: Vec<u64>,
    /// The KBs by a hash of their constraints: the first KB of each hash
    /// (the constraints are kept once, in `kbs`, and growing the index moves
    /// no more than two words per KB).
    kb_index: FastMap<u64, KbId>,
    /// The other KBs of a hash already in `kb_index` (rare).
    kb_collisions: FastMap<u64, Vec<KbId>>,
    /// The cached answers, by KB id.
    facts: Vec<KbFacts>,
    edits: FastMap<(KbId, ConstraintId, bool), KbId>,
    assumptions: Vec<Lit>,
    /// The literals a repair forces, kept so that a repair allocates nothing.
    force: Vec<Force>,
    stats: ReasonerStats,
    trace: Option<Vec<TraceEntry>>,
    /// An estimate of the bytes of the KBs, edits and answers kept ([`Reasoner::stored`]).
    stored: usize,
}

/// Estimated bytes of one kept KB besides its constraints: its handle and
/// allocation, index entry and facts.
const KB_BYTES: usize = 112;

impl Reasoner {
    /// A reasoner over the vocabulary of `language` (base clauses only), with
    /// the default engine ([`Engine::Auto`]).
    pub fn new(language: &Language) -> Self {
        let mut solver = Solver::new();
        let encoding = Encoding::new(&mut solver, language.vocabulary());
        let mut r = Reasoner {
            solver,
            encoding,
            engine: Engine::Witness,
            witnesses: Witnesses::new(language.vocabulary()),
            cores: Cores::default(),
            exact: None,
            asserted: Vec::new(),
            time_atoms: Vec::new(),
            model_values: Vec::new(),
            unexecuted_of_extra: Vec::new(),
            model_times: Vec::new(),
            clock: None,
            kbs: Vec::new(),
            kb_sigs: Vec::new(),
            kb_index: FastMap::default(),
            kb_collisions: FastMap::default(),
            facts: Vec::new(),
            edits: FastMap::default(),
            assumptions: Vec::new(),
            force: Vec::new(),
            stats: ReasonerStats::default(),
            trace: None,
            stored: 0,
        };
        r.kb(std::iter::empty());
        // Auto never fails: it falls back to the witness engine.
        let _ = r.set_engine(language, Engine::Auto);
        r
    }

    /// A reasoner with the given engine; [`Engine::Exact`] is refused for a
    /// task with more than [`super::EXACT_MAX_ASSIGNMENTS`] total assignments.
    pub fn with_engine(language: &Language, engine: Engine) -> Result<Self> {
        let mut r = Reasoner::new(language);
        r.set_engine(language, engine)?;
        Ok(r)
    }

    /// Change the engine; cached answers stay (every engine gives the same answers).
    pub fn set_engine(&mut self, language: &Language, engine: Engine) -> Result<()> {
        let voc = language.vocabulary();
        let resolved = match engine {
            Engine::Auto if exact::assignments(voc) <= super::EXACT_MAX_ASSIGNMENTS => Engine::Exact,
            Engine::Auto => Engine::Witness,
            e => e,
        };
        if resolved == Engine::Exact && self.exact.is_none() {
            self.exact = Some(Exact::new(voc)?);
        }
        self.engine = resolved;
        Ok(())
    }

    /// The engine in use (`Auto` resolved to the one it chose).
    pub fn engine(&self) -> Engine {
        self.engine
    }

    /// Give a clock (nanoseconds) to measure the time spent inside the solver
    /// ([`ReasonerStats::solver_nanos`]); the core never reads a clock itself.
    pub fn set_clock(&mut self, clock: Option<Clock>) {
        self.clock = clock;
    }

    /// Intern the knowledge base holding exactly these constraints.
    pub fn kb(&mut self, constraints: impl IntoIterator<Item = ConstraintId>) -> KbId {
        let mut v: Vec<ConstraintId> = constraints.into_iter().collect();
        v.sort_unstable();
        v.dedup();
        let h = {
            use std::hash::{Hash, Hasher};
            let mut h = super::hash::FastHasher::default();
            v.hash(&mut h);
            h.finish()
        };
        let same = |kbs: &[Box<[ConstraintId]>], id: KbId| *kbs[id.0 as usize] == *v;
        let first = self.kb_index.get(&h).copied();
        if let Some(id) = first {
            if same(&self.kbs, id) {
                return id;
            }
            if let Some(&id) = self.kb_collisions.get(&h).and_then(|ids| ids.iter().find(|&&id| same(&self.kbs, id))) {
                return id;
            }
        }
        // Past the limit, KBs still work but share no more cache entries.
        let id = KbId(self.kbs.len() as u32);
        if self.kbs.len() < MAX_KBS {
            match first {
                None => {
                    self.kb_index.insert(h, id);
                }
                Some(_) => self.kb_collisions.entry(h).or_default().push(id),
            }
        }
        self.stored += KB_BYTES + 4 * v.len();
        self.kb_sigs.push(super::cores::signature(v.iter().map(|c| c.index())));
        self.kbs.push(v.into_boxed_slice());
        id
    }

    /// The empty knowledge base.
    pub fn empty_kb(&self) -> KbId {
        KbId(0)
    }

    /// The constraints of a knowledge base, sorted.
    pub fn constraints(&self, kb: KbId) -> &[ConstraintId] {
        &self.kbs[kb.0 as usize]
    }

    /// `in(c)`: is `c` an explicit member?
    pub fn contains(&self, kb: KbId, c: ConstraintId) -> bool {
        self.constraints(kb).binary_search(&c).is_ok()
    }

    /// The KB with `c` added (`add`) or removed.
    pub fn edit(&mut self, kb: KbId, c: ConstraintId, add: bool) -> KbId {
        if let Some(&r) = self.edits.get(&(kb, c, add)) {
            return r;
        }
        let cs = self.constraints(kb);
        let next: Vec<ConstraintId> = if add {
            cs.iter().copied().chain(std::iter::once(c)).collect()
        } else {
            cs.iter().copied().filter(|&x| x != c).collect()
        };
        let r = self.kb(next);
        self.edits.insert((kb, c, add), r);
        self.stored += 24;
        r
    }

    /// Is the KB consistent (`¬entailed(false)`)?
    pub fn consistent(&mut self, language: &Language, kb: KbId) -> bool {
        self.ask(language, kb, Query::Consistent)
    }

    /// `entailed(c)`: `KB ⊨ c`.
    pub fn entails(&mut self, language: &Language, kb: KbId, c: ConstraintId) -> bool {
        self.ask(language, kb, Query::Entails(c))
    }

    /// `sat(c)`: is `KB ∧ c` satisfiable?
    pub fn satisfiable(&mut self, language: &Language, kb: KbId, c: ConstraintId) -> bool {
        self.ask(language, kb, Query::Satisfiable(c))
    }

    /// `KB ⊨ e`: has time point `e` been executed?
    pub fn executed(&mut self, language: &Language, kb: KbId, e: TimePointId) -> bool {
        self.ask(language, kb, Query::Executed(e))
    }

    /// `KB ⊨ suc`: with `X = {e : KB ⊨ e}`, is `KB ∧ ⋀_{e∉X} ¬guard(e)` satisfiable?
    pub fn success(&mut self, language: &Language, kb: KbId) -> bool {
        self.ask(language, kb, Query::Success)
    }

    /// Is `KB ∧ ⋀ assignments` satisfiable? Not cached (used to enumerate subplans).
    pub fn satisfiable_with(&mut self, language: &Language, kb: KbId, assignments: &[(VarId, u32)]) -> bool {
        if !self.consistent(language, kb) {
            return false;
        }
        self.stats.queries += 1;
        let answer = match self.engine {
            Engine::Exact => {
                self.stats.exact_answers += 1;
                let ex = self.exact.as_mut().expect("exact engine without tables");
                ex.prepare_kb(language, kb, &self.kbs[kb.0 as usize]);
                let mut rows: Vec<u64> = ex.kb().to_vec();
                for &(v, d) in assignments {
                    for (x, y) in rows.iter_mut().zip(ex.value(v, d)) {
                        *x &= y;
                    }
                }
                rows.iter().any(|&x| x != 0)
            }
            engine => {
                let mut m = if engine == Engine::Witness { self.witness_kb(language, kb) } else { 0 };
                for &(v, d) in assignments {
                    m &= self.witnesses.value(v, d);
                }
                if m != 0 {
                    self.stats.witness_answers += 1;
                    true
                } else {
                    let extra: Vec<Lit> = assignments.iter().map(|&(v, d)| self.encoding.value_lit(v, d)).collect();
                    self.solve(language, kb, &extra, None)
                }
            }
        };
        if let Some(t) = &mut self.trace {
            t.push(TraceEntry { kb, query: TracedQuery::SatisfiableWith(assignments.to_vec()), answer });
        }
        answer
    }

    /// The answer to `query` about `kb` if it is cached — no computation,
    /// nothing counted (`entailed(e)` of a time point is cached as
    /// [`Query::Executed`]). A caller answering many questions at once asks
    /// this first, so that a known "no" spares it the others' computations.
    pub fn known(&self, kb: KbId, query: Query) -> Option<bool> {
        let facts = self.facts.get(kb.0 as usize)?;
        match query {
            Query::Consistent => facts.consistent,
            Query::Success => facts.success,
            Query::Executed(e) => facts.executed(e),
            Query::Entails(c) => facts.answer(c, false),
            Query::Satisfiable(c) => facts.answer(c, true),
        }
    }

    /// The cached answer, if any.
    fn cached(&mut self, kb: KbId, query: Query) -> Option<bool> {
        let facts = self.facts.get(kb.0 as usize);
        match query {
            Query::Consistent => facts.and_then(|f| f.consistent),
            Query::Success => facts.and_then(|f| f.success),
            Query::Executed(e) => facts.and_then(|f| f.executed(e)),
            Query::Entails(c) => facts.and_then(|f| f.answer(c, false)),
            Query::Satisfiable(c) => facts.and_then(|f| f.answer(c, true)),
        }
    }

    fn remember(&mut self, kb: KbId, query: Query, answer: bool, time_points: usize) {
        let i = kb.0 as usize;
        if i >= self.facts.len() {
            self.facts.resize_with(i + 1, KbFacts::default);
        }
        let f = &mut self.facts[i];
        self.stored += 8;
        match query {
            Query::Consistent => f.consistent = Some(answer),
            Query::Success => f.success = Some(answer),
            Query::Executed(e) => f.set_executed(e, answer, time_points),
            Query::Entails(c) => f.set_answer(c, false, answer),
            Query::Satisfiable(c) => f.set_answer(c, true, answer),
        }
    }

    /// The time point `e` when constraint `c` is the atom `e` itself (computed once).
    fn time_atom(&mut self, language: &Language, c: ConstraintId) -> Option<TimePointId> {
        let i = c.index();
        if i >= self.time_atoms.len() {
            self.time_atoms.resize(i + 1, None);
        }
        *self.time_atoms[i].get_or_insert_with(|| match language.constraint(c).expr {
            Expr::Time(e) => Some(e),
            _ => None,
        })
    }

    /// Answer a query, from the cache when possible. `entailed(e)` for a time
    /// point `e` is the query `KB ⊨ e` and is answered (and cached) as `Executed(e)`.
    pub fn ask(&mut self, language: &Language, kb: KbId, query: Query) -> bool {
        let query = match query {
            Query::Entails(c) if self.engine != Engine::Sat => match self.time_atom(language, c) {
                Some(e) => Query::Executed(e),
                None => query,
            },
            q => q,
        };
        self.stats.queries += 1;
        if let Some(a) = self.cached(kb, query) {
            self.stats.cache_hits += 1;
            return a;
        }
        if let (Query::Executed(e), Engine::Witness | Engine::Exact) = (query, self.engine) {
            return self.executed_row(language, kb, e);
        }
        let answer = self.compute(language, kb, query);
        self.remember(kb, query, answer, language.vocabulary().time_points().len());
        if let Some(t) = &mut self.trace {
            t.push(TraceEntry { kb, query: TracedQuery::Query(query), answer });
        }
        answer
    }

    /// `KB ⊨ e` for every time point at once (the witness and exact engines),
    /// recorded as one query each; returns the answer for `asked`.
    fn executed_row(&mut self, language: &Language, kb: KbId, asked: TimePointId) -> bool {
        let n = language.vocabulary().time_points().len();
        // The consistency test comes first, as for any query.
        let consistent = self.consistent(language, kb);
        let witness = consistent && self.engine == Engine::Witness;
        // Time points a constraint of the KB asserts outright (witness engine only).
        let mut asserted = vec![false; n];
        if witness {
            for i in 0..self.kbs[kb.0 as usize].len() {
                let c = self.kbs[kb.0 as usize][i];
                for &t in self.asserted_by(language, c) {
                    asserted[t.index()] = true;
                }
            }
        }
        let mut answer = false;
        for (i, &syntactic) in asserted.iter().enumerate() {
            let e = TimePointId::new(i as u32);
            let q = Query::Executed(e);
            let a = match self.cached(kb, q) {
                Some(a) => a,
                None => {
                    // Answered now although not asked yet: counted as asked (and as a cache hit when it is).
                    if e != asked {
                        self.stats.queries += 1;
                    }
                    let a = if !consistent {
                        true
                    } else if witness {
                        self.executed_by_witness(language, kb, e, syntactic)
                    } else {
                        self.compute(language, kb, q)
                    };
                    self.remember(kb, q, a, n);
                    if let Some(t) = &mut self.trace {
                        t.push(TraceEntry { kb, query: TracedQuery::Query(q), answer: a });
                    }
                    a
                }
            };
            if e == asked {
                answer = a;
            }
        }
        answer
    }

    /// Start recording every query answered without the cache (a cache miss,
    /// and every [`Reasoner::satisfiable_with`]), in the order answered: a
    /// query's sub-queries (the consistency test before any other query, the
    /// `Executed` queries of `Success`) come before it. Off by default; when
    /// off it costs one branch per cache miss.
    pub fn enable_trace(&mut self) {
        if self.trace.is_none() {
            self.trace = Some(Vec::new());
        }
    }

    /// The queries recorded since [`Reasoner::enable_trace`] (empty when the trace is off).
    pub fn trace(&self) -> &[TraceEntry] {
        self.trace.as_deref().unwrap_or(&[])
    }

    /// Take the recorded queries, leaving the trace on and empty.
    pub fn take_trace(&mut self) -> Vec<TraceEntry> {
        self.trace.as_mut().map(std::mem::take).unwrap_or_default()
    }

    fn compute(&mut self, language: &Language, kb: KbId, query: Query) -> bool {
        // An inconsistent KB entails everything and satisfies nothing.
        if query != Query::Consistent && !self.consistent(language, kb) {
            return matches!(query, Query::Entails(_) | Query::Executed(_));
        }
        match self.engine {
            Engine::Exact => self.compute_exact(language, kb, query),
            Engine::Witness => self.compute_witness(language, kb, query),
            Engine::Sat | Engine::Auto => self.compute_sat(language, kb, query),
        }
    }

    /// The time points `e` of the KB's consistent successors not executed: `X` of `suc`.
    fn unexecuted(&mut self, language: &Language, kb: KbId) -> Vec<TimePointId> {
        let n = language.vocabulary().time_points().len();
        let mut out = Vec::with_capacity(n);
        // Every answer cached (the usual case: the KB's row is answered at
        // once): read them off the row, counted as the cache hits they are.
        if let Some(f) = self.facts.get(kb.index()) {
            let all = (0..n).all(|i| {
                let e = TimePointId::new(i as u32);
                match f.executed(e) {
                    Some(false) => {
                        out.push(e);
                        true
                    }
                    Some(true) => true,
                    None => false,
                }
            });
            if all {
                self.stats.queries += n as u64;
                self.stats.cache_hits += n as u64;
                return out;
            }
            out.clear();
        }
        for i in 0..n {
            let e = TimePointId::new(i as u32);
            if !self.executed(language, kb, e) {
                out.push(e);
            }
        }
        out
    }

    /// One solver call per query (the first release's engine).
    fn compute_sat(&mut self, language: &Language, kb: KbId, query: Query) -> bool {
        match query {
            Query::Consistent => self.solve(language, kb, &[], None),
            Query::Entails(c) => {
                let l = self.lit(language, c);
                !self.solve(language, kb, &[!l], None)
            }
            Query::Satisfiable(c) => {
                let l = self.lit(language, c);
                self.solve(language, kb, &[l], None)
            }
            Query::Executed(e) => {
                let l = self.encoding.time_lit(e);
                !self.solve(language, kb, &[!l], None)
            }
            Query::Success => {
                let voc = language.vocabulary();
                let extra: Vec<Lit> = self
                    .unexecuted(language, kb)
                    .into_iter()
                    .map(|e| self.encoding.not_guard_lit(&mut self.solver, e, voc))
                    .collect();
                self.solve(language, kb, &extra, None)
            }
        }
    }

    /// Truth tables: no solver.
    fn compute_exact(&mut self, language: &Language, kb: KbId, query: Query) -> bool {
        let unexecuted = if query == Query::Success { self.unexecuted(language, kb) } else { Vec::new() };
        self.stats.exact_answers += 1;
        let ex = self.exact.as_mut().expect("exact engine without tables");
        ex.prepare_kb(language, kb, &self.kbs[kb.0 as usize]);
        match query {
            Query::Consistent => ex.kb().iter().any(|&x| x != 0),
            Query::Entails(c) => {
                ex.prepare_constraint(language, c);
                !exact::escapes(ex.kb(), ex.constraint(c))
            }
            Query::Satisfiable(c) => {
                ex.prepare_constraint(language, c);
                exact::meets(ex.kb(), ex.constraint(c))
            }
            Query::Executed(e) => !exact::escapes(ex.kb(), ex.time(e)),
            Query::Success => {
                let mut rows: Vec<u64> = ex.kb().to_vec();
                for e in unexecuted {
                    for (x, y) in rows.iter_mut().zip(ex.not_guard(e)) {
                        *x &= y;
                    }
                }
                rows.iter().any(|&x| x != 0)
            }
        }
    }

    /// The kept witnesses that satisfy the KB.
    fn witness_kb(&mut self, language: &Language, kb: KbId) -> u128 {
        self.witnesses.kb(language, kb, &self.kbs[kb.0 as usize])
    }

    /// The time points constraint `c` asserts as top-level conjuncts (computed once).
    fn asserted_by(&mut self, language: &Language, c: ConstraintId) -> &[TimePointId] {
        let j = c.index();
        if j >= self.asserted.len() {
            self.asserted.resize(j + 1, None);
        }
        self.asserted[j].get_or_insert_with(|| {
            let parts: &[Expr] = match &language.constraint(c).expr {
                Expr::And(parts) => parts,
                other => std::slice::from_ref(other),
            };
            parts.iter().filter_map(|p| if let Expr::Time(t) = p { Some(*t) } else { None }).collect()
        })
    }

    /// Does a member of the KB assert `e` as a top-level conjunct?
    fn asserts(&mut self, language: &Language, kb: KbId, e: TimePointId) -> bool {
        for i in 0..self.kbs[kb.0 as usize].len() {
            let c = self.kbs[kb.0 as usize][i];
            if self.asserted_by(language, c).contains(&e) {
                return true;
            }
        }
        false
    }

    /// Has the KB a model where constraint `c` is `value`? (`sat(c)` for true,
    /// `¬entailed(c)` for false; `query` is the one asked, `kb_mask` the KB's
    /// witnesses.) Witnesses, then cores, then a repaired witness, then the solver.
    fn model_where(
        &mut self,
        language: &Language,
        kb: KbId,
        kb_mask: u128,
        c: ConstraintId,
        value: bool,
        query: Query,
    ) -> bool {
        let rows = self.witnesses.constraint(language, c);
        if kb_mask & if value { rows } else { !rows } != 0 {
            self.stats.witness_answers += 1;
            return true;
        }
        if self.core_settles(language, query, kb, &[]) {
            self.stats.core_answers += 1;
            return false;
        }
        let expr = &language.constraint(c).expr;
        let mut force = std::mem::take(&mut self.force);
        let repaired = forcing(expr, value, &mut force)
            && self.witnesses.repair(language, kb, kb_mask, &self.kbs[kb.0 as usize], &force, expr, !value);
        self.force = force;
        if repaired {
            self.stats.witness_answers += 1;
            return true;
        }
        let l = self.lit(language, c);
        self.solve(language, kb, &[if value { l } else { !l }], Some(query))
    }

    /// `KB ⊨ e` with the witness engine (the KB consistent; `asserted`: a
    /// member asserts `e`): syntax, witnesses, cores, a repaired witness, then the solver.
    fn executed_by_witness(&mut self, language: &Language, kb: KbId, e: TimePointId, asserted: bool) -> bool {
        let q = Query::Executed(e);
        if asserted {
            self.stats.syntactic_answers += 1;
            return true;
        }
        let kb_mask = self.witness_kb(language, kb);
        if kb_mask & !self.witnesses.time(e) != 0 {
            self.stats.witness_answers += 1;
            return false;
        }
        if self.core_settles(language, q, kb, &[]) {
            self.stats.core_answers += 1;
            return true;
        }
        let goal = Expr::Time(e);
        if self.witnesses.repair(language, kb, kb_mask, &self.kbs[kb.0 as usize], &[Force::Time(e, false)], &goal, true)
        {
            self.stats.witness_answers += 1;
            return false;
        }
        let l = self.encoding.time_lit(e);
        !self.solve(language, kb, &[!l], Some(q))
    }

    /// Witnesses, cores and syntax first; the solver for the rest.
    fn compute_witness(&mut self, language: &Language, kb: KbId, query: Query) -> bool {
        let kb_mask = self.witness_kb(language, kb);
        match query {
            Query::Consistent => {
                if kb_mask != 0 {
                    self.stats.witness_answers += 1;
                    return true;
                }
                if self.core_settles(language, Query::Consistent, kb, &[]) {
                    self.stats.core_answers += 1;
                    return false;
                }
                self.solve(language, kb, &[], Some(Query::Consistent))
            }
            Query::Entails(c) => {
                if self.contains(kb, c) {
                    self.stats.syntactic_answers += 1;
                    return true;
                }
                !self.model_where(language, kb, kb_mask, c, false, query)
            }
            Query::Satisfiable(c) => self.model_where(language, kb, kb_mask, c, true, query),
            Query::Executed(e) => {
                let asserted = self.asserts(language, kb, e);
                self.executed_by_witness(language, kb, e, asserted)
            }
            Query::Success => {
                let voc = language.vocabulary();
                let unexecuted = self.unexecuted(language, kb);
                let mut m = self.witness_kb(language, kb);
                for &e in &unexecuted {
                    m &= self.witnesses.not_guard(voc, e);
                }
                if m != 0 {
                    self.stats.witness_answers += 1;
                    return true;
                }
                if self.core_settles(language, Query::Success, kb, &unexecuted) {
                    self.stats.core_answers += 1;
                    return false;
                }
                let extra: Vec<Lit> =
                    unexecuted.iter().map(|&e| self.encoding.not_guard_lit(&mut self.solver, e, voc)).collect();
                self.unexecuted_of_extra = unexecuted;
                self.solve(language, kb, &extra, Some(Query::Success))
            }
        }
    }

    /// Does a kept core of `query` settle it for the KB? A core not yet
    /// verified is verified now, by one call under its literals alone (the
    /// members' activation literals and, for a core of the query itself, the
    /// query's extra literals): a core that passes is marked, one that fails
    /// is dropped (its model kept as a witness) and the next is tried.
    fn core_settles(&mut self, language: &Language, query: Query, kb: KbId, unexecuted: &[TimePointId]) -> bool {
        let sigs = [self.kb_sigs[kb.0 as usize], super::cores::signature(unexecuted.iter().map(|e| e.index()))];
        while let Some(i) = self.cores.find(query, &self.kbs[kb.0 as usize], unexecuted, sigs) {
            if self.cores.get(query, i).verified {
                return true;
            }
            if self.refutes(language, query, i) {
                self.cores.mark_verified(query, i);
                return true;
            }
            self.cores.remove(query, i);
        }
        false
    }

    /// Is the core of `query` at position `i` a refutation? One solver call.
    fn refutes(&mut self, language: &Language, query: Query, i: usize) -> bool {
        let core = self.cores.get(query, i);
        let (members, unexecuted) = (core.members.clone(), core.unexecuted.clone());
        let mut lits = std::mem::take(&mut self.assumptions);
        lits.clear();
        for &c in members.iter() {
            lits.push(self.lit(language, c));
        }
        match query {
            Query::Consistent => {}
            Query::Entails(c) => {
                let l = self.lit(language, c);
                lits.push(!l);
            }
            Query::Satisfiable(c) => {
                let l = self.lit(language, c);
                lits.push(l);
            }
            Query::Executed(e) => lits.push(!self.encoding.time_lit(e)),
            Query::Success => {
                let voc = language.vocabulary();
                for &e in unexecuted.iter() {
                    lits.push(self.encoding.not_guard_lit(&mut self.solver, e, voc));
                }
            }
        }
        self.solver.assume(&lits);
        self.stats.sat_calls += 1;
        let started = self.clock.as_mut().map(|c| c());
        let sat = self.solver.solve().expect("varisat solve without proof output");
        if let (Some(t0), Some(clock)) = (started, self.clock.as_mut()) {
            self.stats.solver_nanos += clock().saturating_sub(t0);
        }
        if sat {
            // Any total assignment is a witness for the KBs it satisfies.
            self.keep_model();
        }
        self.assumptions = lits;
        !sat
    }

    fn lit(&mut self, language: &Language, c: ConstraintId) -> Lit {
        let expr = &language.constraint(c).expr;
        self.encoding.constraint_lit(&mut self.solver, c, expr)
    }

    /// SAT(KB ∧ extra) with the KB's activation literals as assumptions. With
    /// the witness engine, a model is kept as a witness, and an unsatisfiable
    /// core as a core of `core_query` (of `Consistent` when it does not use `extra`).
    fn solve(&mut self, language: &Language, kb: KbId, extra: &[Lit], core_query: Option<Query>) -> bool {
        let mut assumptions = std::mem::take(&mut self.assumptions);
        assumptions.clear();
        for i in 0..self.kbs[kb.0 as usize].len() {
            let c = self.kbs[kb.0 as usize][i];
            assumptions.push(self.lit(language, c));
        }
        let members = assumptions.len();
        assumptions.extend_from_slice(extra);
        self.solver.assume(&assumptions);
        self.stats.sat_calls += 1;
        let started = self.clock.as_mut().map(|c| c());
        // Without proof output varisat's solve cannot fail.
        let answer = self.solver.solve().expect("varisat solve without proof output");
        if let (Some(t0), Some(clock)) = (started, self.clock.as_mut()) {
            self.stats.solver_nanos += clock().saturating_sub(t0);
        }
        if self.engine == Engine::Witness {
            if answer {
                self.keep_model_of(language, kb);
            } else if let Some(q) = core_query {
                self.keep_core(q, kb, &assumptions, members);
            }
        }
        self.assumptions = assumptions;
        answer
    }

    /// Keep the solver's last model, a model of `kb`, as a witness (the KB's
    /// mask kept current, [`Witnesses::insert_model_of`]).
    fn keep_model_of(&mut self, language: &Language, kb: KbId) {
        if let Some(model) = self.solver.model() {
            self.encoding.read_model(&model, &mut self.model_values, &mut self.model_times);
            let members = &self.kbs[kb.0 as usize];
            self.witnesses.insert_model_of(language, &self.model_values, &self.model_times, kb, members);
        }
    }

    /// Keep the solver's last model as a witness.
    fn keep_model(&mut self) {
        if let Some(model) = self.solver.model() {
            self.encoding.read_model(&model, &mut self.model_values, &mut self.model_times);
            self.witnesses.insert(&self.model_values, &self.model_times);
        }
    }

    /// After `assumptions` (the KB's `members` activation literals, then the
    /// query's extra literals) were refuted, keep a core for `query`. varisat's
    /// failed core is not always a refutation on its own (seen on random
    /// tasks), so a core smaller than the assumptions is kept unverified and
    /// checked by one more call when it first settles a query
    /// ([`Reasoner::core_settles`]); a core never used costs no call.
    fn keep_core(&mut self, query: Query, kb: KbId, assumptions: &[Lit], members: usize) {
        // Which members and extra literals a set of literals stands for (a
        // literal may stand for a member and an extra literal at once: count both).
        let lits: &[Lit] = self.solver.failed_core().unwrap_or(&[]);
        let mut used_extra = false;
        let (mut cs, mut ts) = (Vec::new(), Vec::new());
        for l in lits {
            for (i, a) in assumptions.iter().enumerate() {
                if a == l {
                    if i < members {
                        cs.push(self.kbs[kb.0 as usize][i]);
                    } else {
                        used_extra = true;
                        if query == Query::Success {
                            ts.push(self.unexecuted_of_extra[i - members]);
                        }
                    }
                }
            }
        }
        let verified = lits.len() >= assumptions.len();
        cs.sort_unstable();
        cs.dedup();
        ts.sort_unstable();
        ts.dedup();
        let core = Core::new(cs.into(), ts.into(), verified);
        self.cores.keep(if used_extra { query } else { Query::Consistent }, core);
    }

    /// Counters so far.
    pub fn stats(&self) -> ReasonerStats {
        ReasonerStats { kbs: self.kbs.len(), clauses: self.encoding.clauses, ..self.stats }
    }

    /// Start again from the base clauses with only the KBs of `keep` (sorted,
    /// without repeats), which get new ids in the same order — the empty KB
    /// stays `KbId(0)` — and return them, one per kept KB. Every cached
    /// answer, witness, core and learnt clause goes (they only save work;
    /// no later answer changes); the engine, the clock and the counters stay.
    /// `None`, and nothing changed, while a trace is kept: its entries name
    /// KBs by id ([`Reasoner::enable_trace`]).
    pub fn compact(&mut self, language: &Language, keep: &[KbId]) -> Option<Vec<KbId>> {
        if self.trace.is_some() {
            return None;
        }
        let mut fresh = Reasoner::new(language);
        if fresh.engine != self.engine {
            // The engine was accepted for this task before, so it is again.
            fresh.set_engine(language, self.engine).ok()?;
        }
        fresh.clock = self.clock.take();
        fresh.stats = self.stats;
        let renamed = keep.iter().map(|&kb| fresh.kb(self.constraints(kb).iter().copied())).collect();
        *self = fresh;
        Some(renamed)
    }

    /// An estimate of the bytes the reasoner keeps for its KBs, their edits
    /// and its remembered answers (the solver's clauses aside): what a
    /// search's storage limit counts (`docs/algorithm.md`, "Limits").
    pub fn stored(&self) -> usize {
        self.stored
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::{ConstraintKind, Expr, Vocabulary};

    #[test]
    fn trace_records_cache_misses_in_order_and_is_off_by_default() {
        let mut voc = Vocabulary::new();
        let x = voc.add_variable("x", &["a", "b"]).unwrap();
        let mut lang = Language::new(voc, &["A"]).unwrap();
        let a = lang.intern(&Expr::Assign(x, 0), ConstraintKind::Task).unwrap();
        let b = lang.intern(&Expr::Assign(x, 1), ConstraintKind::Task).unwrap();
        let mut r = Reasoner::new(&lang);
        let kb = r.kb([a]);
        assert!(r.entails(&lang, kb, a));
        assert!(r.trace().is_empty());
        r.enable_trace();
        assert!(!r.satisfiable(&lang, kb, b));
        assert!(!r.satisfiable(&lang, kb, b)); // a cache hit: not recorded
        assert!(r.satisfiable_with(&lang, kb, &[(x, 0)]));
        let sat = |q| TracedQuery::Query(q);
        assert_eq!(
            r.take_trace(),
            [
                TraceEntry { kb, query: sat(Query::Satisfiable(b)), answer: false },
                TraceEntry { kb, query: TracedQuery::SatisfiableWith(vec![(x, 0)]), answer: true },
            ]
        );
        let kb2 = r.kb([a, b]);
        assert!(!r.consistent(&lang, kb2));
        assert!(r.entails(&lang, kb2, b));
        // The consistency test comes first; an inconsistent KB entails everything.
        assert_eq!(
            r.trace(),
            [
                TraceEntry { kb: kb2, query: sat(Query::Consistent), answer: false },
                TraceEntry { kb: kb2, query: sat(Query::Entails(b)), answer: true },
            ]
        );
    }
}
