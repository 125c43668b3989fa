#![allow(clippy::unwrap_used)]
mod support;
use fmu_estimator::model::RoadClass;
use fmu_plant::model::Params;

#[test]
fn smoke() {
    for q in [5.0, 20.0, 50.0, 200.0] {
    for class in [RoadClass::A, RoadClass::C] {
        let mut p = support::tuned(class, 20.0);
        p.noise.sigma_force = q;
        let rec = support::drive(class, 20.0, 1, 20.0, Params::linear(), p);
        let e = support::band_errors(&rec, 2.0);
        eprintln!("q {q} {:?}: filtered {:.3e} m, smoothed {:.3e} m, road {:.3e} m, airborne {} s, sigma {:.3e}", class, e.filtered, e.smoothed, e.road, rec.airborne_time, rec.zr_sigma.last().unwrap());
    }
    }
}

#[test]
fn look() {
    let class = RoadClass::C;
    let rec = support::drive(class, 20.0, 1, 6.0, Params::linear(), support::tuned(class, 20.0));
    for n in (2000..6000).step_by(97) {
        eprintln!("{n}: zr {:.5} hat {:.5} err {:.5}", rec.zr[n], rec.zr_hat[n], rec.zr_hat[n]-rec.zr[n]);
    }
}

#[test]
fn small_r() {
    let class = RoadClass::C;
    for s in [1e-1, 1e-2, 1e-3, 1e-4] {
        let mut p = support::tuned(class, 20.0);
        p.noise.sigma_zs_ddot = s;
        p.noise.sigma_zu_ddot = s;
        p.noise.sigma_susp_deflection = s * 1e-2;
        let rec = support::drive(class, 20.0, 1, 20.0, Params::linear(), p);
        let e = support::band_errors(&rec, 2.0);
        eprintln!("sigma {s}: filtered {:.3e} m, smoothed {:.3e} m, road {:.3e} m", e.filtered, e.smoothed, e.road);
    }
}
