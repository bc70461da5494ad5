//! The MCTS of "Adaptation and Communication in Human-Robot Teaming to
//! Handle Discrepancies in Agents' Beliefs about Plans" (sections "Search
//! Tree", "Tree Policy & Simulation (Default) Policy", "Back Up", "Implicit
//! Belief Revision", "Performance Optimization"); `docs/algorithm.md`
//! ("Search Tree, Tree Policy, Back Up") for what the paper leaves open and
//! our further decisions: one split node for coinciding views, the deadline
//! checks, settled nodes.

use super::act::{Act, ActKind};
use super::config::{Goal, LnTable, MctsConfig};
use super::tree::{Children, Edge, Node, NodeId, NodeKind, Stats, Tree, View};
use super::workspace::{StateId, Workspace};
use crate::logic::{AgentId, Formula, FormulaId};
use crate::model::Poll;
use rand::rngs::StdRng;
use rand::RngExt;

const EPS: f64 = 1e-9;

/// Why a search stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// All iterations were run.
    Iterations,
    /// The caller's deadline (or cancel) stopped it.
    Deadline,
    /// The tree reached its node limit.
    NodeLimit,
    /// The workspace holds as much as it may ([`Workspace::max_stored`]).
    StorageLimit,
    /// The root has nothing left to explore (every path is terminal).
    Exhausted,
}

impl StopReason {
    /// Every reason, in the order of the enum.
    pub const ALL: [StopReason; 5] = [
        StopReason::Iterations,
        StopReason::Deadline,
        StopReason::NodeLimit,
        StopReason::StorageLimit,
        StopReason::Exhausted,
    ];

    /// The reason's one name on the wire and in run records (`iterations`, `node_limit`, …).
    pub fn wire_name(self) -> &'static str {
        match self {
            StopReason::Iterations => "iterations",
            StopReason::Deadline => "deadline",
            StopReason::NodeLimit => "node_limit",
            StopReason::StorageLimit => "storage_limit",
            StopReason::Exhausted => "exhausted",
        }
    }

    /// The reason for people (the wire name with spaces: `node limit`).
    pub fn label(self) -> &'static str {
        match self {
            StopReason::Iterations => "iterations",
            StopReason::Deadline => "deadline",
            StopReason::NodeLimit => "node limit",
            StopReason::StorageLimit => "storage limit",
            StopReason::Exhausted => "exhausted",
        }
    }
}

/// One of the root's actions with its score and visits: why the agent chose.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RootAction {
    /// The action (machine text, e.g. `execute e_mug`).
    pub action: String,
    /// Its score.
    pub score: f64,
    /// Its visits.
    pub visits: u32,
}

/// How an iteration ended.
enum Step {
    /// It ran to its back-up.
    Done,
    /// Nothing is left to explore.
    Exhausted,
    /// The clock stopped it before its back-up.
    Interrupted,
}

/// The result of one search.
pub struct SearchResult {
    /// The chosen action, `None` to wait.
    pub choice: Option<Act>,
    /// The root's actions with scores and visits, in expansion order.
    pub root_actions: Vec<(Act, f64, u32)>,
    /// Iterations run.
    pub iterations: u32,
    /// Why the search stopped.
    pub stop: StopReason,
    /// The tree.
    pub tree: Tree,
}

/// The caller's `stop` closure as the search asks it: every iteration and
/// inside long ones; once it has said stop, the answer stays stop.
struct Clock<'s> {
    stop: &'s mut dyn FnMut(u32) -> bool,
    /// Iterations completed (what `stop` is told, at least 1).
    done: u32,
    fired: bool,
}

impl Clock<'_> {
    /// Has the caller asked the search to stop?
    fn expired(&mut self) -> bool {
        if !self.fired {
            self.fired = (self.stop)(self.done.max(1));
        }
        self.fired
    }
}

/// A workspace operation that asks the clock now and then while it works
/// (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up": Deadline); `Err(Cut)` if the clock stopped it.
fn within<T>(
    ws: &mut Workspace,
    clock: &mut Clock<'_>,
    op: impl FnOnce(&mut Workspace, &mut Poll<'_>) -> Option<T>,
) -> Result<T, Cut> {
    let mut ask = || clock.expired();
    op(ws, &mut Poll::new(&mut ask)).ok_or(Cut)
}

/// The search was cut short inside an iteration: by the clock, or because
/// the workspace holds as much as it may.
struct Cut;

/// Which remembered truth of a state: the termination formula or `suc`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Truth {
    /// The termination formula.
    Done,
    /// `suc`.
    Suc,
}

/// Whether a root or decision node may expand a pending candidate: while
/// its best expanded action scores strictly above `penalty`, it has nothing
/// to expand (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up":
/// lazy expansion).
#[derive(Clone, Copy, Debug)]
struct Bar {
    /// The highest penalty among the pending candidates when all of them are
    /// communications, else ∞ (∞ for the other nodes).
    penalty: f64,
    /// The best subjective score among the expanded actions (−∞ with none),
    /// kept by the back-up while candidates are pending.
    best: f64,
}

impl Bar {
    /// The bar of a node with nothing known yet: anything may be expanded.
    const OPEN: Bar = Bar { penalty: f64::INFINITY, best: f64::NEG_INFINITY };
}

/// The most nodes a search reserves room for before it starts.
const RESERVED_NODES: usize = 4096;

/// The MCTS over one workspace.
pub struct Mcts<'w> {
    ws: &'w mut Workspace,
    config: MctsConfig,
    rng: StdRng,
    tree: Tree,
    /// What the tree policy and the back-up read of each node, by node id:
    /// the authoritative copy while the search runs, written back into
    /// `tree` when it ends.
    stats: Vec<Stats>,
    /// By node id, what a root or decision node with pending candidates
    /// needs to know whether it may expand one ([`Bar`]).
    bars: Vec<Bar>,
    agents: Vec<AgentId>,
    /// By agent: the other agents, whom it may ask.
    others: Vec<Vec<AgentId>>,
    /// The termination formula, interned once (SearchAction: failure, tested before `suc`).
    done_id: FormulaId,
    /// `suc`, interned.
    suc_id: FormulaId,
    /// The agents who may execute (the rollouts' movers), in agent order.
    movers: Vec<AgentId>,
    /// The path of the current iteration, kept between iterations.
    path: Vec<NodeId>,
    /// `ln` of every visit count up to the root's.
    ln_table: LnTable,
    /// What is known of `done` and `suc` (in that order) at each state, by state id.
    truths: Vec<[Option<bool>; 2]>,
    /// The rollouts' order of movers, kept between rollouts.
    order: Vec<AgentId>,
}

/// The formula whose truth ends a path of the subroutine `goal` (paper, "Overall
/// Algorithm"): SearchAction `entailed(⊥)` (utility 0; `suc` and the horizon are
/// tested after it), ExplainFailure `⋀_i B_i entailed(⊥)`, AskIfFailure
/// `B_a entailed(⊥) ∨ B_a ¬entailed(⊥)`, ExplainSuccess `⋀_i B_i suc` (utility 1).
fn termination_formula(goal: Goal, ego: AgentId, agents: &[AgentId], failure: &Formula) -> Formula {
    let everyone = |f: &Formula| Formula::all(agents.iter().map(|&a| f.clone().believed_by(a)).collect());
    match goal {
        Goal::SearchAction => failure.clone(),
        Goal::ExplainFailure => everyone(failure),
        Goal::AskIfFailure => {
            Formula::Or(vec![failure.clone().believed_by(ego), failure.clone().not().believed_by(ego)])
        }
        Goal::ExplainSuccess => everyone(&Formula::Suc),
    }
}

impl<'w> Mcts<'w> {
    /// A search from the root state `s_ego = (M, min_a(W_d))`.
    pub fn new(ws: &'w mut Workspace, config: MctsConfig, root: StateId, rng: StdRng) -> Self {
        let agents: Vec<AgentId> = ws.language.agent_ids().collect();
        let done = termination_formula(config.goal, config.ego, &agents, ws.failure());
        let mut node = Node::new(NodeKind::RootDecision, root, None);
        node.agent = Some(config.ego);
        let (done_id, suc_id) = (ws.intern_formula(&done), ws.intern_formula(&Formula::Suc));
        let movers = agents.iter().copied().filter(|&a| config.actions_of(a).execution).collect();
        let nodes = Self::first_nodes(node, &config);
        // As many slots as nodes: a Breakfast search holds about half a slot
        // per node, a random V=8 task about three (the list then grows).
        let room = nodes.capacity();
        let others = agents.iter().map(|&a| agents.iter().copied().filter(|&b| b != a).collect()).collect();
        let mut stats = Vec::with_capacity(nodes.capacity());
        stats.extend(nodes.iter().map(Stats::of));
        Mcts {
            ws,
            config,
            rng,
            tree: Tree { nodes, edges: Vec::with_capacity(room) },
            stats,
            bars: {
                let mut bars = Vec::with_capacity(room);
                bars.push(Bar::OPEN);
                bars
            },
            agents,
            others,
            done_id,
            suc_id,
            movers,
            path: Vec::new(),
            ln_table: LnTable::take(),
            truths: Vec::new(),
            order: Vec::new(),
        }
    }

    /// The node list holding the root, with room for a typical search (two
    /// nodes per iteration, at most [`RESERVED_NODES`]: Breakfast searches
    /// build 0.85–1.8 nodes an iteration, random V=8 tasks about 3.5; each
    /// growth copies every node).
    fn first_nodes(root: Node, config: &MctsConfig) -> Vec<Node> {
        let room =
            (config.iterations as usize).saturating_mul(2).saturating_add(16).min(config.max_nodes).min(RESERVED_NODES);
        let mut nodes = Vec::with_capacity(room);
        nodes.push(root);
        nodes
    }

    /// Run the search. `stop(n)` is asked before every iteration and inside
    /// long ones (before each expansion, between the predict children of a
    /// split, between rollout steps, and inside the workspace's updates,
    /// candidate lists and truth, every few dozen worlds' work), `n` the
    /// iterations completed so far (at least 1); once it answers true the
    /// search ends within that call's work, leaving out the interrupted
    /// iteration and abandoning the workspace operation it was in. `stop(0)` is called once
    /// as the search begins, its answer ignored, so that a caller can start a
    /// per-decision clock.
    pub fn run(mut self, stop: &mut dyn FnMut(u32) -> bool) -> SearchResult {
        let _ = stop(0);
        let mut clock = Clock { stop, done: 0, fired: false };
        let mut reason = StopReason::Iterations;
        for i in 0..self.config.iterations {
            clock.done = i;
            if i > 0 && clock.expired() {
                reason = StopReason::Deadline;
                break;
            }
            if self.tree.nodes.len() >= self.config.max_nodes {
                reason = StopReason::NodeLimit;
                break;
            }
            if self.full() {
                reason = StopReason::StorageLimit;
                break;
            }
            match self.iterate(&mut clock) {
                Step::Done => {}
                Step::Exhausted => {
                    reason = StopReason::Exhausted;
                    clock.done += 1;
                    break;
                }
                Step::Interrupted => {
                    reason = if clock.fired { StopReason::Deadline } else { StopReason::StorageLimit };
                    break;
                }
            }
            clock.done = i + 1;
        }
        let done = clock.done;
        for (node, stats) in self.tree.nodes.iter_mut().zip(&self.stats) {
            stats.store(node);
        }
        let tree = &self.tree;
        let root_actions: Vec<(Act, f64, u32)> = tree
            .action_slots(0)
            .iter()
            .map(|e| {
                let s = &tree.nodes[e.subjective()];
                (tree.candidate(0, e).clone(), s.score, s.visits)
            })
            .collect();
        let choice = choose(&root_actions, &mut self.rng);
        SearchResult { choice, root_actions, iterations: done, stop: reason, tree: self.tree }
    }

    /// Does the workspace hold as much as it may?
    fn full(&self) -> bool {
        self.ws.stored() >= self.ws.max_stored
    }

    /// Should the iteration stop here: has the clock stopped it, or is the
    /// workspace full?
    fn cut(&mut self, clock: &mut Clock<'_>) -> bool {
        clock.expired() || self.full()
    }

    /// The termination test of the configured subroutine at a global state.
    fn terminal(&mut self, s: StateId, horizon: u32, clock: &mut Clock<'_>) -> Result<Option<f64>, Cut> {
        Ok(match self.config.goal {
            Goal::SearchAction => {
                if self.holds_remembered(s, Truth::Done, clock)? {
                    Some(0.0)
                } else if self.holds_remembered(s, Truth::Suc, clock)? || horizon >= self.config.horizon {
                    Some(1.0)
                } else {
                    None
                }
            }
            _ => self.holds_remembered(s, Truth::Done, clock)?.then_some(1.0),
        })
    }

    /// `s ⊨ done` or `s ⊨ suc`, asked of the workspace once per state and
    /// search (remembered only once answered).
    #[inline(never)]
    fn holds_remembered(&mut self, s: StateId, which: Truth, clock: &mut Clock<'_>) -> Result<bool, Cut> {
        let i = s.index();
        if self.truths.len() <= i {
            self.truths.resize(i + 1, [None; 2]);
        }
        let slot = which as usize;
        if let Some(known) = self.truths[i][slot] {
            return Ok(known);
        }
        let f = if which == Truth::Done { self.done_id } else { self.suc_id };
        let holds = within(self.ws, clock, |ws, p| ws.holds_within(s, f, p))?;
        self.truths[i][slot] = Some(holds);
        Ok(holds)
    }

    /// One iteration: select down the tree, expand one thing, back up.
    /// Interrupted by the clock, it backs up nothing and leaves the tree as
    /// it was, apart from candidate lists and decision nodes it created.
    fn iterate(&mut self, clock: &mut Clock<'_>) -> Step {
        self.ln_table.cover(self.stats[0].visits + 1);
        let mut path = std::mem::take(&mut self.path);
        let descent = self.descend(&mut path, clock);
        let step = match descent {
            None => Step::Interrupted,
            Some(expanded) => {
                self.back_up(&path, expanded);
                let exhausted = if self.config.skip_settled {
                    // Settled, or nothing to expand and no live action: every later
                    // iteration would do the same nothing.
                    self.stats[0].settled || (path.len() == 1 && !expanded)
                } else {
                    path.len() == 1 && self.tree.nodes[0].terminal
                };
                if exhausted {
                    Step::Exhausted
                } else {
                    Step::Done
                }
            }
        };
        self.path = path;
        step
    }

    /// The tree policy of one iteration: from the root down to the node
    /// where it expands something or stops, each node visited pushed on
    /// `path` (cleared first). Whether it expanded something; `None` if the
    /// clock stopped it (or the workspace is full). A function of its own
    /// (not inlined), like the other phases of an iteration, so that a
    /// profile by symbol shows the phases apart.
    ///
    /// The tree is layered: a root or decision node's actions lead to split
    /// nodes, a split's children are predict nodes and a predict node's are
    /// decision nodes. So one round of the loop is the three steps in that
    /// order, and no step asks which kind of node it is at.
    #[inline(never)]
    fn descend(&mut self, path: &mut Vec<NodeId>, clock: &mut Clock<'_>) -> Option<bool> {
        path.clear();
        path.push(0);
        let mut node = 0;
        let mut expanded = false;
        loop {
            // A root or decision node: expand a candidate, or go into an action's view.
            debug_assert!(matches!(self.tree.nodes[node].kind, NodeKind::RootDecision | NodeKind::Decision));
            if self.prepare(node, clock).is_err() {
                return None;
            }
            if let Some(pos) = self.next_expandable(node) {
                return self.expand_action(node, pos, clock).then_some(true);
            }
            let Some(split) = self.select_action(node) else { break };
            path.push(split);
            // A split node: into one of its predict children (one per outcome).
            let n = &self.tree.nodes[split];
            debug_assert_eq!(n.kind, NodeKind::Split);
            if n.terminal || n.children.is_empty() {
                break;
            }
            let Some(predict) = self.select_predict(split) else { break };
            path.push(predict);
            // A predict node: its decision children are made on the first visit.
            let n = &self.tree.nodes[predict];
            debug_assert_eq!(n.kind, NodeKind::Predict);
            if n.terminal || n.depth >= self.config.max_depth {
                break;
            }
            if n.children.is_empty() {
                self.expand_predict(predict);
                expanded = true;
                if self.tree.nodes[predict].children.is_empty() {
                    break;
                }
            }
            let Some(decision) = self.select_decision(predict) else { break };
            path.push(decision);
            node = decision;
        }
        Some(expanded)
    }

    /// Back up. A node's score is a function of its children's scores (and
    /// noop probabilities), not of visits. Only the last two nodes of the
    /// path can have new children or actions, and only if the iteration
    /// `expanded` something: without an expansion nothing is rescored, and
    /// once a rescore changes nothing, nothing above it can change either;
    /// only the visits are counted (`skip_settled` needs every node
    /// re-settled).
    #[inline(never)]
    fn back_up(&mut self, path: &[NodeId], expanded: bool) {
        if !expanded && !self.config.skip_settled {
            // Nothing below any node of the path changed but visits.
            for &id in path {
                self.stats[id].visits += 1;
            }
            return;
        }
        let mut changed = true;
        for (i, &id) in path.iter().enumerate().rev() {
            self.stats[id].visits += 1;
            if changed || self.config.skip_settled {
                let before = (self.stats[id].score.to_bits(), self.stats[id].p_noop.to_bits());
                self.rescore(id);
                self.settle(id);
                let after = (self.stats[id].score.to_bits(), self.stats[id].p_noop.to_bits());
                changed = before != after || i + 2 >= path.len();
            }
        }
    }

    /// Does a view of an action matter to its root or decision node? The
    /// subjective score always does; the objective one is the expectation's
    /// `oc`, which is 0 for noop whatever its split holds.
    fn view_matters(e: &Edge, objective: bool) -> bool {
        !objective || e.kind != ActKind::Noop
    }

    /// Mark a node settled when nothing below it can change what is read of
    /// it (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up": visits that change nothing). Called at
    /// creation and on back-up, children first; only with `skip_settled`,
    /// the one reader of the mark.
    fn settle(&mut self, id: NodeId) {
        if !self.config.skip_settled {
            return; // nothing reads `settled` then
        }
        let (n, stats) = (&self.tree.nodes[id], &self.stats);
        let settled = match n.kind {
            NodeKind::Split => {
                n.terminal
                    || stats[n.children.range()].iter().all(|c| c.settled)
                    || stats[n.children.range()].iter().any(|c| c.settled && c.score <= 0.0)
            }
            NodeKind::Predict => {
                n.terminal
                    || n.depth >= self.config.max_depth
                    || (!n.children.is_empty() && stats[n.children.range()].iter().all(|c| c.settled))
            }
            NodeKind::RootDecision | NodeKind::Decision => {
                let actions = self.tree.action_slots(id);
                n.ready
                    && n.pending == 0
                    && ((n.kind == NodeKind::Decision && actions.iter().all(|e| e.kind == ActKind::Noop))
                        || actions.iter().all(|e| {
                            stats[e.subjective()].settled
                                && (!Self::view_matters(e, true) || stats[e.objective()].settled)
                        }))
            }
        };
        self.stats[id].settled = settled;
    }

    /// Compute the candidate actions of a root or decision node once
    /// (`Err` if the clock stopped it: the node is left unprepared).
    fn prepare(&mut self, id: NodeId, clock: &mut Clock<'_>) -> Result<(), Cut> {
        if self.tree.nodes[id].ready {
            return Ok(());
        }
        self.prepare_candidates(id, clock)
    }

    /// [`Self::prepare`] for a node that is not ready yet.
    #[inline(never)]
    fn prepare_candidates(&mut self, id: NodeId, clock: &mut Clock<'_>) -> Result<(), Cut> {
        let n = &self.tree.nodes[id];
        let (state, agent) = (n.state, n.agent.unwrap_or(self.config.ego));
        let types = self.config.actions_of(agent);
        let others = &self.others[agent.index()];
        let candidates = within(self.ws, clock, |ws, p| ws.candidates_polled(state, agent, types, others, p))?;
        // The workspace's list is shared; the node's slots hold positions in it.
        let only_noop = self.tree.nodes[id].depth >= self.config.max_depth;
        let no_noop = !self.config.root_noop && self.tree.nodes[id].kind == NodeKind::RootDecision;
        self.tree.set_candidates(id, candidates, |a| (!only_noop || *a == Act::Noop) && !(no_noop && *a == Act::Noop));
        self.tree.nodes[id].ready = true;
        self.bars[id].penalty = self.pending_penalty(id);
        Ok(())
    }

    /// The position in `pending` of the next candidate to expand, if any:
    /// communications are skipped while an expanded action scores strictly
    /// above their penalty. The pending candidates are looked at only when
    /// one of them may be expanded (the best score is not above the node's
    /// [`Bar`]).
    fn next_expandable(&self, id: NodeId) -> Option<usize> {
        if self.tree.nodes[id].pending == 0 {
            return None;
        }
        let bar = self.bars[id];
        debug_assert_eq!(bar.best.to_bits(), self.best_action_score(id).to_bits(), "node {id}: the bar's best score");
        if bar.best > bar.penalty {
            debug_assert!(
                !self.tree.pending_slots(id).iter().any(|e| self.expandable(e, bar.best)),
                "node {id}: nothing pending is expandable above its bar"
            );
            return None;
        }
        self.next_pending(id, bar.best)
    }

    /// [`Self::next_expandable`] for a node with candidates left that may
    /// expand one, `best` its best action's subjective score.
    #[inline(never)]
    fn next_pending(&self, id: NodeId, best: f64) -> Option<usize> {
        self.tree.pending_slots(id).iter().position(|e| self.expandable(e, best))
    }

    /// May a pending candidate be expanded at a node whose best expanded
    /// action scores `best`?
    fn expandable(&self, e: &Edge, best: f64) -> bool {
        !e.kind.is_communication() || best <= self.config.penalties.of(e.kind)
    }

    /// The best subjective score among the expanded actions of a root or
    /// decision node (−∞ with none).
    fn best_action_score(&self, id: NodeId) -> f64 {
        self.tree.action_slots(id).iter().map(|e| self.stats[e.subjective()].score).fold(f64::NEG_INFINITY, f64::max)
    }

    /// [`Bar::penalty`] of a root or decision node for its pending
    /// candidates as they are now.
    fn pending_penalty(&self, id: NodeId) -> f64 {
        self.tree
            .pending_slots(id)
            .iter()
            .map(|e| if e.kind.is_communication() { self.config.penalties.of(e.kind) } else { f64::INFINITY })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Add a node (and its stats); its id.
    #[inline(always)]
    fn push(&mut self, node: Node) -> NodeId {
        let id = self.tree.nodes.len();
        assert!(id < u32::MAX as usize, "fewer than 2^32 nodes");
        self.stats.push(Stats::of(&node));
        self.bars.push(Bar::OPEN);
        self.tree.nodes.push(node);
        id
    }

    /// Expand the candidate at `pos` of a root or decision node: its split
    /// node(s). False, with the tree as it was, if the clock stopped it or
    /// the workspace is full.
    #[inline(never)]
    fn expand_action(&mut self, id: NodeId, pos: usize, clock: &mut Clock<'_>) -> bool {
        if self.cut(clock) {
            return false;
        }
        let before = self.tree.nodes.len();
        let n = &self.tree.nodes[id];
        // The candidate list is shared: a handle to it, no copy of the action.
        let candidates = n.candidates.clone().expect("a prepared node has candidates");
        let act = &candidates[self.tree.pending_slots(id)[pos].candidate as usize];
        let agent = n.agent.unwrap_or(self.config.ego);
        let edge = if n.kind == NodeKind::RootDecision {
            let state = n.state;
            self.split(id, state, agent, act, View::Root, clock).map(|s| (s, s))
        } else {
            let objective_state = n.state;
            let subjective_state = self.ws.subjective(objective_state, agent);
            if subjective_state == objective_state {
                // The agent's most plausible worlds are the parent's state: one
                // split serves both views (`docs/algorithm.md`, "Search Tree").
                self.split(id, objective_state, agent, act, View::Both, clock).map(|s| (s, s))
            } else {
                self.split(id, subjective_state, agent, act, View::Subjective, clock).and_then(|sub| {
                    self.split(id, objective_state, agent, act, View::Objective, clock).map(|obj| (sub, obj))
                })
            }
        };
        let Some((subjective, objective)) = edge else {
            self.tree.nodes.truncate(before);
            self.stats.truncate(before);
            self.bars.truncate(before);
            return false;
        };
        self.tree.expand(id, pos, subjective, objective);
        self.bars[id].penalty = self.pending_penalty(id);
        self.stats[id].acted = true;
        true
    }

    /// A split node for `act` by `agent` applied to `state`, with its predict
    /// children scored by rollouts; `None` if the clock stopped it (the nodes
    /// it pushed are then left for the caller to drop).
    fn split(
        &mut self,
        parent: NodeId,
        state: StateId,
        agent: AgentId,
        act: &Act,
        view: View,
        clock: &mut Clock<'_>,
    ) -> Option<NodeId> {
        let p = &self.tree.nodes[parent];
        let (horizon, depth) = (p.horizon + u32::from(act.kind() == ActKind::Execution), p.depth + 1);
        let mut node = Node::new(NodeKind::Split, state, Some(parent));
        node.agent = Some(agent);
        node.act = Some(act.clone());
        node.view = Some(view);
        node.horizon = horizon;
        node.depth = depth;
        node.penalty = self.config.penalties.of(act.kind());
        let public = self.config.public_executions;
        match within(self.ws, clock, |ws, p| ws.apply_polled(state, agent, act, public, p)).ok()? {
            Err(_) => {
                node.terminal = true;
                node.settled = true;
                node.score = 0.0;
                Some(self.push(node))
            }
            Ok(t) => {
                node.state = t.state;
                if t.implicit_revision && matches!(act.kind(), ActKind::Execution | ActKind::Intent) {
                    node.revision = true;
                    node.terminal = true;
                    node.settled = true;
                    node.score = 0.0;
                    return Some(self.push(node));
                }
                let id = self.push(node);
                let designated = self.ws.state(t.state).designated().len();
                // The predict children are pushed one after another: ids id + 1, id + 2, …
                self.tree.nodes[id].children.start = (id + 1) as u32;
                for i in 0..designated {
                    let w = self.ws.state(t.state).designated()[i];
                    if self.cut(clock) {
                        return None;
                    }
                    let g = self.ws.repoint_one(t.state, w);
                    let mut pn = Node::new(NodeKind::Predict, g, Some(id));
                    pn.horizon = horizon;
                    pn.depth = depth;
                    pn.waiter = (*act == Act::Noop).then_some(agent);
                    match self.terminal(g, horizon, clock).ok()? {
                        Some(v) => {
                            pn.terminal = true;
                            pn.score = v;
                        }
                        None => {
                            let r = self.rollout(g, horizon, pn.waiter, clock)?;
                            pn.rollout = r;
                            pn.score = r;
                        }
                    }
                    let c = self.push(pn);
                    debug_assert_eq!(c, self.tree.nodes[id].children.range().end);
                    self.settle(c);
                    self.tree.nodes[id].children.len += 1;
                }
                self.rescore(id);
                self.settle(id);
                Some(id)
            }
        }
    }

    /// Create the decision nodes of a predict node: one per agent who may act here.
    #[inline(never)]
    fn expand_predict(&mut self, id: NodeId) {
        let n = &self.tree.nodes[id];
        let (state, waiter, horizon, depth) = (n.state, n.waiter, n.horizon, n.depth);
        // The decision children are pushed one after another, from the end of the list.
        self.tree.nodes[id].children = Children { start: self.tree.nodes.len() as u32, len: 0 };
        for i in 0..self.agents.len() {
            let a = self.agents[i];
            if Some(a) == waiter || !self.config.actions_of(a).any_action() {
                continue;
            }
            let mut d = Node::new(NodeKind::Decision, state, Some(id));
            d.agent = Some(a);
            d.horizon = horizon;
            d.depth = depth;
            let c = self.push(d);
            debug_assert_eq!(c, self.tree.nodes[id].children.range().end);
            self.tree.nodes[id].children.len += 1;
        }
    }

    /// UCB1 of a child with `visits` visits, given `ln_parent = ln(max(1, parent visits))`
    /// computed once per selection and the exploration constant `c`.
    #[inline(always)]
    fn ucb(c: f64, exploit: f64, visits: u32, ln_parent: f64) -> f64 {
        if visits == 0 {
            return f64::INFINITY;
        }
        exploit + c * (ln_parent / visits as f64).sqrt()
    }

    /// Tree policy at a root or decision node: UCB1 on the subjective score,
    /// then the less visited of the two views; with `skip_settled`, actions
    /// and views that are settled (or do not matter, like noop's objective
    /// view) are passed over.
    ///
    /// A node with one action (often a decision node that can only wait) is
    /// answered where the walk is; several go through [`Self::select_ucb`].
    #[inline(always)]
    fn select_action(&self, id: NodeId) -> Option<NodeId> {
        if self.config.skip_settled {
            return self.select_live_action(id);
        }
        match self.tree.action_slots(id) {
            [] => None,
            // One action: UCB1 picks it whatever its value.
            [e] => Some(self.less_visited_view(e)),
            _ => Some(self.select_ucb(id)),
        }
    }

    /// The view of an action the tree policy goes into: the objective one
    /// when it is a node of its own with fewer visits, else the subjective.
    #[inline(always)]
    fn less_visited_view(&self, e: &Edge) -> NodeId {
        let (s, o) = (e.subjective(), e.objective());
        if s != o && self.stats[o].visits < self.stats[s].visits {
            o
        } else {
            s
        }
    }

    /// [`Self::select_action`] at a node with two actions or more, without
    /// `skip_settled`: every view is live, so nothing is tested per action
    /// and no `Option` is carried through the argmax. The actions are read
    /// as the node's dense run of 16-byte slots and the children's
    /// statistics from the dense array (no [`Node`] is touched).
    #[inline(never)]
    fn select_ucb(&self, id: NodeId) -> NodeId {
        let actions = self.tree.action_slots(id);
        let stats = &self.stats;
        let l = self.ln_table.of(stats[id].visits);
        let c = self.config.exploration;
        let value = |e: &Edge| {
            // The objective view is read only when it is a node of its own.
            let s = &stats[e.subjective()];
            let visits = if e.subjective == e.objective { s.visits } else { s.visits + stats[e.objective()].visits };
            Self::ucb(c, s.score, visits, l)
        };
        // The first action is the best so far; a later one replaces it only
        // when strictly above, as UCB1's argmax does.
        let (mut best, mut at) = (value(&actions[0]), 0);
        for (i, e) in actions.iter().enumerate().skip(1) {
            let u = value(e);
            if u > best {
                (best, at) = (u, i);
            }
        }
        self.less_visited_view(&actions[at])
    }

    /// [`Self::select_action`] with `skip_settled`: only live views count,
    /// each view's liveness found once.
    fn select_live_action(&self, id: NodeId) -> Option<NodeId> {
        let actions = self.tree.action_slots(id);
        let stats = &self.stats;
        // Is a view live (it matters and is not settled)?
        let live = |e: &Edge| {
            let sub = !stats[e.subjective()].settled;
            let obj = Self::view_matters(e, true) && !stats[e.objective()].settled;
            (sub, obj)
        };
        let (i, views) = if let [e] = actions {
            // One action: UCB1 picks it (if live) whatever its value.
            let views = live(e);
            if !(views.0 || views.1) {
                return None;
            }
            (0, views)
        } else {
            let l = self.ln_table.of(stats[id].visits);
            let c = self.config.exploration;
            let mut best: Option<(f64, usize, (bool, bool))> = None;
            for (i, e) in actions.iter().enumerate() {
                let views = live(e);
                if !(views.0 || views.1) {
                    continue;
                }
                let s = &stats[e.subjective()];
                let visits =
                    if e.subjective == e.objective { s.visits } else { s.visits + stats[e.objective()].visits };
                let u = Self::ucb(c, s.score, visits, l);
                if best.is_none_or(|(b, _, _)| u > b) {
                    best = Some((u, i, views));
                }
            }
            let (_, i, views) = best?;
            (i, views)
        };
        let e = &actions[i];
        Some(match views {
            (true, true) => self.less_visited_view(e),
            (true, false) => e.subjective(),
            _ => e.objective(),
        })
    }

    /// UCB1 over the children of a split or predict node (with
    /// `skip_settled`, those not settled), on their score (`sign` -1: the
    /// worst case first). A single child is picked where the walk is (most
    /// splits and predict nodes have one: a call would cost more than the
    /// choice); several go through [`Self::select_among`].
    #[inline(always)]
    fn select_child(&self, id: NodeId, sign: f64) -> Option<NodeId> {
        let children = self.tree.nodes[id].children;
        if children.len() == 1 {
            // One candidate: UCB1 picks it whatever its value.
            let c = children.start as NodeId;
            return (!(self.config.skip_settled && self.stats[c].settled)).then_some(c);
        }
        self.select_among(id, children, sign)
    }

    /// [`Self::select_child`] over a node's several `children`.
    #[inline(never)]
    fn select_among(&self, id: NodeId, children: Children, sign: f64) -> Option<NodeId> {
        let skip = self.config.skip_settled;
        let l = self.ln_table.of(self.stats[id].visits);
        let c = self.config.exploration;
        // The children are consecutive nodes: one run of the dense array.
        let run = &self.stats[children.range()];
        let mut best: Option<(f64, usize)> = None;
        for (i, child) in run.iter().enumerate() {
            if skip && child.settled {
                continue;
            }
            let u = Self::ucb(c, sign * child.score, child.visits, l);
            if best.is_none_or(|(b, _)| u > b) {
                best = Some((u, i));
            }
        }
        best.map(|b| children.start as NodeId + b.1)
    }

    /// Tree policy at a split node: UCB1 on the negated score (the worst case first).
    fn select_predict(&self, id: NodeId) -> Option<NodeId> {
        self.select_child(id, -1.0)
    }

    /// Tree policy at a predict node: UCB1 on the decision child's score.
    fn select_decision(&self, id: NodeId) -> Option<NodeId> {
        self.select_child(id, 1.0)
    }

    /// Back up: recompute a node's score from its children's current scores.
    fn rescore(&mut self, id: NodeId) {
        let n = &self.tree.nodes[id];
        if n.terminal {
            return;
        }
        if n.pending > 0 {
            // A root or decision node with candidates left: its bar's best score.
            self.bars[id].best = self.best_action_score(id);
        }
        match n.kind {
            NodeKind::Split => {
                let min = self.stats[n.children.range()].iter().map(|c| c.score).fold(f64::INFINITY, f64::min);
                let score = if min.is_finite() { min * n.penalty } else { 0.0 };
                self.stats[id].score = score;
            }
            NodeKind::RootDecision => {
                let max =
                    self.tree.action_slots(id).iter().map(|e| self.stats[e.subjective()].score).fold(0.0, f64::max);
                self.stats[id].score = max;
            }
            NodeKind::Decision => {
                let (e, p_noop) = self.expectation(id);
                let st = &mut self.stats[id];
                st.score = e;
                st.p_noop = p_noop;
            }
            NodeKind::Predict => {
                let children = &self.stats[n.children.range()];
                let ready = !children.is_empty() && children.iter().all(|c| c.acted);
                if !ready {
                    self.stats[id].score = n.rollout;
                    return;
                }
                let mut all_wait = 1.0;
                let mut act_sum = 0.0;
                let mut e_sum = 0.0;
                for d in children {
                    all_wait *= d.p_noop;
                    act_sum += 1.0 - d.p_noop;
                    e_sum += d.score;
                }
                let score = if act_sum <= EPS { 0.0 } else { (1.0 - all_wait) * e_sum / act_sum };
                self.stats[id].score = score.clamp(0.0, 1.0);
            }
        }
    }

    /// A decision node's expected utility `E_a` and `P_a(noop)` over its best actions.
    fn expectation(&self, id: NodeId) -> (f64, f64) {
        let actions = self.tree.action_slots(id);
        let nodes = &self.stats;
        // (subjective score, objective score with noop's counted 0, is noop),
        // in the actions' order; no allocation, the same sums in the same order.
        let score = |e: &Edge| {
            let noop = e.kind == ActKind::Noop;
            let oc = if noop { 0.0 } else { nodes[e.objective()].score };
            (nodes[e.subjective()].score, oc, noop)
        };
        if let [e] = actions {
            // One action (often a decision node's noop): the operations below
            // on one term. It is then among the best (a perfect action is an
            // execution, no noop).
            let v = score(e);
            if 0.0f64.max(v.0) <= EPS {
                return (0.0, 1.0);
            }
            let total = -0.0 + v.0;
            let p_noop = if v.2 { -0.0 + v.0 / total } else { -0.0 };
            return (-0.0 + v.0 / total * v.1, p_noop);
        }
        let mut max = 0.0f64;
        let mut perfect = false;
        for e in actions {
            let (s, _, _) = score(e);
            max = max.max(s);
            perfect |= e.kind == ActKind::Execution && s >= 1.0 - EPS;
        }
        if max <= EPS {
            return (0.0, 1.0);
        }
        let best = |(s, _, noop): (f64, f64, bool)| s >= max - EPS && !(perfect && noop);
        // Sums start from -0.0, as `Iterator::sum` does (an empty one is -0.0).
        let mut total = -0.0;
        for e in actions {
            let v = score(e);
            if best(v) {
                total += v.0;
            }
        }
        let (mut e_sum, mut p_noop) = (-0.0, -0.0);
        for e in actions {
            let v = score(e);
            if best(v) {
                e_sum += v.0 / total * v.1;
                if v.2 {
                    p_noop += v.0 / total;
                }
            }
        }
        (e_sum, p_noop)
    }

    /// Simulation policy: agents in random order execute a random time point
    /// they believe feasible; 0 when nobody can act. The agent who just
    /// waited does not move first.
    /// `None` if the clock stopped it.
    fn rollout(&mut self, start: StateId, horizon: u32, waiter: Option<AgentId>, clock: &mut Clock<'_>) -> Option<f64> {
        let mut order = std::mem::take(&mut self.order);
        let score = self.rollout_with(&mut order, start, horizon, waiter, clock);
        self.order = order;
        score
    }

    /// [`Self::rollout`] with the scratch list of movers `order`.
    #[inline(never)]
    fn rollout_with(
        &mut self,
        order: &mut Vec<AgentId>,
        start: StateId,
        horizon: u32,
        waiter: Option<AgentId>,
        clock: &mut Clock<'_>,
    ) -> Option<f64> {
        let mut s = start;
        let mut h = horizon;
        let mut first = true;
        let limit = self.config.horizon + self.ws.language.vocabulary().time_points().len() as u32 + 1;
        let public = self.config.public_executions;
        for step in 0..limit {
            if let Some(v) = self.terminal(s, h, clock).ok()? {
                return Some(v);
            }
            if step > 0 && self.cut(clock) {
                return None;
            }
            order.clear();
            order.extend_from_slice(&self.movers);
            if first {
                order.retain(|&a| Some(a) != waiter);
            }
            first = false;
            // Fisher–Yates with the seeded generator.
            for i in (1..order.len()).rev() {
                let j = self.rng.random_range(0..=i);
                order.swap(i, j);
            }
            let mut moved = false;
            for &a in order.iter() {
                let options = within(self.ws, clock, |ws, p| ws.executable_within(s, a, p)).ok()?;
                if options.is_empty() {
                    continue;
                }
                let e = options[self.rng.random_range(0..options.len())];
                match within(self.ws, clock, |ws, p| ws.apply_polled(s, a, &Act::Execute(e), public, p)).ok()? {
                    Ok(t) => {
                        s = t.state;
                        h += 1;
                        moved = true;
                        break;
                    }
                    Err(_) => continue,
                }
            }
            if !moved {
                return Some(0.0);
            }
        }
        Some(self.terminal(s, h, clock).ok()?.unwrap_or(0.0))
    }
}

/// The root's choice: the action with the highest score if it is positive,
/// a non-noop on a tie (uniformly at random among tied non-noops, with the
/// search's seeded generator); otherwise wait (`None`).
fn choose(actions: &[(Act, f64, u32)], rng: &mut StdRng) -> Option<Act> {
    let max = actions.iter().map(|a| a.1).fold(0.0, f64::max);
    if max <= EPS {
        return None;
    }
    let tied: Vec<&Act> = actions.iter().filter(|a| a.1 >= max - EPS && a.0 != Act::Noop).map(|a| &a.0).collect();
    if tied.is_empty() {
        return None; // only noop is best: wait
    }
    Some(tied[rng.random_range(0..tied.len())].clone())
}
