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
    /// The assignment in each slot: values, then time points.
    rows: Vec<(Vec<u32>, Vec<bool>)>,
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

/// How many kept witnesses a repair tries.
const REPAIR_TRIES: usize = 4;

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
            rows: Vec::new(),
        }
    }

    /// Keep a total assignment (`values[v]` the value index of `v`, `times[e]`),
    /// replacing the oldest when the ring is full; an assignment already kept is not kept twice.
    pub fn insert(&mut self, values: &[u32], times: &[bool]) {
        let mut same = self.filled;
        for (v, &d) in values.iter().enumerate() {
            same &= self.values[v][d as usize];
        }
        for (e, &t) in times.iter().enumerate() {
            same &= if t { self.times[e] } else { !self.times[e] };
        }
        if same != 0 {
            return;
        }
        let slot = self.next;
        self.next = (self.next + 1) % SLOTS;
        let bit: Slots = 1 << slot;
        for (v, &d) in values.iter().enumerate() {
            for (i, m) in self.values[v].iter_mut().enumerate() {
                if i == d as usize {
                    *m |= bit;
                } else {
                    *m &= !bit;
                }
            }
        }
        for (e, &t) in times.iter().enumerate() {
            if t {
                self.times[e] |= bit;
            } else {
                self.times[e] &= !bit;
            }
        }
        self.filled |= bit;
        self.epoch += 1;
        if self.rows.len() <= slot {
            self.rows.resize(slot + 1, (Vec::new(), Vec::new()));
        }
        self.rows[slot] = (values.to_vec(), times.to_vec());
    }

    /// Look for a model of `KB ∧ goal` near the kept models of the KB (`kb_mask`):
    /// force the literals `force` into one of them (a time point forced true
    /// also gets its guard) and check every member and `goal` on the result.
    /// A model found is kept; the solver is not involved.
    pub fn repair(
        &mut self,
        language: &Language,
        kb_mask: Slots,
        members: &[ConstraintId],
        force: &[Force],
        goal: &Expr,
        negated: bool,
    ) -> bool {
        let voc = language.vocabulary();
        let mut mask = kb_mask;
        let mut tried = 0;
        // The variables to move off a value, with the value to avoid.
        let avoid: Vec<(VarId, u32)> =
            force.iter().filter_map(|f| if let Force::NotValue(v, d) = *f { Some((v, d)) } else { None }).collect();
        while mask != 0 && tried < REPAIR_TRIES {
            let slot = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            tried += 1;
            let (mut values, mut times) = self.rows[slot].clone();
            for f in force {
                match *f {
                    Force::Value(v, d) => values[v.0 as usize] = d,
                    Force::Time(e, t) => {
                        times[e.0 as usize] = t;
                        if t {
                            for &(v, d) in &voc.time_point(e).guard {
                                values[v.0 as usize] = d;
                            }
                        }
                    }
                    Force::NotValue(..) => {}
                }
            }
            // Each variable to move takes its other values in turn (one variable at most, to stay cheap).
            let choices: Vec<u32> = match avoid.as_slice() {
                [] => vec![u32::MAX],
                [(v, d)] => (0..voc.variable(*v).values.len() as u32).filter(|x| x != d).collect(),
                _ => vec![],
            };
            for alt in choices {
                if let [(v, _)] = avoid.as_slice() {
                    values[v.0 as usize] = alt;
                }
                if goal.eval(&values, &times) != negated
                    && members.iter().all(|&c| language.constraint(c).expr.eval(&values, &times))
                {
                    self.insert(&values, &times);
                    return true;
                }
            }
        }
        false
    }

    /// The slots where `v = d`.
    pub fn value(&self, v: VarId, d: u32) -> Slots {
        self.values[v.0 as usize][d as usize] & self.filled
    }

    /// The slots where time point `e` holds.
    pub fn time(&self, e: TimePointId) -> Slots {
        self.times[e.0 as usize] & self.filled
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
        let i = c.0 as usize;
        if i >= self.constraints.len() {
            self.constraints.resize(i + 1, Stamped::default());
        }
        if self.constraints[i].epoch != self.epoch {
            let mask = self.eval(&language.constraint(c).expr);
            self.constraints[i] = Stamped { epoch: self.epoch, mask };
        }
        self.constraints[i].mask
    }

    /// The slots where `guard(e)` is false.
    pub fn not_guard(&mut self, vocabulary: &Vocabulary, e: TimePointId) -> Slots {
        let i = e.0 as usize;
        if self.not_guards[i].epoch != self.epoch {
            let guard = vocabulary.time_point(e).guard.iter().fold(self.filled, |m, &(v, d)| m & self.value(v, d));
            self.not_guards[i] = Stamped { epoch: self.epoch, mask: !guard & self.filled };
        }
        self.not_guards[i].mask
    }

    /// The slots that satisfy every constraint of a knowledge base.
    pub fn kb(&mut self, language: &Language, kb: KbId, constraints: &[ConstraintId]) -> Slots {
        let i = kb.0 as usize;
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
        self.kbs[i].mask
    }
}
