//! The search tree (paper, "Search Tree"): root decision, split, predict and
//! decision nodes, subjective and objective edges, and its introspection as
//! serialisable data with a DOT export.

use super::act::Act;
use super::workspace::StateId;
use crate::logic::{AgentId, Language};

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

/// One action of a root or decision node with its split children.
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

/// A node of the search tree.
#[derive(Clone, Debug)]
pub struct Node {
    /// Node type.
    pub kind: NodeKind,
    /// Root/decision: the deciding agent; split: the actor.
    pub agent: Option<AgentId>,
    /// Split: the action that led here.
    pub act: Option<Act>,
    /// Split: root, subjective, objective or both.
    pub view: Option<View>,
    /// The node's state.
    pub state: StateId,
    /// Parent node.
    pub parent: Option<NodeId>,
    /// Split: predict children; predict: decision children.
    pub children: Vec<NodeId>,
    /// Root/decision: expanded actions.
    pub actions: Vec<ActionEdge>,
    /// Root/decision: candidate actions not yet expanded (front first).
    pub pending: Vec<Act>,
    /// Root/decision: were the candidates computed?
    pub ready: bool,
    /// Utility score in [0, 1].
    pub score: f64,
    /// Predict: the rollout score kept until every decision child has an action.
    pub rollout: f64,
    /// Decision: probability of noop.
    pub p_noop: f64,
    /// Visits.
    pub visits: u32,
    /// Execution actions from the root.
    pub horizon: u32,
    /// Actions from the root.
    pub depth: u32,
    /// Terminal (score fixed).
    pub terminal: bool,
    /// Predict: the agent who just waited (it does not decide here).
    pub waiter: Option<AgentId>,
    /// Split: the action's penalty.
    pub penalty: f64,
    /// Split: the action caused implicit belief revision (score 0).
    pub revision: bool,
    /// Nothing below the node can change its score or what its parent reads
    /// of it any more: the tree policy no longer descends into it.
    pub settled: bool,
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
            children: Vec::new(),
            actions: Vec::new(),
            pending: Vec::new(),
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
    /// Root/decision: has the node an expanded action (`!actions.is_empty()`)?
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
            acted: !node.actions.is_empty(),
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
}

impl Tree {
    /// All children of a node (split/predict children, or the split nodes of its actions).
    pub fn children_of(&self, id: NodeId) -> Vec<NodeId> {
        let n = &self.nodes[id];
        let mut out = n.children.clone();
        for a in &n.actions {
            out.push(a.subjective);
            if a.objective != a.subjective {
                out.push(a.objective);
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
