//! The exact engine: truth tables as bitsets over every total assignment of
//! a small task (decision values × time points), so that every query is a
//! few word operations and the solver is never called (`docs/algorithm.md`,
//! "The KB query engine"). Row `r` assigns variable `v` the value
//! `(r / stride_v) mod |dom(v)|` and time point `e` the bit `V + e` of the
//! mixed-radix number `r`.

use super::engine::EXACT_MAX_ASSIGNMENTS;
use super::reasoner::KbId;
use crate::error::{Error, Result};
use crate::logic::{ConstraintId, Expr, Language, TimePointId, VarId, Vocabulary};

/// A set of rows, one bit each.
type Rows = Box<[u64]>;

/// The truth tables of one task.
pub(crate) struct Exact {
    words: usize,
    /// Every row.
    all: Rows,
    /// `values[v][d]`: rows where `v = d`.
    values: Vec<Vec<Rows>>,
    /// `times[e]`: rows where `e` holds.
    times: Vec<Rows>,
    /// Rows where `guard(e)` is false.
    not_guards: Vec<Rows>,
    /// Rows of each constraint, computed on first use.
    constraints: Vec<Option<Rows>>,
    /// The last knowledge base asked about and its rows.
    last_kb: Option<(KbId, Rows)>,
}

/// The number of total assignments of a vocabulary (saturating).
pub fn assignments(vocabulary: &Vocabulary) -> u64 {
    let mut n: u64 = 1;
    for v in vocabulary.variables() {
        n = n.saturating_mul(v.values.len() as u64);
    }
    for _ in vocabulary.time_points() {
        n = n.saturating_mul(2);
    }
    n
}

fn and(a: &[u64], b: &[u64]) -> Rows {
    a.iter().zip(b).map(|(x, y)| x & y).collect()
}

fn or(a: &[u64], b: &[u64]) -> Rows {
    a.iter().zip(b).map(|(x, y)| x | y).collect()
}

/// Is some row in `a` and in `b`?
pub(crate) fn meets(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).any(|(x, y)| x & y != 0)
}

/// Is some row in `a` and not in `b`?
pub(crate) fn escapes(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).any(|(x, y)| x & !y != 0)
}

impl Exact {
    /// The tables of a vocabulary, refused past [`EXACT_MAX_ASSIGNMENTS`] rows.
    pub fn new(vocabulary: &Vocabulary) -> Result<Self> {
        let rows = assignments(vocabulary);
        if rows > EXACT_MAX_ASSIGNMENTS {
            return Err(Error::limit(
                "engine",
                format!(
                    "the exact engine takes at most {EXACT_MAX_ASSIGNMENTS} total assignments; this task has {}",
                    if rows == u64::MAX { "more than 2^64".to_string() } else { rows.to_string() }
                ),
            ));
        }
        let n = rows as usize;
        let words = n.div_ceil(64);
        let empty = || vec![0u64; words].into_boxed_slice();
        let set = |m: &mut Rows, r: usize| m[r / 64] |= 1 << (r % 64);
        let mut all = empty();
        let mut values: Vec<Vec<Rows>> =
            vocabulary.variables().iter().map(|v| v.values.iter().map(|_| empty()).collect()).collect();
        let mut times: Vec<Rows> = vocabulary.time_points().iter().map(|_| empty()).collect();
        for r in 0..n {
            set(&mut all, r);
            let mut rest = r;
            for (v, var) in vocabulary.variables().iter().enumerate() {
                let d = var.values.len();
                set(&mut values[v][rest % d], r);
                rest /= d;
            }
            for (e, m) in times.iter_mut().enumerate() {
                if (rest >> e) & 1 == 1 {
                    set(m, r);
                }
            }
        }
        let mut exact =
            Exact { words, all, values, times, not_guards: Vec::new(), constraints: Vec::new(), last_kb: None };
        exact.not_guards = (0..vocabulary.time_points().len())
            .map(|e| {
                let guard = Expr::guard(&vocabulary.time_point(TimePointId::new(e as u32)).guard);
                exact.eval(&Expr::Not(Box::new(guard)))
            })
            .collect();
        Ok(exact)
    }

    /// The rows where `v = d`.
    pub fn value(&self, v: VarId, d: u32) -> &[u64] {
        &self.values[v.index()][d as usize]
    }

    /// The rows where `e` holds.
    pub fn time(&self, e: TimePointId) -> &[u64] {
        &self.times[e.index()]
    }

    /// The rows where `guard(e)` is false.
    pub fn not_guard(&self, e: TimePointId) -> &[u64] {
        &self.not_guards[e.index()]
    }

    fn eval(&self, expr: &Expr) -> Rows {
        match expr {
            Expr::True => self.all.clone(),
            Expr::False => vec![0; self.words].into_boxed_slice(),
            Expr::Assign(v, d) => self.value(*v, *d).into(),
            Expr::Time(e) => self.time(*e).into(),
            Expr::Not(c) => self.eval(c).iter().zip(self.all.iter()).map(|(x, a)| !x & a).collect(),
            Expr::And(cs) => cs.iter().fold(self.all.clone(), |m, c| and(&m, &self.eval(c))),
            Expr::Or(cs) => cs.iter().fold(vec![0; self.words].into_boxed_slice(), |m, c| or(&m, &self.eval(c))),
            Expr::Implies(a, b) => {
                let (a, b) = (self.eval(a), self.eval(b));
                a.iter().zip(b.iter()).zip(self.all.iter()).map(|((x, y), all)| (!x | y) & all).collect()
            }
            Expr::Iff(a, b) => {
                let (a, b) = (self.eval(a), self.eval(b));
                a.iter().zip(b.iter()).zip(self.all.iter()).map(|((x, y), all)| !(x ^ y) & all).collect()
            }
        }
    }

    /// Compute the rows of constraint `c` if not yet done.
    pub fn prepare_constraint(&mut self, language: &Language, c: ConstraintId) {
        let i = c.index();
        if i >= self.constraints.len() {
            self.constraints.resize(i + 1, None);
        }
        if self.constraints[i].is_none() {
            self.constraints[i] = Some(self.eval(&language.constraint(c).expr));
        }
    }

    /// The rows of constraint `c` ([`Exact::prepare_constraint`] first).
    pub fn constraint(&self, c: ConstraintId) -> &[u64] {
        self.constraints.get(c.index()).and_then(|m| m.as_deref()).unwrap_or(&[])
    }

    /// Make `kb` the current knowledge base: compute the rows that satisfy all its constraints.
    pub fn prepare_kb(&mut self, language: &Language, kb: KbId, constraints: &[ConstraintId]) {
        if self.last_kb.as_ref().is_some_and(|(k, _)| *k == kb) {
            return;
        }
        let mut rows = self.all.clone();
        for &c in constraints {
            self.prepare_constraint(language, c);
            for (x, y) in rows.iter_mut().zip(self.constraint(c)) {
                *x &= y;
            }
        }
        self.last_kb = Some((kb, rows));
    }

    /// The rows of the current knowledge base ([`Exact::prepare_kb`] first).
    pub fn kb(&self) -> &[u64] {
        self.last_kb.as_ref().map(|(_, r)| &r[..]).unwrap_or(&[])
    }
}
