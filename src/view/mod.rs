//! Pictures of states as plain data, built and tested natively: the model
//! graph of the paper's Figure 1 legend ("Background"), its Graphviz DOT, and
//! a text rendering for terminals.

mod dot;
mod model_graph;
mod model_text;

pub use dot::{agent_colour, escape as dot_escape};
pub use model_graph::{kind_name, EdgeKind, KbConstraint, ModelGraph, PlausibilityEdge, WorldNode};
pub use model_text::{model_text, worlds_text};
