//! The LQR law: the full-state law of eq. 2-17 with gains designed by LQR ([`crate::lqr`]) for
//! a design vehicle and cost weights, once per parameter set, when the law is selected.

use fmi_export::variables::{Kind, Real};
use fmi_export::Variable;
use serde::{Deserialize, Serialize};

use super::full_state;
use super::unit::{ControlLaw, Parameters, Sample, Tunes, tuned};
use crate::lqr::{LqrWeights, Vehicle};

/// Inputs of the LQR design: the design vehicle and the cost weights. The design itself
/// checks them (`design_lqr`), when the law is selected.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Lqr {
    /// The vehicle the gains are designed for (defaults = the plant's defaults).
    pub vehicle: Vehicle,
    /// Cost weights.
    pub weights: LqrWeights,
}

impl Lqr {
    pub const DEFAULT: Lqr = Lqr {
        vehicle: Vehicle::DEFAULT,
        weights: LqrWeights::DEFAULT,
    };
}

impl<P> ControlLaw<P> for Lqr {
    const NAME: &'static str = "lqr";
    const DESCRIPTION: &'static str = "full-state law with gains designed by LQR at initialisation";

    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        sample
            .lqr_gains
            .map_or(0.0, |k| full_state::force(k, sample.measurements))
    }
}

const VEHICLE: Vehicle = Lqr::DEFAULT.vehicle;
const WEIGHTS: LqrWeights = Lqr::DEFAULT.weights;

impl<M: Tunes<Self> + 'static> Parameters<M> for Lqr {
    const VARIABLES: &'static [Variable<M>] = &[
        Variable::parameter(
            "ms",
            "LQR design vehicle: sprung mass",
            Kind::Real(Real::unit("kg").start(VEHICLE.ms).min(0.0), tuned!(vehicle.ms)),
        ),
        Variable::parameter(
            "mu",
            "LQR design vehicle: unsprung mass",
            Kind::Real(Real::unit("kg").start(VEHICLE.mu).min(0.0), tuned!(vehicle.mu)),
        ),
        Variable::parameter(
            "ks",
            "LQR design vehicle: suspension stiffness",
            Kind::Real(Real::unit("N/m").start(VEHICLE.ks).min(0.0), tuned!(vehicle.ks)),
        ),
        Variable::parameter(
            "bs",
            "LQR design vehicle: suspension damping",
            Kind::Real(Real::unit("N.s/m").start(VEHICLE.bs).min(0.0), tuned!(vehicle.bs)),
        ),
        Variable::parameter(
            "kt",
            "LQR design vehicle: tire stiffness",
            Kind::Real(Real::unit("N/m").start(VEHICLE.kt).min(0.0), tuned!(vehicle.kt)),
        ),
        Variable::parameter(
            "bt",
            "LQR design vehicle: tire damping",
            Kind::Real(Real::unit("N.s/m").start(VEHICLE.bt).min(0.0), tuned!(vehicle.bt)),
        ),
        Variable::parameter(
            "q_acc",
            "LQR weight on zs'' squared",
            Kind::Real(
                Real::unit("s4/m2").start(WEIGHTS.q_acc).min(0.0),
                tuned!(weights.q_acc),
            ),
        ),
        Variable::parameter(
            "q_susp",
            "LQR weight on (zs - zu) squared",
            Kind::Real(
                Real::unit("1/m2").start(WEIGHTS.q_susp).min(0.0),
                tuned!(weights.q_susp),
            ),
        ),
        Variable::parameter(
            "q_tire",
            "LQR weight on (zu - zr) squared",
            Kind::Real(
                Real::unit("1/m2").start(WEIGHTS.q_tire).min(0.0),
                tuned!(weights.q_tire),
            ),
        ),
        Variable::parameter(
            "r",
            "LQR weight on F squared (> 0)",
            Kind::Real(Real::unit("1/N2").start(WEIGHTS.r), tuned!(weights.r)),
        ),
    ];
}
