//! Witnesses: the satisfying total assignments the solver has returned,
//! kept in a ring of [`SLOTS`] and indexed by bit masks, so that a query a
//! kept assignment settles (`sat(c)` true, `entailed(c)` false, a time point
//! not executed) needs no solver call (`docs/algorithm.md`, "The KB query
//! engine"). Slot `i` of every mask is bit `i`: the mask of a constraint is
//! the set of kept assignments that satisfy it, computed from the atoms' masks
//! by the constraint's own connectives, and the mask of a knowledge base is
//! the conjunction of its constraints' masks.

use super::reasoner::KbId;
use crate::logic::{ConstraintId, Expr, Language, TimePointId, VarId, Vocabulary};

/// How many assignments are kept.
pub const SLOTS: usize = 128;

/// A set of slots.
pub(crate) type Slots = u128;

/// A mask computed for a given content of the ring (`epoch`).
#[derive(Clone, Copy, Default)]
struct Stamped {
    epoch: u64,
    mask: Slots,
}

/// The kept assignments with their masks.
pub(crate) struct Witnesses {
    /// `values[v][d]`: slots where `v = d`.
    values: Vec<Vec<Slots>>,
    /// `times[e]`: slots where `e` holds.
    times: Vec<Slots>,
    /// Occupied slots.
    filled: Slots,
    /// The slot the next assignment replaces.
    next: usize,
    /// Incremented whenever a slot changes; 0 marks a mask never computed.
    epoch: u64,
    constraints: Vec<Stamped>,
    not_guards: Vec<Stamped>,
    kbs: Vec<Stamped>,
    /// The decision values of every slot, slot after slot (`variables` each).
    row_values: Vec<u32>,
    /// The time points of every slot, slot after slot (`time_points` each).
    row_times: Vec<bool>,
    variables: usize,
    time_points: usize,
    /// Per constraint (computed on first use): the variables and time points
    /// it mentions, as bits (variable `v` is bit `v`, time point `e` bit
    /// `variables + e`).
    /// `support_words` words per constraint, one constraint after another
    /// (one table, so that a repair's scan of the members reads no
    /// allocation of their own).
    supports: Vec<u64>,
    /// Which constraints' supports are computed.
    support_known: Vec<bool>,
    /// Words of one support.
    support_words: usize,
    /// Scratch of [`Witnesses::repair`], kept so that a repair allocates nothing.
    scratch: Scratch,
    /// `guarded[v]`: the time points whose guard mentions variable `v`.
    guarded: Vec<Vec<TimePointId>>,
}

/// What a repair works on: the copy of a witness, the positions the forced
/// literals may change, and the members that mention one of them.
#[derive(Default)]
struct Scratch {
    values: Vec<u32>,
    times: Vec<bool>,
    changed: Vec<u64>,
    touched: Vec<ConstraintId>,
}

/// Set the bits of the variables and time points `expr` mentions.
fn mention(expr: &Expr, variables: usize, bits: &mut [u64]) {
    let mut set = |i: usize| bits[i / 64] |= 1 << (i % 64);
    match expr {
        Expr::True | Expr::False => {}
        Expr::Assign(v, _) => set(v.index()),
        Expr::Time(e) => set(variables + e.index()),
        Expr::Not(c) => mention(c, variables, bits),
        Expr::And(cs) | Expr::Or(cs) => cs.iter().for_each(|c| mention(c, variables, bits)),
        Expr::Implies(a, b) | Expr::Iff(a, b) => {
            mention(a, variables, bits);
            mention(b, variables, bits);
        }
    }
}

/// A literal to force when repairing a witness: `v = d`, or `e` true or false.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Force {
    /// Set `v = d`.
    Value(VarId, u32),
    /// Set time point `e` to the flag.
    Time(TimePointId, bool),
    /// Give `v` a value other than `d` (each other value is tried in turn).
    NotValue(VarId, u32),
}

/// How many kept witnesses a repair tries (a try re-checks only the members
/// the forced literals touch, so trying more is cheaper than a solver call).
const REPAIR_TRIES: usize = 16;

impl Witnesses {
    /// An empty ring over a vocabulary.
    pub fn new(vocabulary: &Vocabulary) -> Self {
        Witnesses {
            values: vocabulary.variables().iter().map(|v| vec![0; v.values.len()]).collect(),
            times: vec![0; vocabulary.time_points().len()],
            filled: 0,
            next: 0,
            epoch: 1,
            constraints: Vec::new(),
            not_guards: vec![Stamped::default(); vocabulary.time_points().len()],
            kbs: Vec::new(),
            row_values: Vec::new(),
            row_times: Vec::new(),
            variables: vocabulary.variables().len(),
            time_points: vocabulary.time_points().len(),
            supports: Vec::new(),
            support_known: Vec::new(),
            support_words: (vocabulary.variables().len() + vocabulary.time_points().len()).div_ceil(64).max(1),
            scratch: Scratch::default(),
            guarded: {
                let mut g = vec![Vec::new(); vocabulary.variables().len()];
                for (i, t) in vocabulary.time_points().iter().enumerate() {
                    for &(v, _) in &t.guard {
                        let list: &mut Vec<TimePointId> = &mut g[v.index()];
                        if !list.contains(&TimePointId::new(i as u32)) {
                            list.push(TimePointId::new(i as u32));
                        }
                    }
                }
                g
            },
        }
    }

    /// The bits of the variables and time points constraint `c` mentions (computed once).
    fn support(&mut self, language: &Language, c: ConstraintId) -> &[u64] {
        let i = c.index();
        let words = self.support_words;
        if i >= self.support_known.len() {
            self.support_known.resize(i + 1, false);
            self.supports.resize((i + 1) * words, 0);
        }
        let bits = &mut self.supports[i * words..(i + 1) * words];
        if !self.support_known[i] {
            mention(&language.constraint(c).expr, self.variables, bits);
            self.support_known[i] = true;
        }
        bits
    }

    /// The values of the witness in `slot`.
    fn values_of(&self, slot: usize) -> &[u32] {
        &self.row_values[slot * self.variables..(slot + 1) * self.variables]
    }

    /// The time points of the witness in `slot`.
    fn times_of(&self, slot: usize) -> &[bool] {
        &self.row_times[slot * self.time_points..(slot + 1) * self.time_points]
    }

    /// Keep a total assignment (`values[v]` the value index of `v`, `times[e]`),
    /// replacing the oldest when the ring is full; an assignment already kept is not kept twice.
    pub fn insert(&mut self, values: &[u32], times: &[bool]) {
        let mut same = self.filled;
        for (v, &d) in values.iter().enumerate() {
            same &= self.values[v][d as usize];
        }
        if same != 0 {
            for (e, &t) in times.iter().enumerate() {
                same &= if t { self.times[e] } else { !self.times[e] };
            }
            if same != 0 {
                return;
            }
        }
        let slot = self.next;
        self.next = (self.next + 1) % SLOTS;
        let bit: Slots = 1 << slot;
        // The slot leaves every value's mask, then joins its own (no branch per value).
        for (v, &d) in values.iter().enumerate() {
            let masks = &mut self.values[v];
            for m in masks.iter_mut() {
                *m &= !bit;
            }
            masks[d as usize] |= bit;
        }
        for (m, &t) in self.times.iter_mut().zip(times) {
            *m = (*m & !bit) | if t { bit } else { 0 };
        }
        self.filled |= bit;
        self.epoch += 1;
        if self.row_values.is_empty() {
            self.row_values = vec![0; SLOTS * self.variables];
            self.row_times = vec![false; SLOTS * self.time_points];
        }
        let (nv, nt) = (self.variables, self.time_points);
        self.row_values[slot * nv..(slot + 1) * nv].copy_from_slice(values);
        self.row_times[slot * nt..(slot + 1) * nt].copy_from_slice(times);
    }

    /// [`Witnesses::insert`] of a model of the knowledge base `kb` (whose
    /// members are `members`): when the KB's mask was current, it stays
    /// current — the slot written now satisfies the KB, the others are as
    /// they were — so that the KB's next question reads its mask instead of
    /// recomputing it and its members' masks over every slot; so do the
    /// members' masks that were current.
    pub fn insert_model_of(
        &mut self,
        language: &Language,
        values: &[u32],
        times: &[bool],
        kb: KbId,
        members: &[ConstraintId],
    ) {
        debug_assert!(
            members.iter().all(|&c| language.constraint(c).expr.eval(values, times)),
            "a model of the KB satisfies its members"
        );
        let (before, slot) = (self.epoch, self.next);
        self.insert(values, times);
        if self.epoch != before {
            let (epoch, bit): (u64, Slots) = (self.epoch, 1 << slot);
            let keep = |stamped: &mut Stamped| {
                if stamped.epoch == before {
                    *stamped = Stamped { epoch, mask: stamped.mask | bit };
                }
            };
            if let Some(stamped) = self.kbs.get_mut(kb.index()) {
                keep(stamped);
            }
            // Each member holds in the new slot too.
            for &c in members {
                if let Some(stamped) = self.constraints.get_mut(c.index()) {
                    keep(stamped);
                }
            }
        }
    }

    /// Look for a model of `KB ∧ goal` near the kept models of the KB `kb` (`kb_mask`):
    /// force the literals `force` into one of them (a time point forced true
    /// also gets its guard) and check `goal` and the members on the result.
    /// A kept model of the KB satisfies every member, so only the members
    /// that mention a variable or time point the literals may change are
    /// checked again. A model found is kept; the solver is not involved, and
    /// nothing is allocated.
    #[allow(clippy::too_many_arguments)]
    pub fn repair(
        &mut self,
        language: &Language,
        kb: KbId,
        kb_mask: Slots,
        members: &[ConstraintId],
        force: &[Force],
        goal: &Expr,
        negated: bool,
    ) -> bool {
        let voc = language.vocabulary();
        // The variable to move off a value, with the value to avoid (one at most, to stay cheap).
        let mut avoid = None;
        for f in force {
            if let Force::NotValue(v, d) = *f {
                if avoid.is_some() {
                    return false;
                }
                avoid = Some((v, d));
            }
        }
        if kb_mask == 0 {
            return false;
        }
        let mut scratch = std::mem::take(&mut self.scratch);
        // The positions the forced literals may change, and the members that mention one.
        let nv = self.variables;
        scratch.changed.clear();
        scratch.changed.resize((nv + self.time_points).div_ceil(64).max(1), 0);
        {
            let changed = &mut scratch.changed;
            let guarded = &self.guarded;
            // A variable moved, and the time points it guards (a repair
            // may clear one whose guard the move falsifies).
            let set = |changed: &mut [u64], i: usize| changed[i / 64] |= 1 << (i % 64);
            let set_var = |changed: &mut [u64], v: VarId| {
                set(changed, v.index());
                for &t in &guarded[v.index()] {
                    set(changed, nv + t.index());
                }
            };
            for f in force {
                match *f {
                    Force::Value(v, _) | Force::NotValue(v, _) => set_var(changed, v),
                    Force::Time(e, t) => {
                        if t {
                            for &(v, _) in &voc.time_point(e).guard {
                                set_var(changed, v);
                            }
                        }
                        set(changed, nv + e.index());
                    }
                }
            }
        }
        scratch.touched.clear();
        for &c in members {
            let support = self.support(language, c);
            if support.iter().zip(&scratch.changed).any(|(a, b)| a & b != 0) {
                scratch.touched.push(c);
            }
        }
        let found = self.repair_from(language, kb_mask, members, force, avoid, goal, negated, &mut scratch);
        if found {
            let Scratch { values, times, .. } = &scratch;
            self.insert_model_of(language, values, times, kb, members);
        }
        self.scratch = scratch;
        found
    }

    /// The search of [`Witnesses::repair`] over up to [`REPAIR_TRIES`] kept
    /// models: true with the model found in `scratch.values` and `scratch.times`.
    #[allow(clippy::too_many_arguments)]
    fn repair_from(
        &self,
        language: &Language,
        kb_mask: Slots,
        members: &[ConstraintId],
        force: &[Force],
        avoid: Option<(VarId, u32)>,
        goal: &Expr,
        negated: bool,
        scratch: &mut Scratch,
    ) -> bool {
        let voc = language.vocabulary();
        let mut mask = kb_mask;
        let mut tried = 0;
        while mask != 0 && tried < REPAIR_TRIES {
            let slot = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            tried += 1;
            scratch.values.clear();
            scratch.values.extend_from_slice(self.values_of(slot));
            scratch.times.clear();
            scratch.times.extend_from_slice(self.times_of(slot));
            let (values, times) = (&mut scratch.values, &mut scratch.times);
            for f in force {
                match *f {
                    Force::Value(v, d) => values[v.index()] = d,
                    Force::Time(e, t) => {
                        times[e.index()] = t;
                        if t {
                            for &(v, d) in &voc.time_point(e).guard {
                                values[v.index()] = d;
                            }
                        }
                    }
                    Force::NotValue(..) => {}
                }
            }
            // The variable to move takes its other values in turn.
            let (first, last) = match avoid {
                None => (u32::MAX, u32::MAX),
                Some((v, _)) => match voc.variable(v).values.len() as u32 {
                    0 => return false,
                    n => (0, n - 1),
                },
            };
            let mut alt = first;
            loop {
                let skip = match avoid {
                    Some((_, d)) if alt == d => true,
                    Some((v, _)) => {
                        values[v.index()] = alt;
                        false
                    }
                    None => false,
                };
                if !skip {
                    self.clear_unguarded(voc, force, values, times);
                }
                if !skip
                    && goal.eval(values, times) != negated
                    && scratch.touched.iter().all(|&c| language.constraint(c).expr.eval(values, times))
                {
                    debug_assert!(
                        members.iter().all(|&c| language.constraint(c).expr.eval(values, times)),
                        "a member the forced literals do not touch still holds"
                    );
                    return true;
                }
                if alt == last {
                    break;
                }
                alt += 1;
            }
        }
        false
    }

    /// After the forced literals moved some variables: set false each time
    /// point they guard that holds in the copy but whose guard no longer
    /// does, unless a forced literal sets that time point itself. (A
    /// witness keeps the time points the solver happened to make true; an
    /// executed time point its move contradicts would otherwise fail the
    /// member `e → guard(e)`.) Every such time point counts among the
    /// positions the repair may change, so the members mentioning it are
    /// checked again.
    fn clear_unguarded(&self, voc: &Vocabulary, force: &[Force], values: &[u32], times: &mut [bool]) {
        let forced_time = |t: TimePointId| force.iter().any(|f| matches!(*f, Force::Time(e, _) if e == t));
        let mut clear = |v: VarId| {
            for &t in &self.guarded[v.index()] {
                if times[t.index()]
                    && !forced_time(t)
                    && !voc.time_point(t).guard.iter().all(|&(w, d)| values[w.index()] == d)
                {
                    times[t.index()] = false;
                }
            }
        };
        for f in force {
            match *f {
                Force::Value(v, _) | Force::NotValue(v, _) => clear(v),
                Force::Time(e, true) => voc.time_point(e).guard.iter().for_each(|&(v, _)| clear(v)),
                Force::Time(_, false) => {}
            }
        }
    }

    /// The slots where `v = d`.
    pub fn value(&self, v: VarId, d: u32) -> Slots {
        self.values[v.index()][d as usize] & self.filled
    }

    /// The slots where time point `e` holds.
    pub fn time(&self, e: TimePointId) -> Slots {
        self.times[e.index()] & self.filled
    }

    /// The slots that satisfy `expr`.
    fn eval(&self, expr: &Expr) -> Slots {
        match expr {
            Expr::True => self.filled,
            Expr::False => 0,
            Expr::Assign(v, d) => self.value(*v, *d),
            Expr::Time(e) => self.time(*e),
            Expr::Not(c) => !self.eval(c) & self.filled,
            Expr::And(cs) => cs.iter().fold(self.filled, |m, c| m & self.eval(c)),
            Expr::Or(cs) => cs.iter().fold(0, |m, c| m | self.eval(c)),
            Expr::Implies(a, b) => (!self.eval(a) | self.eval(b)) & self.filled,
            Expr::Iff(a, b) => !(self.eval(a) ^ self.eval(b)) & self.filled,
        }
    }

    /// The slots that satisfy constraint `c`.
    pub fn constraint(&mut self, language: &Language, c: ConstraintId) -> Slots {
        let i = c.index();
        if i >= self.constraints.len() {
            self.constraints.resize(i + 1, Stamped::default());
        }
        if self.constraints[i].epoch != self.epoch {
            let mask = self.eval(&language.constraint(c).expr);
            self.constraints[i] = Stamped { epoch: self.epoch, mask };
        }
        debug_assert_eq!(
            self.constraints[i].mask,
            self.eval(&language.constraint(c).expr),
            "a current constraint mask (kept current by insert_model_of) is its value"
        );
        self.constraints[i].mask
    }

    /// The slots where `guard(e)` is false.
    pub fn not_guard(&mut self, vocabulary: &Vocabulary, e: TimePointId) -> Slots {
        let i = e.index();
        if self.not_guards[i].epoch != self.epoch {
            let guard = vocabulary.time_point(e).guard.iter().fold(self.filled, |m, &(v, d)| m & self.value(v, d));
            self.not_guards[i] = Stamped { epoch: self.epoch, mask: !guard & self.filled };
        }
        self.not_guards[i].mask
    }

    /// The slots that satisfy every constraint of a knowledge base.
    pub fn kb(&mut self, language: &Language, kb: KbId, constraints: &[ConstraintId]) -> Slots {
        let i = kb.index();
        if i >= self.kbs.len() {
            self.kbs.resize(i + 1, Stamped::default());
        }
        if self.kbs[i].epoch != self.epoch {
            let mut mask = self.filled;
            for &c in constraints {
                if mask == 0 {
                    break;
                }
                mask &= self.constraint(language, c);
            }
            self.kbs[i] = Stamped { epoch: self.epoch, mask };
        }
        debug_assert_eq!(
            self.kbs[i].mask,
            constraints.iter().fold(self.filled, |m, &c| m & self.eval(&language.constraint(c).expr)),
            "a current KB mask (kept current by insert_model_of) is its value"
        );
        self.kbs[i].mask
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::ConstraintKind;

    #[test]
    fn a_repair_clears_the_time_points_whose_guard_it_falsifies_and_no_others() {
        let mut voc = Vocabulary::new();
        let x = voc.add_variable("x", &["a", "b"]).unwrap();
        let y = voc.add_variable("y", &["a", "b"]).unwrap();
        let xa = voc.add_time_point("x_a", vec![(x, 0)]).unwrap();
        let xb = voc.add_time_point("x_b", vec![(x, 1)]).unwrap();
        let yb = voc.add_time_point("y_b", vec![(y, 1)]).unwrap();
        let mut lang = Language::new(voc, &["A"]).unwrap();
        let guard =
            |e: TimePointId, v: VarId, d: u32| Expr::Implies(Box::new(Expr::Time(e)), Box::new(Expr::Assign(v, d)));
        let members: Vec<ConstraintId> = [guard(xa, x, 0), guard(xb, x, 1), guard(yb, y, 1)]
            .iter()
            .map(|g| lang.intern(g, ConstraintKind::Task).unwrap())
            .collect();
        let executed = lang.intern(&Expr::Time(xb), ConstraintKind::Execution).unwrap();
        let mut w = Witnesses::new(lang.vocabulary());
        // The one witness: x = b, y = b, with x_b and y_b true (as a solver may leave them).
        w.insert(&[1, 1], &[false, true, true]);
        let kb = KbId::new(1);
        let mask = w.kb(&lang, kb, &members);
        assert_eq!(mask, 1);
        // sat(x_a): forcing x_a and x = a falsifies the guard of x_b, which is
        // cleared; y_b, guarded by another variable, stays as it was.
        let force = [Force::Time(xa, true)];
        assert!(w.repair(&lang, kb, mask, &members, &force, &Expr::Time(xa), false));
        let slot = (w.next + SLOTS - 1) % SLOTS;
        assert_eq!(w.values_of(slot), [0, 1]);
        assert_eq!(w.times_of(slot), [true, false, true]);
        // With x_b executed (a member asserting it), clearing x_b breaks that
        // member: no repair, whatever it clears.
        let mut with_execution = members.clone();
        with_execution.push(executed);
        let kb2 = KbId::new(2);
        let mask2 = w.kb(&lang, kb2, &with_execution);
        assert_ne!(mask2, 0);
        assert!(!w.repair(&lang, kb2, mask2, &with_execution, &force, &Expr::Time(xa), false));
    }
}
