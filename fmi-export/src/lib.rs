//! The FMI 2.0 Co-Simulation C ABI, written once, generic over a [`Model`].
//!
//! An FMU crate implements [`Model`] (its variables, equations and state) and says
//! `fmi_export::export_fmu!(MyModel);`. This crate supplies everything else: the C functions
//! (of the types `fmi-abi` declares, checked at compile time), the state machine, value-reference checks, logging, FMU state get/set/serialize, `catch_unwind`
//! around every call, and the modelDescription.xml generated from the same variable table.
//! It knows nothing of suspensions.
//!
//! [`fmi3`] is the FMI 3.0 Co-Simulation ABI over the same model and instance:
//! `fmi_export::export_fmu3!(MyModel);` in a cdylib of its own.

pub use fmi_abi;
pub use modeldesc;

/// The FMI 2.0 C types, under the standard's names (the `fmi-abi` crate's, which the importer
/// uses too).
pub use fmi_abi::fmi2 as abi;

pub mod describe;
pub mod error;
pub mod exports;
pub mod fmi3;
pub mod guid;
pub mod instance;
pub mod logging;
pub mod model;
pub mod resource;
pub mod snapshot;
pub mod state_machine;
#[cfg(test)]
mod test_decay;
#[cfg(feature = "testkit")]
pub mod testkit;
pub mod units;
pub mod variables;

pub use describe::{DescribeError, XmlError, describe, model_description_xml};
pub use guid::guid;
pub use logging::Log;
pub use model::{Capabilities, DefaultExperiment, Model, ModelError, ModelInfo, ModelResult};
pub use variables::{
    Access, BaseType, Boolean, Causality, Enumeration, EnumerationItem, EnumerationType, Initial,
    Integer, Kind, Real, Text, Variability, Variable, table,
};
