//! The FMI 3.0 Co-Simulation C ABI over the same [`Model`](crate::Model) and the same
//! [`Instance`](crate::instance::Instance) as FMI 2.0: an FMI 3 call is translated into the FMI 2
//! semantics the instance already has (fmi3EnterInitializationMode is fmi2SetupExperiment plus
//! fmi2EnterInitializationMode, Float64 is Real, Enumerations travel as Int64, value
//! references are renumbered by [`references`]), so both FMUs of a model compute the same
//! numbers from the same code.
//!
//! What the FMU does not have (Model Exchange, Scheduled Execution, clocks, event mode,
//! configuration mode, the types without variables) is still exported, as FMI 3.0.1 asks, and
//! answers fmi3Error (or NULL) with a message saying why. [`export_fmu3!`](crate::export_fmu3)
//! gives every function its `fmi3*` symbol.

pub mod describe;
pub mod exports;
pub mod references;
mod symbols;

pub use describe::{describe_xml, model_description_xml};

#[cfg(test)]
mod tests;
