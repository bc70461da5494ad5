//! The actions an agent considers at a state (paper, "Search Tree": "the set
//! of actions that the agent finds feasible from its perspective"; `docs/algorithm.md`
//! §2, "Candidate communication" and the further rules).

use super::act::{Act, ActKind};
use super::workspace::{IntentPath, StateId, Workspace};
use crate::kb::Query;
use crate::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, FormulaId, FormulaTable, TimePointId, VarId};
use crate::model::{uncut, Poll};
use std::rc::Rc;

/// Which kinds of action an agent may take in a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub struct ActionTypes {
    /// Execution actions.
    pub execution: bool,
    /// Noop.
    pub noop: bool,
    /// Explanations.
    pub explanation: bool,
    /// Questions.
    pub question: bool,
    /// Intent announcements.
    pub intent: bool,
}

impl ActionTypes {
    /// Every kind.
    pub const ALL: ActionTypes =
        ActionTypes { execution: true, noop: true, explanation: true, question: true, intent: true };
    /// Only execution and noop (Pike, and rollouts).
    pub const PHYSICAL: ActionTypes =
        ActionTypes { execution: true, noop: true, explanation: false, question: false, intent: false };
    /// Nothing but noop.
    pub const NONE: ActionTypes =
        ActionTypes { execution: false, noop: true, explanation: false, question: false, intent: false };

    /// May the agent take actions of this kind?
    pub fn allows(&self, kind: ActKind) -> bool {
        match kind {
            ActKind::Execution => self.execution,
            ActKind::Noop => self.noop,
            ActKind::Explanation => self.explanation,
            ActKind::Question => self.question,
            ActKind::Intent => self.intent,
        }
    }

    /// Does it allow anything besides noop?
    pub fn any_action(&self) -> bool {
        self.execution || self.explanation || self.question || self.intent
    }
}

/// The formulas about one constraint `c` that the candidates test, interned
/// once per workspace; indexed by the agent `a` who believes.
pub(super) struct ConstraintFormulas {
    /// `B_a sat(c)`
    believes_sat: Vec<FormulaId>,
    /// `B_a in(c)` and `B_a ¬in(c)`
    believes_in: Vec<[FormulaId; 2]>,
    /// `B_a ⋀_{b≠a} B_b in(c)` and `B_a ⋀_{b≠a} B_b ¬in(c)`
    believes_all_others_know: Vec<[FormulaId; 2]>,
    /// `B_a ⋀_j B_j entailed(c)`
    believes_settled: Vec<FormulaId>,
}

impl ConstraintFormulas {
    fn new(t: &mut FormulaTable, c: ConstraintId, agents: usize) -> Self {
        let ids: Vec<AgentId> = (0..agents as u8).map(AgentId::new).collect();
        let entailed = t.entailed(c);
        let sat = t.sat(c);
        let yes = t.in_kb(c);
        let no = t.not(yes);
        let everyone_entailed: Vec<FormulaId> = ids.iter().map(|&j| t.believes(j, entailed)).collect();
        let settled = t.all(&everyone_entailed);
        let mut f = ConstraintFormulas {
            believes_sat: Vec::with_capacity(agents),
            believes_in: Vec::with_capacity(agents),
            believes_all_others_know: Vec::with_capacity(agents),
            believes_settled: Vec::with_capacity(agents),
        };
        for &a in &ids {
            f.believes_sat.push(t.believes(a, sat));
            f.believes_in.push([t.believes(a, yes), t.believes(a, no)]);
            let mut know = [yes, no];
            for phi in &mut know {
                let parts: Vec<FormulaId> = ids.iter().filter(|&&b| b != a).map(|&b| t.believes(b, *phi)).collect();
                let all = t.all(&parts);
                *phi = t.believes(a, all);
            }
            f.believes_all_others_know.push(know);
            f.believes_settled.push(t.believes(a, settled));
        }
        f
    }
}

impl Workspace {
    /// The candidates' formulas about `c` (interned on first use).
    fn about(&mut self, c: ConstraintId) -> &ConstraintFormulas {
        let i = c.index();
        if self.constraint_formulas.len() <= i {
            self.constraint_formulas.resize_with(i + 1, || None);
        }
        if self.constraint_formulas[i].is_none() {
            let agents = self.language.agent_ids().count();
            self.constraint_formulas[i] = Some(ConstraintFormulas::new(&mut self.formulas, c, agents));
        }
        self.constraint_formulas[i].as_ref().expect("filled above")
    }

    /// The query constraint `e` of time point `e` (interned once).
    fn time_constraint(&mut self, e: TimePointId) -> Option<ConstraintId> {
        let i = e.index();
        if self.time_constraints.len() <= i {
            self.time_constraints.resize(i + 1, None);
        }
        if let Some(c) = self.time_constraints[i] {
            return c;
        }
        let c = self.language.intern(&Expr::Time(e), ConstraintKind::Query).ok();
        self.time_constraints[i] = Some(c);
        c
    }

    /// Time points that `a` owns, not executed at `s`, that `a` believes
    /// feasible (remembered per state and agent).
    pub fn executable(&mut self, s: StateId, a: AgentId) -> Rc<[TimePointId]> {
        uncut(self.executable_within(s, a, &mut Poll::never()))
    }

    /// [`Workspace::executable`] asking `poll`; `None` (nothing remembered)
    /// if it said stop.
    pub(super) fn executable_within(
        &mut self,
        s: StateId,
        a: AgentId,
        poll: &mut Poll<'_>,
    ) -> Option<Rc<[TimePointId]>> {
        if let Some(known) = self.executable_memo.get(&(s, a)) {
            return Some(known.clone());
        }
        let out = self.compute_executable(s, a, poll)?;
        self.stored += 48 + 4 * out.len();
        self.executable_memo.insert((s, a), out.clone());
        Some(out)
    }

    /// The time points `a` may execute at `s` ([`super::workspace::ExecutablePath::Batched`],
    /// found in the workspace's work buffer and copied once into the list
    /// remembered); `None` if `poll` said stop.
    fn compute_executable(&mut self, s: StateId, a: AgentId, poll: &mut Poll<'_>) -> Option<Rc<[TimePointId]>> {
        let points = self.owned_points(a);
        self.executable_found(s, a, &points, poll, |found| Rc::from(found))
    }

    /// The time points `a` owns that have a constraint `e`, with it, in
    /// order (computed once per agent: the same at every state).
    fn owned_points(&mut self, a: AgentId) -> super::workspace::OwnedPoints {
        if let Some(Some(known)) = self.owned_points.get(a.index()) {
            return known.clone();
        }
        let n = self.language.vocabulary().time_points().len();
        let mut points = Vec::with_capacity(n);
        for i in 0..n {
            let e = TimePointId::new(i as u32);
            if self.library.owner(e) != a {
                continue;
            }
            if let Some(c) = self.time_constraint(e) {
                points.push((e, c));
            }
        }
        let points: super::workspace::OwnedPoints = points.into();
        if self.owned_points.len() <= a.index() {
            self.owned_points.resize(a.index() + 1, None);
        }
        self.owned_points[a.index()] = Some(points.clone());
        points
    }

    /// Task and intent constraints that occur in some world's KB of `s`'s
    /// model, and the execution records of executions some agent did not
    /// see (`docs/algorithm.md`, "Partially observable execution (beyond
    /// the paper)": telling the others what one did); `None` if `poll` (one
    /// step per world) said stop.
    fn explainable_constraints(&self, s: StateId, poll: &mut Poll<'_>) -> Option<Vec<ConstraintId>> {
        let mut out: Vec<ConstraintId> = Vec::new();
        let unobserved = self.language.has_unobserved();
        for &kb in self.state(s).model().kbs() {
            if poll.spend(1) {
                return None;
            }
            for &c in self.reasoner.constraints(kb) {
                let kind = self.language.constraint(c).kind;
                let told = match kind {
                    ConstraintKind::Task | ConstraintKind::Intent => true,
                    ConstraintKind::Execution => unobserved && self.language.unobserved_record(c).is_some(),
                    _ => false,
                };
                if told && !out.contains(&c) {
                    out.push(c);
                }
            }
        }
        out.sort_unstable();
        Some(out)
    }

    /// The intent constraints `v = d` of every variable (outer) and value
    /// (inner), `None` where the language is full; interned on first use, in
    /// the order variable by variable, value by value.
    fn intent_table(&mut self) -> Rc<[Vec<Option<ConstraintId>>]> {
        if let Some(t) = &self.intent_constraints {
            return t.clone();
        }
        let vars = self.language.vocabulary().variables().len();
        let mut table = Vec::with_capacity(vars);
        for v in 0..vars as u32 {
            let values = self.language.vocabulary().variables()[v as usize].values.len() as u32;
            let ids = (0..values)
                .map(|d| self.language.intern(&Expr::Assign(VarId::new(v), d), ConstraintKind::Intent).ok())
                .collect();
            table.push(ids);
        }
        let t: Rc<[Vec<Option<ConstraintId>>]> = table.into();
        self.intent_constraints = Some(t.clone());
        t
    }

    /// Intent constraints `v = d` that agent `a` may announce at `s`: every
    /// value of every variable, except the values that `a` believes every
    /// agent already sees as settled (`B_a ⋀_j B_j entailed(v = d)`). A value
    /// forced by `a`'s private knowledge stays a candidate: announcing it is
    /// what a partner who does not see it needs.
    /// `None` if `poll` said stop.
    ///
    /// `B_a ⋀_j B_j entailed(c)` needs, through its conjunct `j = a`, that
    /// `entailed(c)` hold at every one of `a`'s most plausible worlds of
    /// the classes meeting the designated worlds; so a value whose
    /// `entailed(c)` fails at one of them — the KB of the first is asked,
    /// one KB question — is not settled, and its belief is not evaluated
    /// (`docs/algorithm.md`, "Performance Optimization — the workspace").
    /// The values are the same as from evaluating every belief
    /// ([`IntentPath`], compared in `tests/perf_intents.rs`).
    fn intent_constraints(&mut self, s: StateId, a: AgentId, poll: &mut Poll<'_>) -> Option<Vec<ConstraintId>> {
        self.intent_constraints_by(s, a, IntentPath::Probed, poll)
    }

    /// The intent constraints agent `a` may announce at `s`, found the way
    /// `path` says (the same constraints either way, in the same order).
    pub fn announceable_intents(&mut self, s: StateId, a: AgentId, path: IntentPath) -> Vec<ConstraintId> {
        uncut(self.intent_constraints_by(s, a, path, &mut Poll::never()))
    }

    /// [`Workspace::intent_constraints`] found the way `path` says.
    fn intent_constraints_by(
        &mut self,
        s: StateId,
        a: AgentId,
        path: IntentPath,
        poll: &mut Poll<'_>,
    ) -> Option<Vec<ConstraintId>> {
        let table = self.intent_table();
        // One of a's most plausible worlds from the first designated world:
        // rank 0 of its class (ranks are dense from 0 in every class).
        let probe = (path == IntentPath::Probed).then(|| {
            let st = self.state(s);
            let order = st.model().order();
            let (class, rank) = (order.classes_of(a.index()), order.ranks_of(a.index()));
            let k = class[st.designated()[0]];
            let x = (0..class.len()).find(|&v| class[v] == k && rank[v] == 0).expect("ranks are dense from 0");
            st.model().kb(x)
        });
        let mut out = Vec::new();
        for values in table.iter() {
            let mut settled = false;
            for &c in values.iter().flatten() {
                if let Some(kb) = probe {
                    if poll.spend(1) {
                        return None;
                    }
                    if !self.reasoner.ask(&self.language, kb, Query::Entails(c)) {
                        continue;
                    }
                }
                let f = self.about(c).believes_settled[a.index()];
                if self.holds_within(s, f, poll)? {
                    settled = true;
                    break;
                }
            }
            if !settled {
                out.extend(values.iter().flatten());
            }
        }
        Some(out)
    }

    /// The actions agent `a` considers at `s`, in the order a decision node
    /// expands them: executions, noop, explanations, questions, intents.
    /// `others` are the agents `a` may ask. Remembered per state, agent,
    /// action types and `others`.
    pub fn candidates(&mut self, s: StateId, a: AgentId, types: ActionTypes, others: &[AgentId]) -> Rc<[Act]> {
        uncut(self.candidates_polled(s, a, types, others, &mut Poll::never()))
    }

    /// [`Workspace::candidates`] asking `stop` now and then while it works
    /// (at most once every few dozen worlds' KB questions): `None` if it
    /// said stop, with no candidate list remembered.
    pub fn candidates_within(
        &mut self,
        s: StateId,
        a: AgentId,
        types: ActionTypes,
        others: &[AgentId],
        stop: &mut dyn FnMut() -> bool,
    ) -> Option<Rc<[Act]>> {
        self.candidates_polled(s, a, types, others, &mut Poll::new(stop))
    }

    /// [`Workspace::candidates`] asking `poll`.
    pub(super) fn candidates_polled(
        &mut self,
        s: StateId,
        a: AgentId,
        types: ActionTypes,
        others: &[AgentId],
        poll: &mut Poll<'_>,
    ) -> Option<Rc<[Act]>> {
        // At most `MAX_AGENTS` (8) agents: their ids fit a bit set.
        let asked = others.iter().fold(0u16, |m, b| m | 1u16.checked_shl(b.index() as u32).unwrap_or(0));
        let key = (s, a, types, asked);
        if let Some(known) = self.candidate_memo.get(&key) {
            return Some(known.clone());
        }
        let out: Rc<[Act]> = self.compute_candidates(s, a, types, others, poll)?.into();
        self.stored += 64 + 64 * out.len();
        self.candidate_memo.insert(key, out.clone());
        Some(out)
    }

    fn compute_candidates(
        &mut self,
        s: StateId,
        a: AgentId,
        types: ActionTypes,
        others: &[AgentId],
        poll: &mut Poll<'_>,
    ) -> Option<Vec<Act>> {
        let mut out = Vec::with_capacity(16);
        if types.execution {
            out.extend(self.executable_within(s, a, poll)?.iter().copied().map(Act::Execute));
        }
        if types.noop {
            out.push(Act::Noop);
        }
        let constraints =
            if types.explanation || types.question { self.explainable_constraints(s, poll)? } else { vec![] };
        // The intents `a` may announce are the topics of its questions too:
        // found once for both.
        let intents = if types.question || types.intent { self.intent_constraints(s, a, poll)? } else { vec![] };
        if types.explanation {
            for &c in &constraints {
                let f = self.about(c);
                let (believed, all_know) = (f.believes_in[a.index()], f.believes_all_others_know[a.index()]);
                for negated in [false, true] {
                    let (believed, all_know) = (believed[negated as usize], all_know[negated as usize]);
                    if !self.holds_within(s, believed, poll)? {
                        continue;
                    }
                    if self.holds_within(s, all_know, poll)? {
                        continue;
                    }
                    // Only an explanation that removes a world can change anything.
                    if self.extension_within(s, believed, poll)?.is_full() {
                        continue;
                    }
                    out.push(Act::Explain(if negated { Formula::In(c).not() } else { Formula::In(c) }));
                }
            }
        }
        if types.question {
            let mut topics: Vec<ConstraintId> = constraints.clone();
            for &c in &intents {
                if !topics.contains(&c) {
                    topics.push(c);
                }
            }
            // a's most plausible worlds from each designated world: rank 0 of its class.
            let mine: Vec<usize> = {
                let st = self.state(s);
                let order = st.model().order();
                let (class, rank) = (order.classes_of(a.index()), order.ranks_of(a.index()));
                (0..class.len())
                    .filter(|&v| rank[v] == 0 && st.designated().iter().any(|&w| class[w] == class[v]))
                    .collect()
            };
            for &b in others {
                if b == a {
                    continue;
                }
                for &c in &topics {
                    let [yes_id, no_id] = self.about(c).believes_in[b.index()];
                    let yes = self.extension_within(s, yes_id, poll)?.clone();
                    let no = self.extension_within(s, no_id, poll)?;
                    let answer = |w: usize| {
                        if yes.contains(w) {
                            0
                        } else if no.contains(w) {
                            1
                        } else {
                            2
                        }
                    };
                    if mine.iter().any(|&w| answer(w) != answer(mine[0])) {
                        out.push(Act::Ask { to: b, formula: Formula::In(c) });
                    }
                }
            }
        }
        if types.intent {
            for c in intents {
                let f = self.about(c).believes_sat[a.index()];
                if self.holds_within(s, f, poll)? {
                    out.push(Act::Intent(c));
                }
            }
        }
        Some(out)
    }
}
