//! The fixed-lag smoother against an independent computation and on the filter's own model.
//!
//! The truth is simulated from the filter's exact discretisation (as in `consistency.rs`), so
//! the model holds exactly: the fixed-point smoother over the same measurements (the filter
//! run again with the sample appended to its state, no backward recursion) must give what the
//! smoother releases; and with a lag of seconds the smoothed road in the
//! 0.5-20 Hz band must be far closer to the truth than the filter's, whose estimate shrinks
//! the road towards the prior because the car's height above the road's long waves is
//! unobservable from the past alone.

#![allow(clippy::unwrap_used)]

mod support;

use fmu_estimator::model::N;
use fmu_estimator::model::{Estimator, EstimatorParams, discrete::Discrete, state::ZR};
use nalgebra::{DMatrix, DVector};
use support::band::{band_pass, rms};
use support::model_truth::ModelTruth;

const H: f64 = 1e-3;

/// One run on the model: the truth's road, the filter's road, what the smoother reported
/// (index of the point it is for, height, sigma), and the filter's priors and posteriors.
struct Run {
    road: Vec<f64>,
    filtered: Vec<f64>,
    smoothed: Vec<(usize, f64, f64)>,
    measurements: Vec<nalgebra::Vector3<f64>>,
    params: EstimatorParams,
}

fn run(params: EstimatorParams, seed: u64, steps: usize) -> Run {
    let mut estimator = Estimator::new(params, 0.0).unwrap();
    let mut truth = ModelTruth::new(&params, H, seed);
    let mut out = Run {
        road: Vec::new(),
        filtered: Vec::new(),
        smoothed: Vec::new(),
        measurements: Vec::new(),
        params,
    };
    for _ in 0..steps {
        estimator.set_measurement(truth.measure()).unwrap();
        let e = estimator.estimate().unwrap();
        out.road.push(truth.x[ZR]);
        out.filtered.push(e.x[ZR]);
        let index = (e.smoothed_time / H).round() as usize;
        out.smoothed.push((index, e.smoothed, e.smoothed_sigma));
        let m = estimator.measurement();
        out.measurements.push(nalgebra::Vector3::new(
            m.zs_ddot,
            m.zu_ddot,
            m.susp_deflection,
        ));
        estimator.step(H).unwrap();
        truth.advance();
    }
    out
}

/// The fixed-point smoother, by brute force: the filter run again from the start over the same
/// measurements with zr_k appended to the state at point k as a constant, so its estimate at
/// point `last` is E[zr_k | y_0..y_last] and its variance. No recursion of the smoother's.
fn fixed_point(run: &Run, k: usize, last: usize) -> (f64, f64) {
    let n = N + 1;
    let model = fmu_estimator::model::linear::Continuous::new(&run.params);
    let d = Discrete::new(&model, H);
    let noise = run.params.noise;
    let r = DMatrix::from_diagonal(&DVector::from_vec(vec![
        noise.sigma_zs_ddot.powi(2),
        noise.sigma_zu_ddot.powi(2),
        noise.sigma_susp_deflection.powi(2),
    ]));
    let mut c = DMatrix::zeros(3, n);
    c.view_mut((0, 0), (3, N)).copy_from(&model.c);
    let mut ad = DMatrix::identity(n, n);
    ad.view_mut((0, 0), (N, N)).copy_from(&d.ad);
    let mut qd = DMatrix::zeros(n, n);
    qd.view_mut((0, 0), (N, N)).copy_from(&d.qd);
    let mut x = DVector::zeros(n);
    let mut p = DMatrix::zeros(n, n);
    p.view_mut((0, 0), (N, N))
        .copy_from(&Estimator::initial_covariance(&run.params));
    for (i, y) in run.measurements.iter().enumerate().take(last + 1) {
        if i == k {
            // Append zr_k: its row and column are the road's.
            x[N] = x[ZR];
            let road_row = p.row(ZR).clone_owned();
            p.row_mut(N).copy_from(&road_row);
            let road_col = p.column(ZR).clone_owned();
            p.column_mut(N).copy_from(&road_col);
        }
        let y = DVector::from_column_slice(y.as_slice());
        let s = &c * &p * c.transpose() + &r;
        let gain = &p * c.transpose() * s.try_inverse().unwrap();
        x = &x + &gain * (y - &c * &x);
        let i_kc = DMatrix::identity(n, n) - &gain * &c;
        p = &i_kc * &p * i_kc.transpose() + &gain * &r * gain.transpose();
        if i == last {
            return (x[N], p[(N, N)]);
        }
        x = &ad * x;
        p = &ad * p * ad.transpose() + &qd;
    }
    unreachable!("last is within the run")
}

#[test]
fn released_samples_are_the_fixed_point_smoothing_up_to_their_block() {
    // A lag of 50 steps: blocks of 10, each smoothed with the 50 samples held when the 50th
    // arrives. Every state random so the priors are invertible.
    let mut params = EstimatorParams::default();
    params.noise.sigma_bias_acc = 0.05;
    params.smoother_lag = 50.0 * H;
    let r = run(params, 42, 400);
    let mut worst: f64 = 0.0;
    // The block released at step b*10 + 49 holds points b*10 .. b*10 + 49.
    for (n, &(index, zr, sigma)) in r.smoothed.iter().enumerate().skip(50) {
        assert_eq!(index, n - 50, "the reported sample is the lag old");
        if n % 7 != 0 {
            continue;
        }
        let block_end = (index / 10) * 10 + 49;
        let expected = fixed_point(&r, index, block_end);
        let scale = expected.1.sqrt().max(1e-9);
        worst = worst.max((zr - expected.0).abs() / scale);
        assert!(
            (zr - expected.0).abs() < 1e-9 * scale,
            "point {index}: {zr} vs {}",
            expected.0
        );
        assert!(
            (sigma - expected.1.sqrt()).abs() < 1e-9 * scale,
            "sigma at {index}"
        );
    }
    println!("largest difference from the fixed-point smoother: {worst:.2e} of its sigma");
}

#[test]
fn on_its_own_model_a_lag_of_seconds_removes_the_filters_shrinkage() {
    let steps = 40_000;
    // The default lag, 8 s.
    let params = EstimatorParams::default();
    let r = run(params, 7, steps);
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
