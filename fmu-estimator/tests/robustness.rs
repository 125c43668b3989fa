//! Vehicle parameters off by +-20 %: the estimator is told a car that differs from the plant in
//! one parameter at a time (class C, 20 m/s, nonlinear plant, the car's sensors). The estimate
//! must degrade gracefully: at most twice the error with the right car, the filter's below
//! 80 % of the road's own band RMS and the smoothed road's below 20 % (the bounds of the
//! accuracy test). 30 s runs: the smoother's 8 s lag, 20 s of road after the 2 s start.

#![allow(clippy::unwrap_used)]

mod support;

use fmu_estimator::model::RoadClass;
use fmu_plant::model::Params;

#[test]
fn each_vehicle_parameter_off_by_20_percent_degrades_gracefully() {
    let (class, speed) = (RoadClass::C, 20.0);
    let run = |change: &dyn Fn(&mut fmu_plant::Vehicle)| {
        let mut p = support::tuned(class, speed);
        change(&mut p.vehicle);
        let record = support::drive(class, speed, 11, 30.0, Params::default(), p);
        support::band_errors(&record, 2.0)
    };
    let nominal = run(&|_| {});
    println!(
        "nominal: zr_hat {:.3} mm, zr_smoothed {:.3} mm (road {:.3} mm)",
        nominal.filtered * 1e3,
        nominal.smoothed * 1e3,
        nominal.road * 1e3
    );
    type Field = fn(&mut fmu_plant::Vehicle) -> &mut f64;
    let fields: [(&str, Field); 5] = [
        ("ms", |v| &mut v.ms),
        ("mu", |v| &mut v.mu),
        ("ks", |v| &mut v.ks),
        ("bs", |v| &mut v.bs),
        ("kt", |v| &mut v.kt),
    ];
    for (name, field) in fields {
        for factor in [0.8, 1.2] {
            let e = run(&|v| *field(v) *= factor);
            println!(
                "{name} x {factor}: zr_hat {:.3} mm, zr_smoothed {:.3} mm",
                e.filtered * 1e3,
                e.smoothed * 1e3
            );
            assert!(
                e.filtered < 2.0 * nominal.filtered && e.filtered < 0.8 * e.road,
                "{name} x {factor}: {} m against {} m nominal",
                e.filtered,
                nominal.filtered
            );
            assert!(
                e.smoothed < 2.0 * nominal.smoothed && e.smoothed < 0.2 * e.road,
                "{name} x {factor}: smoothed {} m against {} m nominal",
                e.smoothed,
                nominal.smoothed
            );
        }
    }
}
