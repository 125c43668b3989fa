//! FMI 3.0: the types of `fmi3PlatformTypes.h` and the Co-Simulation part of
//! `fmi3FunctionTypes.h`, one file each.
//!
//! `use fmi_abi::fmi3::*` brings in every name of both, and of `other_types`, the functions an
//! FMU exports besides Co-Simulation's.

mod function_types;
mod other_types;
mod platform_types;

pub use function_types::*;
pub use other_types::*;
pub use platform_types::*;
