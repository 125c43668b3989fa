//! QuarterCar.fmu: the 2-DOF quarter car of the thesis in its four variants.
//!
//! The physics is plain Rust in [`model`], usable as a library; [`fmu`] declares the FMU's
//! variables and serves them through the shared export layer. The shared library of the FMU is built by the
//! `binary/` crate beside this one, so this crate stays a plain library.

pub mod fmu;
pub mod model;

pub use fmu::QuarterCar;
pub use model::Vehicle;
