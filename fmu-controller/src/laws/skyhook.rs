//! Skyhook damping, thesis eq. 2-18: `F = kb*zs'`, a damper to an imagined fixed sky.

use fmi_export::variables::{Kind, Real};
use fmi_export::Variable;
use serde::{Deserialize, Serialize};

use super::unit::{ControlLaw, Parameters, Sample, Tunes, tuned};
use crate::error::{ConfigError, all_finite};
use crate::measurements::Measurements;

/// The skyhook gain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Skyhook {
    /// N s/m; < 0 damps the body. Default -4000, the thesis's third gain (it used -15000,
    /// -7000, -4000, -1000).
    pub kb: f64,
}

impl Skyhook {
    pub const DEFAULT: Skyhook = Skyhook { kb: -4000.0 };
}

impl Default for Skyhook {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `F = kb*zs'`.
pub fn force(kb: f64, m: &Measurements) -> f64 {
    kb * m.zs_dot
}

impl<P> ControlLaw<P> for Skyhook {
    const NAME: &'static str = "skyhook";
    const DESCRIPTION: &'static str = "F = kb*zs' (thesis eq. 2-18)";

    fn check(&self) -> Result<(), ConfigError> {
        all_finite(&[("kb", self.kb)])
    }

    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        force(self.kb, sample.measurements)
    }
}

impl<M: Tunes<Self> + 'static> Parameters<M> for Skyhook {
    const VARIABLES: &'static [Variable<M>] = &[Variable::tunable(
        "kb",
        "Skyhook gain: F = kb*zs' (< 0 damps the body)",
        Kind::Real(Real::unit("N.s/m").start(Self::DEFAULT.kb), tuned!(kb)),
    )];
}
