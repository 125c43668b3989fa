//! How a model refuses a call, beneath both the [`Model`](crate::Model) trait and the variable
//! table, which both return it.

use thiserror::Error;

/// Why a model refused a call. The export layer turns it into fmi2Error (or the status given) and
/// a log message, so the message should name the variable and the value at fault.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// The call is not valid now (bad value, unsupported request): fmi2Error.
    #[error("{0}")]
    Invalid(String),
    /// A step that cannot be taken (fmi2Discard): the master may retry with a smaller step.
    #[error("{0}")]
    Discard(String),
    /// The model cannot go on at all (fmi2Fatal).
    #[error("{0}")]
    Fatal(String),
}

impl ModelError {
    /// fmi2Error with the message of `error` (a string, or any library error).
    pub fn invalid(error: impl std::fmt::Display) -> Self {
        Self::Invalid(error.to_string())
    }
}

/// Results are `Result<T, ModelError>` throughout.
pub type ModelResult<T> = Result<T, ModelError>;
