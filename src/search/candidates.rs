//! The actions an agent considers at a state (paper, "Search Tree": "the set
//! of actions that the agent finds feasible from its perspective"; DESIGN.md
//! §2, "Candidate communication" and the further rules).

use super::act::{Act, ActKind};
use super::workspace::{StateId, Workspace};
use crate::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, FormulaId, TimePointId, VarId};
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

impl Workspace {
    /// `B_a φ` for the interned `φ`.
    fn believes_id(&mut self, s: StateId, a: AgentId, f: FormulaId) -> bool {
        let b = self.formulas.believes(a, f);
        self.holds_id(s, b)
    }

    /// The query constraint `e` of time point `e` (interned once).
    fn time_constraint(&mut self, e: TimePointId) -> Option<ConstraintId> {
        let i = e.0 as usize;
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

    /// Time points that `a` owns, not executed at `s`, that `a` believes feasible.
    pub fn executable(&mut self, s: StateId, a: AgentId) -> Vec<TimePointId> {
        let mut out = Vec::new();
        for i in 0..self.language.vocabulary().time_points().len() {
            let e = TimePointId(i as u32);
            if self.library.owner(e) != a {
                continue;
            }
            let Some(c) = self.time_constraint(e) else { continue };
            let entailed = self.formulas.entailed(c);
            if self.holds_id(s, entailed) {
                continue;
            }
            let sat = self.formulas.sat(c);
            if self.believes_id(s, a, sat) {
                out.push(e);
            }
        }
        out
    }

    /// Task and intent constraints that occur in some world's KB of `s`'s model.
    fn explainable_constraints(&self, s: StateId) -> Vec<ConstraintId> {
        let mut out: Vec<ConstraintId> = Vec::new();
        for &kb in self.state(s).model().kbs() {
            for &c in self.reasoner.constraints(kb) {
                let kind = self.language.constraint(c).kind;
                if matches!(kind, ConstraintKind::Task | ConstraintKind::Intent) && !out.contains(&c) {
                    out.push(c);
                }
            }
        }
        out.sort_unstable();
        out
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
                .map(|d| self.language.intern(&Expr::Assign(VarId(v), d), ConstraintKind::Intent).ok())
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
    fn intent_constraints(&mut self, s: StateId, a: AgentId) -> Vec<ConstraintId> {
        let table = self.intent_table();
        let agents = self.language.agent_ids().count();
        let mut out = Vec::new();
        let mut parts: Vec<FormulaId> = Vec::with_capacity(agents);
        for values in table.iter() {
            let mut settled = false;
            for &c in values.iter().flatten() {
                let entailed = self.formulas.entailed(c);
                parts.clear();
                for j in 0..agents {
                    parts.push(self.formulas.believes(AgentId(j as u8), entailed));
                }
                let all = self.formulas.all(&parts);
                if self.believes_id(s, a, all) {
                    settled = true;
                }
            }
            if !settled {
                out.extend(values.iter().flatten());
            }
        }
        out
    }

    /// The actions agent `a` considers at `s`, in the order a decision node
    /// expands them: executions, noop, explanations, questions, intents.
    /// `others` are the agents `a` may ask.
    pub fn candidates(&mut self, s: StateId, a: AgentId, types: ActionTypes, others: &[AgentId]) -> Vec<Act> {
        let mut out = Vec::new();
        if types.execution {
            out.extend(self.executable(s, a).into_iter().map(Act::Execute));
        }
        if types.noop {
            out.push(Act::Noop);
        }
        let constraints = if types.explanation || types.question { self.explainable_constraints(s) } else { vec![] };
        if types.explanation {
            let everyone_else: Vec<AgentId> = self.language.agent_ids().filter(|&b| b != a).collect();
            let n = self.state(s).model().len();
            let mut parts: Vec<FormulaId> = Vec::with_capacity(everyone_else.len());
            for &c in &constraints {
                let yes = self.formulas.in_kb(c);
                let no = self.formulas.not(yes);
                for (phi, negated) in [(yes, false), (no, true)] {
                    let believed = self.formulas.believes(a, phi);
                    if !self.holds_id(s, believed) {
                        continue;
                    }
                    parts.clear();
                    for &b in &everyone_else {
                        parts.push(self.formulas.believes(b, phi));
                    }
                    let all_know = self.formulas.all(&parts);
                    if self.believes_id(s, a, all_know) {
                        continue;
                    }
                    // Only an explanation that removes a world can change anything.
                    if self.extension_id(s, believed).count() == n {
                        continue;
                    }
                    out.push(Act::Explain(if negated { Formula::In(c).not() } else { Formula::In(c) }));
                }
            }
        }
        if types.question {
            let mut topics: Vec<ConstraintId> = constraints.clone();
            for c in self.intent_constraints(s, a) {
                if !topics.contains(&c) {
                    topics.push(c);
                }
            }
            // a's most plausible worlds from each designated world: rank 0 of its class.
            let mine: Vec<usize> = {
                let st = self.state(s);
                let order = st.model().order();
                let (class, rank) = (order.classes_of(a.0 as usize), order.ranks_of(a.0 as usize));
                (0..class.len())
                    .filter(|&v| rank[v] == 0 && st.designated().iter().any(|&w| class[w] == class[v]))
                    .collect()
            };
            for &b in others {
                if b == a {
                    continue;
                }
                for &c in &topics {
                    let phi = self.formulas.in_kb(c);
                    let not_phi = self.formulas.not(phi);
                    let (yes_id, no_id) = (self.formulas.believes(b, phi), self.formulas.believes(b, not_phi));
                    let yes = self.extension_id(s, yes_id).clone();
                    let no = self.extension_id(s, no_id);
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
            for c in self.intent_constraints(s, a) {
                let sat = self.formulas.sat(c);
                if self.believes_id(s, a, sat) {
                    out.push(Act::Intent(c));
                }
            }
        }
        out
    }
}
