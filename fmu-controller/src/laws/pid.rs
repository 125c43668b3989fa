//! The PID law: a sampled PID controller (the thesis's title controller) on a selectable
//! measurement.
//!
//! The controller runs at the communication points `t_k`; the step `h_{k-1} = t_k - t_{k-1}` may
//! change from step to step. At `t_k`, with `e_k = r - y_k`:
//!
//! ```text
//! P_k = kp * e_k
//! I_k = I_{k-1} + ki * h_{k-1} * e_k                       (backward Euler)
//! D_k = (tf * D_{k-1} - kd * (y_k - y_{k-1})) / (tf + h_{k-1})   (backward Euler of -kd*s/(tf*s+1) on y)
//! u_k = clamp(P_k + I_k + D_k, -limit, limit)
//! ```
//!
//! Backward Euler is the natural form for a controller with direct feedthrough: at `t_k` only the
//! past interval is known, and it is unconditionally stable for any `h` and any `tf >= 0`
//! (`tf = 0` gives the plain backward difference). The derivative acts on the measurement, not on
//! the error, so a setpoint change gives no derivative kick. At the first sample there is no past
//! interval: `I_0` is the initial integral (0), `D_0 = 0`.
//!
//! Anti-windup by conditional integration: when the unclamped output is beyond a limit and the
//! integration increment would push it further out, the increment is dropped (`I_k = I_{k-1}`).
//! The integrator thus only grows while the output is inside the limits, so it stays bounded by
//! `limit + |P| + |D|`, and it unwinds as soon as the error changes sign (no back-calculation gain
//! to tune).

use fmi_export::variables::{Access, Enumeration, EnumerationItem, EnumerationType, Kind, Real};
use fmi_export::{ModelError, Variable};
use serde::{Deserialize, Serialize};

use super::unit::{ControlLaw, Parameters, Sample, Tunes, tuned};
use crate::actuator::bound;
use crate::error::{ConfigError, all_finite, require};
use crate::measurements::Measurements;

/// The measurement the PID regulates. Discriminants are the FMI Enumeration values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PidMeasurement {
    /// y = zs (m); kp in N/m, ki in N/(m s), kd in N s/m.
    BodyDisplacement = 1,
    /// y = zs' (m/s); kp in N s/m (kp = -kb of a skyhook), ki in N/m, kd in kg.
    #[default]
    BodyVelocity = 2,
    /// y = zs'' (m/s^2); kp in kg, ki in N s/m, kd in kg s. The plant's zs'' depends on F at
    /// the same instant, so with kp != 0 the coupling is an algebraic loop: the sampled
    /// controller uses the zs'' the plant reported at the communication point (with the force
    /// it held over the last step) unless the master iterates.
    BodyAcceleration = 3,
    /// y = zs - zu (m); kp in N/m, ki in N/(m s), kd in N s/m.
    SuspensionDeflection = 4,
}

impl PidMeasurement {
    /// All measurements in FMI order.
    pub const ALL: [PidMeasurement; 4] = [
        PidMeasurement::BodyDisplacement,
        PidMeasurement::BodyVelocity,
        PidMeasurement::BodyAcceleration,
        PidMeasurement::SuspensionDeflection,
    ];

    /// The FMI Enumeration value (1..=4).
    pub const fn fmi_value(self) -> i32 {
        self as i32
    }

    /// The measurement of an FMI Enumeration value, `None` outside 1..=4.
    pub fn from_fmi(value: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.fmi_value() == value)
    }

    /// Item name for modelDescription.xml.
    pub const fn name(self) -> &'static str {
        match self {
            PidMeasurement::BodyDisplacement => "body_displacement",
            PidMeasurement::BodyVelocity => "body_velocity",
            PidMeasurement::BodyAcceleration => "body_acceleration",
            PidMeasurement::SuspensionDeflection => "suspension_deflection",
        }
    }

    /// What the measurement is, for its enumeration item.
    const fn unit(self) -> &'static str {
        match self {
            PidMeasurement::BodyDisplacement => "zs, m",
            PidMeasurement::BodyVelocity => "zs', m/s",
            PidMeasurement::BodyAcceleration => "zs'', m/s2",
            PidMeasurement::SuspensionDeflection => "zs - zu, m",
        }
    }

    const fn item(self) -> EnumerationItem {
        EnumerationItem {
            name: self.name(),
            value: self as i32,
            description: self.unit(),
        }
    }

    /// Picks y from the measurements.
    pub fn select(self, m: &Measurements) -> f64 {
        match self {
            PidMeasurement::BodyDisplacement => m.zs,
            PidMeasurement::BodyVelocity => m.zs_dot,
            PidMeasurement::BodyAcceleration => m.zs_ddot,
            PidMeasurement::SuspensionDeflection => m.susp_deflection,
        }
    }
}

/// The `PidMeasurement` enumeration of the FMU, one item per measurement.
pub const MEASUREMENT_TYPE: EnumerationType = EnumerationType {
    name: "PidMeasurement",
    description: "The signal the PID regulates",
    items: &[
        PidMeasurement::BodyDisplacement.item(),
        PidMeasurement::BodyVelocity.item(),
        PidMeasurement::BodyAcceleration.item(),
        PidMeasurement::SuspensionDeflection.item(),
    ],
};

/// PID parameters. The output limit is the actuator's `f_max`.
///
/// Defaults: regulate the body velocity to 0 (r = 0), so that P is a skyhook damper
/// (kp = 4000 N s/m, the thesis's middle skyhook gain -4000), I a skyhook spring
/// (ki = 1000 N/m, small so the body still follows a road step, with a 1000/17000 = 6 % sag
/// while the step lasts) and D an acceleration feedback that adds a virtual body mass
/// (kd = 30 kg, a tenth of the body mass, filtered with tf = 10 ms: a 16 Hz corner, above the
/// 9.3 Hz wheel hop of the default car). `tests/laws_defaults.rs` checks them on the thesis's
/// 0.1 m step (peak |zs''| 80 % of passive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain.
    pub ki: f64,
    /// Derivative gain.
    pub kd: f64,
    /// Time constant of the derivative's first-order filter, s (0 = unfiltered).
    pub tf: f64,
    /// Setpoint r in the unit of the measurement.
    pub setpoint: f64,
    /// The regulated measurement y.
    pub measurement: PidMeasurement,
}

impl Pid {
    pub const DEFAULT: Pid = Pid {
        kp: 4000.0,
        ki: 1000.0,
        kd: 30.0,
        tf: 0.01,
        setpoint: 0.0,
        measurement: PidMeasurement::BodyVelocity,
    };
}

impl Default for Pid {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The PID's memory between samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PidState {
    /// Integral term I (already multiplied by ki), N.
    pub integral: f64,
    /// Filtered derivative term D, N.
    pub derivative: f64,
    /// The measurement at the previous sample; `None` before the first step.
    pub y_prev: Option<f64>,
}

/// The PID evaluated at one sample, with the memory to keep if the sample is committed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidSample {
    /// Output after the limits, N.
    pub output: f64,
    /// Output before the limits, N.
    pub unclamped: f64,
    /// Proportional term, N.
    pub proportional: f64,
    /// Whether the limits cut the output or anti-windup held the integrator.
    pub saturated: bool,
    /// Memory after this sample.
    pub state: PidState,
}

/// Evaluates the PID at a sample with measurement `y`; `h_prev` is the step that led to this
/// sample (`None` at the first sample) and `limit` the output limit (may be infinite).
pub fn sample(
    params: &Pid,
    limit: f64,
    state: &PidState,
    y: f64,
    h_prev: Option<f64>,
) -> PidSample {
    let e = params.setpoint - y;
    let proportional = params.kp * e;
    let derivative = match (state.y_prev, h_prev) {
        (Some(y_prev), Some(h)) => {
            (params.tf * state.derivative - params.kd * (y - y_prev)) / (params.tf + h)
        }
        _ => 0.0,
    };
    let increment = h_prev.map_or(0.0, |h| params.ki * h * e);
    let free = proportional + state.integral + increment + derivative;
    let winds_up = (free > limit && increment > 0.0) || (free < -limit && increment < 0.0);
    let integral = if winds_up {
        state.integral
    } else {
        state.integral + increment
    };
    let unclamped = proportional + integral + derivative;
    let output = bound(unclamped, -limit, limit);
    PidSample {
        output,
        unclamped,
        proportional,
        saturated: winds_up || output != unclamped,
        state: PidState {
            integral,
            derivative,
            y_prev: Some(y),
        },
    }
}

impl<P> ControlLaw<P> for Pid {
    const NAME: &'static str = "pid";
    const DESCRIPTION: &'static str =
        "PID on pid_measurement, derivative on the measurement, anti-windup";

    fn check(&self) -> Result<(), ConfigError> {
        all_finite(&[
            ("pid.kp", self.kp),
            ("pid.ki", self.ki),
            ("pid.kd", self.kd),
            ("pid.tf", self.tf),
            ("pid.setpoint", self.setpoint),
        ])?;
        require("pid.tf", self.tf, self.tf >= 0.0, ">= 0")
    }

    /// The PID's own output before the limits: the actuator applies the same `f_max` clamp.
    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        sample.pid_output.unwrap_or(0.0)
    }
}

impl<M: Tunes<Self> + 'static> Parameters<M> for Pid {
    const VARIABLES: &'static [Variable<M>] = &[
        Variable::tunable(
            "kp",
            "PID proportional gain (unit depends on pid_measurement)",
            Kind::Real(Real::unit("").start(Self::DEFAULT.kp), tuned!(kp)),
        ),
        Variable::tunable(
            "ki",
            "PID integral gain (unit depends on pid_measurement)",
            Kind::Real(Real::unit("").start(Self::DEFAULT.ki), tuned!(ki)),
        ),
        Variable::tunable(
            "kd",
            "PID derivative gain (unit depends on pid_measurement)",
            Kind::Real(Real::unit("").start(Self::DEFAULT.kd), tuned!(kd)),
        ),
        Variable::tunable(
            "pid_setpoint",
            "PID setpoint r, in the unit of pid_measurement",
            Kind::Real(Real::unit("").start(Self::DEFAULT.setpoint), tuned!(setpoint)),
        ),
        Variable::parameter(
            "pid_tf",
            "Time constant of the PID derivative filter (0 = unfiltered)",
            Kind::Real(Real::unit("s").start(Self::DEFAULT.tf).min(0.0), tuned!(tf)),
        ),
        Variable::parameter(
            "pid_measurement",
            "The measurement the PID regulates",
            Kind::Enumeration(
                Enumeration {
                    declared_type: &MEASUREMENT_TYPE,
                    start: Some(Self::DEFAULT.measurement.fmi_value()),
                },
                Access::read_write(|m| Ok(m.law().measurement.fmi_value()), set_measurement),
            ),
        ),
    ];
}

/// `pid_measurement` from its enumeration value.
fn set_measurement<M: Tunes<Pid>>(model: &mut M, value: i32) -> fmi_export::ModelResult<()> {
    let measurement = PidMeasurement::from_fmi(value).ok_or_else(|| {
        ModelError::invalid(format!("pid_measurement = {value} is not 1..=4"))
    })?;
    model.tune(|pid| pid.measurement = measurement)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_sample_has_no_integral_or_derivative_history() {
        let p = Pid {
            kp: 2.0,
            ki: 10.0,
            kd: 5.0,
            tf: 0.01,
            ..Pid::default()
        };
        let s = sample(&p, f64::INFINITY, &PidState::default(), 0.3, None);
        assert_eq!(s.output, 2.0 * -0.3);
        assert_eq!(
            s.state,
            PidState {
                integral: 0.0,
                derivative: 0.0,
                y_prev: Some(0.3)
            }
        );
    }

    #[test]
    fn anti_windup_holds_only_the_increment_pushing_outwards() {
        let p = Pid {
            kp: 0.0,
            ki: 100.0,
            kd: 0.0,
            tf: 0.0,
            ..Pid::default()
        };
        let at_limit = PidState {
            integral: 10.0,
            derivative: 0.0,
            y_prev: Some(0.0),
        };
        // e = +1 pushes beyond +10: held.
        let s = sample(&p, 10.0, &at_limit, -1.0, Some(0.01));
        assert_eq!(s.state.integral, 10.0);
        assert!(s.saturated);
        // e = -1 pulls back inside: integrated.
        let s = sample(&p, 10.0, &at_limit, 1.0, Some(0.01));
        assert_eq!(s.state.integral, 9.0);
        assert!(!s.saturated);
    }
}
