//! The actuator between the controller's demand and the force on the masses.
//!
//! A chain of three stages, each ideal by default:
//!
//! ```text
//! demand -> force limit |F| <= f_max -> rate limit -> first-order lag -> F
//! ```
//!
//! - Force limit: the hydraulic cylinder's force is bounded by supply pressure times piston area;
//!   the rig's supply is 2000 psi = 13.79 MPa ([`SUPPLY_PRESSURE_PA`], [`force_limit`]).
//! - Rate limit: the change between two consecutive held forces is at most `rate_max * h_prev`,
//!   `h_prev` being the previous communication step (the only interval known when the force is
//!   computed). Before the first step no time has elapsed, so a finite rate limit holds the
//!   initial force (0, at rest).
//! - Lag (servo-valve bandwidth, `tau`): the delivered force is the state of `tau*F' = u - F` with
//!   `u` held over the step, advanced exactly: `F += (1 - exp(-h/tau))*(u - F)`. With `tau > 0`
//!   the output is that state, so it does not depend on the current inputs (no direct
//!   feedthrough); with `tau = 0` the output is `u` itself.

use serde::{Deserialize, Serialize};

/// The rig's hydraulic supply, 2000 psi in Pa (1 psi = 6894.757 Pa).
pub const SUPPLY_PRESSURE_PA: f64 = 2000.0 * 6_894.757_293_168;

/// The force limit of a cylinder: supply pressure (Pa) times effective piston area (m^2).
///
/// Example: the rig's 13.79 MPa on a 1.45 cm^2 annulus gives 2000 N.
pub fn force_limit(pressure_pa: f64, piston_area_m2: f64) -> f64 {
    pressure_pa * piston_area_m2
}

/// Actuator parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Actuator {
    /// Force limit, N (> 0; default infinite = ideal).
    pub f_max: f64,
    /// Rate limit, N/s (> 0; default infinite = ideal).
    pub rate_max: f64,
    /// Lag time constant, s (>= 0; default 0 = no lag).
    pub tau: f64,
}

impl Actuator {
    /// The ideal actuator: no force limit, no rate limit, no lag.
    pub const DEFAULT: Actuator = Actuator {
        f_max: f64::INFINITY,
        rate_max: f64::INFINITY,
        tau: 0.0,
    };
}

impl Default for Actuator {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The actuator's memory between samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ActuatorState {
    /// Output of the rate limiter held over the last step, N.
    pub limited: f64,
    /// State of the lag, N (equal to `limited` when there is no lag).
    pub lag: f64,
}

/// The actuator evaluated at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorSample {
    /// Delivered force F, N.
    pub force: f64,
    /// Input of the lag (after force and rate limits), N; held over the coming step.
    pub limited: f64,
    /// Whether the force or the rate limit cut the demand at this sample.
    pub saturated: bool,
}

impl Actuator {
    /// Evaluates the chain for `demand`; `h_prev` is the step that led to this sample.
    pub fn sample(
        &self,
        state: &ActuatorState,
        demand: f64,
        h_prev: Option<f64>,
    ) -> ActuatorSample {
        let clipped = bound(demand, -self.f_max, self.f_max);
        let limited = if self.rate_max.is_finite() {
            let max_change = self.rate_max * h_prev.unwrap_or(0.0);
            bound(
                clipped,
                state.limited - max_change,
                state.limited + max_change,
            )
        } else {
            clipped
        };
        let force = if self.tau > 0.0 { state.lag } else { limited };
        ActuatorSample {
            force,
            limited,
            saturated: limited != demand,
        }
    }

    /// The memory after holding `sample.limited` over a step `h`.
    pub fn advance(&self, state: &ActuatorState, sample: &ActuatorSample, h: f64) -> ActuatorState {
        let lag = if self.tau > 0.0 {
            let gain = -(-h / self.tau).exp_m1();
            state.lag + gain * (sample.limited - state.lag)
        } else {
            sample.limited
        };
        ActuatorState {
            limited: sample.limited,
            lag,
        }
    }
}

/// `x` limited to `[lo, hi]`; unlike `f64::clamp` it cannot panic (NaN bounds are ignored), so
/// no parameter value can abort the FMU.
pub(crate) fn bound(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}
