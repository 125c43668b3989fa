//! What the FMI 2 and FMI 3 layers' unit tests share about their first-order decay models:
//! the model's description (each test keeps its own variables and state).

use crate::model::{Capabilities, DefaultExperiment, ModelInfo};

/// The description of the tests' decay model: variable steps, 0 to 1 s in steps of 0.1 s.
pub const DECAY_INFO: ModelInfo = ModelInfo {
    model_name: "Decay",
    model_identifier: "Decay",
    description: "first-order decay",
    author: "",
    version: "1",
    copyright: "",
    license: "",
    capabilities: Capabilities {
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        provides_directional_derivative: false,
    },
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
        tolerance: None,
    },
};
