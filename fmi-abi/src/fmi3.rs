//! FMI 3.0: the types of `fmi3PlatformTypes.h` and the Co-Simulation part of
//! `fmi3FunctionTypes.h`, one file each.
//!
//! `use fmi_abi::fmi3::*` brings in every name of both.

mod function_types;
mod platform_types;

pub use function_types::*;
pub use platform_types::*;
