//! FMI 2.0: the types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`, one file each.
//!
//! `use fmi_abi::fmi2::*` brings in every name of both headers.

mod function_types;
mod types_platform;

pub use function_types::*;
pub use types_platform::*;
