//! The `qcar` command line: one file per subcommand, flags as fmpy's.

pub mod clock;
pub mod dcp_slave;
pub mod design;
pub mod exit;
pub mod export_ssp;
pub mod fleet;
pub mod info;
pub mod interrupt;
pub mod map;
pub mod numbers;
pub mod output_folder;
pub mod plot;
pub mod run;
pub mod simulate;
pub mod sweep;
pub mod thesis;
pub mod validate;

/// A run that an FMU ended early by refusing a step (fmi2Discard): the results up to the last
/// good time are complete, but the run did not reach its stop time, so `qcar` exits with 2
/// (1 is an error).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct EndedEarly(pub String);

/// A run stopped by Ctrl-C: the results up to the last point are complete, `qcar` exits with
/// 130.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);
