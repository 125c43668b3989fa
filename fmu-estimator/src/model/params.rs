//! What the estimator is told: the car (the plant's [`Vehicle`]), the road it expects, how
//! noisy its sensors are, and how far back the smoother looks.

use fmu_plant::Vehicle;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// ISO 8608 road classes, A (very good) to H (very poor): the class sets Gd(n0), the geometric
/// mean of the class's band at n0 = 0.1 cycles/m (A 16e-6 m^3, each further class four times
/// more), the same values as the engine's random road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RoadClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl RoadClass {
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Position in [`Self::ALL`], 0 for A.
    pub fn index(self) -> usize {
        Self::ALL.iter().position(|&c| c == self).unwrap_or(0)
    }

    /// Gd(n0) in m^3.
    pub fn gd0(self) -> f64 {
        16e-6 * 4f64.powi(self.index() as i32)
    }

    /// The FMU's enumeration value: A = 1 ... H = 8.
    pub fn fmi_value(self) -> i32 {
        self.index() as i32 + 1
    }

    pub fn from_fmi(value: i32) -> Option<Self> {
        usize::try_from(value - 1)
            .ok()
            .and_then(|i| Self::ALL.get(i).copied())
    }

    /// The letter, for messages and the enumeration's items.
    pub const fn letter(self) -> &'static str {
        match self {
            RoadClass::A => "A",
            RoadClass::B => "B",
            RoadClass::C => "C",
            RoadClass::D => "D",
            RoadClass::E => "E",
            RoadClass::F => "F",
            RoadClass::G => "G",
            RoadClass::H => "H",
        }
    }
}

/// The road the filter expects (see [`super::shaping`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoadModel {
    pub class: RoadClass,
    /// Driving speed, m/s (> 0).
    pub speed: f64,
    /// Spatial band in cycles/m, ISO 8608's 0.011 to 2.83 by default: below `n_min` and above
    /// `n_max` the model's PSD rolls off.
    pub n_min: f64,
    pub n_max: f64,
}

impl RoadModel {
    pub const DEFAULT: RoadModel = RoadModel {
        class: RoadClass::C,
        speed: 20.0,
        n_min: 0.011,
        n_max: 2.83,
    };
}

/// The noise the filter assumes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// Standard deviation of one sample of the body accelerometer, m/s^2.
    pub sigma_zs_ddot: f64,
    /// Standard deviation of one sample of the wheel accelerometer, m/s^2.
    pub sigma_zu_ddot: f64,
    /// Standard deviation of one sample of the ride-height (deflection) sensor, m.
    pub sigma_susp_deflection: f64,
    /// Standard deviation of the force on the body, and of the one on the wheel, that the
    /// linear model with these parameters does not explain (a car off its nominal values,
    /// friction, lift-off), N.
    pub sigma_force: f64,
    /// Their correlation time, s (> 0).
    pub tau_force: f64,
    /// Standard deviation of each accelerometer's (constant) bias before the run, m/s^2.
    pub sigma_bias_acc: f64,
    /// Standard deviation of the ride-height sensor's bias before the run, m.
    pub sigma_bias_deflection: f64,
}

impl Noise {
    /// The defaults, matching the sensors of `experiments/estimate_iso_c.toml`: production
    /// MEMS accelerometers (about 0.05 m/s^2 per sample at 1 kHz, with quantization; an offset
    /// of 1 mg = 0.01 m/s^2 after calibration) and a Hall-effect ride-height sensor (0.2 mm).
    /// The accelerometers' biases are estimated: left out, a bias is read as a force and,
    /// through a smoother seconds long, as a drift of the road (class C smoothed 0.35 of the
    /// road in band without, 0.10 with).
    pub const DEFAULT: Noise = Noise {
        sigma_zs_ddot: 0.05,
        sigma_zu_ddot: 0.05,
        sigma_susp_deflection: 2e-4,
        sigma_force: 50.0,
        tau_force: 0.05,
        sigma_bias_acc: 0.01,
        sigma_bias_deflection: 2e-3,
    };
}

/// Everything the estimator is told.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EstimatorParams {
    /// The car it assumes (the plant's vehicle type; the defaults are the plant's).
    pub vehicle: Vehicle,
    pub road: RoadModel,
    pub noise: Noise,
    /// How far behind the present the smoothed road is, s (rounded to whole communication
    /// steps; 0 = the filtered estimate). Seconds, not tenths: the car's height above the
    /// road's long waves needs that much later data to be told from the road (see
    /// [`super::smoother`]); 8 s reach the quality of smoothing over the whole run.
    pub smoother_lag: f64,
}

impl EstimatorParams {
    pub const DEFAULT: EstimatorParams = EstimatorParams {
        vehicle: Vehicle::DEFAULT,
        road: RoadModel::DEFAULT,
        noise: Noise::DEFAULT,
        smoother_lag: 8.0,
    };

    /// Checks every parameter; the first bad one is reported by name.
    pub fn validate(&self) -> Result<(), ParamError> {
        let v = &self.vehicle;
        let n = &self.noise;
        let positive = [
            ("ms", v.ms),
            ("mu", v.mu),
            ("kt", v.kt),
            ("speed", self.road.speed),
            ("n_min", self.road.n_min),
            ("sigma_zs_ddot", n.sigma_zs_ddot),
            ("sigma_zu_ddot", n.sigma_zu_ddot),
            ("sigma_susp_deflection", n.sigma_susp_deflection),
            ("tau_force", n.tau_force),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError::NotPositive { name, value });
            }
        }
        let non_negative = [
            ("ks", v.ks),
            ("bs", v.bs),
            ("bt", v.bt),
            ("sigma_force", n.sigma_force),
            ("sigma_bias_acc", n.sigma_bias_acc),
            ("sigma_bias_deflection", n.sigma_bias_deflection),
            ("smoother_lag", self.smoother_lag),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError::Negative { name, value });
            }
        }
        let (low, high) = (self.road.n_min, self.road.n_max);
        if !(high.is_finite() && high > low) {
            return Err(ParamError::Band { low, high });
        }
        Ok(())
    }
}

impl Default for EstimatorParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A parameter outside its range, named with its value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    #[error("parameter `{name}` = {value} must be finite and > 0")]
    NotPositive { name: &'static str, value: f64 },
    #[error("parameter `{name}` = {value} must be finite and >= 0")]
    Negative { name: &'static str, value: f64 },
    #[error(
        "the road band must satisfy 0 < n_min < n_max, not n_min = {low} and n_max = {high} cycles/m"
    )]
    Band { low: f64, high: f64 },
}
