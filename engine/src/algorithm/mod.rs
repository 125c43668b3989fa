//! Co-simulation algorithms: fixed-step Gauss-Seidel and Jacobi, both multi-rate, with an
//! optional rollback that halves a discarded step.
//!
//! An algorithm sees only `Participant` trait objects through a `System`, so an FMU, a road
//! source and a remote rig are driven the same way. The exchanges of one communication point come
//! from a schedule derived from the dependencies (`schedule`), compiled once into a transfer plan
//! (`plan`); results leave through observers (`observer`), never from inside the loop's logic.

pub mod execution;
pub mod grid;
pub mod observer;
pub mod plan;
mod rollback;
pub mod schedule;
pub mod values;

use thiserror::Error;

use crate::participant::ParticipantError;

pub use execution::{prepare, run, run_paced};
pub use grid::Grid;
pub use observer::{Observer, ObserverError, RunInfo, Wanted};
pub use plan::Recorded;
pub use schedule::AlgebraicLoop;
pub use values::{Column, Layout, Values};

/// How values move at a communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Sequential: each participant's inputs are set from outputs read after their own inputs
    /// were set, in the order the direct-feedthrough dependencies require.
    GaussSeidel,
    /// Parallel: all outputs are read at t, then all inputs set, then all participants step.
    Jacobi,
}

/// The time grid and the coupling of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub method: Method,
    /// Start time in s.
    pub start: f64,
    /// Stop time in s; if `stop - start` is not a whole number of base steps, the last step is
    /// shortened to end there.
    pub stop: f64,
    /// Base communication step in s.
    pub step: f64,
    /// Per participant (system order): its communication step as a multiple of `step`. Missing
    /// entries mean 1. Between its steps a participant's inputs and outputs are held.
    pub multiples: Vec<u64>,
    /// On a discarded step, restore every participant and retry the step in halves, at most
    /// this many times nested (see `rollback`); `None`: a discarded step ends the run.
    pub rollback: Option<u32>,
}

impl Settings {
    /// A single-rate run.
    pub fn fixed(method: Method, start: f64, stop: f64, step: f64) -> Self {
        Self {
            method,
            start,
            stop,
            step,
            multiples: Vec::new(),
            rollback: None,
        }
    }
}

/// How a run ended when it did not fail.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Index of the last communication point observed.
    pub last_step: u64,
    /// Its time in s.
    pub end_time: f64,
    /// The participant that refused a step (fmi2Discard), which ended the run early.
    pub discarded_by: Option<String>,
    /// The participant that ended the simulation itself (fmi2Terminated): the run ended
    /// normally at `end_time`, with that point recorded as the last.
    pub terminated_by: Option<String>,
}

/// Why a run could not start or did not finish.
#[derive(Debug, Error)]
pub enum RunError {
    #[error("invalid settings: {0}")]
    Settings(String),
    #[error(transparent)]
    AlgebraicLoop(#[from] AlgebraicLoop),
    #[error("{}", participant_failure(call, participant, *time, source))]
    Participant {
        participant: String,
        call: &'static str,
        time: f64,
        #[source]
        source: Box<ParticipantError>,
    },
    #[error("observer failed at t = {time} s: {source}")]
    Observer {
        time: f64,
        #[source]
        source: ObserverError,
    },
}

/// A participant's failure: its own message when it names the call and time already (an FMU's
/// does), else with them.
fn participant_failure(
    call: &str,
    participant: &str,
    time: f64,
    source: &ParticipantError,
) -> String {
    match source {
        ParticipantError::Call { .. } | ParticipantError::Crashed { .. } => source.to_string(),
        _ => format!("{call} of `{participant}` failed at t = {time} s: {source}"),
    }
}

impl RunError {
    /// A participant's call failed at `time`.
    pub fn participant(
        participant: &str,
        call: &'static str,
        time: f64,
        source: ParticipantError,
    ) -> Self {
        Self::Participant {
            participant: participant.to_owned(),
            call,
            time,
            source: Box::new(source),
        }
    }
}
