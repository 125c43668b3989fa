//! Observers watch a run from outside: the algorithm hands them the values at each communication
//! point, and they decide what to do with them (write a CSV, show progress). Keeping them out of
//! the algorithm, as libcosim does, means a new result format never touches the stepping logic.

use thiserror::Error;

use super::values::{Layout, NoSuchColumn, Values};

/// What an observer knows about the run before it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunInfo {
    /// Start time in s.
    pub start: f64,
    /// Stop time in s.
    pub stop: f64,
    /// Base communication step in s.
    pub step: f64,
    /// Number of base steps; communication points are numbered 0 ..= steps.
    pub steps: u64,
}

/// An observer could not do its work (usually: the results file could not be written).
#[derive(Debug, Error)]
pub enum ObserverError {
    #[error("{context}: {source}")]
    Io {
        context: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{0}")]
    Other(String),
    /// The user asked the run to stop (Ctrl-C): not a failure of the run itself.
    #[error("interrupted")]
    Interrupted,
}

impl From<NoSuchColumn> for ObserverError {
    fn from(error: NoSuchColumn) -> Self {
        Self::Other(error.to_string())
    }
}

/// The outputs an observer reads: the master reads only these and the connected ones, since
/// every value read crosses the FMI boundary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Wanted {
    /// Every output of every participant.
    Everything,
    /// These outputs, by qualified name (`plant.zs`); a name that is no output is reported by
    /// the observer when it starts, as before.
    Only(Vec<String>),
}

/// Something that watches a run.
pub trait Observer {
    /// Which outputs it reads (default: all of them).
    fn wants(&self) -> Wanted {
        Wanted::Everything
    }

    /// Called once before the first communication point, with every output's place in `Values`.
    fn started(&mut self, _layout: &Layout, _info: &RunInfo) -> Result<(), ObserverError> {
        Ok(())
    }

    /// Whether it looks at the values of point `step`: outputs read only for observers are not
    /// read at points none of them samples (their values in `observed` are then stale).
    fn samples(&self, _step: u64) -> bool {
        true
    }

    /// Called at communication point `step` (time = start + step * h), after all values of that
    /// point are exchanged and before any participant steps on.
    fn observed(&mut self, step: u64, time: f64, values: &Values) -> Result<(), ObserverError>;

    /// Called once at the end, also when the run failed, so everything observed so far is kept.
    fn finished(&mut self) -> Result<(), ObserverError> {
        Ok(())
    }
}
