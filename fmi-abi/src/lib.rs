//! The C types of the FMI standard, written once for both sides of the ABI.
//!
//! An FMU built with `fmi-export` exports functions of exactly these types, and the master's
//! importer calls functions of exactly these types, so the two cannot drift apart. The names
//! are the standard's (`fmi2Status`, `fmi2GetRealTYPE`, ...), so a header and its module can
//! be read side by side. No dependencies, no logic beyond naming the status values.
//!
//! One module per version of the standard: [`fmi2`] for FMI 2.0, [`fmi3`] for FMI 3.0
//! (Co-Simulation).

pub mod fmi2;
pub mod fmi3;
