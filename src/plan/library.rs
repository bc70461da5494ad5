//! The multi-agent temporal plan library `⟨V, E, O, Ag, f⟩` and its encoding
//! into knowledge bases (paper, "Task Representation & Encoding" and
//! "Encoding in Knowledge Base"; `docs/algorithm.md` "Task Representation & Encoding").
//!
//! `V` and `E` (with guards) live in the [`Vocabulary`](crate::logic::Vocabulary)
//! of the language, `Ag` in its agents; the library adds the owner `f(e)` of
//! every time point and the ordering constraints `O`. The constraints `C` are
//! not part of the library: they sit in the worlds of the initial model.

use super::cycles::elementary_cycles;
use crate::error::{Error, Result};
use crate::kb::Reasoner;
use crate::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, Language, TimePointId, VarId};
use crate::model::State;
use crate::update::{actions, ActionModel, Predecessor};

/// An ordering constraint `o = ⟨e_i, e_j, guard(o)⟩`: `e_i` precedes `e_j` when the guard holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OrderingConstraint {
    /// `e_i`, which must come first.
    pub before: TimePointId,
    /// `e_j`, which must come after.
    pub after: TimePointId,
    /// `guard(o)`: a conjunction of assignments.
    pub guard: Vec<(VarId, u32)>,
}

/// `⟨V, E, O, Ag, f⟩` over a language, with its encoding constraints.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanLibrary {
    owners: Vec<AgentId>,
    orderings: Vec<OrderingConstraint>,
    encoding: Vec<ConstraintId>,
    nogoods: usize,
}

fn has_conflict(guard: &[(VarId, u32)]) -> bool {
    guard.iter().any(|&(v, d)| guard.iter().any(|&(w, e)| v == w && d != e))
}

impl PlanLibrary {
    /// Validate the library and intern its encoding: `e → guard(e)` for every
    /// time point and `¬⋀ guard(o)` for every elementary cycle of `O`.
    /// `owners[e]` is `f(e)`.
    pub fn new(language: &mut Language, owners: Vec<AgentId>, orderings: Vec<OrderingConstraint>) -> Result<Self> {
        let voc = language.vocabulary().clone();
        let n = voc.time_points().len();
        if owners.len() != n {
            return Err(Error::invalid("time_points", format!("{} time points but {} owners", n, owners.len())));
        }
        if let Some(i) = owners.iter().position(|a| a.index() >= language.agents().len()) {
            return Err(Error::invalid(format!("time_points.{}", voc.time_points()[i].name), "owner is not an agent"));
        }
        for (k, o) in orderings.iter().enumerate() {
            let at = format!("orderings[{k}]");
            if o.before.index() >= n || o.after.index() >= n {
                return Err(Error::invalid(at, "names an unknown time point"));
            }
            if o.before == o.after {
                return Err(Error::invalid(at, "a time point cannot precede itself"));
            }
            if has_conflict(&o.guard) {
                return Err(Error::invalid(at, "the guard gives one variable two values"));
            }
            for e in [o.before, o.after] {
                let tp = voc.time_point(e);
                if let Some(&(v, d)) = tp.guard.iter().find(|a| !o.guard.contains(a)) {
                    let var = voc.variable(v);
                    return Err(Error::invalid(
                        at,
                        format!(
                            "the guard must imply the guard of {} (it lacks {}={})",
                            tp.name, var.name, var.values[d as usize]
                        ),
                    ));
                }
            }
        }
        let mut encoding = Vec::new();
        for (i, tp) in voc.time_points().iter().enumerate() {
            if tp.guard.is_empty() {
                continue;
            }
            let c = Expr::Implies(Box::new(Expr::Time(TimePointId::new(i as u32))), Box::new(Expr::guard(&tp.guard)));
            encoding.push(language.intern(&c, ConstraintKind::Encoding)?);
        }
        let edges: Vec<(usize, usize)> = orderings.iter().map(|o| (o.before.index(), o.after.index())).collect();
        let mut nogoods = 0;
        for cycle in elementary_cycles(n, &edges)? {
            let mut guard: Vec<(VarId, u32)> = cycle.iter().flat_map(|&i| orderings[i].guard.clone()).collect();
            guard.sort_unstable();
            guard.dedup();
            if has_conflict(&guard) {
                continue; // the cycle can never be active
            }
            encoding.push(language.intern(&Expr::guard(&guard).not(), ConstraintKind::Encoding)?);
            nogoods += 1;
        }
        encoding.sort_unstable();
        encoding.dedup();
        Ok(PlanLibrary { owners, orderings, encoding, nogoods })
    }

    /// `f(e)`: the agent who executes `e`.
    pub fn owner(&self, e: TimePointId) -> AgentId {
        self.owners[e.index()]
    }

    /// The ordering constraints `O`.
    pub fn orderings(&self) -> &[OrderingConstraint] {
        &self.orderings
    }

    /// The encoding constraints (guards and nogoods) added to every world.
    pub fn encoding(&self) -> &[ConstraintId] {
        &self.encoding
    }

    /// Number of ordering nogoods in the encoding.
    pub fn nogood_count(&self) -> usize {
        self.nogoods
    }

    /// The time points owned by `agent`.
    pub fn time_points_of(&self, agent: AgentId) -> impl Iterator<Item = TimePointId> + '_ {
        self.owners.iter().enumerate().filter(move |(_, &a)| a == agent).map(|(i, _)| TimePointId::new(i as u32))
    }

    /// The ordering constraints into `e` as predecessors of its execution.
    pub fn predecessors(&self, e: TimePointId) -> Vec<Predecessor> {
        self.orderings
            .iter()
            .filter(|o| o.after == e)
            .map(|o| Predecessor { time_point: o.before, guard: Expr::guard(&o.guard) })
            .collect()
    }

    /// CompileInitialState: add the encoding to every world's KB.
    pub fn compile(&self, reasoner: &mut Reasoner, state: &State) -> State {
        state.map_kbs(|kb| self.encoding.iter().fold(kb, |kb, &c| reasoner.edit(kb, c, true)))
    }

    /// The execution action of `e` by its owner (with the ordering postcondition).
    pub fn execution(&self, language: &mut Language, e: TimePointId) -> Result<ActionModel> {
        actions::execution(language, self.owner(e), e, &self.predecessors(e))
    }

    /// The action model of executing `e` as if everyone saw it (the paper's
    /// public execution, whoever observes `e`).
    pub fn public_execution(&self, language: &mut Language, e: TimePointId) -> Result<ActionModel> {
        actions::public_execution(language, self.owner(e), e, &self.predecessors(e))
    }

    /// The formula `entailed(false)`: execution has failed.
    pub fn failure(language: &mut Language) -> Result<Formula> {
        Ok(Formula::Entailed(language.intern(&Expr::False, ConstraintKind::Query)?))
    }
}
