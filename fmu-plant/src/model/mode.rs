//! The linear modes (tire contact x spring seated, x the pieces of the rig's servo laws) and
//! their augmented system matrices.
//!
//! Between events the plant is linear, so one matrix describes each mode. The state is augmented
//! with the inputs' Taylor coefficients and a constant 1 (for gravity and the static loads), so a
//! whole step is the exponential of one 11x11 matrix that does not depend on the input values;
//! see [`Aug`].
//!
//! Coordinates are deviations from the static equilibrium at t0 (`e = z - z0`, `r = zr - zr0`):
//! in the equilibrium mode (contact, seated) the affine term then vanishes exactly, so a plant at
//! rest stays at exactly zero, and the absolute height of the road does not cost precision. The
//! absolute geometry (free lengths) enters the switching functions as constants.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::params::Params;
use super::rig::ServoMode;
use super::servo::{Cylinder, force_row, rate_row, surface_row, surface_velocity_row};
use super::vehicle::Vehicle;

/// Size of the augmented vector.
pub const N_AUG: usize = 13;
/// The augmented vector `y`.
pub type AugVector = SVector<f64, N_AUG>;
/// The augmented system matrix `M` with `y' = M y`.
pub type AugMatrix = SMatrix<f64, N_AUG, N_AUG>;
/// A linear functional on the augmented vector (a switching function or an output).
pub type AugRow = SMatrix<f64, 1, N_AUG>;

/// Indices into the augmented vector `y`. Positions are deviations from the static equilibrium
/// at t0 (m, z up); inputs are local Taylor coefficients,
/// `r(t0 + tau) = r + r1*tau + r2*tau^2/2`, the same for `F`.
pub struct Aug;

impl Aug {
    /// Body displacement zs - zs0, m.
    pub const ZS: usize = 0;
    /// Wheel displacement zu - zu0, m.
    pub const ZU: usize = 1;
    /// Body velocity zs', m/s.
    pub const VS: usize = 2;
    /// Wheel velocity zu', m/s.
    pub const VU: usize = 3;
    /// Road displacement zr - zr0, m.
    pub const ZR: usize = 4;
    /// Road velocity zr', m/s.
    pub const ZR1: usize = 5;
    /// Road acceleration zr'', m/s^2.
    pub const ZR2: usize = 6;
    /// Actuator force F, N.
    pub const F: usize = 7;
    /// Actuator force rate F', N/s.
    pub const F1: usize = 8;
    /// Actuator force second derivative F'', N/s^2.
    pub const F2: usize = 9;
    /// The constant 1 that carries gravity and the static loads.
    pub const ONE: usize = 10;
    /// Force delivered by the hydraulic actuator, N (0 and unused when it is ideal). After
    /// `ONE`, so that with ideal cylinders every product sums the car's terms in the order it
    /// did before the rig existed (and gives the same bits).
    pub const FA: usize = 11;
    /// Wheel pan position from mid-stroke (the road height at t0), m (0 and unused when the
    /// road is ideal).
    pub const ZP: usize = 12;
}

/// Which force laws are active: the contact and seating switches of the nonlinear plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Mode {
    /// The tire touches the road and pushes (Ft = raw tire law); otherwise Ft = 0.
    pub contact: bool,
    /// The spring sits on its seat and pushes (Fs = raw spring law); otherwise Fs = 0.
    pub seated: bool,
    /// The piece of the hydraulic actuator's law in use ([`ServoMode::FOLLOW`] when ideal).
    pub actuator: ServoMode,
    /// The piece of the wheel pan's law in use ([`ServoMode::FOLLOW`] when ideal).
    pub pan: ServoMode,
}

impl Mode {
    /// The linear plant's only mode, also the mode of the static equilibrium.
    pub const LINEAR: Mode = Mode::car(true, true);

    /// The four modes of the car (contact x seated) with the cylinders following their
    /// commands, in [`Mode::index`] order.
    pub const ALL: [Mode; 4] = [
        Mode::car(true, true),
        Mode::car(true, false),
        Mode::car(false, true),
        Mode::car(false, false),
    ];

    /// Number of distinct modes, for per-mode tables.
    pub const COUNT: usize = 4 * ServoMode::COUNT * ServoMode::COUNT;

    /// A mode of the car with the cylinders following their commands.
    pub const fn car(contact: bool, seated: bool) -> Mode {
        Mode {
            contact,
            seated,
            actuator: ServoMode::FOLLOW,
            pan: ServoMode::FOLLOW,
        }
    }

    /// Position in `0..COUNT`, for per-mode tables; the modes of [`Mode::ALL`] come first.
    pub fn index(self) -> usize {
        let car = usize::from(!self.contact) * 2 + usize::from(!self.seated);
        let servos = self.actuator.index() + ServoMode::COUNT * self.pan.index();
        car + 4 * servos
    }
}

/// Static spring load `ks*s0 = ms*g` (0 without a spring, which then carries nothing).
pub fn static_spring_force(p: &Params) -> f64 {
    if p.vehicle.ks > 0.0 {
        p.vehicle.ms * p.g
    } else {
        0.0
    }
}

/// Static tire load `kt*gap0 = (ms + mu)*g`.
pub fn static_tire_force(p: &Params) -> f64 {
    (p.vehicle.ms + p.vehicle.mu) * p.g
}

/// `y' = M y` in `mode`: the equations of motion plus the inputs' polynomial dynamics.
pub fn system_matrix(p: &Params, mode: Mode) -> AugMatrix {
    let Vehicle {
        ms,
        mu,
        ks,
        bs,
        kt,
        bt,
    } = p.vehicle;
    let sk = if mode.seated { ks } else { 0.0 };
    let ck = if mode.contact { kt } else { 0.0 };
    let cb = if mode.contact { bt } else { 0.0 };
    let mut m = AugMatrix::zeros();
    // The actuator's force on the body (F, or the cylinder's), the surface under the tire (the
    // road, or the pan) and its velocity. With ideal cylinders these are the unit rows of F, zr
    // and zr', and every entry below is the one the plant had before the rig existed.
    let force = force_row(p);
    let surface = surface_row(p);
    let surface_velocity = surface_velocity_row(p, &mode);
    m[(Aug::ZS, Aug::VS)] = 1.0;
    m[(Aug::ZU, Aug::VU)] = 1.0;
    // ms*zs'' = Fs + Fd + F - ms*g
    m[(Aug::VS, Aug::ZS)] = -sk / ms;
    m[(Aug::VS, Aug::ZU)] = sk / ms;
    m[(Aug::VS, Aug::VS)] = -bs / ms;
    m[(Aug::VS, Aug::VU)] = bs / ms;
    m[(Aug::VS, Aug::ONE)] = body_static_acceleration(p, mode);
    add_row(&mut m, Aug::VS, &force, 1.0 / ms);
    // mu*zu'' = -Fs - Fd - F + Ft - mu*g
    m[(Aug::VU, Aug::ZS)] = sk / mu;
    m[(Aug::VU, Aug::ZU)] = -(sk + ck) / mu;
    m[(Aug::VU, Aug::VS)] = bs / mu;
    m[(Aug::VU, Aug::VU)] = -(bs + cb) / mu;
    m[(Aug::VU, Aug::ONE)] = wheel_static_acceleration(p, mode);
    add_row(&mut m, Aug::VU, &surface, ck / mu);
    add_row(&mut m, Aug::VU, &surface_velocity, cb / mu);
    add_row(&mut m, Aug::VU, &force, -1.0 / mu);
    // Inputs: polynomials in local time.
    m[(Aug::ZR, Aug::ZR1)] = 1.0;
    m[(Aug::ZR1, Aug::ZR2)] = 1.0;
    m[(Aug::F, Aug::F1)] = 1.0;
    m[(Aug::F1, Aug::F2)] = 1.0;
    // The cylinders: their servo laws in this mode (zero rows when ideal).
    for cyl in Cylinder::ALL {
        if let Some(s) = cyl.servo(p) {
            m.set_row(cyl.state(), &rate_row(&s, cyl, cyl.mode_of(&mode)));
        }
    }
    m
}

/// `m[row, :] += c * r`, over the non-zero entries of `r` only (so an ideal cylinder's unit row
/// writes exactly `c` where the plant wrote it before, and nothing elsewhere).
fn add_row(m: &mut AugMatrix, row: usize, r: &AugRow, c: f64) {
    for (j, &v) in r.iter().enumerate() {
        if v != 0.0 {
            m[(row, j)] += c * v;
        }
    }
}

/// Body acceleration at the equilibrium position in `mode`: the static spring load (if the
/// spring pushes) against gravity. Written so it is exactly 0 in the equilibrium mode.
fn body_static_acceleration(p: &Params, mode: Mode) -> f64 {
    if mode.seated && p.vehicle.ks > 0.0 {
        0.0
    } else {
        -p.g
    }
}

/// Wheel acceleration at the equilibrium position in `mode`: tire load (if in contact), minus the
/// spring load (if seated), minus its weight. The loads are counted in masses so the
/// equilibrium mode gives exactly 0.
fn wheel_static_acceleration(p: &Params, mode: Mode) -> f64 {
    let spring = mode.seated && p.vehicle.ks > 0.0;
    let ms_count = f64::from(i8::from(mode.contact) - i8::from(spring));
    let mu_count = f64::from(i8::from(mode.contact) - 1);
    p.g * (ms_count * p.vehicle.ms + mu_count * p.vehicle.mu) / p.vehicle.mu
}

/// An upper bound of the spectral radius of the mode's 4x4 mechanical system.
///
/// For `M q'' + C q' + K q = 0` with symmetric non-negative `C`, `K`, every eigenvalue solves
/// `l^2 + c l + k = 0` with `c`, `k` Rayleigh quotients of the mass-normalised `C`, `K`, hence
/// `|l| <= max(c) + sqrt(max(k))`. Closed form, cannot fail, and tight for this plant (79 vs
/// the true 59 rad/s with the defaults); it sizes the event-search sub-intervals. The servos
/// add their own rates `1/tau` ([`servo_rate_bound`]).
pub fn spectral_bound(p: &Params, mode: Mode) -> f64 {
    let Vehicle {
        ms,
        mu,
        ks,
        bs,
        kt,
        bt,
    } = p.vehicle;
    let sk = if mode.seated { ks } else { 0.0 };
    let ck = if mode.contact { kt } else { 0.0 };
    let cb = if mode.contact { bt } else { 0.0 };
    let cross = (ms * mu).sqrt();
    let k_max = sym2_max_eig(sk / ms, -sk / cross, (sk + ck) / mu);
    let c_max = sym2_max_eig(bs / ms, -bs / cross, (bs + cb) / mu);
    c_max.max(0.0) + k_max.max(0.0).sqrt()
}

/// Largest eigenvalue of the symmetric matrix `[[a, b], [b, d]]`.
fn sym2_max_eig(a: f64, b: f64, d: f64) -> f64 {
    0.5 * (a + d) + (0.25 * (a - d) * (a - d) + b * b).sqrt()
}

/// The fastest rate of the hydraulic servos, 1/s (0 when both cylinders are ideal): their
/// lags' eigenvalues are `-1/tau`, and the tire damper couples the pan's into the wheel.
pub fn servo_rate_bound(p: &Params) -> f64 {
    Cylinder::ALL
        .iter()
        .filter_map(|cyl| cyl.servo(p))
        .map(|s| 1.0 / s.tau)
        .fold(0.0, f64::max)
}
