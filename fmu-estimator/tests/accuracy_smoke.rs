#![allow(clippy::unwrap_used)]
mod support;
use fmu_estimator::model::RoadClass;
use fmu_plant::model::Params;

#[test]
fn smoke() {
    for class in [RoadClass::A, RoadClass::C, RoadClass::E] {
        let rec = support::drive(class, 20.0, 1, 20.0, Params::default(), support::tuned(class, 20.0));
        let e = support::band_errors(&rec, 2.0);
        eprintln!("{:?}: filtered {:.3e} m, smoothed {:.3e} m, road {:.3e} m, airborne {} s, sigma {:.3e}", class, e.filtered, e.smoothed, e.road, rec.airborne_time, rec.zr_sigma.last().unwrap());
    }
}
