//! The estimator: plain safe Rust, no FFI.
//!
//! The quarter car of `physics.md`, linear (tire always in contact, spring always seated), its
//! states measured from the static equilibrium, with the road as two more states:
//!
//! ```text
//! x = [zs, zs', zu, zu', zr, zr', fb, fw, bs, bu, bd]
//! ms*zs'' =  ks*(zu - zs) + bs*(zu' - zs') + F                                  + fb
//! mu*zu'' = -ks*(zu - zs) - bs*(zu' - zs') - F + kt*(zr - zu) + bt*(zr' - zu') + fw
//! zr''    = -(a + b)*zr' - a*b*zr + c*w                        (the road, see [`shaping`])
//! fb'     = -fb/tau + sqrt(2/tau)*sigma_force*wb,  fw' likewise with ww
//! bs' = bu' = bd' = 0                                          (the sensors' biases)
//! y = [zs'' + bs, zu'' + bu, zs - zu + bd] + v                 (what the car measures)
//! ```
//!
//! `fb`, `fw` are the forces on body and wheel the linear model with these parameters does not
//! explain (a car off its nominal values, friction, lift-off): first-order Gauss-Markov
//! processes of standard deviation `sigma_force` and correlation time `tau_force`, estimated
//! as states. They are states, not white noise on the velocities, because an accelerometer
//! measures every force: white force noise would reach the measured accelerations directly,
//! and a filter that ignored that would believe the body's velocity random-walks unseen and
//! stop integrating its accelerometers. `w`, `wb`, `ww` are unit white noise, `v` the
//! sensors' white noise (standard deviations `sigma_*`). The actuator force `F` is a known
//! input (0 for a passive car). The sensors' biases are constants the filter estimates,
//! starting from a standard deviation of `sigma_bias_acc` (each accelerometer) and
//! `sigma_bias_deflection` (the ride-height sensor): a bias left unmodelled reads as a road.
//!
//! - [`params`]: the vehicle, the road model, the noise levels and the smoother lag;
//! - [`shaping`]: the ISO 8608 shaping filter and the PSD it gives;
//! - [`linear`]: the continuous matrices;
//! - [`discrete`]: their exact discretisation over a step (matrix exponentials, Van Loan);
//! - [`smoother`]: the fixed-lag smoother of the road;
//! - [`estimator`]: the filter and smoother together, one measurement per communication point.

pub mod discrete;
pub mod estimator;
pub mod linear;
pub mod params;
pub mod shaping;
pub mod smoother;

pub use estimator::{Estimate, Estimator, Measurement};
pub use params::{EstimatorParams, Noise, ParamError, RoadClass, RoadModel};

/// Number of states.
pub const N: usize = 11;
/// Number of measurements.
pub const M: usize = 3;

/// Index of each state in `x`.
pub mod state {
    pub const ZS: usize = 0;
    pub const ZS_DOT: usize = 1;
    pub const ZU: usize = 2;
    pub const ZU_DOT: usize = 3;
    pub const ZR: usize = 4;
    pub const ZR_DOT: usize = 5;
    pub const FB: usize = 6;
    pub const FW: usize = 7;
    pub const BIAS_ZS_DDOT: usize = 8;
    pub const BIAS_ZU_DDOT: usize = 9;
    pub const BIAS_DEFLECTION: usize = 10;
}

pub type Vector = nalgebra::SVector<f64, N>;
pub type Matrix = nalgebra::SMatrix<f64, N, N>;
pub type MeasVector = nalgebra::SVector<f64, M>;
pub type MeasMatrix = nalgebra::SMatrix<f64, M, N>;
pub type MeasSquare = nalgebra::SMatrix<f64, M, M>;
