//! SuspensionController.fmu: the active-suspension controller of the thesis and beyond.
//!
//! The control laws, actuator and LQR design are plain Rust ([`controller`], [`laws`] (one
//! module per law, the PID among them), [`actuator`], [`lqr`]), usable as a library; [`fmu`] declares the FMU's variables and
//! serves them through the shared export layer. The shared library of the FMU is built by the
//! `binary/` crate beside this one, so this crate stays a plain library.

pub mod actuator;
pub mod controller;
pub mod error;
pub mod fmu;
pub mod laws;
pub mod lqr;
pub mod measurements;
pub mod semi_active;

pub use fmu::SuspensionController;
