//! Errors of configuring and stepping the controller.

use crate::laws::preview::PreviewError;
use crate::lqr::LqrError;

/// A parameter set the controller refuses; the controller keeps its previous configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A parameter is NaN or infinite where that makes no sense.
    #[error("parameter `{name}` is not finite ({value})")]
    NonFinite {
        /// Parameter path, e.g. `actuator.tau`.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter is outside its admissible range.
    #[error("parameter `{name}` = {value} must be {requirement}")]
    OutOfRange {
        /// Parameter path, e.g. `actuator.f_max`.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// The LQR law was selected but its design failed.
    #[error("parameter set `lqr`: {0}")]
    Lqr(#[from] LqrError),
    /// The preview law was selected but its design failed.
    #[error("parameter set `preview`: {0}")]
    Preview(#[from] PreviewError),
}

/// A communication step the controller refuses; its memory is unchanged.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The step size is not a positive finite number.
    #[error("communication step size {0} must be finite and > 0")]
    InvalidStepSize(f64),
}

/// A restored (deserialized) controller state that no running controller could have produced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    /// The parameters in the state are invalid.
    #[error("restored state: {0}")]
    Params(#[from] ConfigError),
    /// A memory field is not finite or out of range.
    #[error("restored state: `{name}` is not valid ({value})")]
    Memory {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
}

/// The first of `values` that is NaN or infinite, as the error that names it.
pub fn all_finite(values: &[(&'static str, f64)]) -> Result<(), ConfigError> {
    match values.iter().find(|(_, value)| !value.is_finite()) {
        Some(&(name, value)) => Err(ConfigError::NonFinite { name, value }),
        None => Ok(()),
    }
}

/// `Ok` if `holds`, else the error saying that `name` must be `requirement`.
pub fn require(
    name: &'static str,
    value: f64,
    holds: bool,
    requirement: &'static str,
) -> Result<(), ConfigError> {
    if holds {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            name,
            value,
            requirement,
        })
    }
}
