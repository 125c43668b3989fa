//! No control: the actuator pushes with F = 0, the suspension is the plant's own.

use serde::{Deserialize, Serialize};

use super::unit::{ControlLaw, Parameters, Sample};

/// The passive law has no parameters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Passive;

impl Passive {
    pub const DEFAULT: Passive = Passive;
}

impl<P> ControlLaw<P> for Passive {
    const NAME: &'static str = "passive";
    const DESCRIPTION: &'static str = "F = 0";

    fn force(&self, _sample: &Sample<'_, P>) -> f64 {
        0.0
    }
}

impl<M: 'static> Parameters<M> for Passive {}
