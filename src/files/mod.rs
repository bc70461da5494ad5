//! Model files and action files: JSON documents for states `(M, W_d)` with
//! formulas to check, and for the actions that update them (paper,
//! "Background", "Conditional Doxastic Logic on Knowledge Bases" and
//! "Dynamic Model of Evolution"). The formats, with examples, are in
//! `docs/formats.md`; the examples are the files in `domains/models/`.
//!
//! Errors name the file and the JSON path (`case.json: worlds[1].kb[0]`);
//! formulas and constraints that do not parse carry the character position.
//! Limits: [`MAX_FILE_BYTES`], [`MAX_MODEL_FORMULAS`], [`MAX_ACTIONS`], and
//! those of the model and the parser ([`crate::model::MAX_WORLDS`],
//! [`crate::logic::MAX_TEXT_LEN`], [`crate::logic::MAX_FORMULA_DEPTH`], …).

mod action_file;
pub(crate) mod json;
pub(crate) mod levels;
pub(crate) mod model_file;
mod model_writer;

pub use action_file::{apply_actions, load_actions, load_actions_file, LoadedAction, MAX_ACTIONS};
pub use json::{read_text, MAX_FILE_BYTES};
pub use model_file::{load_model, load_model_file, LoadedModel, ModelFormula, MAX_MODEL_FORMULAS};
pub use model_writer::write_model;
