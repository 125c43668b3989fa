//! The static control laws: pure functions of the measurements.
//!
//! Sign convention (physics.md): `F` is the actuator force between the masses, `+F` on the sprung
//! mass (body), `-F` on the unsprung mass (wheel). Every signal is a deviation from the static
//! equilibrium, so each law gives `F = 0` at rest.

use serde::{Deserialize, Serialize};

/// The measurements the controller reads at a communication point.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Suspension deflection zs - zu, m.
    pub susp_deflection: f64,
    /// Body velocity zs', m/s.
    pub zs_dot: f64,
    /// Tire deflection zu - zr, m.
    pub tire_deflection: f64,
    /// Wheel velocity zu', m/s.
    pub zu_dot: f64,
    /// Body displacement zs, m.
    pub zs: f64,
    /// Body acceleration zs'', m/s^2.
    pub zs_ddot: f64,
}

/// A measurement that is NaN or infinite; the controller keeps its previous inputs.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("input `{name}` is not finite ({value})")]
pub struct InputError {
    /// Field name of the offending input.
    pub name: &'static str,
    /// Offending value.
    pub value: f64,
}

impl Measurements {
    /// Checks that every input is finite, naming the first that is not.
    pub fn check(&self) -> Result<(), InputError> {
        // The sum is finite only if every term is (a NaN or an infinity survives addition), so
        // the usual case costs five additions; only a failure looks for the culprit.
        let sum = self.susp_deflection
            + self.zs_dot
            + self.tire_deflection
            + self.zu_dot
            + self.zs
            + self.zs_ddot;
        if sum.is_finite() {
            return Ok(());
        }
        let fields = [
            ("susp_deflection", self.susp_deflection),
            ("zs_dot", self.zs_dot),
            ("tire_deflection", self.tire_deflection),
            ("zu_dot", self.zu_dot),
            ("zs", self.zs),
            ("zs_ddot", self.zs_ddot),
        ];
        match fields.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((name, value)) => Err(InputError { name, value }),
            None => Ok(()),
        }
    }

    /// The relative velocity zs' - zu' across the suspension.
    pub fn relative_velocity(&self) -> f64 {
        self.zs_dot - self.zu_dot
    }
}

/// The control law, chosen by a parameter. Discriminants are the FMI Enumeration values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Law {
    /// F = 0.
    Passive = 1,
    /// Thesis eq. 2-17 with the parameter gains.
    FullState = 2,
    /// Thesis eq. 2-18, F = kb*zs'.
    #[default]
    Skyhook = 3,
    /// PID on a selectable measurement (the thesis's title controller).
    Pid = 4,
    /// F = -kg*zu' (force kg*zu' on the wheel).
    Groundhook = 5,
    /// alpha*skyhook + (1 - alpha)*groundhook.
    Hybrid = 6,
    /// Eq. 2-17 with gains designed by LQR.
    Lqr = 7,
}

impl Law {
    /// All laws in FMI order.
    pub const ALL: [Law; 7] = [
        Law::Passive,
        Law::FullState,
        Law::Skyhook,
        Law::Pid,
        Law::Groundhook,
        Law::Hybrid,
        Law::Lqr,
    ];

    /// The FMI Enumeration value (1..=7).
    pub fn fmi_value(self) -> i32 {
        self as i32
    }

    /// The law of an FMI Enumeration value, `None` outside 1..=7.
    pub fn from_fmi(value: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.fmi_value() == value)
    }

    /// Item name for modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Law::Passive => "passive",
            Law::FullState => "full_state",
            Law::Skyhook => "skyhook",
            Law::Pid => "pid",
            Law::Groundhook => "groundhook",
            Law::Hybrid => "hybrid",
            Law::Lqr => "lqr",
        }
    }
}

/// Gains of the full-state law (thesis eq. 2-17).
///
/// Defaults: the LQR design for the default vehicle and weights ([`crate::lqr::LqrWeights`]),
/// rounded to three significant digits; `tests/laws_defaults.rs` checks the rounding and that
/// they are stable and beat passive on the thesis's 0.1 m step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullStateGains {
    /// Gain on zs - zu, N/m.
    pub k1: f64,
    /// Gain on zs', N s/m.
    pub k2: f64,
    /// Gain on zu - zr, N/m.
    pub k3: f64,
    /// Gain on zu', N s/m.
    pub k4: f64,
}

impl Default for FullStateGains {
    fn default() -> Self {
        Self {
            k1: 9610.0,
            k2: -958.0,
            k3: 9350.0,
            k4: 23.7,
        }
    }
}

impl FullStateGains {
    /// The gains as `[k1, k2, k3, k4]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.k1, self.k2, self.k3, self.k4]
    }
}

/// Full-state feedback, thesis eq. 2-17:
/// `F = k1*(zs - zu) + k2*zs' + k3*(zu - zr) + k4*zu'`.
pub fn full_state(k: [f64; 4], m: &Measurements) -> f64 {
    k[0] * m.susp_deflection + k[1] * m.zs_dot + k[2] * m.tire_deflection + k[3] * m.zu_dot
}

/// Skyhook damping, thesis eq. 2-18: `F = kb*zs'`; `kb < 0` damps the body.
pub fn skyhook(kb: f64, m: &Measurements) -> f64 {
    kb * m.zs_dot
}

/// Groundhook damping: the force on the wheel is `kg*zu'`, so `F = -kg*zu'` on the body.
///
/// The gain is stated on the mass it damps, like the skyhook's, so `kg < 0` damps the wheel
/// just as `kb < 0` damps the body.
pub fn groundhook(kg: f64, m: &Measurements) -> f64 {
    -kg * m.zu_dot
}

/// Hybrid skyhook/groundhook: `alpha*skyhook + (1 - alpha)*groundhook`, alpha in [0, 1]
/// (1 = pure skyhook, comfort; 0 = pure groundhook, road holding).
pub fn hybrid(alpha: f64, kb: f64, kg: f64, m: &Measurements) -> f64 {
    alpha * skyhook(kb, m) + (1.0 - alpha) * groundhook(kg, m)
}

/// Semi-active clipping: a controllable damper can only dissipate, so a force that would push
/// along the relative velocity (`F*(zs' - zu') > 0`) becomes 0. A passive damper's body force
/// `bs*(zu' - zs')` always satisfies `F*(zs' - zu') <= 0`.
pub fn semi_active(f: f64, m: &Measurements) -> f64 {
    if f * m.relative_velocity() > 0.0 {
        0.0
    } else {
        f
    }
}
