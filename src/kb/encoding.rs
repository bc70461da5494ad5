//! The SAT encoding of constraints (`docs/algorithm.md`, "Performance
//! Optimization — the SAT layer"): one-hot booleans per decision variable with an always-on
//! exactly-one, a boolean per time point, and Tseitin definitions. Every
//! constraint gets one defining literal `x_c` with `x_c ↔ c`; assuming `x_c`
//! activates `c`, so the defining literal is the constraint's activation
//! literal and a knowledge base is a set of assumptions.

use crate::logic::{ConstraintId, Expr, TimePointId, VarId, Vocabulary};
use varisat::{ExtendFormula, Lit, Solver};

/// Literals of the atoms and defined constraints inside one solver.
pub(crate) struct Encoding {
    /// `value_lits[v][d]` is `v = d`.
    value_lits: Vec<Vec<Lit>>,
    /// `time_lits[e]` is `e` (executed).
    time_lits: Vec<Lit>,
    /// A literal fixed to true.
    truth: Lit,
    /// Defining literal per constraint id (`None` until first used).
    defined: Vec<Option<Lit>>,
    /// `¬guard(e)` per time point, defined on first use.
    not_guards: Vec<Option<Lit>>,
    /// Solver variables of the atoms (and the truth literal): the first ones created.
    base_vars: usize,
    /// Clauses added so far (for statistics).
    pub clauses: usize,
}

impl Encoding {
    /// Add the base clauses (exactly one value per variable) to `solver`.
    pub fn new(solver: &mut Solver<'static>, vocabulary: &Vocabulary) -> Self {
        let truth = solver.new_lit();
        solver.add_clause(&[truth]);
        let mut clauses = 1;
        let mut value_lits = Vec::new();
        for var in vocabulary.variables() {
            let lits: Vec<Lit> = var.values.iter().map(|_| solver.new_lit()).collect();
            solver.add_clause(&lits);
            clauses += 1;
            for i in 0..lits.len() {
                for j in i + 1..lits.len() {
                    solver.add_clause(&[!lits[i], !lits[j]]);
                    clauses += 1;
                }
            }
            value_lits.push(lits);
        }
        let time_lits: Vec<Lit> = vocabulary.time_points().iter().map(|_| solver.new_lit()).collect();
        let base_vars =
            value_lits.iter().flatten().chain(&time_lits).map(|l| l.index()).max().unwrap_or(0).max(truth.index()) + 1;
        Encoding {
            base_vars,
            value_lits,
            time_lits,
            truth,
            defined: Vec::new(),
            not_guards: vec![None; vocabulary.time_points().len()],
            clauses,
        }
    }

    /// The literal of `v = d`.
    pub fn value_lit(&self, v: VarId, d: u32) -> Lit {
        self.value_lits[v.index()][d as usize]
    }

    /// The literal of time point `e`.
    pub fn time_lit(&self, e: TimePointId) -> Lit {
        self.time_lits[e.index()]
    }

    /// The defining (activation) literal of constraint `c`, encoding it on first use.
    pub fn constraint_lit(&mut self, solver: &mut Solver<'static>, c: ConstraintId, expr: &Expr) -> Lit {
        let i = c.index();
        if i >= self.defined.len() {
            self.defined.resize(i + 1, None);
        }
        if let Some(l) = self.defined[i] {
            return l;
        }
        let l = self.define(solver, expr);
        self.defined[i] = Some(l);
        l
    }

    /// Read the decision values and time points of a model the solver returned
    /// (`model` lists the literal true in it for each variable it assigned).
    pub fn read_model(&self, model: &[Lit], values: &mut Vec<u32>, times: &mut Vec<bool>) {
        let base = self.base_vars;
        let mut positive = vec![false; base];
        for l in model.iter().filter(|l| l.index() < base) {
            positive[l.index()] = l.is_positive();
        }
        values.clear();
        for lits in &self.value_lits {
            values.push(lits.iter().position(|l| positive[l.index()] == l.is_positive()).unwrap_or(0) as u32);
        }
        times.clear();
        times.extend(self.time_lits.iter().map(|l| positive[l.index()] == l.is_positive()));
    }

    /// The literal of `¬guard(e)`.
    pub fn not_guard_lit(&mut self, solver: &mut Solver<'static>, e: TimePointId, vocabulary: &Vocabulary) -> Lit {
        if let Some(l) = self.not_guards[e.index()] {
            return l;
        }
        let guard = Expr::guard(&vocabulary.time_point(e).guard);
        let l = !self.define(solver, &guard);
        self.not_guards[e.index()] = Some(l);
        l
    }

    /// A literal equivalent to `expr` (Tseitin).
    fn define(&mut self, solver: &mut Solver<'static>, expr: &Expr) -> Lit {
        match expr {
            Expr::True => self.truth,
            Expr::False => !self.truth,
            Expr::Assign(v, d) => self.value_lits[v.index()][*d as usize],
            Expr::Time(e) => self.time_lits[e.index()],
            Expr::Not(c) => !self.define(solver, c),
            Expr::And(cs) => {
                let parts: Vec<Lit> = cs.iter().map(|c| self.define(solver, c)).collect();
                self.gate(solver, &parts, true)
            }
            Expr::Or(cs) => {
                let parts: Vec<Lit> = cs.iter().map(|c| self.define(solver, c)).collect();
                self.gate(solver, &parts, false)
            }
            Expr::Implies(a, b) => {
                let parts = [!self.define(solver, a), self.define(solver, b)];
                self.gate(solver, &parts, false)
            }
            Expr::Iff(a, b) => {
                let (a, b) = (self.define(solver, a), self.define(solver, b));
                let x = solver.new_lit();
                solver.add_clause(&[!x, !a, b]);
                solver.add_clause(&[!x, a, !b]);
                solver.add_clause(&[x, a, b]);
                solver.add_clause(&[x, !a, !b]);
                self.clauses += 4;
                x
            }
        }
    }

    /// `x ↔ ⋀ parts` (conj) or `x ↔ ⋁ parts`.
    fn gate(&mut self, solver: &mut Solver<'static>, parts: &[Lit], conj: bool) -> Lit {
        let x = solver.new_lit();
        // For a disjunction, x ↔ ⋁p is ¬x ↔ ⋀¬p: the same clauses with polarities flipped.
        let (y, sign) = if conj { (x, false) } else { (!x, true) };
        let lit = |l: Lit| if sign { !l } else { l };
        let mut big = vec![y];
        for &p in parts {
            solver.add_clause(&[!y, lit(p)]);
            big.push(!lit(p));
        }
        solver.add_clause(&big);
        self.clauses += parts.len() + 1;
        x
    }
}
