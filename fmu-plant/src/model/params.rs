//! The physical parameters of the quarter car and their validation.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::rig::{ActuatorModel, Rig, Servo};
use super::vehicle::Vehicle;

/// Parameters of the plant (SI units): the car, gravity, and which contacts can open; defaults
/// from `physics.md` ([`Vehicle::DEFAULT`]).
///
/// With both switches off the plant is the linear model of the thesis (eq. 2-11/2-12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Masses, stiffnesses and damping.
    pub vehicle: Vehicle,
    /// Gravitational acceleration, m/s^2 (0 allowed).
    pub g: f64,
    /// The road can only push: the wheel leaves the road when the tire force would pull.
    pub tire_liftoff: bool,
    /// The spring can only push: it leaves its seat when extended past its free length.
    pub spring_lift: bool,
    /// The suspension actuator: ideal (the force is `F`) or the rig's hydraulic cylinder.
    pub actuator: ActuatorModel,
    /// The road: ideal (the tire stands on `zr`) or the rig's hydraulic wheel pan.
    pub road_actuator: ActuatorModel,
    /// The rig's figures, used by the hydraulic models.
    pub rig: Rig,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            vehicle: Vehicle::DEFAULT,
            g: 9.81,
            tire_liftoff: true,
            spring_lift: true,
            actuator: ActuatorModel::Ideal,
            road_actuator: ActuatorModel::Ideal,
            rig: Rig::DEFAULT,
        }
    }
}

/// A parameter outside its physical range; names the parameter and the offending value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    /// Masses and the tire stiffness must be strictly positive (the tire carries the car).
    #[error("parameter `{name}` = {value} must be finite and > 0")]
    NotPositive {
        /// Parameter name as in [`Params`].
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Damping, the suspension spring and gravity may vanish but not be negative.
    #[error("parameter `{name}` = {value} must be finite and >= 0")]
    Negative {
        /// Parameter name as in [`Params`].
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A limit must be > 0; infinity stands for no limit.
    #[error("parameter `{name}` = {value} must be > 0 (inf for no limit)")]
    NotPositiveLimit {
        /// Parameter name as in [`Params`].
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A restored state holds a NaN or infinite value.
    #[error("state value `{name}` = {value} must be finite")]
    StateNotFinite {
        /// Which value.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A restored state puts an ideal cylinder in a servo's piece or has a state, or a
    /// hydraulic one beyond its limit.
    #[error(
        "state of `{name}` does not fit its model (ideal cylinders have none, hydraulic ones stay within their limit)"
    )]
    ServoStateInvalid {
        /// The parameter that selects the cylinder's model.
        name: &'static str,
    },
    /// The start time must be a finite number.
    #[error("start time t0 = {value} must be finite")]
    StartTimeNotFinite {
        /// The rejected value.
        value: f64,
    },
    /// The initial road height must be a finite number.
    #[error("initial road height zr0 = {value} must be finite")]
    RoadNotFinite {
        /// The rejected value.
        value: f64,
    },
}

impl Params {
    /// The linear plant of the thesis: no lift-off, no spring lift.
    pub fn linear() -> Self {
        Self {
            tire_liftoff: false,
            spring_lift: false,
            ..Self::default()
        }
    }

    /// Checks every parameter; the first bad one is reported by name.
    pub fn validate(&self) -> Result<(), ParamError> {
        let v = &self.vehicle;
        for (name, value) in [("ms", v.ms), ("mu", v.mu), ("kt", v.kt)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError::NotPositive { name, value });
            }
        }
        for (name, value) in [("ks", v.ks), ("bs", v.bs), ("bt", v.bt), ("g", self.g)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError::Negative { name, value });
            }
        }
        self.rig.validate()
    }

    /// The suspension actuator's servo, `None` when it is ideal: force limit supply pressure
    /// times piston area, N; rate limit N/s.
    pub fn actuator_servo(&self) -> Option<Servo> {
        (self.actuator == ActuatorModel::Hydraulic).then_some(Servo {
            tau: self.rig.actuator_tau,
            limit: self.rig.force_limit(),
            rate: self.rig.actuator_rate_max,
        })
    }

    /// The wheel pan's servo, `None` when the road is ideal: stroke m, velocity limit m/s.
    pub fn pan_servo(&self) -> Option<Servo> {
        (self.road_actuator == ActuatorModel::Hydraulic).then_some(Servo {
            tau: self.rig.road_tau,
            limit: self.rig.road_stroke,
            rate: self.rig.road_velocity_max,
        })
    }

    /// Static equilibrium `(zs0, zu0)` on a road at height `zr0`: the tire carries both masses,
    /// the spring carries the body.
    pub fn equilibrium(&self, zr0: f64) -> (f64, f64) {
        let Vehicle { ms, mu, ks, kt, .. } = self.vehicle;
        let zu0 = zr0 - (ms + mu) * self.g / kt;
        let zs0 = if ks > 0.0 {
            zu0 - ms * self.g / ks
        } else {
            // Without a spring the body cannot be held up: it rests on the seat (zs = zu).
            zu0
        };
        (zs0, zu0)
    }
}
