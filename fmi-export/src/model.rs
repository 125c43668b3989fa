//! What an FMU crate implements: its variables, equations and state, and nothing of FMI's C ABI.

pub use crate::error::{ModelError, ModelResult};
use crate::logging::Log;
use crate::variables::Variable;
use serde::Serialize;
use serde::de::DeserializeOwned;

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

/// A Co-Simulation model. The export layer owns the FMI state machine, the value-reference
/// checks (type, causality, variability against [`Model::VARIABLES`]), logging, FMU state and the
/// C ABI, and serves fmi2Get/Set* through the bindings of [`Model::VARIABLES`]; the model only
/// sees values that belong to a variable of the right type, at a time when setting it is
/// allowed, within its declared range.
///
/// The whole model value is the FMU state: `Clone` is fmi2GetFMUstate, serde is
/// fmi2SerializeFMUstate. Start values declared in [`Model::VARIABLES`] are applied through the
/// bindings right after `Default::default()`, so the table is the one source of defaults.
pub trait Model: Default + Clone + Serialize + DeserializeOwned + Send + 'static {
    const INFO: ModelInfo;
    /// Every variable, each declared once with the field it is bound to; assembled with
    /// [`table`](crate::variables::table), which numbers the value references.
    const VARIABLES: &'static [Variable<Self>];

    /// Called once at the end of every fmi2Set* call, after each of its values went through
    /// its binding (and once after the start values): a model that derives something from
    /// several of its inputs does it here once per call, not once per value.
    fn after_set(&mut self) -> ModelResult<()> {
        Ok(())
    }

    /// Called by fmi2ExitInitializationMode: check parameters, compute the initial state.
    fn initialize(&mut self, start_time: f64, log: &Log) -> ModelResult<()>;

    /// Advance the model from `time` to `time + step`. On an error the model must be left as it
    /// was before the call, so a rollback-free master can still read consistent outputs.
    fn do_step(&mut self, time: f64, step: f64, log: &Log) -> ModelResult<()>;

    /// fmi2SetRealInputDerivatives: the `order`-th time derivative of the Real input `input`,
    /// valid over the next step.
    fn set_input_derivative(
        &mut self,
        input: &Variable<Self>,
        _order: i32,
        _value: f64,
    ) -> ModelResult<()> {
        Err(ModelError::invalid(format!(
            "input derivatives are not supported ({})",
            input.name
        )))
    }

    /// fmi2GetRealOutputDerivatives.
    fn output_derivative(&self, output: &Variable<Self>, order: i32) -> ModelResult<f64> {
        Err(ModelError::invalid(format!(
            "output derivatives of order {order} are not supported ({})",
            output.name
        )))
    }

    /// One entry of the Jacobian, d(unknown)/d(known), for fmi2GetDirectionalDerivative.
    fn partial_derivative(
        &self,
        unknown: &Variable<Self>,
        known: &Variable<Self>,
    ) -> ModelResult<f64> {
        Err(ModelError::invalid(format!(
            "directional derivatives are not supported (d{}/d{})",
            unknown.name, known.name
        )))
    }
}
