//! Pictures of states as plain data, built and tested natively: the model
//! graph of the paper's Figure 1 legend ("Background"), its Graphviz DOT,
//! a text rendering for terminals, perspectives ("Robot thinks Human thinks"),
//! and what a world's name says about the updates that made it (the "nothing
//! happened" worlds of `docs/algorithm.md`, "Partially observable execution").

mod dot;
mod model_graph;
mod model_text;
mod model_view;
mod perspective;
mod world_name;

pub use dot::{agent_colour, escape as dot_escape, html_text, wrap, DotOptions};
pub use model_graph::{
    kind_name, nothing_happened_line, EdgeKind, Junction, KbConstraint, ModelGraph, PlausibilityEdge, WorldNode,
    JUNCTION_ABOVE, NOTHING_HAPPENED_LEGEND,
};
pub use model_text::{model_text, worlds_text};
pub use model_view::{
    evaluate, evaluate_in, formula_truths, model_agents, model_view, world_subplans, Evaluation, FormulaTruth,
    ModelAgent, ModelView, SubplanList, WorldTruth, MAX_LISTED_SUBPLANS,
};
pub use perspective::{chain_without_repeats, chain_words, Perspective};
pub use world_name::{executed_before, executed_in, Executed, NamedEvent, WorldName, SKIP_EVENT};

/// Most worlds a picture of a model is drawn for: beyond it a layout is
/// unreadable (and Graphviz in the page runs out of memory near a thousand
/// worlds), so the page lists the worlds without a picture.
pub const MAX_DRAWN_WORLDS: usize = 64;
