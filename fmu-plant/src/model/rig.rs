//! The virtual rig: the thesis's hydraulic quarter-car rig (chapter 3) as options of the plant.
//!
//! The rig has two hydraulic cylinders on one pump unit whose relief valve holds 2000 psi
//! (thesis 3.4): one plays the road under the wheel (it moves the wheel pan), one is the
//! suspension's actuator between the masses. Each is an ideal source by default (the force
//! `F` as commanded, the pan at the road height `zr`); `hydraulic` makes it a servo:
//!
//! ```text
//! x' = clamp((clamp(u, -L, L) - x) / tau, -R, R)
//! ```
//!
//! a first-order lag (the servo valve, time constant `tau`) towards the command `u` clipped to
//! the cylinder's limit `L`, with its rate limited to `R` (the valve's flow). For the
//! actuator `x` is the delivered force, `L` the supply pressure times the piston area and `R`
//! a force rate; for the road cylinder `x` is the pan position from mid-stroke, `L` the stroke
//! and `R` a velocity. A lag towards a target inside `[-L, L]` from a state inside it never
//! leaves it, so the clipped command is the whole force (or stroke) limit.
//!
//! Each piece of the law is linear in the plant's augmented state, so a servo adds one linear
//! state per cylinder and the piece in use becomes part of the mode ([`ServoMode`]); the
//! switches between pieces are located inside the step like lift-off ([`super::servo`]).

use serde::{Deserialize, Serialize};

use super::params::ParamError;

/// 2000 psi, the pressure the thesis's pump unit reached and held (thesis 3.4), in Pa
/// (1 psi = 6894.757 Pa; 13.79 MPa).
pub const SUPPLY_PRESSURE_PA: f64 = 2000.0 * 6_894.757_293_168;

/// How a cylinder is modelled. The discriminants are the FMI Enumeration values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ActuatorModel {
    /// An ideal source: the force (the pan) is the command at every instant.
    #[default]
    Ideal = 1,
    /// A hydraulic servo: lag, limit and rate limit (module docs).
    Hydraulic = 2,
}

impl ActuatorModel {
    /// Both models, in FMI order.
    pub const ALL: [ActuatorModel; 2] = [ActuatorModel::Ideal, ActuatorModel::Hydraulic];

    /// The FMI Enumeration value.
    pub const fn fmi_value(self) -> i32 {
        self as i32
    }

    /// The model of an FMI Enumeration value, `None` for any other integer.
    pub fn from_fmi(value: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.fmi_value() == value)
    }

    /// The item name in modelDescription.xml.
    pub const fn name(self) -> &'static str {
        match self {
            ActuatorModel::Ideal => "ideal",
            ActuatorModel::Hydraulic => "hydraulic",
        }
    }
}

/// The rig's figures (SI units). Where the thesis gives a figure it is used; the rest are
/// stated assumptions (see each field and README "QuarterCar.fmu").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rig {
    /// Supply pressure, Pa: 2000 psi (thesis 3.4), shared by both cylinders.
    pub supply_pressure: f64,
    /// Effective piston area of the suspension actuator, m^2: 3.35e-4, the Alleyne-Hedrick
    /// quarter-car rig's (the thesis gives none); with 2000 psi a 4.62 kN force limit.
    pub piston_area: f64,
    /// Servo-valve time constant of the actuator, s: 1/30 (Alleyne-Hedrick; a 4.8 Hz corner).
    pub actuator_tau: f64,
    /// Force rate limit of the actuator (the valve's flow), N/s; infinite = none. Assumed
    /// 100 kN/s (the thesis gives no valve data): below the 139 kN/s that the lag itself asks
    /// for at a full-scale step, so large steps are flow limited.
    pub actuator_rate_max: f64,
    /// Servo time constant of the road cylinder, s: assumed the actuator's 1/30 s (the same
    /// kind of servo valve on the same supply; the thesis gives none).
    pub road_tau: f64,
    /// Half stroke of the road cylinder, m: the pan moves at most this far up or down from
    /// mid-stroke (the road height at initialisation); infinite = none. Assumed 0.15 m, so the
    /// thesis's largest step (0.1 m) fits.
    pub road_stroke: f64,
    /// Velocity limit of the pan (the valve's flow over the road cylinder's area), m/s;
    /// infinite = none. Assumed 1 m/s, a road simulator's typical figure.
    pub road_velocity_max: f64,
}

impl Rig {
    /// The defaults, which are also the FMU parameters' start values.
    pub const DEFAULT: Rig = Rig {
        supply_pressure: SUPPLY_PRESSURE_PA,
        piston_area: 3.35e-4,
        actuator_tau: 1.0 / 30.0,
        actuator_rate_max: 1.0e5,
        road_tau: 1.0 / 30.0,
        road_stroke: 0.15,
        road_velocity_max: 1.0,
    };

    /// The actuator's force limit: supply pressure times piston area, N.
    pub fn force_limit(&self) -> f64 {
        self.supply_pressure * self.piston_area
    }

    /// Checks every figure; the first bad one is reported by name.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value) in [
            ("supply_pressure", self.supply_pressure),
            ("piston_area", self.piston_area),
            ("actuator_tau", self.actuator_tau),
            ("road_tau", self.road_tau),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError::NotPositive { name, value });
            }
        }
        for (name, value) in [
            ("actuator_rate_max", self.actuator_rate_max),
            ("road_stroke", self.road_stroke),
            ("road_velocity_max", self.road_velocity_max),
        ] {
            // NaN is refused with the rest; +inf (no limit) passes.
            if value.is_nan() || value <= 0.0 {
                return Err(ParamError::NotPositiveLimit { name, value });
            }
        }
        Ok(())
    }
}

impl Default for Rig {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One hydraulic servo's figures: `x' = clamp((clamp(u, -limit, limit) - x)/tau, -rate, rate)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Lag time constant, s (> 0).
    pub tau: f64,
    /// Bound of the state (and of the clipped command), in the state's unit (> 0, may be inf).
    pub limit: f64,
    /// Bound of the state's rate, in its unit per second (> 0, may be inf).
    pub rate: f64,
}

/// Which side of its limit the command is on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Clip {
    /// Inside `[-limit, limit]`: the target is the command.
    #[default]
    Inside,
    /// Above `limit`: the target is `limit`.
    Above,
    /// Below `-limit`: the target is `-limit`.
    Below,
}

/// Whether the rate limit is active.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Slew {
    /// The lag's own rate is within the limit: `x' = (target - x)/tau`.
    #[default]
    Free,
    /// Rising at the limit: `x' = rate`.
    Up,
    /// Falling at the limit: `x' = -rate`.
    Down,
}

/// The piece of a servo's law in use. An ideal cylinder stays at the default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ServoMode {
    /// The command's side of the limit.
    pub clip: Clip,
    /// The rate limit's state.
    pub slew: Slew,
}

impl ServoMode {
    /// Following the command, no limit active (and the only mode of an ideal cylinder).
    pub const FOLLOW: ServoMode = ServoMode {
        clip: Clip::Inside,
        slew: Slew::Free,
    };

    /// Number of distinct modes, for per-mode tables.
    pub const COUNT: usize = 9;

    /// Position in `0..COUNT`.
    pub fn index(self) -> usize {
        let clip = match self.clip {
            Clip::Inside => 0,
            Clip::Above => 1,
            Clip::Below => 2,
        };
        let slew = match self.slew {
            Slew::Free => 0,
            Slew::Up => 1,
            Slew::Down => 2,
        };
        clip * 3 + slew
    }

    /// Whether a limit (force or stroke, rate or velocity) shapes the response now.
    pub fn limited(self) -> bool {
        self != Self::FOLLOW
    }
}
