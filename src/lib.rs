//! # Epistemic Pike
//!
//! A reference implementation of Zhang & Williams, "Adaptation and
//! Communication in Human-Robot Teaming to Handle Discrepancies in Agents'
//! Beliefs about Plans" (ICAPS 2023).
#![warn(missing_docs)]

pub mod agents;
pub mod cases;
pub mod error;
pub mod files;
pub mod kb;
pub mod logic;
pub mod model;
pub mod plan;
pub mod search;
pub mod update;
pub mod view;

#[cfg(target_arch = "wasm32")]
pub mod wasm;
