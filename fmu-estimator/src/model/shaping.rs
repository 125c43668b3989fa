//! The road as the filter sees it: an ISO 8608 profile, driven at a constant speed.
//!
//! ISO 8608 gives the one-sided displacement PSD over the spatial frequency n (cycles/m),
//! `Gd(n) = Gd(n0) (n/n0)^-2`, n0 = 0.1 cycles/m. Driven at v m/s, the temporal frequency is
//! f = v n and the one-sided PSD over f is `G(f) = Gd(f/v)/v = Gd(n0) n0^2 v / f^2`: the height of
//! integrated white noise. A pure integrator has infinite variance, so the model cuts the band
//! where ISO 8608 does (0.011 to 2.83 cycles/m by default, the band of the engine's random road)
//! with one real pole at each end:
//!
//! ```text
//! zr(s) = c / ((s + a)(s + b)) w(s),   a = 2 pi n_min v,   b = 2 pi n_max v,
//! c = pi b n0 sqrt(2 Gd(n0) v)
//! ```
//!
//! with `w` unit white noise (two-sided intensity 1). Its one-sided PSD is
//! `G(f) = 2 c^2 / ((w^2 + a^2)(w^2 + b^2))`, w = 2 pi f, which for a << w << b is the ISO 8608
//! `Gd(n0) n0^2 v / f^2` ([`model_psd`] against [`iso_psd`] is a test). As a second-order
//! system, zr' is a state too, so the tire damper's bt (zr' - zu') needs no white noise in
//! the wheel's acceleration, and the accelerations measured are functions of the state.

use std::f64::consts::PI;

use super::params::RoadModel;

/// ISO 8608's reference spatial frequency, cycles/m.
pub const N0: f64 = 0.1;

/// The shaping filter's constants: `zr'' = -(a + b) zr' - a b zr + c w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shaping {
    /// Low corner, rad/s.
    pub a: f64,
    /// High corner, rad/s.
    pub b: f64,
    /// Gain of the unit white noise, m/s^1.5.
    pub c: f64,
}

impl Shaping {
    pub fn new(road: &RoadModel) -> Self {
        let v = road.speed;
        let a = 2.0 * PI * road.n_min * v;
        let b = 2.0 * PI * road.n_max * v;
        let c = PI * b * N0 * (2.0 * road.class.gd0() * v).sqrt();
        Self { a, b, c }
    }
}

/// The one-sided PSD of the model's road height at `f` Hz, m^2/Hz.
pub fn model_psd(road: &RoadModel, f: f64) -> f64 {
    let Shaping { a, b, c } = Shaping::new(road);
    let w2 = (2.0 * PI * f).powi(2);
    2.0 * c * c / ((w2 + a * a) * (w2 + b * b))
}

/// ISO 8608's one-sided PSD at `f` Hz for the class at the speed, m^2/Hz.
pub fn iso_psd(road: &RoadModel, f: f64) -> f64 {
    road.class.gd0() * N0 * N0 * road.speed / (f * f)
}
