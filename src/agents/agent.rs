//! A team member: EPike (Algorithm 1 of the paper, "Overall Algorithm") or
//! the Pike baseline (paper, "Experiment Results": a naive EPike that assumes
//! what it believes is believed by all; `docs/algorithm.md` "Pike").

use crate::error::Result;
use crate::logic::{AgentId, ConstraintKind, Expr, Formula};
use crate::model::{Plausibility, PlausibilityModel, State};
use crate::search::{Act, Goal, Mcts, MctsConfig, RootAction, StateId, StopReason, Tree, Workspace};
use rand::rngs::StdRng;
use std::rc::Rc;

/// Which algorithm an agent runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AgentKind {
    /// Epistemic Pike.
    Epike,
    /// The Pike baseline.
    Pike,
    /// A person playing through the page: tracked like EPike, decides nothing itself.
    Human,
}

impl AgentKind {
    /// Parse `epike` or `pike`.
    pub fn parse(s: &str) -> Option<AgentKind> {
        match s.trim().to_ascii_lowercase().as_str() {
            "epike" => Some(AgentKind::Epike),
            "pike" => Some(AgentKind::Pike),
            "human" | "me" => Some(AgentKind::Human),
            _ => None,
        }
    }

    /// Every kind, in the order of the enum.
    pub const ALL: [AgentKind; 3] = [AgentKind::Epike, AgentKind::Pike, AgentKind::Human];

    /// The kind's one name on the wire and in records (`epike`, `pike`, `human`).
    pub fn wire_name(self) -> &'static str {
        match self {
            AgentKind::Epike => "epike",
            AgentKind::Pike => "pike",
            AgentKind::Human => "human",
        }
    }

    /// The kind for people (`EPike`, `Pike`, `human`).
    pub fn label(self) -> &'static str {
        match self {
            AgentKind::Epike => "EPike",
            AgentKind::Pike => "Pike",
            AgentKind::Human => "human",
        }
    }
}

/// What an agent decided on one callback, and why.
#[derive(Clone, Debug)]
pub struct Decision {
    /// The agent.
    pub agent: AgentId,
    /// The action, or `None` to wait.
    pub act: Option<Act>,
    /// The subroutine of Algorithm 1 that ran (`None`: no search was needed).
    pub goal: Option<Goal>,
    /// The root's actions with scores and visits.
    pub root: Vec<RootAction>,
    /// Iterations run.
    pub iterations: u32,
    /// Why the search stopped.
    pub stop: Option<StopReason>,
    /// The search tree, when kept.
    pub tree: Option<Tree>,
}

/// A team member with its own state.
pub struct TeamAgent {
    /// Algorithm.
    pub kind: AgentKind,
    /// Who it is.
    pub me: AgentId,
    /// Its state: `(M, cc_a(w*))` for EPike, the collapsed model for Pike.
    pub state: StateId,
}

impl TeamAgent {
    /// An agent starting from the global pointed model `(M, {w*})`.
    pub fn new(ws: &mut Workspace, kind: AgentKind, me: AgentId, truth: &State) -> Result<Self> {
        let state = match kind {
            AgentKind::Epike | AgentKind::Human => ws.intern(&truth.local(me)),
            AgentKind::Pike => {
                // Common knowledge of the ego's most plausible KBs: one class, all equally plausible.
                let own = truth.perspective(me);
                let kbs: Vec<_> = own.designated().iter().map(|&w| truth.model().kb(w)).collect();
                ws.intern(&common_knowledge(ws, kbs)?)
            }
        };
        Ok(TeamAgent { kind, me, state })
    }

    /// Observe an action taken by `actor` (Algorithm 1, line 3: `s ← s ⊗ act'`).
    /// Returns true when the agent's model did not expect the action (see
    /// [`Workspace::observe`]); an explanation or answer the model rules out
    /// leaves the state as it was.
    pub fn observe(&mut self, ws: &mut Workspace, actor: AgentId, act: &Act) -> Result<bool> {
        match self.kind {
            AgentKind::Epike | AgentKind::Human => match ws.observe(self.state, actor, act) {
                Ok((t, surprised)) => {
                    self.state = t.state;
                    Ok(surprised)
                }
                Err(_) if !matches!(act, Act::Execute(_) | Act::Intent(_)) => Ok(true),
                Err(e) => Err(e),
            },
            AgentKind::Pike => {
                self.state = pike_observe(ws, self.state, act)?;
                Ok(false)
            }
        }
    }

    /// Answer a question about `φ` from the agent's own state: 0 yes (`B φ`), 1 no (`B ¬φ`), 2 unsure.
    pub fn answer(&self, ws: &mut Workspace, formula: &Formula) -> u8 {
        if ws.holds(self.state, &formula.clone().believed_by(self.me)) {
            0
        } else if ws.holds(self.state, &formula.clone().not().believed_by(self.me)) {
            1
        } else {
            2
        }
    }

    /// Algorithm 1, lines 4–14: decide what to do now.
    pub fn decide(
        &self,
        ws: &mut Workspace,
        iterations: u32,
        rng: StdRng,
        keep_tree: bool,
        stop: &mut dyn FnMut(u32) -> bool,
    ) -> Decision {
        self.decide_with(ws, iterations, rng, keep_tree, true, stop)
    }

    /// [`TeamAgent::decide`], with noop offered at the root of the search or
    /// not: an agent out of patience (`RunOptions::patience`) searches without
    /// it and so takes its best other action with a positive score, if any.
    pub fn decide_with(
        &self,
        ws: &mut Workspace,
        iterations: u32,
        rng: StdRng,
        keep_tree: bool,
        root_noop: bool,
        stop: &mut dyn FnMut(u32) -> bool,
    ) -> Decision {
        let a = self.me;
        let failure = ws.failure().clone();
        let everyone = |f: &Formula| Formula::all(ws.language.agent_ids().map(|i| f.clone().believed_by(i)).collect());
        let all_fail = everyone(&failure);
        let all_suc = everyone(&Formula::Suc);
        let s = self.state;
        let goal = if ws.holds(s, &failure.clone().believed_by(a)) {
            (!ws.holds(s, &all_fail.believed_by(a))).then_some(Goal::ExplainFailure)
        } else if !ws.holds(s, &failure.not().believed_by(a)) {
            Some(Goal::AskIfFailure)
        } else if ws.holds(s, &Formula::Suc.believed_by(a)) {
            (!ws.holds(s, &all_suc.believed_by(a))).then_some(Goal::ExplainSuccess)
        } else {
            Some(Goal::SearchAction)
        };
        let mut decision = Decision { agent: a, act: None, goal, root: vec![], iterations: 0, stop: None, tree: None };
        let Some(goal) = goal else { return decision };
        if self.kind == AgentKind::Human {
            return decision; // a person decides through the page
        }
        if self.kind == AgentKind::Pike && goal != Goal::SearchAction {
            return decision; // Pike never explains or asks.
        }
        let mut config = match self.kind {
            AgentKind::Epike => MctsConfig::epike(goal, a),
            AgentKind::Pike | AgentKind::Human => MctsConfig::pike(goal, a),
        };
        config.iterations = iterations;
        config.root_noop = root_noop;
        let root = {
            let believed = ws.state(s).believed_by(a);
            ws.intern(&believed)
        };
        let result = Mcts::new(ws, config, root, rng).run(stop);
        decision.act = result.choice;
        decision.root = result
            .root_actions
            .iter()
            .map(|(act, score, visits)| RootAction { action: act.text(&ws.language), score: *score, visits: *visits })
            .collect();
        decision.iterations = result.iterations;
        decision.stop = Some(result.stop);
        if keep_tree {
            decision.tree = Some(result.tree);
        }
        decision
    }
}

/// The state where the KBs are common knowledge: one class, all equally plausible, all designated.
fn common_knowledge(ws: &Workspace, kbs: Vec<crate::kb::KbId>) -> Result<State> {
    let n = kbs.len();
    let agents = ws.language.agents().len();
    let names = (1..=n).map(|i| format!("p{i}")).collect();
    let model = PlausibilityModel::new(kbs, names, Plausibility::uniform(agents, n))?;
    State::new(Rc::new(model), (0..n).collect())
}

/// Pike's observation: add the postcondition (execution record or intent) to
/// every world without epistemic preconditions; drop the worlds it makes
/// inconsistent unless it makes all of them inconsistent.
fn pike_observe(ws: &mut Workspace, s: StateId, act: &Act) -> Result<StateId> {
    let kbs: Vec<_> = ws.state(s).model().kbs().to_vec();
    let mut next = Vec::new();
    for kb in kbs {
        let kb = match act {
            Act::Execute(e) => {
                let mut parts = vec![Expr::Time(*e)];
                for p in ws.library.predecessors(*e) {
                    if !ws.reasoner.executed(&ws.language, kb, p.time_point) {
                        parts.push(p.guard.clone().not());
                    }
                }
                let record = ws.language.intern(&Expr::and(parts), ConstraintKind::Execution)?;
                ws.reasoner.edit(kb, record, true)
            }
            Act::Intent(c) => ws.reasoner.edit(kb, *c, true),
            _ => kb,
        };
        next.push(kb);
    }
    let consistent: Vec<_> = next.iter().copied().filter(|&kb| ws.reasoner.consistent(&ws.language, kb)).collect();
    let keep = if consistent.is_empty() { next } else { consistent };
    let state = common_knowledge(ws, keep)?;
    Ok(ws.intern(&state))
}
