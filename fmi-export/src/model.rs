//! What an FMU crate implements: its variables, equations and state, and nothing of FMI's C ABI.

use crate::logging::Log;
use crate::variables::Variable;
use serde::Serialize;
use serde::de::DeserializeOwned;
use thiserror::Error;

/// The static facts about a model that go into modelDescription.xml and are checked at
/// instantiation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// The C identifier of the binary (`binaries/linux64/<model_identifier>.so`).
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
    pub capabilities: Capabilities,
    pub default_experiment: DefaultExperiment,
}

/// The Co-Simulation capability flags the model supports beyond what the export layer always
/// provides (FMU state get/set and serialization work for every model).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub provides_directional_derivative: bool,
}

/// The experiment a tool proposes by default (FMI DefaultExperiment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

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

/// A Co-Simulation model. The export layer owns the FMI state machine, the value-reference
/// checks (type, causality, variability against [`Model::VARIABLES`]), logging, FMU state and the
/// C ABI; the model only sees value references that exist with the right type, at a time when
/// setting them is allowed.
///
/// The whole model value is the FMU state: `Clone` is fmi2GetFMUstate, serde is
/// fmi2SerializeFMUstate. Start values declared in [`Model::VARIABLES`] are applied through the
/// setters right after `Default::default()`, so the table is the one source of defaults.
pub trait Model: Default + Clone + Serialize + DeserializeOwned + Send + 'static {
    const INFO: ModelInfo;
    const VARIABLES: &'static [Variable];

    fn get_real(&self, vr: u32) -> ModelResult<f64>;
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()>;

    /// One fmi2GetReal call's references, every one already checked against
    /// [`Model::VARIABLES`]. The default reads them one by one; a model whose outputs come from
    /// one evaluation can serve the batch in one pass.
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> ModelResult<()> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            *slot = self.get_real(*vr)?;
        }
        Ok(())
    }

    /// One fmi2SetReal call's values, every one already checked (settable now, finite, within
    /// its bounds). The default sets them one by one; a model that recomputes something per
    /// change can apply the batch at once.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> ModelResult<()> {
        for (vr, value) in vrs.iter().zip(values) {
            self.set_real(*vr, *value)?;
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        Err(ModelError::invalid(format!("no Integer variable {vr}")))
    }
    fn set_integer(&mut self, vr: u32, _value: i32) -> ModelResult<()> {
        Err(ModelError::invalid(format!("no Integer variable {vr}")))
    }
    fn get_boolean(&self, vr: u32) -> ModelResult<bool> {
        Err(ModelError::invalid(format!("no Boolean variable {vr}")))
    }
    fn set_boolean(&mut self, vr: u32, _value: bool) -> ModelResult<()> {
        Err(ModelError::invalid(format!("no Boolean variable {vr}")))
    }
    fn get_string(&self, vr: u32) -> ModelResult<String> {
        Err(ModelError::invalid(format!("no String variable {vr}")))
    }
    fn set_string(&mut self, vr: u32, _value: &str) -> ModelResult<()> {
        Err(ModelError::invalid(format!("no String variable {vr}")))
    }

    /// Called by fmi2ExitInitializationMode: check parameters, compute the initial state.
    fn initialize(&mut self, start_time: f64, log: &Log) -> ModelResult<()>;

    /// Advance the model from `time` to `time + step`. On an error the model must be left as it
    /// was before the call, so a rollback-free master can still read consistent outputs.
    fn do_step(&mut self, time: f64, step: f64, log: &Log) -> ModelResult<()>;

    /// fmi2SetRealInputDerivatives: the `order`-th time derivative of a Real input, valid over the
    /// next step.
    fn set_input_derivative(&mut self, vr: u32, _order: i32, _value: f64) -> ModelResult<()> {
        Err(ModelError::invalid(format!(
            "input derivatives are not supported (variable {vr})"
        )))
    }

    /// fmi2GetRealOutputDerivatives.
    fn output_derivative(&self, vr: u32, order: i32) -> ModelResult<f64> {
        Err(ModelError::invalid(format!(
            "output derivatives of order {order} are not supported (variable {vr})"
        )))
    }

    /// One entry of the Jacobian, d(unknown)/d(known), for fmi2GetDirectionalDerivative.
    fn partial_derivative(&self, unknown: u32, known: u32) -> ModelResult<f64> {
        Err(ModelError::invalid(format!(
            "directional derivatives are not supported (d{unknown}/d{known})"
        )))
    }
}
