//! The actions an agent considers at a state (paper, "Search Tree": "the set
//! of actions that the agent finds feasible from its perspective"; DESIGN.md
//! §2, "Candidate communication" and the further rules).

use super::act::{Act, ActKind};
use super::workspace::{StateId, Workspace};
use crate::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, TimePointId, VarId};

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
    /// `B_a φ`.
    fn believes(&mut self, s: StateId, a: AgentId, f: Formula) -> bool {
        self.holds(s, &f.believed_by(a))
    }

    /// Time points that `a` owns, not executed at `s`, that `a` believes feasible.
    pub fn executable(&mut self, s: StateId, a: AgentId) -> Vec<TimePointId> {
        let mine: Vec<TimePointId> = self.library.time_points_of(a).collect();
        let mut out = Vec::new();
        for e in mine {
            let Ok(c) = self.language.intern(&Expr::Time(e), ConstraintKind::Query) else { continue };
            if !self.holds(s, &Formula::Entailed(c)) && self.believes(s, a, Formula::Sat(c)) {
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

    /// Intent constraints `v = d` that agent `a` may announce at `s`: every
    /// value of every variable, except the values that `a` believes every
    /// agent already sees as settled (`B_a ⋀_j B_j entailed(v = d)`). A value
    /// forced by `a`'s private knowledge stays a candidate: announcing it is
    /// what a partner who does not see it needs.
    fn intent_constraints(&mut self, s: StateId, a: AgentId) -> Vec<ConstraintId> {
        let vars = self.language.vocabulary().variables().len();
        let agents: Vec<AgentId> = self.language.agent_ids().collect();
        let mut out = Vec::new();
        for v in 0..vars as u32 {
            let values = self.language.vocabulary().variables()[v as usize].values.len() as u32;
            let mut ids = Vec::new();
            let mut settled = false;
            for d in 0..values {
                let Ok(c) = self.language.intern(&Expr::Assign(VarId(v), d), ConstraintKind::Intent) else { continue };
                let all = Formula::all(agents.iter().map(|&j| Formula::Entailed(c).believed_by(j)).collect());
                if self.believes(s, a, all) {
                    settled = true;
                }
                ids.push(c);
            }
            if !settled {
                out.extend(ids);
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
            for &c in &constraints {
                for phi in [Formula::In(c), Formula::In(c).not()] {
                    if !self.believes(s, a, phi.clone()) {
                        continue;
                    }
                    let all_know = Formula::all(everyone_else.iter().map(|&b| phi.clone().believed_by(b)).collect());
                    if self.believes(s, a, all_know) {
                        continue;
                    }
                    // Only an explanation that removes a world can change anything.
                    if self.extension(s, &phi.clone().believed_by(a)).count() == n {
                        continue;
                    }
                    out.push(Act::Explain(phi));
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
            let order = self.state(s).model().order().clone();
            let mine: Vec<usize> = {
                let st = self.state(s);
                let mut v: Vec<usize> =
                    st.designated().iter().flat_map(|&w| order.min(a.0 as usize, order.cc(a.0 as usize, w))).collect();
                v.sort_unstable();
                v.dedup();
                v
            };
            for &b in others {
                if b == a {
                    continue;
                }
                for &c in &topics {
                    let phi = Formula::In(c);
                    let yes = self.extension(s, &phi.clone().believed_by(b));
                    let no = self.extension(s, &phi.clone().not().believed_by(b));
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
                        out.push(Act::Ask { to: b, formula: phi });
                    }
                }
            }
        }
        if types.intent {
            for c in self.intent_constraints(s, a) {
                if self.believes(s, a, Formula::Sat(c)) {
                    out.push(Act::Intent(c));
                }
            }
        }
        out
    }
}
