//! A DCP slave: the state machine ([`Slave`]) that answers every datagram as DCPLib does, and a
//! UDP server ([`server`]) that feeds it. What the slave computes is a [`Model`]; a new one is
//! made for every run (at STC_initialize), so a reset or a new master starts from scratch.

mod allowed;
pub mod failsafe;
mod machine;
pub mod server;

pub use failsafe::FailSafe;
pub use machine::{Action, Slave, SlaveStats};

use crate::value::Value;

/// What a slave serves: inputs set by value reference, outputs read by value reference, steps.
pub trait Model {
    /// Sets an input before initialisation or before a step.
    fn set_input(&mut self, vr: u64, value: &Value) -> Result<(), String>;
    /// Reads an output.
    fn get_output(&mut self, vr: u64) -> Result<Value, String>;
    /// Initialises at time 0 with the inputs set so far.
    fn initialize(&mut self) -> Result<(), String>;
    /// Advances from `time` to `time + step` s.
    fn step(&mut self, time: f64, step: f64) -> Result<(), String>;
    /// Ends the run.
    fn stop(&mut self);
}

/// Makes the model of each run.
pub type ModelFactory = Box<dyn FnMut() -> Result<Box<dyn Model>, String>>;
