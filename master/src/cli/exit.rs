//! The exit codes of `qcar`, listed in `--help` and the README. 2 means "an FMU ended the run
//! early", so usage errors get 64 (EX_USAGE of sysexits.h), not clap's 2.

use std::process::ExitCode;

pub const OK: u8 = 0;
/// Something failed; the message says what, and results so far are kept.
pub const ERROR: u8 = 1;
/// An FMU refused a step (fmi2Discard) and the run ended there; results up to then are complete.
pub const ENDED_EARLY: u8 = 2;
/// An FMU crashed (its process died or hung and was killed; `isolate`); results up to the last
/// completed step are kept.
pub const CRASHED: u8 = 3;
/// The command line is wrong.
pub const USAGE: u8 = 64;
/// Interrupted (Ctrl-C); the rows written so far are flushed and complete.
pub const INTERRUPTED: u8 = 130;

/// The exit codes, for `--help`.
pub const HELP: &str = "\
Exit codes:
  0    success
  1    error (the message names the FMU, call and time; results so far are kept)
  2    an FMU discarded a step and the run ended there (results up to then are complete)
  3    an FMU crashed or hung (isolated: --isolate or isolate = true; the message names the
       FMU, call, time and signal; results up to the last completed step are kept)
  64   usage error (unknown flag, missing value ...)
  130  interrupted (Ctrl-C; the rows written so far are flushed)";

/// Prints a command-line error (or the help or version asked for) and says how to exit.
pub fn usage(error: &clap::Error) -> ExitCode {
    let _ = error.print();
    match error.kind() {
        clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion => {
            ExitCode::from(OK)
        }
        _ => ExitCode::from(USAGE),
    }
}
