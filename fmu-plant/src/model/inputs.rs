//! The plant's two inputs and their local polynomial form (FMI input derivatives).

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// An input of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Input {
    /// Road height zr, m (absolute, the same datum as the initial road height).
    Road,
    /// Actuator force F, N (+F on the body, -F on the wheel).
    Force,
}

impl Input {
    /// Both inputs.
    pub const ALL: [Input; 2] = [Input::Road, Input::Force];

    /// The variable name used in errors and in the model description.
    pub const fn name(self) -> &'static str {
        match self {
            Input::Road => "zr",
            Input::Force => "F",
        }
    }

    /// The input of this name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|input| input.name() == name)
    }
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A rejected input value or derivative; names the input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// NaN or infinite value.
    #[error("input `{input}` (derivative order {order}) = {value} is not finite")]
    NotFinite {
        /// The input.
        input: Input,
        /// 0 for the value itself, else the derivative order.
        order: u32,
        /// The rejected value.
        value: f64,
    },
    /// Only first and second derivatives are supported.
    #[error("input `{input}`: derivative order {order} not supported (1 or 2)")]
    UnsupportedOrder {
        /// The input.
        input: Input,
        /// The rejected order.
        order: u32,
    },
}

/// Highest input derivative order the plant interpolates with (FMI `maxOutputDerivativeOrder`
/// counterpart for inputs).
pub const MAX_INPUT_DERIVATIVE_ORDER: u32 = 2;

/// An input over the coming step: `u(t + tau) = value + d1*tau + d2*tau^2/2`.
///
/// Setting the value clears the derivatives (FMI sets derivatives after the value at each
/// communication point); after a step the value is the polynomial's end value, so a continuous
/// input set again at the next point has no spurious jump, and the derivatives are cleared.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct InputPoly {
    /// Value at the current instant.
    pub value: f64,
    /// First derivative over the coming step.
    pub d1: f64,
    /// Second derivative over the coming step.
    pub d2: f64,
}

impl InputPoly {
    /// A constant input.
    pub fn constant(value: f64) -> Self {
        Self {
            value,
            d1: 0.0,
            d2: 0.0,
        }
    }
}

/// Rejects a non-finite input value or derivative, naming it.
pub fn check_finite(input: Input, order: u32, value: f64) -> Result<(), InputError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(InputError::NotFinite {
            input,
            order,
            value,
        })
    }
}
