//! The fixed-lag smoother against an independent computation and on the filter's own model.
//!
//! The truth is simulated from the filter's exact discretisation (as in `consistency.rs`), so
//! the model holds exactly: the Rauch-Tung-Striebel smoother over the same measurements,
//! computed here from the filter's priors and posteriors by its own (different) recursion,
//! must give what the smoother releases; and with a lag of seconds the smoothed road in the
//! 0.5-20 Hz band must be far closer to the truth than the filter's, whose estimate shrinks
//! the road towards the prior because the car's height above the road's long waves is
//! unobservable from the past alone.

#![allow(clippy::unwrap_used)]

mod support;

use engine::sensors::standard_normal;
use fmu_estimator::model::{
    Estimator, EstimatorParams, Matrix, Measurement, Vector, discrete::Discrete, state::ZR,
};
use nalgebra::SymmetricEigen;
use support::band::{band_pass, rms};

const H: f64 = 1e-3;

fn sqrt_psd(m: &Matrix) -> Matrix {
    let e = SymmetricEigen::new(*m);
    let d = e.eigenvalues.map(|v| v.max(0.0).sqrt());
    e.eigenvectors * Matrix::from_diagonal(&d) * e.eigenvectors.transpose()
}

/// The corrected covariance of the present point.
fn posterior(estimator: &Estimator) -> (Vector, Matrix) {
    let (x, p) = estimator.prior();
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
    let y = estimator.measurement();
    let nu = nalgebra::Vector3::new(y.zs_ddot, y.zu_ddot, y.susp_deflection) - c * x;
    (
        x + k * nu,
        i_kc * p * i_kc.transpose() + k * r * k.transpose(),
    )
}

/// One run on the model: the truth's road, the filter's road, what the smoother reported
/// (index of the point it is for, height, sigma), and the filter's priors and posteriors.
struct Run {
    road: Vec<f64>,
    filtered: Vec<f64>,
    smoothed: Vec<(usize, f64, f64)>,
    priors: Vec<(Vector, Matrix)>,
    posteriors: Vec<(Vector, Matrix)>,
    ad: Matrix,
}

fn run(params: EstimatorParams, seed: u64, steps: usize, keep_covariances: bool) -> Run {
    let mut estimator = Estimator::new(params, 0.0).unwrap();
    let d: Discrete = estimator.discrete(H).clone();
    let q_sqrt = sqrt_psd(&d.qd);
    let c = estimator.model().c;
    let sigmas = [
        params.noise.sigma_zs_ddot,
        params.noise.sigma_zu_ddot,
        params.noise.sigma_susp_deflection,
    ];
    let mut k = 0u64;
    let mut draw = move || {
        k += 1;
        standard_normal(seed, 0, k)
    };
    let mut x = sqrt_psd(&Estimator::initial_covariance(&params)) * Vector::from_fn(|_, _| draw());
    let mut out = Run {
        road: Vec::new(),
        filtered: Vec::new(),
        smoothed: Vec::new(),
        priors: Vec::new(),
        posteriors: Vec::new(),
        ad: d.ad,
    };
    for _ in 0..steps {
        let y = c * x;
        estimator
            .set_measurement(Measurement {
                zs_ddot: y[0] + sigmas[0] * draw(),
                zu_ddot: y[1] + sigmas[1] * draw(),
                susp_deflection: y[2] + sigmas[2] * draw(),
                force: 0.0,
            })
            .unwrap();
        let e = estimator.estimate().unwrap();
        out.road.push(x[ZR]);
        out.filtered.push(e.x[ZR]);
        let index = (e.smoothed_time / H).round() as usize;
        out.smoothed.push((index, e.smoothed, e.smoothed_sigma));
        if keep_covariances {
            let (px, pp) = estimator.prior();
            out.priors.push((*px, *pp));
            out.posteriors.push(posterior(&estimator));
        }
        estimator.step(H).unwrap();
        x = d.ad * x + q_sqrt * Vector::from_fn(|_, _| draw());
    }
    out
}

/// RTS over points 0..=last: x_k|n = x_k|k + G_k (x_k+1|n - x_k+1|k), G_k = P_k|k Adᵀ P_k+1|k⁻¹,
/// P_k|n = P_k|k + G_k (P_k+1|n - P_k+1|k) G_kᵀ.
fn rts(run: &Run, last: usize) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); last + 1];
    let (mut xs, mut ps) = run.posteriors[last];
    out[last] = (xs[ZR], ps[(ZR, ZR)]);
    for k in (0..last).rev() {
        let (xc, pc) = &run.posteriors[k];
        let (xp, pp) = &run.priors[k + 1];
        let g = pc * run.ad.transpose() * pp.clone().pseudo_inverse(1e-30).unwrap();
        xs = xc + g * (xs - xp);
        ps = pc + g * (ps - pp) * g.transpose();
        out[k] = (xs[ZR], ps[(ZR, ZR)]);
    }
    out
}

#[test]
fn released_samples_are_the_rts_smoothing_up_to_their_block() {
    // A lag of 50 steps: blocks of 10, each smoothed with the 50 samples held when the 50th
    // arrives. Every state random so the priors are invertible.
    let mut params = EstimatorParams::default();
    params.noise.sigma_bias_acc = 0.05;
    params.smoother_lag = 50.0 * H;
    let r = run(params, 42, 400, true);
    let mut worst: f64 = 0.0;
    // The block released at step b*10 + 49 holds points b*10 .. b*10 + 49.
    for (n, &(index, zr, sigma)) in r.smoothed.iter().enumerate().skip(50) {
        assert_eq!(index, n - 50, "the reported sample is the lag old");
        let block_end = (index / 10) * 10 + 49;
        let expected = rts(&r, block_end)[index];
        let scale = expected.1.sqrt().max(1e-9);
        worst = worst.max((zr - expected.0).abs() / scale);
        assert!(
            (zr - expected.0).abs() < 1e-6 * scale,
            "point {index}: {zr} vs {}",
            expected.0
        );
        assert!(
            (sigma - expected.1.sqrt()).abs() < 1e-6 * scale,
            "sigma at {index}"
        );
    }
    println!("largest difference from RTS: {worst:.2e} of its sigma");
}

#[test]
fn on_its_own_model_a_lag_of_seconds_removes_the_filters_shrinkage() {
    let steps = 40_000;
    let mut params = EstimatorParams::default();
    params.smoother_lag = 8.0;
    let r = run(params, 7, steps, false);
    let lag = (params.smoother_lag / H).round() as usize;
    let (first, last) = (2000, steps - lag);
    let smoothed: Vec<f64> = (first..last)
        .map(|n| r.smoothed[n + lag].1 - r.road[n])
        .collect();
    let filtered: Vec<f64> = (first..last).map(|n| r.filtered[n] - r.road[n]).collect();
    let road = rms(&band_pass(&r.road[first..last], H));
    let (f, s) = (
        rms(&band_pass(&filtered, H)) / road,
        rms(&band_pass(&smoothed, H)) / road,
    );
    println!("0.5-20 Hz error / road: filtered {f:.3}, smoothed over 8 s {s:.3}");
    assert!(
        f > 0.15,
        "the filter's shrinkage ({f}) is what this test is about"
    );
    assert!(s < 0.25 * f, "smoothed {s} against filtered {f}");
}
