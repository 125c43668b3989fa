//! The model against independent expectations: the discretisation against the plant library's
//! own exact step, Van Loan's Qd against a quadrature of its integral, the shaping filter's
//! PSD against ISO 8608's.

#![allow(clippy::unwrap_used)]

use fmu_estimator::model::discrete::Discrete;
use fmu_estimator::model::linear::Continuous;
use fmu_estimator::model::shaping::{iso_psd, model_psd};
use fmu_estimator::model::{EstimatorParams, Matrix, RoadClass, Vector};
use fmu_plant::model::{Params, Plant};

/// With the road at rest (zr = zr' = 0) and the other states at 0, x_n+1 = Ad x_n + Bd F is the
/// linear plant's exact step (its own 11x11 matrix exponential) for a force held over steps.
#[test]
fn ad_and_bd_step_as_the_linear_plant_does() {
    let params = EstimatorParams::default();
    let model = Continuous::new(&params);
    let h = 1e-3;
    let d = Discrete::new(&model, h);
    let mut plant = Plant::new(Params::linear(), 0.0).unwrap();
    let mut x = Vector::zeros();
    let mut worst: f64 = 0.0;
    for n in 0..2000 {
        let force = if n < 500 { 800.0 } else { -300.0 };
        plant.set_force(force).unwrap();
        plant.step(h).unwrap();
        x = d.ad * x + d.bd * force;
        let o = plant.outputs();
        for (ours, theirs) in [
            (x[0], o.zs),
            (x[1], o.zs_dot),
            (x[2], o.zu),
            (x[3], o.zu_dot),
        ] {
            worst = worst.max((ours - theirs).abs() / theirs.abs().max(1e-3));
        }
    }
    assert!(worst < 1e-9, "worst relative difference {worst}");
}

/// Qd = ∫0^h exp(A s) Qc exp(Aᵀ s) ds by composite Simpson with 400 intervals, each exp
/// from nalgebra: Van Loan's closed form must agree to 1e-8 of its largest entry.
#[test]
fn van_loan_qd_is_the_integral_it_stands_for() {
    let mut params = EstimatorParams::default();
    params.road.class = RoadClass::D;
    let model = Continuous::new(&params);
    let h = 2e-3;
    let d = Discrete::new(&model, h);
    let intervals = 400;
    let ds = h / intervals as f64;
    let mut sum = Matrix::zeros();
    for i in 0..=intervals {
        let s = i as f64 * ds;
        let e = (model.a * s).exp();
        let weight = if i == 0 || i == intervals {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += e * model.qc * e.transpose() * weight;
    }
    let quadrature = sum * (ds / 3.0);
    let scale = d.qd.abs().max();
    let diff = (quadrature - d.qd).abs().max();
    assert!(diff < 1e-8 * scale, "{diff} against {scale}");
}

/// Within the band (well above n_min v, well below n_max v) the model's PSD is ISO 8608's
/// n^-2 for every class; at the corners it is half of it, as one real pole gives.
#[test]
fn the_shaping_filter_gives_the_iso_8608_psd_of_the_class() {
    for class in [RoadClass::A, RoadClass::C, RoadClass::E] {
        for speed in [10.0, 30.0] {
            let mut p = EstimatorParams::default();
            p.road.class = class;
            p.road.speed = speed;
            let road = p.road;
            let (f_low, f_high) = (road.n_min * speed, road.n_max * speed);
            let f = (f_low * f_high).sqrt();
            let ratio = model_psd(&road, f) / iso_psd(&road, f);
            // The two corners' factors at the band's geometric middle.
            let expected = 1.0 / ((1.0 + (f_low / f).powi(2)) * (1.0 + (f / f_high).powi(2)));
            assert!((ratio - expected).abs() < 1e-12, "{ratio} vs {expected}");
            assert!((ratio - 1.0).abs() < 0.01, "{class:?} {speed}: {ratio}");
            let at_low = model_psd(&road, f_low) / iso_psd(&road, f_low);
            assert!((at_low - 0.5).abs() < 0.01, "{at_low}");
        }
    }
}
