//! Knowledge bases and the queries on them, answered by one incremental
//! varisat solver under assumptions and cached by (KB, query) — what the
//! paper calls incremental checking and caching ("Performance Optimization").

use super::encoding::Encoding;
use super::hash::FastMap;
use crate::logic::{ConstraintId, Language, TimePointId, VarId};
use varisat::{Lit, Solver};

/// Most distinct knowledge bases one reasoner keeps.
pub const MAX_KBS: usize = 1 << 22;

/// A knowledge base: an interned set of constraints. Copying it is free.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KbId(pub u32);

/// A question about one knowledge base.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

/// One solver for all knowledge bases of a task, with their query cache.
pub struct Reasoner {
    solver: Solver<'static>,
    encoding: Encoding,
    kbs: Vec<Box<[ConstraintId]>>,
    kb_index: FastMap<Box<[ConstraintId]>, KbId>,
    cache: FastMap<(KbId, Query), bool>,
    edits: FastMap<(KbId, ConstraintId, bool), KbId>,
    assumptions: Vec<Lit>,
    stats: ReasonerStats,
    trace: Option<Vec<TraceEntry>>,
}

impl Reasoner {
    /// A reasoner over the vocabulary of `language` (base clauses only).
    pub fn new(language: &Language) -> Self {
        let mut solver = Solver::new();
        let encoding = Encoding::new(&mut solver, language.vocabulary());
        let mut r = Reasoner {
            solver,
            encoding,
            kbs: Vec::new(),
            kb_index: FastMap::default(),
            cache: FastMap::default(),
            edits: FastMap::default(),
            assumptions: Vec::new(),
            stats: ReasonerStats::default(),
            trace: None,
        };
        r.kb(std::iter::empty());
        r
    }

    /// Intern the knowledge base holding exactly these constraints.
    pub fn kb(&mut self, constraints: impl IntoIterator<Item = ConstraintId>) -> KbId {
        let mut v: Vec<ConstraintId> = constraints.into_iter().collect();
        v.sort_unstable();
        v.dedup();
        let key = v.into_boxed_slice();
        if let Some(&id) = self.kb_index.get(&key) {
            return id;
        }
        // Past the limit, KBs still work but share no more cache entries.
        let id = KbId(self.kbs.len() as u32);
        if self.kbs.len() < MAX_KBS {
            self.kb_index.insert(key.clone(), id);
        }
        self.kbs.push(key);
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
        let extra: Vec<Lit> = assignments.iter().map(|&(v, d)| self.encoding.value_lit(v, d)).collect();
        self.stats.queries += 1;
        let answer = self.solve(language, kb, Some(&extra));
        if let Some(t) = &mut self.trace {
            t.push(TraceEntry { kb, query: TracedQuery::SatisfiableWith(assignments.to_vec()), answer });
        }
        answer
    }

    /// Answer a query, from the cache when possible.
    pub fn ask(&mut self, language: &Language, kb: KbId, query: Query) -> bool {
        self.stats.queries += 1;
        if let Some(&a) = self.cache.get(&(kb, query)) {
            self.stats.cache_hits += 1;
            return a;
        }
        let answer = self.compute(language, kb, query);
        self.cache.insert((kb, query), answer);
        if let Some(t) = &mut self.trace {
            t.push(TraceEntry { kb, query: TracedQuery::Query(query), answer });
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
        match query {
            Query::Consistent => self.solve(language, kb, None),
            Query::Entails(c) => {
                let l = self.lit(language, c);
                !self.solve(language, kb, Some(&[!l]))
            }
            Query::Satisfiable(c) => {
                let l = self.lit(language, c);
                self.solve(language, kb, Some(&[l]))
            }
            Query::Executed(e) => {
                let l = self.encoding.time_lit(e);
                !self.solve(language, kb, Some(&[!l]))
            }
            Query::Success => {
                let voc = language.vocabulary();
                let mut extra = Vec::new();
                for i in 0..voc.time_points().len() {
                    let e = TimePointId(i as u32);
                    if !self.executed(language, kb, e) {
                        extra.push(self.encoding.not_guard_lit(&mut self.solver, e, voc));
                    }
                }
                self.solve(language, kb, Some(&extra))
            }
        }
    }

    fn lit(&mut self, language: &Language, c: ConstraintId) -> Lit {
        let expr = &language.constraint(c).expr;
        self.encoding.constraint_lit(&mut self.solver, c, expr)
    }

    /// SAT(KB ∧ extra) with the KB's activation literals as assumptions.
    fn solve(&mut self, language: &Language, kb: KbId, extra: Option<&[Lit]>) -> bool {
        let mut assumptions = std::mem::take(&mut self.assumptions);
        assumptions.clear();
        for i in 0..self.kbs[kb.0 as usize].len() {
            let c = self.kbs[kb.0 as usize][i];
            assumptions.push(self.lit(language, c));
        }
        assumptions.extend_from_slice(extra.unwrap_or(&[]));
        self.solver.assume(&assumptions);
        self.stats.sat_calls += 1;
        // Without proof output varisat's solve cannot fail.
        let answer = self.solver.solve().expect("varisat solve without proof output");
        self.assumptions = assumptions;
        answer
    }

    /// Counters so far.
    pub fn stats(&self) -> ReasonerStats {
        ReasonerStats { kbs: self.kbs.len(), clauses: self.encoding.clauses, ..self.stats }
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
