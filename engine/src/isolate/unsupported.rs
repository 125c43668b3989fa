//! The hidden host subcommand where isolation is not built (every platform but Linux): it
//! only says why, so a stray `qcar __fmu-host` is an error, not a crash.

use std::ffi::OsString;
use std::process::ExitCode;

/// The hidden subcommand that hosts an isolated participant (Linux only).
pub const SUBCOMMAND: &str = "__fmu-host";

/// Refuses: there is no child side on this platform.
pub fn main(_args: impl Iterator<Item = OsString>) -> ExitCode {
    eprintln!("qcar {SUBCOMMAND}: {}", super::UNSUPPORTED);
    ExitCode::FAILURE
}
