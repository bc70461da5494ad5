//! The search tree (paper, "Search Tree"): root decision, split, predict and
//! decision nodes, subjective and objective edges, and its introspection as
//! serialisable data with a DOT export.

use super::act::{Act, ActKind};
use super::workspace::StateId;
use crate::logic::{AgentId, Language};
use std::rc::Rc;

/// Index of a node in the tree.
pub type NodeId = usize;

/// The paper's node types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// The root: the ego's best action (bold circle).
    RootDecision,
    /// The state after an action, split into global states (diamond).
    Split,
    /// What may happen from a global state (square).
    Predict,
    /// One agent's choice (circle).
    Decision,
}

impl NodeKind {
    /// Every kind, in the order of the enum.
    pub const ALL: [NodeKind; 4] = [NodeKind::RootDecision, NodeKind::Split, NodeKind::Predict, NodeKind::Decision];

    /// The kind's one name on the wire (`root_decision`, `split`, `predict`, `decision`).
    pub fn wire_name(self) -> &'static str {
        match self {
            NodeKind::RootDecision => "root_decision",
            NodeKind::Split => "split",
            NodeKind::Predict => "predict",
            NodeKind::Decision => "decision",
        }
    }

    /// The kind for people (`root decision`, `split`, `predict`, `decision`).
    pub fn label(self) -> &'static str {
        match self {
            NodeKind::RootDecision => "root decision",
            NodeKind::Split => "split",
            NodeKind::Predict => "predict",
            NodeKind::Decision => "decision",
        }
    }
}

/// How a split node hangs below its decision node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum View {
    /// Below the root, where the two views coincide.
    Root,
    /// The acting agent's own view (a perspective shift; thick edge).
    Subjective,
    /// The parent predict node's view (thin edge).
    Objective,
    /// Below a decision node, where the acting agent's view is the parent's
    /// state: one split node is both the subjective and the objective child.
    Both,
}

impl View {
    /// Is this split the acting agent's own view (a perspective shift)?
    pub fn is_subjective(self) -> bool {
        matches!(self, View::Subjective | View::Both)
    }
}

/// One action of a root or decision node with its split children (as the
/// views and the tests read it: [`Tree::actions`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ActionEdge {
    /// The action.
    pub act: Act,
    /// The split node from the agent's view.
    pub subjective: NodeId,
    /// The split node from the parent's view (equal to `subjective` at the
    /// root, and below it when both views are the same state).
    pub objective: NodeId,
}

/// One slot of a root or decision node in [`Tree::edges`]: an expanded
/// action with its split children, or a candidate not yet expanded (its
/// split ids then 0). 16 bytes: the tree policy reads a node's actions as
/// one dense run of slots (`docs/algorithm.md`, "Search Tree, Tree Policy,
/// Back Up": the tree's lists in arenas).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// The action's position in the node's candidate list ([`Node::candidates`]).
    pub candidate: u32,
    /// The split node from the agent's view.
    pub subjective: u32,
    /// The split node from the parent's view.
    pub objective: u32,
    /// The action's kind.
    pub kind: ActKind,
}

impl Edge {
    /// A candidate not yet expanded.
    pub(crate) fn pending(candidate: usize, kind: ActKind) -> Self {
        Edge { candidate: candidate as u32, subjective: 0, objective: 0, kind }
    }

    /// The split node from the agent's view, as a node id.
    #[inline]
    pub fn subjective(&self) -> NodeId {
        self.subjective as NodeId
    }

    /// The split node from the parent's view, as a node id.
    #[inline]
    pub fn objective(&self) -> NodeId {
        self.objective as NodeId
    }
}

/// The children of a split or predict node: a run of consecutive node ids
/// (a split's predict children and a predict node's decision children are
/// each pushed together), so a node lists them without a list of its own.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Children {
    /// The first child's id.
    pub start: u32,
    /// How many children.
    pub len: u32,
}

impl Children {
    /// The children's ids, in order.
    #[inline]
    pub fn range(&self) -> std::ops::Range<NodeId> {
        self.start as NodeId..(self.start + self.len) as NodeId
    }

    /// The children's ids, in order.
    pub fn iter(&self) -> std::ops::Range<NodeId> {
        self.range()
    }

    /// How many children.
    #[inline]
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// No children?
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Is `id` one of the children?
    pub fn contains(&self, id: &NodeId) -> bool {
        self.range().contains(id)
    }
}

/// A node of the search tree.
///
/// The fields are laid out in the order written (`repr(C)`): first the 32
/// bytes the tree policy reads of a node on its way down (kind, flags,
/// depth, children, slots, state), then what the back-up reads of it
/// (penalty, rollout score), then the rest; a descent touches one cache
/// line of most nodes instead of two or three.
#[derive(Clone, Debug)]
#[repr(C)]
pub struct Node {
    /// Node type.
    pub kind: NodeKind,
    /// Terminal (score fixed).
    pub terminal: bool,
    /// Root/decision: were the candidates computed?
    pub ready: bool,
    /// Split: root, subjective, objective or both.
    pub view: Option<View>,
    /// Actions from the root.
    pub depth: u32,
    /// Split: predict children; predict: decision children.
    pub children: Children,
    /// Root/decision: where the node's slots start in [`Tree::edges`]: its
    /// `actions` expanded actions in expansion order, then its `pending`
    /// candidates not yet expanded (front first).
    pub edges: u32,
    /// Root/decision: how many actions are expanded.
    pub actions: u32,
    /// Root/decision: how many candidates are not yet expanded.
    pub pending: u32,
    /// The node's state.
    pub state: StateId,
    /// Split: the action's penalty.
    pub penalty: f64,
    /// Predict: the rollout score kept until every decision child has an action.
    pub rollout: f64,
    /// Utility score in [0, 1].
    pub score: f64,
    /// Decision: probability of noop.
    pub p_noop: f64,
    /// Visits.
    pub visits: u32,
    /// Execution actions from the root.
    pub horizon: u32,
    /// Root/decision: the deciding agent; split: the actor.
    pub agent: Option<AgentId>,
    /// Predict: the agent who just waited (it does not decide here).
    pub waiter: Option<AgentId>,
    /// Split: the action caused implicit belief revision (score 0).
    pub revision: bool,
    /// Nothing below the node can change its score or what its parent reads
    /// of it any more: the tree policy no longer descends into it.
    pub settled: bool,
    /// Parent node.
    pub parent: Option<NodeId>,
    /// Root/decision: the candidate actions (the workspace's list, shared).
    pub candidates: Option<Rc<[Act]>>,
    /// Split: the action that led here.
    pub act: Option<Act>,
}

impl Node {
    /// A fresh node.
    pub fn new(kind: NodeKind, state: StateId, parent: Option<NodeId>) -> Self {
        Node {
            kind,
            agent: None,
            act: None,
            view: None,
            state,
            parent,
            children: Children::default(),
            candidates: None,
            edges: 0,
            actions: 0,
            pending: 0,
            ready: false,
            score: 0.0,
            rollout: 0.0,
            p_noop: 1.0,
            visits: 0,
            horizon: 0,
            depth: 0,
            terminal: false,
            waiter: None,
            penalty: 1.0,
            revision: false,
            settled: false,
        }
    }
}

/// The fields of a node the tree policy and the back-up read, kept in a
/// dense array beside the nodes while a search runs (`docs/algorithm.md`,
/// "Search Tree, Tree Policy, Back Up"): selection walks 24 bytes a child
/// instead of a whole [`Node`]. The search writes them back into the nodes
/// when it ends.
///
/// Why a copy and not one source of truth: the tree a search returns is
/// read as [`Tree::nodes`] with their public `score` and `visits` (the
/// views, the run session, the tests, which print whole nodes to compare
/// two searches), and the write-back is one pass over the nodes at the end
/// (measured: about 8 instructions a node, 0.2 % of the instructions of a
/// Breakfast decision).
/// `acted` mirrors `Node::actions > 0`, so that a predict node's back-up
/// reads its decision children in the dense array alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Stats {
    /// [`Node::score`].
    pub score: f64,
    /// [`Node::p_noop`].
    pub p_noop: f64,
    /// [`Node::visits`].
    pub visits: u32,
    /// [`Node::settled`].
    pub settled: bool,
    /// Root/decision: has the node an expanded action ([`Node::actions`] > 0)?
    pub acted: bool,
}

impl Stats {
    /// The stats of a node as it stands.
    pub(crate) fn of(node: &Node) -> Self {
        Stats {
            score: node.score,
            p_noop: node.p_noop,
            visits: node.visits,
            settled: node.settled,
            acted: node.actions > 0,
        }
    }

    /// Write the stats back into their node.
    pub(crate) fn store(self, node: &mut Node) {
        node.score = self.score;
        node.p_noop = self.p_noop;
        node.visits = self.visits;
        node.settled = self.settled;
    }
}

/// A node as data for pictures (`epike tree`, the page).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NodeView {
    /// Node index.
    pub id: NodeId,
    /// Parent index.
    pub parent: Option<NodeId>,
    /// Node type.
    pub kind: NodeKind,
    /// Deciding agent or actor.
    pub agent: Option<String>,
    /// The action leading to a split node.
    pub action: Option<String>,
    /// Edge from the parent: root, subjective, objective or both.
    pub view: Option<View>,
    /// The chain of perspective shifts from the root ("R", "H", …).
    pub perspective: Vec<String>,
    /// Score.
    pub score: f64,
    /// Visits.
    pub visits: u32,
    /// Terminal?
    pub terminal: bool,
    /// Implicit belief revision at this split?
    pub revision: bool,
    /// Handle to the node's state.
    pub state: StateId,
    /// Children, most visited first.
    pub children: Vec<NodeId>,
}

/// A search tree.
#[derive(Clone, Debug, Default)]
pub struct Tree {
    /// The nodes; 0 is the root.
    pub nodes: Vec<Node>,
    /// The slots of every root and decision node, each node's a run of
    /// consecutive slots ([`Node::edges`]) reserved when its candidates are
    /// computed (one per candidate).
    pub edges: Vec<Edge>,
}

impl Tree {
    /// The expanded actions' slots of a root or decision node, in expansion order.
    #[inline]
    pub fn action_slots(&self, id: NodeId) -> &[Edge] {
        let n = &self.nodes[id];
        &self.edges[n.edges as usize..(n.edges + n.actions) as usize]
    }

    /// The slots of the candidates a root or decision node has not expanded, front first.
    #[inline]
    pub fn pending_slots(&self, id: NodeId) -> &[Edge] {
        let n = &self.nodes[id];
        let start = (n.edges + n.actions) as usize;
        &self.edges[start..start + n.pending as usize]
    }

    /// The candidate of a slot of node `id`.
    pub fn candidate(&self, id: NodeId, slot: &Edge) -> &Act {
        &self.nodes[id].candidates.as_ref().expect("a node with slots has candidates")[slot.candidate as usize]
    }

    /// The expanded actions of a root or decision node with their split children.
    pub fn actions(&self, id: NodeId) -> Vec<ActionEdge> {
        self.action_slots(id)
            .iter()
            .map(|e| ActionEdge {
                act: self.candidate(id, e).clone(),
                subjective: e.subjective(),
                objective: e.objective(),
            })
            .collect()
    }

    /// The candidates of a root or decision node not yet expanded, front first.
    pub fn pending(&self, id: NodeId) -> Vec<Act> {
        self.pending_slots(id).iter().map(|e| self.candidate(id, e).clone()).collect()
    }

    /// Give a root or decision node its candidates, those at `keep`
    /// positions of `candidates` (in order) pending: one slot each at the
    /// end of [`Tree::edges`].
    pub(crate) fn set_candidates(&mut self, id: NodeId, candidates: Rc<[Act]>, keep: impl Fn(&Act) -> bool) {
        let start = self.edges.len();
        self.edges
            .extend(candidates.iter().enumerate().filter(|(_, a)| keep(a)).map(|(i, a)| Edge::pending(i, a.kind())));
        let n = &mut self.nodes[id];
        n.edges = u32::try_from(start).expect("fewer than 2^32 slots");
        n.actions = 0;
        n.pending = (self.edges.len() - start) as u32;
        n.candidates = Some(candidates);
    }

    /// Expand the pending candidate at `pos` (among the pending, front
    /// first) of node `id` into the action with the split children
    /// `subjective` and `objective`: it becomes the last expanded action,
    /// the other pending candidates keeping their order.
    pub(crate) fn expand(&mut self, id: NodeId, pos: usize, subjective: NodeId, objective: NodeId) {
        let n = &mut self.nodes[id];
        assert!(pos < n.pending as usize, "a pending candidate");
        let first = (n.edges + n.actions) as usize;
        n.actions += 1;
        n.pending -= 1;
        let mut slot = self.edges[first + pos];
        self.edges.copy_within(first..first + pos, first + 1);
        slot.subjective = u32::try_from(subjective).expect("fewer than 2^32 nodes");
        slot.objective = u32::try_from(objective).expect("fewer than 2^32 nodes");
        self.edges[first] = slot;
    }

    /// All children of a node (split/predict children, or the split nodes of its actions).
    pub fn children_of(&self, id: NodeId) -> Vec<NodeId> {
        let n = &self.nodes[id];
        let mut out: Vec<NodeId> = n.children.iter().collect();
        for a in self.action_slots(id) {
            out.push(a.subjective());
            if a.objective != a.subjective {
                out.push(a.objective());
            }
        }
        out
    }

    /// The perspective chain of a node: the root's agent, then every agent
    /// whose subjective edge (or an edge that is both) lies on the path — an agent's subjective edge
    /// directly inside its own perspective is no new shift ("R thinks R
    /// thinks" is "R thinks"), so consecutive repeats are dropped.
    pub fn perspective(&self, id: NodeId) -> Vec<AgentId> {
        let mut chain = Vec::new();
        let mut at = Some(id);
        while let Some(i) = at {
            let n = &self.nodes[i];
            if n.view.is_some_and(View::is_subjective) {
                if let Some(a) = n.agent {
                    chain.push(a);
                }
            }
            if n.kind == NodeKind::RootDecision {
                if let Some(a) = n.agent {
                    chain.push(a);
                }
            }
            at = n.parent;
        }
        chain.reverse();
        chain.dedup();
        chain
    }

    /// One node as data, without its children.
    pub fn node_view(&self, language: &Language, id: NodeId) -> NodeView {
        let n = &self.nodes[id];
        NodeView {
            id,
            parent: n.parent,
            kind: n.kind,
            agent: n.agent.map(|a| language.agent_name(a).to_string()),
            action: n.act.as_ref().map(|a| a.text(language)),
            view: n.view,
            perspective: self.perspective(id).into_iter().map(|a| language.agent_name(a).to_string()).collect(),
            score: n.score,
            visits: n.visits,
            terminal: n.terminal,
            revision: n.revision,
            state: n.state,
            children: vec![],
        }
    }

    /// The tree as data, limited to `max_nodes` nodes with at least `min_visits`
    /// visits, most visited children first (breadth-first from the root).
    pub fn view(&self, language: &Language, max_nodes: usize, min_visits: u32) -> Vec<NodeView> {
        let mut out = Vec::new();
        let mut queue = std::collections::VecDeque::from([0usize]);
        while let Some(id) = queue.pop_front() {
            if out.len() >= max_nodes || id >= self.nodes.len() {
                break;
            }
            let mut children: Vec<NodeId> = self
                .children_of(id)
                .into_iter()
                .filter(|&c| self.nodes[c].visits >= min_visits.max(if c == 0 { 0 } else { 1 }))
                .collect();
            children.sort_by(|&a, &b| self.nodes[b].visits.cmp(&self.nodes[a].visits).then(a.cmp(&b)));
            queue.extend(children.iter().copied());
            out.push(NodeView { children, ..self.node_view(language, id) });
        }
        let kept: std::collections::HashSet<NodeId> = out.iter().map(|v| v.id).collect();
        for v in &mut out {
            v.children.retain(|c| kept.contains(c));
        }
        out
    }
}

/// DOT of a tree view with the paper's shapes: root bold circle, split
/// diamond, predict square, decision circle; thick edges are subjective,
/// thin ones objective, and an edge that is both is drawn thick and doubled.
pub fn tree_dot(nodes: &[NodeView]) -> String {
    let mut s = String::from("digraph search_tree {\n  node [fontname=\"Helvetica\", fontsize=10];\n");
    for n in nodes {
        let (shape, style) = match n.kind {
            NodeKind::RootDecision => ("circle", "bold"),
            NodeKind::Split => ("diamond", "solid"),
            NodeKind::Predict => ("square", "solid"),
            NodeKind::Decision => ("circle", "solid"),
        };
        let mut label = String::new();
        if let Some(a) = &n.action {
            label.push_str(a);
            label.push('\n');
        } else if let Some(a) = &n.agent {
            label.push_str(a);
            label.push('\n');
        }
        label.push_str(&format!("{:.3} / {}", n.score, n.visits));
        s.push_str(&format!(
            "  n{} [shape={shape}, style={style}, label=\"{}\"];\n",
            n.id,
            crate::view::dot_escape(&label)
        ));
    }
    for n in nodes {
        for &c in &n.children {
            let child = nodes.iter().find(|m| m.id == c);
            let style = match child.and_then(|m| m.view) {
                Some(View::Subjective) => " [penwidth=3]",
                Some(View::Both) => " [penwidth=3, color=\"black:white:black\"]",
                _ => "",
            };
            s.push_str(&format!("  n{} -> n{}{};\n", n.id, c, style));
        }
    }
    s.push_str("}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::TimePointId;
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    /// The slots of several nodes, filled and expanded in a random
    /// interleaving, read the same as plain per-node lists (the old layout:
    /// a `Vec` of pending candidates, `remove(pos)` on expansion, and a
    /// `Vec` of expanded actions).
    #[test]
    fn slots_behave_as_plain_lists() {
        for seed in 0..200 {
            let mut rng = StdRng::seed_from_u64(seed);
            let mut tree = Tree::default();
            let mut plain: Vec<(Vec<Act>, Vec<ActionEdge>)> = Vec::new();
            for _ in 0..rng.random_range(1..6) {
                let id = tree.nodes.len();
                tree.nodes.push(Node::new(NodeKind::Decision, StateId::new(0), None));
                let list: Rc<[Act]> = (0..rng.random_range(0..9))
                    .map(|i| if rng.random_range(0..3) == 0 { Act::Noop } else { Act::Execute(TimePointId::new(i)) })
                    .collect();
                let noop = rng.random_range(0..2) == 0;
                let keep = |a: &Act| noop || *a != Act::Noop;
                plain.push((list.iter().filter(|a| keep(a)).cloned().collect(), Vec::new()));
                tree.set_candidates(id, list, keep);
                // Expand some candidates of any node made so far.
                for _ in 0..rng.random_range(0..6) {
                    let at = rng.random_range(0..tree.nodes.len());
                    let (pending, actions) = &mut plain[at];
                    if pending.is_empty() {
                        continue;
                    }
                    let pos = rng.random_range(0..pending.len());
                    let (sub, obj) = (rng.random_range(0..1000), rng.random_range(0..1000));
                    let act = pending.remove(pos);
                    actions.push(ActionEdge { act, subjective: sub, objective: obj });
                    tree.expand(at, pos, sub, obj);
                }
                for (i, (pending, actions)) in plain.iter().enumerate() {
                    assert_eq!(&tree.pending(i), pending, "seed {seed}, node {i}");
                    assert_eq!(&tree.actions(i), actions, "seed {seed}, node {i}");
                    let n = &tree.nodes[i];
                    assert_eq!((n.pending as usize, n.actions as usize), (pending.len(), actions.len()));
                    let kinds: Vec<ActKind> = tree.pending_slots(i).iter().map(|e| e.kind).collect();
                    assert_eq!(kinds, pending.iter().map(Act::kind).collect::<Vec<_>>());
                }
            }
        }
    }

    /// A run of consecutive children lists exactly its ids.
    #[test]
    fn children_are_a_run_of_ids() {
        let c = Children { start: 5, len: 3 };
        assert_eq!(c.iter().collect::<Vec<_>>(), vec![5, 6, 7]);
        assert!(c.contains(&7) && !c.contains(&8) && !c.contains(&4));
        assert_eq!((c.len(), c.is_empty(), Children::default().is_empty()), (3, false, true));
    }
}
