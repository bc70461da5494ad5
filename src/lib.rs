//! # Epistemic Pike
//!
//! A reference implementation of Zhang & Williams, "Adaptation and
//! Communication in Human-Robot Teaming to Handle Discrepancies in Agents'
//! Beliefs about Plans" (ICAPS 2023).
//!
//! Everyone's nested beliefs about which plans are feasible are a
//! plausibility model whose worlds are constraint knowledge bases
//! ([`model`], [`kb`]); formulas of conditional doxastic logic on knowledge
//! bases ([`logic`]) are true or false in it; execution, intent, explanation
//! and question actions update it ([`update`]); EPike chooses what to do by
//! Monte Carlo tree search ([`search`], [`agents`]). Decisions the paper
//! leaves open are recorded in `docs/algorithm.md`.
//!
//! The paper's four statements about Case 1 (section "Conditional Doxastic
//! Logic on Knowledge Bases"), on the model of its figure "Plausibility model
//! for nested beliefs on plans":
//!
//! ```ignore-wasm32
//! let text = include_str!("../domains/models/breakfast_case1.json");
//! let mut m = epike::files::load_model(text, "breakfast_case1.json").unwrap();
//! for f in [
//!     "B[R] in((mug & coffee) | (glass & juice))",
//!     "B[R] B[H] !in((mug & coffee) | (glass & juice))",
//!     "!B[R] entailed(mug & coffee)",
//!     "B[R] !sat(mug & juice) & B[R] B[H] sat(mug & juice)",
//! ] {
//!     let phi = epike::logic::parse_formula(f, &mut m.language).unwrap();
//!     assert!(m.state.satisfies(&m.language, &mut m.reasoner, &phi), "{f}");
//! }
//! ```
//!
//! A team of two EPike agents on Breakfast Case 1 (the paper's "Motivating
//! Example"): the robot waits for the human's drink, then fetches the
//! matching container.
//!
//! ```ignore-wasm32
//! use epike::agents::{run_team, AgentKind, Outcome, RunOptions};
//! let text = include_str!("../domains/breakfast/case1.json");
//! let case = epike::cases::load_case(text, "case1.json", "breakfast/case1").unwrap();
//! let options = RunOptions { iterations: 300, seed: 1, ..Default::default() };
//! let run = run_team(case, &[AgentKind::Epike, AgentKind::Epike], options).unwrap();
//! assert_eq!(run.outcome, Outcome::Success);
//! assert_eq!(run.steps[0].agent, "Human");
//! ```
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
