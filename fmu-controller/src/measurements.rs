//! What the controller reads at a communication point: the plant's outputs it is fed.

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
