//! What a run shows people besides its record (`docs/algorithm.md`,
//! "The run session"): a state of the run asked for by a typed request (the real
//! situation, an agent's own state, or a node of a decision's search tree,
//! at some step), the search trees as data with people's words, and what
//! changed since a reader last looked ([`RunChange`]), so that a page keeps
//! the record and is sent only the new steps, decisions, lines and events,
//! with each new step's and decision's plain words beside them
//! (`src/agents/words.rs`), which the record's bytes do not carry.

use super::session::{RunEvent, RunSession, MAX_KEPT_TREE_NODES};
use super::simulator::{DecisionRecord, Outcome, StepRecord};
use super::words::{act_sentence, decision_words, step_words, DecisionWords, StateWords, StepWords};
use crate::error::{Error, Result};
use crate::files::LoadedModel;
use crate::kb::Reasoner;
use crate::model::State;
use crate::search::{NodeView, Tree};
use crate::view::{chain_without_repeats, chain_words};
use serde::{Deserialize, Serialize};

/// Most nodes one tree view returns.
pub const MAX_TREE_VIEW_NODES: usize = 20_000;

/// A [`StateRequest`] as data: `{of: "truth"|"agent"|"node", step?, agent?,
/// decision?, node?, without_truth?}`; [`StateSpec::request`] checks it, naming the field.
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpec {
    /// `truth`, `agent` or `node`.
    #[serde(default)]
    pub of: String,
    /// After this many steps.
    #[serde(default)]
    pub step: Option<usize>,
    /// The agent (for `agent`).
    #[serde(default)]
    pub agent: Option<String>,
    /// The decision (for `node`).
    #[serde(default)]
    pub decision: Option<usize>,
    /// The node (for `node`).
    #[serde(default)]
    pub node: Option<usize>,
    /// For `agent`: do not tell which world is the true one (for a person
    /// playing without seeing the truth); the real situation cannot be asked for so.
    #[serde(default)]
    pub without_truth: bool,
}

impl StateSpec {
    /// The request, or an error naming the missing or bad field.
    pub fn request(&self) -> Result<StateRequest> {
        let need = |x: Option<usize>, what: &str, question: &str| x.ok_or_else(|| Error::invalid(what, question));
        match self.of.as_str() {
            "truth" if self.without_truth => Err(Error::invalid(
                "without_truth",
                "the real situation is the truth itself: ask for an agent's state without the truth",
            )),
            "truth" => Ok(StateRequest::Truth { step: self.step }),
            "agent" => Ok(StateRequest::Agent {
                step: self.step,
                agent: self.agent.clone().ok_or_else(|| Error::invalid("agent", "whose state?"))?,
                without_truth: self.without_truth,
            }),
            "node" => Ok(StateRequest::Node {
                decision: need(self.decision, "decision", "which decision's tree?")?,
                node: need(self.node, "node", "which node?")?,
            }),
            other => Err(Error::invalid("of", format!("{other:?} is not truth, agent or node"))),
        }
    }
}

/// Which state of a run to look at; `step` (default: the last) for the
/// truth and an agent's state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StateRequest {
    /// The real situation `(M, {w*})`.
    Truth {
        /// After this many steps (default: the last).
        step: Option<usize>,
    },
    /// An agent's own state.
    Agent {
        /// After this many steps (default: the last).
        step: Option<usize>,
        /// The agent's name in formulas.
        agent: String,
        /// Leave the true world out ([`RunStateView::true_world`] is `None`).
        without_truth: bool,
    },
    /// The state of a node of a decision's search tree.
    Node {
        /// The decision, by its index in the record.
        decision: usize,
        /// The node, by its index in the tree.
        node: usize,
    },
}

impl StateRequest {
    /// The request's wire name: `truth`, `agent` or `node`.
    pub fn wire_name(&self) -> &'static str {
        match self {
            StateRequest::Truth { .. } => "truth",
            StateRequest::Agent { .. } => "agent",
            StateRequest::Node { .. } => "node",
        }
    }
}

/// A node of a search tree as people see it.
#[derive(Clone, Debug, Serialize)]
pub struct TreeNodeInfo {
    /// The node as the search exports it.
    #[serde(flatten)]
    pub view: NodeView,
    /// The action in the case's words (split nodes).
    pub words: Option<String>,
    /// The perspective chain without repeats ([`chain_without_repeats`]).
    pub chain: Vec<String>,
    /// The same for people: "Robot thinks Human thinks".
    pub chain_words: String,
    /// Actions from the root.
    pub depth: u32,
    /// All children in the tree (a view may show fewer).
    pub child_count: usize,
}

/// A decision's search tree as data.
#[derive(Clone, Debug, Serialize)]
pub struct TreeInfo {
    /// The decision's index.
    pub decision: usize,
    /// The decision as recorded.
    pub record: DecisionRecord,
    /// Nodes in the whole tree.
    pub total_nodes: usize,
    /// The nodes shown: breadth-first from the root, most visited children first.
    pub nodes: Vec<TreeNodeInfo>,
}

/// A state of a run, with what a picture of it needs.
#[derive(Clone, Debug)]
pub struct RunStateView {
    /// The state.
    pub state: State,
    /// People's words for its constraints.
    pub words: StateWords,
    /// The true world, for the real situation and agents' states that share its worlds.
    pub true_world: Option<usize>,
    /// The steps taken when it was the state.
    pub step: usize,
    /// The perspective the state is already in (a tree node's chain, names).
    pub chain: Vec<String>,
    /// The same, for people ("Robot", "Human").
    pub chain_labels: Vec<String>,
    /// For an agent's state: the perspective that shows what it believes.
    pub suggested_perspective: Vec<String>,
    /// For a node: the node.
    pub node: Option<TreeNodeInfo>,
}

/// How much of a run a reader has been sent: counts of steps, decisions,
/// transcript lines and events.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunCursor {
    steps: usize,
    decisions: usize,
    transcript: usize,
    events: usize,
}

/// What changed in a run since a [`RunCursor`]: for each list, the index
/// from which the reader's copy is replaced (`*_from`, at most its length)
/// and the items from there; and the outcome fields, whole. A run that went
/// back (truncated) has lists that are prefixes of the old ones, so the
/// reader cuts its copy at `*_from` and appends.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunChange<'a> {
    /// The reader's steps are kept up to here.
    pub steps_from: usize,
    /// The steps from `steps_from` on.
    pub steps: &'a [StepRecord],
    /// The same steps in plain English, one for each of `steps`.
    pub step_words: Vec<StepWords>,
    /// The reader's decisions are kept up to here.
    pub decisions_from: usize,
    /// The decisions from `decisions_from` on.
    pub decisions: &'a [DecisionRecord],
    /// The same decisions in words (subroutine, choice, why), one for each of `decisions`.
    pub decision_words: Vec<DecisionWords>,
    /// The reader's transcript lines are kept up to here.
    pub transcript_from: usize,
    /// The lines from `transcript_from` on.
    pub transcript: &'a [String],
    /// The reader's events are kept up to here.
    pub events_from: usize,
    /// The events from `events_from` on.
    pub events: &'a [RunEvent],
    /// How the run ended (`hang` while it runs).
    pub outcome: Outcome,
    /// The outcome for people ([`Outcome::label`]).
    pub outcome_label: &'static str,
    /// Did the step cap end the run?
    pub step_cap_hit: bool,
    /// On failure: does every agent believe execution failed?
    pub all_believe_failure: bool,
    /// On success: does every agent believe execution succeeded?
    pub all_believe_success: bool,
}

impl RunStateView {
    /// The state as a model of its own, to look at and ask about: a copy of
    /// the run's language and of the state's knowledge bases in a reasoner of
    /// its own, so that formulas typed by people never touch the run's
    /// language and runs stay reproducible whatever is asked of them.
    pub fn to_model(&self, session: &RunSession) -> LoadedModel {
        let ws = session.sim().workspace();
        let language = ws.language.clone();
        let mut reasoner = Reasoner::new(&language);
        let state = self.state.map_kbs(|kb| reasoner.kb(ws.reasoner.constraints(kb).iter().copied()));
        LoadedModel { description: Some(session.case_name().to_string()), language, reasoner, state, formulas: vec![] }
    }
}

impl RunSession {
    /// What changed since `cursor`, which moves to now.
    pub fn change_since(&self, cursor: &mut RunCursor) -> RunChange<'_> {
        let r = self.sim().record();
        let events = self.events();
        let from = |seen: usize, len: usize| seen.min(len);
        let (language, text) = (&self.sim().workspace().language, self.sim().text());
        let steps = &r.steps[from(cursor.steps, r.steps.len())..];
        let decisions = &r.decisions[from(cursor.decisions, r.decisions.len())..];
        let team = self.team();
        let kind_of = |d: &DecisionRecord| {
            let a = text.agents.iter().position(|x| *x == d.agent);
            a.and_then(|a| team.get(a)).copied().unwrap_or(super::AgentKind::Epike)
        };
        let change = RunChange {
            steps_from: from(cursor.steps, r.steps.len()),
            steps,
            step_words: steps.iter().map(step_words).collect(),
            decisions_from: from(cursor.decisions, r.decisions.len()),
            decisions,
            decision_words: decisions.iter().map(|d| decision_words(language, text, d, kind_of(d))).collect(),
            transcript_from: from(cursor.transcript, r.transcript.len()),
            transcript: &r.transcript[from(cursor.transcript, r.transcript.len())..],
            events_from: from(cursor.events, events.len()),
            events: &events[from(cursor.events, events.len())..],
            outcome: r.outcome,
            outcome_label: r.outcome.label(),
            step_cap_hit: r.step_cap_hit,
            all_believe_failure: r.all_believe_failure,
            all_believe_success: r.all_believe_success,
        };
        *cursor = RunCursor {
            steps: r.steps.len(),
            decisions: r.decisions.len(),
            transcript: r.transcript.len(),
            events: events.len(),
        };
        change
    }

    /// The kept search tree of `decision`, or an error saying why there is none.
    pub fn tree(&self, decision: usize) -> Result<&Tree> {
        let sim = self.sim();
        let Some(d) = sim.record().decisions.get(decision) else {
            return Err(Error::invalid("decision", format!("no decision {decision} in this run")));
        };
        sim.tree(decision).ok_or_else(|| {
            if d.subroutine.is_none() || d.iterations == 0 {
                Error::invalid("decision", format!("decision {decision} needed no search, so it has no tree"))
            } else {
                let why = if sim.trees_let_go() {
                    "the run's states filled the storage limit, so its trees were let go".to_string()
                } else {
                    format!("more than {MAX_KEPT_TREE_NODES} nodes kept already")
                };
                Error::limit("decision", format!("the tree of decision {decision} was not kept ({why})"))
            }
        })
    }

    /// An agent's name for people, given its name in formulas (the name itself if unknown).
    pub fn label_of(&self, name: &str) -> String {
        let sim = self.sim();
        sim.workspace().language.agent(name).map_or_else(|| name.to_string(), |a| sim.text().agent(a).to_string())
    }

    fn node_info(&self, tree: &Tree, view: NodeView) -> TreeNodeInfo {
        let sim = self.sim();
        let n = &tree.nodes[view.id];
        let words = match (&n.act, n.agent) {
            (Some(act), Some(a)) => Some(act_sentence(&sim.workspace().language, sim.text(), a, act)),
            _ => None,
        };
        let chain = chain_without_repeats(&view.perspective);
        let labels: Vec<String> = chain.iter().map(|a| self.label_of(a)).collect();
        TreeNodeInfo {
            depth: n.depth,
            child_count: tree.children_of(view.id).len(),
            words,
            chain_words: chain_words(&labels),
            chain,
            view,
        }
    }

    /// The search tree of `decision` as data: at most `max_nodes` (clamped to
    /// 1..=[`MAX_TREE_VIEW_NODES`]) nodes of at least `min_visits` visits.
    pub fn tree_info(&self, decision: usize, max_nodes: usize, min_visits: u32) -> Result<TreeInfo> {
        let tree = self.tree(decision)?;
        let language = &self.sim().workspace().language;
        let views = tree.view(language, max_nodes.clamp(1, MAX_TREE_VIEW_NODES), min_visits);
        Ok(TreeInfo {
            decision,
            record: self.sim().record().decisions[decision].clone(),
            total_nodes: tree.nodes.len(),
            nodes: views.into_iter().map(|v| self.node_info(tree, v)).collect(),
        })
    }

    /// The search tree of `decision` as Graphviz DOT (as `epike tree --dot` draws it).
    pub fn tree_dot(&self, decision: usize, max_nodes: usize, min_visits: u32) -> Result<String> {
        let tree = self.tree(decision)?;
        let language = &self.sim().workspace().language;
        Ok(crate::search::tree_dot(&tree.view(language, max_nodes.clamp(1, MAX_TREE_VIEW_NODES), min_visits)))
    }

    /// The state `request` names, with its words and what its picture needs.
    pub fn state_view(&self, request: &StateRequest) -> Result<RunStateView> {
        let sim = self.sim();
        let ws = sim.workspace();
        let last = self.steps();
        let step = match request {
            StateRequest::Truth { step } | StateRequest::Agent { step, .. } => step.unwrap_or(last),
            StateRequest::Node { .. } => last,
        };
        let Some(snap) = sim.history().get(step) else {
            return Err(Error::invalid("step", format!("no step {step}: the run has {last} steps")));
        };
        let truth = ws.state(snap.truth);
        let true_world = truth.designated().first().copied();
        let (state, chain, suggested, node, true_world) = match request {
            StateRequest::Truth { .. } => (truth.clone(), vec![], vec![], None, true_world),
            StateRequest::Agent { agent, without_truth, .. } => {
                let a = self.agent(agent)?;
                let Some(&id) = snap.agents.get(a.index()) else {
                    return Err(Error::invalid("agent", format!("no state for agent {agent}")));
                };
                let s = ws.state(id).clone();
                let same = s.model().kbs() == truth.model().kbs() && s.model().order() == truth.model().order();
                let shown = if same && !without_truth { true_world } else { None };
                (s, vec![], vec![agent.clone()], None, shown)
            }
            StateRequest::Node { decision, node } => {
                let tree = self.tree(*decision)?;
                if *node >= tree.nodes.len() {
                    return Err(Error::invalid("node", format!("no node {node} (the tree has {})", tree.nodes.len())));
                }
                let info = self.node_info(tree, tree.node_view(&ws.language, *node));
                (ws.state(tree.nodes[*node].state).clone(), info.chain.clone(), vec![], Some(info), None)
            }
        };
        let words = StateWords::of(&ws.language, &ws.reasoner, sim.text(), &state);
        let chain_labels = chain.iter().map(|n| self.label_of(n)).collect();
        Ok(RunStateView { state, words, true_world, step, chain, chain_labels, suggested_perspective: suggested, node })
    }
}
