//! The conformance test kit: what every FMU built on this crate must withstand, driven through
//! its C functions as a careless importer would. Both FMUs' `robust_*` tests run it.
//!
//! - [`fuzz`]: random FMI call sequences checked against the FMI 2.0 Co-Simulation state table
//!   (section 4.2.4), written out here independently of the export layer's own state machine.
//!   Each call is either *legal* (right state, arguments a correct importer would pass: the
//!   expected status is fmi2OK, or fmi2Discard for a step) or *illegal* (wrong state, unknown
//!   value reference, NULL array, implausible length, NaN, wrong time, foreign or damaged FMU
//!   state: the expected status is fmi2Error with a fresh fmi2Error log message, and nothing
//!   changes); after fmi2Reset the instance must behave bit for bit as a new one.
//! - [`state`]: truncated, corrupted and foreign serialized FMU states.
//! - [`threads`]: many instances on two threads, bit for bit as run alone.
//!
//! Enabled by the `testkit` feature, for the model crates' dev-dependencies only.

// Test support: failing loudly is what a test helper should do.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod driver;
mod fuzz;
mod rng;
mod run;
pub mod state;
mod state_table;
mod table;
pub mod threads;

pub use driver::{Poison, Tally};
pub use fuzz::fuzz;
pub use run::{foreign_states, serialized_state};
