//! Groundhook damping: the force on the wheel is `kg*zu'`, so `F = -kg*zu'` on the body.
//!
//! The gain is stated on the mass it damps, like the skyhook's, so `kg < 0` damps the wheel
//! just as `kb < 0` damps the body.

use fmi_export::variables::{Kind, Real};
use fmi_export::Variable;
use serde::{Deserialize, Serialize};

use super::unit::{ControlLaw, Parameters, Sample, Tunes, tuned};
use crate::error::{ConfigError, all_finite};
use crate::measurements::Measurements;

/// The groundhook gain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Groundhook {
    /// N s/m; < 0 damps the wheel. Default -1000, doubling the wheel's damping.
    pub kg: f64,
}

impl Groundhook {
    pub const DEFAULT: Groundhook = Groundhook { kg: -1000.0 };
}

impl Default for Groundhook {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `F = -kg*zu'`.
pub fn force(kg: f64, m: &Measurements) -> f64 {
    -kg * m.zu_dot
}

impl<P> ControlLaw<P> for Groundhook {
    const NAME: &'static str = "groundhook";
    const DESCRIPTION: &'static str = "F = -kg*zu'";

    fn check(&self) -> Result<(), ConfigError> {
        all_finite(&[("kg", self.kg)])
    }

    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        force(self.kg, sample.measurements)
    }
}

impl<M: Tunes<Self> + 'static> Parameters<M> for Groundhook {
    const VARIABLES: &'static [Variable<M>] = &[Variable::tunable(
        "kg",
        "Groundhook gain: F = -kg*zu' (< 0 damps the wheel)",
        Kind::Real(Real::unit("N.s/m").start(Self::DEFAULT.kg), tuned!(kg)),
    )];
}
