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

/// How many road heights ahead the preview law reads (`zr_ahead_0 .. zr_ahead_49`).
///
/// 50 samples at the default spacing `preview_dt` = 0.01 s look 0.49 s ahead (9.8 m at
/// 20 m/s). The preview gains of the default car ring at the closed-loop wheel hop (57 rad/s,
/// a 0.11 s period: 11 samples a period at 0.01 s) and decay: at 0.5 s they are about 1 % of
/// their peak (250 N/m against 23 000 N/m). On a 0.05 m bump (tests/laws_preview.rs) the LQR
/// cost falls to 31.20 % of plain LQR's with 50 samples and to 31.02 % with 75, 100 or 150, so
/// a longer horizon buys little and 50 inputs keep the FMU's interface small. The spacing is a
/// parameter: 0.02 s looks twice as far at half the road resolution.
pub const PREVIEW_SAMPLES: usize = 50;

/// One value per road sample ahead, `[0]` under the wheel now, `[j]` at `j*preview_dt` s ahead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerSample(pub [f64; PREVIEW_SAMPLES]);

impl Default for PerSample {
    fn default() -> Self {
        Self([0.0; PREVIEW_SAMPLES])
    }
}

impl Serialize for PerSample {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.0.as_slice().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for PerSample {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let values = Vec::<f64>::deserialize(deserializer)?;
        let n = values.len();
        <[f64; PREVIEW_SAMPLES]>::try_from(values)
            .map(Self)
            .map_err(|_| serde::de::Error::invalid_length(n, &"50 values, one per road sample"))
    }
}

/// What the preview law reads besides the measurements: the road ahead, from a map or a sensor.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PreviewInputs {
    /// Road heights ahead `zr(t + j*preview_dt)`, m (deviations from the static equilibrium's
    /// road; only their differences act, so an offset of the map does not matter).
    pub zr_ahead: PerSample,
    /// Trust in the road ahead, 0..1 (clamped): scales the feedforward, 0 = plain LQR.
    pub confidence: f64,
}

impl PreviewInputs {
    /// Checks that every value is finite, naming the first that is not.
    pub fn check(&self) -> Result<(), InputError> {
        if !self.confidence.is_finite() {
            return Err(InputError {
                name: "preview_confidence",
                value: self.confidence,
            });
        }
        match self.zr_ahead.0.iter().position(|v| !v.is_finite()) {
            Some(j) => Err(InputError {
                name: ZR_AHEAD_NAMES[j],
                value: self.zr_ahead.0[j],
            }),
            None => Ok(()),
        }
    }
}

/// Declares the names of the road inputs once, for the FMU's variables and the error messages.
macro_rules! zr_ahead_names {
    ($($j:literal)+) => {
        /// `zr_ahead_0 .. zr_ahead_49`, the FMU input names of [`PreviewInputs::zr_ahead`].
        pub const ZR_AHEAD_NAMES: [&str; PREVIEW_SAMPLES] = [$(concat!("zr_ahead_", $j)),+];
    };
}

zr_ahead_names!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29
    30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49);
