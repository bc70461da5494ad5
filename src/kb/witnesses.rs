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
    /// How a repair picks the kept models it tries.
    path: RepairPath,
}

/// How [`Witnesses::repair`] picks the kept models it tries. Both find only
/// true models of the KB and the goal; they differ in how many kept models
/// they consider and what that costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) enum RepairPath {
    /// Every kept model of the KB at once: the goal and the touched members
    /// are evaluated on the slot masks with the forced literals substituted
    /// (one bit operation per connective for all 128 slots), and only a slot
    /// where all of them hold is built and checked.
    #[default]
    Masks,
    /// One kept model after another, up to [`REPAIR_TRIES`] of them, each
    /// built and checked (the first repair; kept for comparison).
    #[cfg_attr(not(test), allow(dead_code))]
    PerSlot,
}

/// What a repair works on: the copy of a witness, the positions the forced
/// literals may change, and the members that mention one of them.
#[derive(Default)]
struct Scratch {
    values: Vec<u32>,
    times: Vec<bool>,
    changed: Vec<u64>,
    touched: Vec<ConstraintId>,
    /// Per variable: the value the forced literals give it, or [`UNFORCED`].
    forced_values: Vec<u32>,
    /// Per time point: 0 not forced, 1 forced false, 2 forced true; 3 when
    /// not forced but guarded by a moved variable (cleared where its guard
    /// no longer holds).
    forced_times: Vec<u8>,
}

/// A variable the forced literals leave as it is.
const UNFORCED: u32 = u32::MAX;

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
            path: RepairPath::default(),
        }
    }

    /// Choose how a repair picks the kept models it tries.
    #[cfg(test)]
    pub(crate) fn set_repair_path(&mut self, path: RepairPath) {
        self.path = path;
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
        if self.row_values.is_empty() {
            self.row_values = vec![0; SLOTS * self.variables];
            self.row_times = vec![false; SLOTS * self.time_points];
        }
        let (nv, nt) = (self.variables, self.time_points);
        // The slot leaves the mask of the value its old row had (a slot never
        // filled is in no mask: clearing its bit changes nothing), then joins its own.
        let old = &self.row_values[slot * nv..(slot + 1) * nv];
        for ((masks, &was), &d) in self.values.iter_mut().zip(old).zip(values) {
            masks[was as usize] &= !bit;
            masks[d as usize] |= bit;
        }
        for (m, &t) in self.times.iter_mut().zip(times) {
            *m = (*m & !bit) | if t { bit } else { 0 };
        }
        self.filled |= bit;
        self.epoch += 1;
        debug_assert!(
            self.values
                .iter()
                .enumerate()
                .all(|(v, masks)| masks.iter().enumerate().all(|(d, &m)| (m & bit != 0) == (d as u32 == values[v]))),
            "the slot is in exactly the mask of its value"
        );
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
        self.touch(language, members, force, &mut scratch);
        let (candidates, tries) = match self.path {
            RepairPath::Masks => {
                (self.repair_candidates(language, kb_mask, force, avoid, goal, negated, &mut scratch), SLOTS)
            }
            RepairPath::PerSlot => (kb_mask, REPAIR_TRIES),
        };
        let found = candidates != 0
            && self.repair_from(language, candidates, tries, members, force, avoid, goal, negated, &mut scratch);
        debug_assert!(self.path != RepairPath::Masks || candidates == 0 || found, "a slot the masks pass is repaired");
        if found {
            let Scratch { values, times, .. } = &scratch;
            self.insert_model_of(language, values, times, kb, members);
        }
        self.scratch = scratch;
        found
    }

    /// The members a repair forcing `force` checks again, into
    /// `scratch.touched`: those that mention a variable or time point the
    /// forced literals may change (a moved variable, the time points it
    /// guards, a forced time point).
    fn touch(&mut self, language: &Language, members: &[ConstraintId], force: &[Force], scratch: &mut Scratch) {
        let voc = language.vocabulary();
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
        if self.support_words == 1 {
            // One word a support (most tasks): a test per member, no slice.
            let changed = scratch.changed[0];
            for &c in members {
                let i = c.index();
                if !self.support_known.get(i).copied().unwrap_or(false) {
                    self.support(language, c);
                }
                if self.supports[i] & changed != 0 {
                    scratch.touched.push(c);
                }
            }
            return;
        }
        for &c in members {
            let support = self.support(language, c);
            if support.iter().zip(&scratch.changed).any(|(a, b)| a & b != 0) {
                scratch.touched.push(c);
            }
        }
    }

    /// The slots of `kb_mask` that [`Witnesses::repair_from`] repairs: those
    /// where, with the forced literals substituted (and the avoided variable
    /// given each other value in turn), the goal and every touched member
    /// (`scratch.touched`) hold.
    #[allow(clippy::too_many_arguments)]
    fn repair_candidates(
        &self,
        language: &Language,
        kb_mask: Slots,
        force: &[Force],
        avoid: Option<(VarId, u32)>,
        goal: &Expr,
        negated: bool,
        scratch: &mut Scratch,
    ) -> Slots {
        let voc = language.vocabulary();
        // The forced values and time points, applied in order as repair_from does.
        scratch.forced_values.clear();
        scratch.forced_values.resize(self.variables, UNFORCED);
        scratch.forced_times.clear();
        scratch.forced_times.resize(self.time_points, 0);
        let (fv, ft) = (&mut scratch.forced_values, &mut scratch.forced_times);
        for f in force {
            match *f {
                Force::Value(v, d) => fv[v.index()] = d,
                Force::Time(e, t) => {
                    ft[e.index()] = 1 + u8::from(t);
                    if t {
                        for &(v, d) in &voc.time_point(e).guard {
                            fv[v.index()] = d;
                        }
                    }
                }
                Force::NotValue(..) => {}
            }
        }
        // The time points a moved variable guards, unless forced themselves.
        let mut clearable = |v: VarId| {
            for &t in &self.guarded[v.index()] {
                if ft[t.index()] == 0 {
                    ft[t.index()] = 3;
                }
            }
        };
        for f in force {
            match *f {
                Force::Value(v, _) | Force::NotValue(v, _) => clearable(v),
                Force::Time(e, true) => voc.time_point(e).guard.iter().for_each(|&(v, _)| clearable(v)),
                Force::Time(_, false) => {}
            }
        }
        let mut found: Slots = 0;
        let mut alt = match avoid {
            None => UNFORCED,
            Some(_) => 0,
        };
        loop {
            if let Some((v, d)) = avoid {
                if alt as usize >= voc.variable(v).values.len() {
                    break;
                }
                if alt == d {
                    alt += 1;
                    continue;
                }
                scratch.forced_values[v.index()] = alt;
            }
            let g = self.eval_forced(voc, goal, scratch);
            let mut m = kb_mask & if negated { !g } else { g };
            for &c in &scratch.touched {
                if m == 0 {
                    break;
                }
                m &= self.eval_forced(voc, &language.constraint(c).expr, scratch);
            }
            found |= m;
            if avoid.is_none() {
                break;
            }
            alt += 1;
        }
        found
    }

    /// The search of [`Witnesses::repair`] over up to `tries` of the kept
    /// models in `mask`, lowest slot first: true with the model found in
    /// `scratch.values` and `scratch.times`.
    #[allow(clippy::too_many_arguments)]
    fn repair_from(
        &self,
        language: &Language,
        kb_mask: Slots,
        tries: usize,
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
        while mask != 0 && tried < tries {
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
                    if alt != first {
                        // An earlier value may have cleared time points this one keeps.
                        times.copy_from_slice(self.times_of(slot));
                        for f in force {
                            if let Force::Time(e, t) = *f {
                                times[e.index()] = t;
                            }
                        }
                    }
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

    /// The slots where `v = d` once the forced values of `scratch` are substituted.
    fn value_forced(&self, v: VarId, d: u32, scratch: &Scratch) -> Slots {
        match scratch.forced_values[v.index()] {
            UNFORCED => self.value(v, d),
            x if x == d => self.filled,
            _ => 0,
        }
    }

    /// The slots that satisfy `expr` once the forced literals of `scratch`
    /// are substituted, and each clearable time point holds only where its
    /// guard still does ([`Witnesses::clear_unguarded`]).
    fn eval_forced(&self, voc: &Vocabulary, expr: &Expr, scratch: &Scratch) -> Slots {
        match expr {
            Expr::True => self.filled,
            Expr::False => 0,
            Expr::Assign(v, d) => self.value_forced(*v, *d, scratch),
            Expr::Time(e) => match scratch.forced_times[e.index()] {
                0 => self.time(*e),
                1 => 0,
                2 => self.filled,
                _ => voc
                    .time_point(*e)
                    .guard
                    .iter()
                    .fold(self.time(*e), |m, &(v, d)| m & self.value_forced(v, d, scratch)),
            },
            Expr::Not(c) => !self.eval_forced(voc, c, scratch) & self.filled,
            Expr::And(cs) => cs.iter().fold(self.filled, |m, c| m & self.eval_forced(voc, c, scratch)),
            Expr::Or(cs) => cs.iter().fold(0, |m, c| m | self.eval_forced(voc, c, scratch)),
            Expr::Implies(a, b) => {
                (!self.eval_forced(voc, a, scratch) | self.eval_forced(voc, b, scratch)) & self.filled
            }
            Expr::Iff(a, b) => !(self.eval_forced(voc, a, scratch) ^ self.eval_forced(voc, b, scratch)) & self.filled,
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

#[cfg(test)]
mod repair_paths {
    use super::*;
    use crate::logic::ConstraintKind;

    /// A small deterministic generator.
    struct Rng(u64);

    impl Rng {
        fn below(&mut self, n: usize) -> usize {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 33) % n as u64) as usize
        }
    }

    /// A random formula over the variables (their domain sizes) and time points.
    fn formula(rng: &mut Rng, domains: &[usize], times: usize, depth: usize) -> Expr {
        let atom = |rng: &mut Rng| {
            if rng.below(3) == 0 {
                Expr::Time(TimePointId::new(rng.below(times) as u32))
            } else {
                let v = rng.below(domains.len());
                Expr::Assign(VarId::new(v as u32), rng.below(domains[v]) as u32)
            }
        };
        if depth == 0 {
            return atom(rng);
        }
        let sub = |rng: &mut Rng| Box::new(formula(rng, domains, times, depth - 1));
        match rng.below(6) {
            0 => Expr::Not(sub(rng)),
            1 => Expr::And(vec![*sub(rng), *sub(rng)]),
            2 => Expr::Or(vec![*sub(rng), *sub(rng)]),
            3 => Expr::Implies(sub(rng), sub(rng)),
            4 => Expr::Iff(sub(rng), sub(rng)),
            _ => atom(rng),
        }
    }

    #[test]
    fn the_masks_pass_exactly_the_slots_a_per_slot_repair_repairs() {
        let mut rng = Rng(11);
        let mut checked = (0, 0);
        for round in 0..40 {
            let domains: Vec<usize> = (0..4).map(|_| 2 + rng.below(2)).collect();
            let mut voc = Vocabulary::new();
            let names = ["a", "b", "c"];
            let vars: Vec<VarId> = domains
                .iter()
                .enumerate()
                .map(|(i, &n)| voc.add_variable(&format!("x{i}"), &names[..n]).unwrap())
                .collect();
            let times = 5;
            for t in 0..times {
                let mut guard = vec![];
                for _ in 0..1 + rng.below(2) {
                    let v = rng.below(vars.len());
                    if !guard.iter().any(|&(w, _): &(VarId, u32)| w == vars[v]) {
                        guard.push((vars[v], rng.below(domains[v]) as u32));
                    }
                }
                voc.add_time_point(&format!("t{t}"), guard).unwrap();
            }
            let mut lang = Language::new(voc, &["A"]).unwrap();
            let mut members = Vec::new();
            for _ in 0..4 {
                let e = formula(&mut rng, &domains, times, 2);
                if let Ok(c) = lang.intern(&e, ConstraintKind::Task) {
                    if !members.contains(&c) {
                        members.push(c);
                    }
                }
            }
            members.sort_unstable();
            let mut w = Witnesses::new(lang.vocabulary());
            for _ in 0..(60 + rng.below(100)) {
                let values: Vec<u32> = domains.iter().map(|&n| rng.below(n) as u32).collect();
                let ts: Vec<bool> = (0..times).map(|_| rng.below(2) == 0).collect();
                w.insert(&values, &ts);
            }
            let kb = KbId::new(round + 1);
            let kb_mask = w.kb(&lang, kb, &members);
            for _ in 0..20 {
                let mut force = Vec::new();
                let mut avoid = None;
                for _ in 0..1 + rng.below(3) {
                    let v = rng.below(vars.len());
                    let d = rng.below(domains[v]) as u32;
                    force.push(match rng.below(4) {
                        0 => Force::Value(vars[v], d),
                        1 if avoid.is_none() => {
                            avoid = Some((vars[v], d));
                            Force::NotValue(vars[v], d)
                        }
                        _ => Force::Time(TimePointId::new(rng.below(times) as u32), rng.below(2) == 0),
                    });
                }
                let goal = formula(&mut rng, &domains, times, 2);
                let negated = rng.below(2) == 0;
                let mut scratch = std::mem::take(&mut w.scratch);
                w.touch(&lang, &members, &force, &mut scratch);
                let masks = w.repair_candidates(&lang, kb_mask, &force, avoid, &goal, negated, &mut scratch);
                let mut per_slot: Slots = 0;
                for slot in 0..SLOTS {
                    let bit: Slots = 1 << slot;
                    if kb_mask & bit != 0
                        && w.repair_from(&lang, bit, 1, &members, &force, avoid, &goal, negated, &mut scratch)
                    {
                        per_slot |= bit;
                    }
                }
                w.scratch = scratch;
                assert_eq!(masks, per_slot, "force {force:?}, goal {goal:?}, negated {negated}");
                checked.0 += 1;
                checked.1 += usize::from(per_slot != 0);
            }
            // Both paths find a model, or neither, when the per-slot one may try every slot.
            let force = [Force::Time(TimePointId::new(0), true)];
            let goal = Expr::Time(TimePointId::new(0));
            let mut a = std::mem::take(&mut w.scratch);
            w.touch(&lang, &members, &force, &mut a);
            let masks = w.repair_candidates(&lang, kb_mask, &force, None, &goal, false, &mut a);
            let all =
                kb_mask != 0 && w.repair_from(&lang, kb_mask, SLOTS, &members, &force, None, &goal, false, &mut a);
            w.scratch = a;
            assert_eq!(masks != 0, all);
        }
        // The cases are neither all repairable nor none.
        assert!(checked.1 > checked.0 / 10 && checked.1 < checked.0, "{checked:?}");
    }

    #[test]
    fn both_repair_paths_answer_alike_through_repair() {
        let mut voc = Vocabulary::new();
        let x = voc.add_variable("x", &["a", "b", "c"]).unwrap();
        let y = voc.add_variable("y", &["a", "b"]).unwrap();
        let t = voc.add_time_point("x_b", vec![(x, 1)]).unwrap();
        let mut lang = Language::new(voc, &["A"]).unwrap();
        // y = a → x ≠ b
        let rule = Expr::Implies(Box::new(Expr::Assign(y, 0)), Box::new(Expr::Not(Box::new(Expr::Assign(x, 1)))));
        let members = vec![lang.intern(&rule, ConstraintKind::Task).unwrap()];
        for path in [RepairPath::Masks, RepairPath::PerSlot] {
            let mut w = Witnesses::new(lang.vocabulary());
            w.set_repair_path(path);
            // Only the second witness (y = b) allows x = b.
            w.insert(&[0, 0], &[false]);
            w.insert(&[2, 1], &[false]);
            let kb = KbId::new(1);
            let mask = w.kb(&lang, kb, &members);
            assert_eq!(mask, 0b11);
            assert!(w.repair(&lang, kb, mask, &members, &[Force::Time(t, true)], &Expr::Time(t), false), "{path:?}");
            let slot = (w.next + SLOTS - 1) % SLOTS;
            assert_eq!((w.values_of(slot), w.times_of(slot)), (&[1, 1][..], &[true][..]), "{path:?}");
            // x ≠ c with y = a: x = a (already kept) or x = b (breaks the rule); with y forced to a.
            let mask = w.kb(&lang, kb, &members);
            let not_c = Expr::Not(Box::new(Expr::Assign(x, 2)));
            let force = [Force::Value(y, 0), Force::NotValue(x, 0), Force::NotValue(x, 2)];
            assert!(!w.repair(&lang, kb, mask, &members, &force, &not_c, false), "two avoided values: {path:?}");
            let force = [Force::Value(y, 0), Force::NotValue(x, 0)];
            assert!(!w.repair(&lang, kb, mask, &members, &force, &not_c, false), "{path:?}");
        }
    }
}
