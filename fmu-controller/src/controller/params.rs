//! The controller's parameters and their validation.

use serde::{Deserialize, Serialize};

use crate::actuator::Actuator;
use crate::error::{ConfigError, all_finite, require};
use crate::laws::{Has, Law, LawParams, Registered};

/// Every parameter of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// The control law (default skyhook).
    pub law: Law,
    /// Clip every law to what a controllable damper can do (only dissipate). Default off.
    pub semi_active: bool,
    /// Every law's parameters, each law's own (`laws.skyhook.kb`, `laws.pid.kp`, ...).
    pub laws: LawParams,
    /// The actuator (ideal by default).
    pub actuator: Actuator,
}

impl ControllerParams {
    pub const DEFAULT: ControllerParams = ControllerParams {
        law: Law::DEFAULT,
        semi_active: false,
        laws: LawParams::DEFAULT,
        actuator: Actuator::DEFAULT,
    };

    /// The default parameters, but running `law` with the parameters given:
    /// `ControllerParams::with_law(Skyhook { kb: -15000.0 })`.
    pub fn with_law<L: Registered>(law: L) -> Self
    where
        LawParams: Has<L>,
    {
        let mut params = Self {
            law: L::LAW,
            ..Self::DEFAULT
        };
        *params.laws.get_mut() = law;
        params
    }
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ControllerParams {
    /// Checks every parameter, naming the first offending one. The LQR design is checked by
    /// the controller, which runs it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.laws.check()?;
        let a = &self.actuator;
        all_finite(&[("actuator.tau", a.tau)])?;
        for (name, value) in [
            ("actuator.f_max", a.f_max),
            ("actuator.rate_max", a.rate_max),
        ] {
            if value.is_nan() {
                return Err(ConfigError::NonFinite { name, value });
            }
        }
        require("actuator.tau", a.tau, a.tau >= 0.0, ">= 0")?;
        let ideal = "> 0 (inf = ideal)";
        require("actuator.f_max", a.f_max, a.f_max > 0.0, ideal)?;
        require("actuator.rate_max", a.rate_max, a.rate_max > 0.0, ideal)
    }
}
