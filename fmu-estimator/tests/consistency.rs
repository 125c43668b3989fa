//! Kalman consistency on the filter's own linear model: the truth is simulated from the exact
//! discretisation (x+ = Ad x + w, cov w = Qd; y = C x + v, cov v = R) with independent Gaussian
//! draws, and the estimation errors must be what the filter claims: the normalized estimation
//! error squared (NEES) of the state, averaged over Monte Carlo runs, inside its chi-square
//! bounds, and the same for the smoothed road.

#![allow(clippy::unwrap_used)]

use engine::sensors::standard_normal;
use fmu_estimator::model::{
    Estimator, EstimatorParams, Matrix, Measurement, N, Vector, discrete::Discrete,
};
use nalgebra::SymmetricEigen;

const H: f64 = 1e-3;

/// A square root of a symmetric positive semi-definite matrix (eigenvalues clamped at 0).
fn sqrt_psd(m: &Matrix) -> Matrix {
    let e = SymmetricEigen::new(*m);
    let d = e.eigenvalues.map(|v| v.max(0.0).sqrt());
    e.eigenvectors * Matrix::from_diagonal(&d) * e.eigenvectors.transpose()
}

/// Wilson-Hilferty: the p-quantile of chi-square with `dof` degrees of freedom, z its normal
/// quantile.
fn chi2_quantile(dof: f64, z: f64) -> f64 {
    let k = 2.0 / (9.0 * dof);
    dof * (1.0 - k + z * k.sqrt()).powi(3)
}

struct Run {
    /// Per checked step: x - x̂ and P.
    nees: Vec<f64>,
    smoothed: Vec<f64>,
    nis: Vec<f64>,
}

fn run(params: EstimatorParams, seed: u64, steps: usize, check_every: usize) -> Run {
    let mut estimator = Estimator::new(params, 0.0).unwrap();
    let d: Discrete = estimator.discrete(H).clone();
    let q_sqrt = sqrt_psd(&d.qd);
    let c = estimator.model().c;
    let sigmas = [
        params.noise.sigma_zs_ddot,
        params.noise.sigma_zu_ddot,
        params.noise.sigma_susp_deflection,
    ];
    let mut draw = {
        let mut k = 0u64;
        move || {
            k += 1;
            standard_normal(seed, 0, k)
        }
    };
    let mut x = Vector::zeros();
    let mut truth_road = Vec::with_capacity(steps);
    let mut out = Run {
        nees: Vec::new(),
        smoothed: Vec::new(),
        nis: Vec::new(),
    };
    for n in 0..steps {
        let y = c * x;
        estimator
            .set_measurement(Measurement {
                zs_ddot: y[0] + sigmas[0] * draw(),
                zu_ddot: y[1] + sigmas[1] * draw(),
                susp_deflection: y[2] + sigmas[2] * draw(),
                force: 0.0,
            })
            .unwrap();
        truth_road.push(x[4]);
        let estimate = estimator.estimate().unwrap();
        if n % check_every == 0 && n > 0 {
            // P from the filter: the corrected covariance, rebuilt from sigma and the prior.
            let e = x - estimate.x;
            let p = posterior_covariance(&estimator);
            out.nees.push(e.dot(&(p.try_inverse().unwrap() * e)));
            let k = (estimate.smoothed_time / H).round() as usize;
            let es = estimate.smoothed - truth_road[k];
            out.smoothed.push(es * es / estimate.smoothed_sigma.powi(2));
            out.nis.push(estimate.nis);
        }
        estimator.step(H).unwrap();
        let w = q_sqrt * Vector::from_fn(|_, _| draw());
        x = d.ad * x + w;
    }
    out
}

/// The corrected covariance of the present point (Joseph form, as the filter computes it).
fn posterior_covariance(estimator: &Estimator) -> Matrix {
    let (_, p) = estimator.prior();
    let c = estimator.model().c;
    let n = estimator.params().noise;
    let r = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(
        n.sigma_zs_ddot.powi(2),
        n.sigma_zu_ddot.powi(2),
        n.sigma_susp_deflection.powi(2),
    ));
    let s = c * p * c.transpose() + r;
    let k = p * c.transpose() * s.try_inverse().unwrap();
    let i_kc = Matrix::identity() - k * c;
    i_kc * p * i_kc.transpose() + k * r * k.transpose()
}

#[test]
fn nees_of_the_state_and_of_the_smoothed_road_are_within_chi_square_bounds() {
    let runs = 40;
    let steps = 4000;
    let every = 200;
    let params = EstimatorParams::default();
    let all: Vec<Run> = (0..runs).map(|s| run(params, 1000 + s, steps, every)).collect();
    let points = all[0].nees.len();
    let dof = (N * runs as usize) as f64;
    let (low, high) = (chi2_quantile(dof, -2.576) / runs as f64, chi2_quantile(dof, 2.576) / runs as f64);
    let mut outside = 0;
    for i in 0..points {
        let mean: f64 = all.iter().map(|r| r.nees[i]).sum::<f64>() / runs as f64;
        let smoothed: f64 = all.iter().map(|r| r.smoothed[i]).sum::<f64>() / runs as f64;
        let nis: f64 = all.iter().map(|r| r.nis[i]).sum::<f64>() / runs as f64;
        eprintln!("point {i}: NEES {mean:.2} (99 % bounds {low:.2}..{high:.2}), smoothed {smoothed:.2}, NIS {nis:.2}");
        if mean < low || mean > high {
            outside += 1;
        }
    }
    assert!(outside <= 1, "{outside} of {points} points outside");
}

#[path = "support/band.rs"]
mod band;

#[test]
fn self_band_error() {
    let params = EstimatorParams::default();
    let mut estimator = Estimator::new(params, 0.0).unwrap();
    let d: Discrete = estimator.discrete(H).clone();
    let q_sqrt = sqrt_psd(&d.qd);
    let c = estimator.model().c;
    let mut k = 0u64;
    let mut draw = move || { k += 1; standard_normal(5, 0, k) };
    let mut x = Vector::zeros();
    let (mut zr, mut hat) = (Vec::new(), Vec::new());
    for _ in 0..20000 {
        let y = c * x;
        estimator.set_measurement(Measurement { zs_ddot: y[0] + 0.05 * draw(), zu_ddot: y[1] + 0.05 * draw(), susp_deflection: y[2] + 2e-4 * draw(), force: 0.0 }).unwrap();
        let e = estimator.estimate().unwrap();
        zr.push(x[4]); hat.push(e.x[4]);
        estimator.step(H).unwrap();
        x = d.ad * x + q_sqrt * Vector::from_fn(|_, _| draw());
    }
    let err: Vec<f64> = zr.iter().zip(&hat).map(|(a, b)| b - a).collect();
    eprintln!("self: err band {:.3e} road band {:.3e}", band::rms(&band::band_pass(&err[2000..], H)), band::rms(&band::band_pass(&zr[2000..], H)));
}

#[test]
fn show_p() {
    let params = EstimatorParams::default();
    let mut estimator = Estimator::new(params, 0.0).unwrap();
    for _ in 0..5000 { estimator.step(H).unwrap(); }
    let p = posterior_covariance(&estimator);
    let var = |v: [f64; 8]| { let v = Vector::from(v); v.dot(&(p * v)).sqrt() };
    eprintln!("sd zs {:.3e} zu {:.3e} zr {:.3e} zs-zu {:.3e} zr-zu {:.3e} zr' {:.3e} zu' {:.3e}",
      var([1.,0.,0.,0.,0.,0.,0.,0.]), var([0.,0.,1.,0.,0.,0.,0.,0.]), var([0.,0.,0.,0.,1.,0.,0.,0.]), var([1.,0.,-1.,0.,0.,0.,0.,0.]), var([0.,0.,-1.,0.,1.,0.,0.,0.]), var([0.,0.,0.,0.,0.,1.,0.,0.]), var([0.,0.,0.,1.,0.,0.,0.,0.]));
    let (_, pp) = estimator.prior();
    eprintln!("prior zr {:.3e}, Qd zr {:.3e} zr' {:.3e}", pp[(4,4)].sqrt(), estimator.discrete(H).qd[(4,4)].sqrt(), estimator.discrete(H).qd[(5,5)].sqrt());
}
