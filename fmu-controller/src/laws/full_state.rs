//! Full-state feedback, thesis eq. 2-17: `F = k1*(zs - zu) + k2*zs' + k3*(zu - zr) + k4*zu'`.

use fmi_export::variables::{Kind, Real};
use fmi_export::Variable;
use serde::{Deserialize, Serialize};

use super::unit::{ControlLaw, Parameters, Sample, Tunes, tuned};
use crate::error::{ConfigError, all_finite};
use crate::measurements::Measurements;

/// Gains of the full-state law.
///
/// Defaults: the LQR design for the default vehicle and weights ([`crate::lqr::LqrWeights`]),
/// rounded to three significant digits; `tests/laws_defaults.rs` checks the rounding and that
/// they are stable and beat passive on the thesis's 0.1 m step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullState {
    /// Gain on zs - zu, N/m.
    pub k1: f64,
    /// Gain on zs', N s/m.
    pub k2: f64,
    /// Gain on zu - zr, N/m.
    pub k3: f64,
    /// Gain on zu', N s/m.
    pub k4: f64,
}

impl FullState {
    pub const DEFAULT: FullState = FullState {
        k1: 9610.0,
        k2: -958.0,
        k3: 9350.0,
        k4: 23.7,
    };

    /// The gains as `[k1, k2, k3, k4]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.k1, self.k2, self.k3, self.k4]
    }
}

impl Default for FullState {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The law with gains `k = [k1, k2, k3, k4]` (the LQR law uses it with designed gains).
pub fn force(k: [f64; 4], m: &Measurements) -> f64 {
    k[0] * m.susp_deflection + k[1] * m.zs_dot + k[2] * m.tire_deflection + k[3] * m.zu_dot
}

impl<P> ControlLaw<P> for FullState {
    const NAME: &'static str = "full_state";
    const DESCRIPTION: &'static str =
        "F = k1*(zs-zu) + k2*zs' + k3*(zu-zr) + k4*zu' (thesis eq. 2-17)";

    fn check(&self) -> Result<(), ConfigError> {
        all_finite(&[
            ("full_state.k1", self.k1),
            ("full_state.k2", self.k2),
            ("full_state.k3", self.k3),
            ("full_state.k4", self.k4),
        ])
    }

    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        force(self.to_array(), sample.measurements)
    }
}

impl<M: Tunes<Self> + 'static> Parameters<M> for FullState {
    const VARIABLES: &'static [Variable<M>] = &[
        Variable::tunable(
            "k1",
            "Full-state gain on the suspension deflection zs - zu",
            Kind::Real(Real::unit("N/m").start(Self::DEFAULT.k1), tuned!(k1)),
        ),
        Variable::tunable(
            "k2",
            "Full-state gain on the body velocity zs'",
            Kind::Real(Real::unit("N.s/m").start(Self::DEFAULT.k2), tuned!(k2)),
        ),
        Variable::tunable(
            "k3",
            "Full-state gain on the tire deflection zu - zr",
            Kind::Real(Real::unit("N/m").start(Self::DEFAULT.k3), tuned!(k3)),
        ),
        Variable::tunable(
            "k4",
            "Full-state gain on the wheel velocity zu'",
            Kind::Real(Real::unit("N.s/m").start(Self::DEFAULT.k4), tuned!(k4)),
        ),
    ];
}
