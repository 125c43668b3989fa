//! Kalman consistency on the filter's own linear model: the truth is simulated from the exact
//! discretisation (x+ = Ad x + w, cov w = Qd; y = C x + v, cov v = R) with independent Gaussian
//! draws, and the estimation errors must be what the filter claims: the normalized estimation
//! error squared (NEES) of the state, averaged over Monte Carlo runs, inside its chi-square
//! bounds, and the same for the smoothed road.

#![allow(clippy::unwrap_used)]

mod support;

use fmu_estimator::model::{Estimator, EstimatorParams, Matrix, N};
use support::model_truth::ModelTruth;

const H: f64 = 1e-3;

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
    let mut truth = ModelTruth::new(&params, H, seed);
    let mut truth_road = Vec::with_capacity(steps);
    let mut out = Run {
        nees: Vec::new(),
        smoothed: Vec::new(),
        nis: Vec::new(),
    };
    for n in 0..steps {
        estimator.set_measurement(truth.measure()).unwrap();
        let x = truth.x;
        truth_road.push(x[4]);
        let estimate = estimator.estimate().unwrap();
        if n % check_every == 0 && n > 0 {
            // P from the filter: the corrected covariance, rebuilt from sigma and the prior.
            let e = x - estimate.x;
            let p = posterior_covariance(&estimator);
            out.nees.push(e.dot(&(p.try_inverse().unwrap() * e)));
            let k = (estimate.smoothed_time / H).round() as usize;
            let es = estimate.smoothed - truth_road[k];
            // The first smoothed samples are of t0, where the road is known exactly.
            if estimate.smoothed_sigma > 0.0 {
                out.smoothed.push(es * es / estimate.smoothed_sigma.powi(2));
            }
            out.nis.push(estimate.nis);
        }
        estimator.step(H).unwrap();
        truth.advance();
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
    let runs = 30;
    let steps = 3000;
    let every = 200;
    // Every state random (the accelerometer biases too), so P is invertible.
    let mut params = EstimatorParams::default();
    params.noise.sigma_bias_acc = 0.05;
    // A lag the 3 s runs hold (the default's 8 s would leave no smoothed sample to check).
    params.smoother_lag = 1.0;
    let all: Vec<Run> = (0..runs)
        .map(|s| run(params, 1000 + s, steps, every))
        .collect();
    let points = all[0].nees.len();
    let dof = (N * runs as usize) as f64;
    let (low, high) = (
        chi2_quantile(dof, -2.576) / runs as f64,
        chi2_quantile(dof, 2.576) / runs as f64,
    );
    let mut outside = 0;
    for i in 0..points {
        let mean: f64 = all.iter().map(|r| r.nees[i]).sum::<f64>() / runs as f64;
        let nis: f64 = all.iter().map(|r| r.nis[i]).sum::<f64>() / runs as f64;
        println!("point {i}: NEES {mean:.2} (99 % bounds {low:.2}..{high:.2}), NIS {nis:.2}");
        if mean < low || mean > high {
            outside += 1;
        }
    }
    // 99 % bounds at each of the points: one outside by chance is allowed.
    assert!(outside <= 1, "{outside} of {points} points outside");
    // The smoothed road: its normalized error squared, chi-square with 1 degree of freedom
    // per sample, averaged over every run and point (dof = the count).
    let smoothed: Vec<f64> = all
        .iter()
        .flat_map(|r| r.smoothed.iter().copied())
        .collect();
    let count = smoothed.len() as f64;
    let mean = smoothed.iter().sum::<f64>() / count;
    let (low, high) = (
        chi2_quantile(count, -2.576) / count,
        chi2_quantile(count, 2.576) / count,
    );
    println!(
        "smoothed road: mean normalized error squared {mean:.3} over {count} samples (99 % bounds {low:.3}..{high:.3})"
    );
    assert!(mean > low && mean < high, "{mean}");
}
