//! The preview law: the LQR state feedback of the `lqr` law plus the optimal feedforward of the
//! road heights ahead, `zr_ahead_0 .. zr_ahead_{N-1}` (N = [`PREVIEW_SAMPLES`], spacing
//! `preview_dt` s), scaled by `preview_confidence` in 0..1 (clamped). Confidence 0 gives the
//! `lqr` law's force bit for bit, so a map that is absent or misaligned degrades to plain LQR.
//!
//! # Design (continuous-time optimal preview)
//!
//! The state feedback is the `lqr` law's: the design model, cost and gains of [`crate::lqr`]
//! (`x = [zs-zu, zs', zu-zr, zu']`, `x' = A x + B u + E w`, `w = zr'`,
//! `E = [0, 0, -1, bt/mu]'`, cost `x'Qx + 2x'Nu + R u^2`, `R = r + q_acc/ms^2`), with the
//! stabilising CARE solution `P` and `K = R^-1 (B'P + N')`. The road enters through its
//! velocity `w`, which the LQR treats as an unknown disturbance; here it is known ahead.
//!
//! With `w` known, the cost-to-go is `V(x, t) = x'Px + 2 g(t)'x + c(t)`. Minimising the HJB
//! equation over `u`, `2N'x + 2Ru + 2B'(Px + g) = 0`, gives
//! `u = -K x - R^-1 B' g`, and the terms linear in `x` give the costate equation
//! `g' = -Ac' g - P E w` with `Ac = A - B K`. The road is known up to `T = (N-1)*preview_dt`
//! ahead and assumed flat (`w = 0`) beyond, so `g(T) = 0` and
//! `g(t) = integral over [0, T] of exp(Ac' s) P E w(t + s) ds`.
//!
//! The road between two samples is taken as a straight line, so over interval `j`
//! (`[j*dt, (j+1)*dt]`) `w_j = (r_{j+1} - r_j)/dt` is constant, and
//! `g = sum_j exp(Ac' j dt) Psi P E w_j` with `Psi = integral over [0, dt] of exp(Ac' s) ds`;
//! `exp(Ac' dt)` and `Psi` come exactly from one matrix exponential of
//! `[[Ac', I], [0, 0]]*dt` (Van Loan). The force of interval `j` is `h_j (r_{j+1} - r_j)`,
//! `h_j = -R^-1 B' exp(Ac' j dt) Psi P E / dt`; collected per sample, the preview gain on `r_i`
//! is `kp_i = h_{i-1} - h_i` (with `h_{-1} = h_{N-1} = 0`). The gains sum to zero: a road that
//! is level ahead, whatever its height, gives no feedforward. In the full-state convention
//!
//! ```text
//! F = k1*(zs-zu) + k2*zs' + k3*(zu-zr) + k4*zu' + c * sum_j kp_j * zr_ahead_j,  c in [0, 1]
//! ```
//!
//! The design is continuous-time so that its state feedback is exactly the `lqr` law's; the
//! road samples only parametrise the known road. (The discrete-time alternative, the road as a
//! shift register of extra states and a discrete Riccati equation, would change the state gains
//! to the discrete LQR's, and confidence 0 would no longer be the `lqr` law.) `tests/laws_preview.rs` checks the gains
//! against a backward Runge-Kutta integration of the costate equation (no matrix exponential,
//! no regrouping), and that preview lowers the LQR cost on a bump, more with a longer horizon.

use fmi_export::Variable;
use fmi_export::variables::{Kind, Real};
use nalgebra::{RowVector4, SMatrix, Vector4};
use serde::{Deserialize, Serialize};

use super::full_state;
use super::unit::{ControlLaw, Parameters, Sample, Tunes, tuned};
use crate::error::{ConfigError, all_finite, require};
use crate::lqr::{DesignModel, LqrDesign, LqrError, LqrWeights, Vehicle, design_lqr};
pub use crate::measurements::PREVIEW_SAMPLES;

/// The preview law's own parameter; the design vehicle and weights are the `lqr` law's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Preview {
    /// Spacing of the road samples ahead, s (> 0).
    pub preview_dt: f64,
}

impl Preview {
    pub const DEFAULT: Preview = Preview { preview_dt: 0.01 };
}

impl Default for Preview {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A preview design: the LQR design and the preview gains.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewDesign {
    /// The state feedback, the `lqr` law's design.
    pub lqr: LqrDesign,
    /// Spacing of the road samples, s.
    pub preview_dt: f64,
    /// `kp_j`, N/m: the force per metre of road height `j*preview_dt` s ahead.
    pub gains: Vec<f64>,
}

/// Why no preview design could be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PreviewError {
    /// The road samples' spacing or count is unusable.
    #[error("preview parameter `{name}` = {value} must be {requirement}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// The LQR design (the state feedback) failed.
    #[error(transparent)]
    Lqr(#[from] LqrError),
}

/// Designs the preview law for `horizon` road samples spaced `preview_dt` s (see the module
/// docs): the LQR design of the vehicle and weights, then the preview gains.
pub fn design_preview(
    vehicle: &Vehicle,
    weights: &LqrWeights,
    horizon: usize,
    preview_dt: f64,
) -> Result<PreviewDesign, PreviewError> {
    if !(preview_dt.is_finite() && preview_dt > 0.0) {
        return Err(PreviewError::OutOfRange {
            name: "preview_dt",
            value: preview_dt,
            requirement: "finite and > 0 s",
        });
    }
    if horizon == 0 {
        return Err(PreviewError::OutOfRange {
            name: "horizon",
            value: 0.0,
            requirement: ">= 1 sample",
        });
    }
    let lqr = design_lqr(vehicle, weights)?;
    let h = interval_gains(vehicle, weights, &lqr, horizon - 1, preview_dt);
    let gains = (0..horizon)
        .map(|i| {
            let before = if i == 0 { 0.0 } else { h[i - 1] };
            let after = h.get(i).copied().unwrap_or(0.0);
            before - after
        })
        .collect();
    Ok(PreviewDesign {
        lqr,
        preview_dt,
        gains,
    })
}

/// `h_j`, N/m: the force per metre of road rise over interval `j`, for `intervals` intervals.
fn interval_gains(
    vehicle: &Vehicle,
    weights: &LqrWeights,
    lqr: &LqrDesign,
    intervals: usize,
    dt: f64,
) -> Vec<f64> {
    let model = DesignModel::new(vehicle);
    let k_row = -RowVector4::from_row_slice(&lqr.k);
    let ac_t = (model.a - model.b * k_row).transpose();
    let r = weights.r + weights.q_acc * model.d[0] * model.d[0];
    let e = Vector4::new(0.0, 0.0, -1.0, vehicle.bt / vehicle.mu);
    let mut van_loan = SMatrix::<f64, 8, 8>::zeros();
    van_loan.fixed_view_mut::<4, 4>(0, 0).copy_from(&(ac_t * dt));
    van_loan
        .fixed_view_mut::<4, 4>(0, 4)
        .copy_from(&(nalgebra::Matrix4::identity() * dt));
    let exp = van_loan.exp();
    let step = exp.fixed_view::<4, 4>(0, 0).into_owned();
    let psi = exp.fixed_view::<4, 4>(0, 4).into_owned();
    let mut v = psi * lqr.riccati_solution * e / dt;
    let mut h = Vec::with_capacity(intervals);
    for _ in 0..intervals {
        h.push(-model.b.dot(&v) / r);
        v = step * v;
    }
    h
}

/// The preview law's force: the LQR force plus the confidence times the feedforward.
pub fn force(
    k: [f64; 4],
    gains: &[f64; PREVIEW_SAMPLES],
    sample: &crate::measurements::PreviewInputs,
    m: &crate::measurements::Measurements,
) -> f64 {
    let feedback = full_state::force(k, m);
    let confidence = sample.confidence.clamp(0.0, 1.0);
    if confidence == 0.0 {
        // Exactly the lqr law's force (adding +0.0 would turn a -0.0 into +0.0).
        return feedback;
    }
    let feedforward: f64 = gains
        .iter()
        .zip(&sample.zr_ahead.0)
        .map(|(kp, zr)| kp * zr)
        .sum();
    feedback + confidence * feedforward
}

impl<P> ControlLaw<P> for Preview {
    const NAME: &'static str = "preview";
    const DESCRIPTION: &'static str =
        "LQR plus the optimal feedforward of the road ahead (zr_ahead_*), scaled by preview_confidence";

    fn check(&self) -> Result<(), ConfigError> {
        all_finite(&[("preview_dt", self.preview_dt)])?;
        require("preview_dt", self.preview_dt, self.preview_dt > 0.0, "> 0")
    }

    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        match (sample.lqr_gains, sample.preview_gains) {
            (Some(k), Some(gains)) => force(k, gains, sample.preview, sample.measurements),
            _ => 0.0,
        }
    }
}

impl<M: Tunes<Self> + 'static> Parameters<M> for Preview {
    const VARIABLES: &'static [Variable<M>] = &[Variable::parameter(
        "preview_dt",
        "Preview law: spacing of the road samples zr_ahead_* (50 of them)",
        Kind::Real(
            Real::unit("s").start(Preview::DEFAULT.preview_dt).min(0.0),
            tuned!(preview_dt),
        ),
    )];
}
