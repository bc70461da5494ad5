//! The MCTS of EPike's online executive (paper, "Online Execution Problem":
//! Search Tree, Tree Policy & Simulation Policy, Back Up, Implicit Belief
//! Revision, Performance Optimization).

mod act;
mod candidates;
mod config;
mod mcts;
mod tree;
mod workspace;

pub use act::{Act, ActKind, Penalties};
pub use candidates::ActionTypes;
pub use config::{ln, Goal, MctsConfig, DEFAULT_ITERATIONS, DEFAULT_MAX_NODES, DEFAULT_MAX_STORED, MAX_ITERATIONS};
pub use mcts::{Mcts, RootAction, SearchResult, StopReason};
pub use tree::{tree_dot, ActionEdge, Children, Edge, Node, NodeId, NodeKind, NodeView, Tree, View};
pub use workspace::{
    ApplyPath, ExecutablePath, IntentPath, Renumbering, StateId, Transition, Workspace, WorkspaceStats,
};
