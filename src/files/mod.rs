//! Model files and action files: JSON documents for states `(M, W_d)` with
//! formulas to check, and for the actions that update them (paper,
//! "Background", "Conditional Doxastic Logic on Knowledge Bases" and
//! "Dynamic Model of Evolution"). The formats, with examples, are in
//! `docs/formats.md`; the examples are the files in `domains/models/`.
//!
//! Errors name the file and the JSON path (`case.json: worlds[1].kb[0]`);
//! formulas and constraints that do not parse carry the character position;
//! [`crate::error::Error::position_in`] finds the line and column of any of
//! these in the file's text, [`crate::error::Error::span_in`] the range an
//! editor marks ([`TextSpan`]).
//! Limits (all in `docs/formats.md`, "Limits"): [`MAX_FILE_BYTES`],
//! [`MAX_JSON_DEPTH`], [`MAX_MODEL_FORMULAS`], [`MAX_NAMED_CONSTRAINTS`],
//! [`MAX_ACTIONS`], [`MAX_POSTCONDITION`], and those of the language, the
//! model and the parser ([`crate::logic::MAX_VARIABLES`],
//! [`crate::model::MAX_WORLDS`], [`crate::logic::MAX_TEXT_LEN`],
//! [`crate::logic::MAX_FORMULA_DEPTH`], …). Every count limit is checked
//! before the entries it counts are read, and everything after is linear in
//! the file (names are checked with hash maps).

mod action_file;
pub(crate) mod json;
pub(crate) mod levels;
pub(crate) mod model_file;
mod model_writer;
pub(crate) mod names;
mod position;

pub use action_file::{apply_actions, load_actions, load_actions_file, LoadedAction, MAX_ACTIONS, MAX_POSTCONDITION};
pub use json::{read_text, MAX_FILE_BYTES, MAX_JSON_DEPTH};
pub use model_file::{
    load_model, load_model_file, LoadedModel, ModelFormula, MAX_MODEL_FORMULAS, MAX_NAMED_CONSTRAINTS,
};
pub use model_writer::write_model;
pub use position::{TextPosition, TextSpan};
