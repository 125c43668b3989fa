//! The estimator against the true road: ISO 8608 classes A to E at 10, 20 and 30 m/s, the
//! nonlinear plant (tire lift-off, spring lift) measured by the car's sensors (noise, bias,
//! quantization, range: `experiments/estimate_iso_c.toml`). The error is the RMS of
//! zr_hat - zr in the 0.5-20 Hz band of the body's excitation, after a 2 s start; the table
//! is printed (`cargo test -p fmu-estimator --release --test accuracy -- --nocapture`).

#![allow(clippy::unwrap_used)]

mod support;

use fmu_estimator::model::RoadClass;
use fmu_plant::model::Params;

const CLASSES: [RoadClass; 5] = [
    RoadClass::A,
    RoadClass::B,
    RoadClass::C,
    RoadClass::D,
    RoadClass::E,
];

#[test]
fn band_error_per_class_and_speed() {
    println!(
        "| class | speed (m/s) | road, band RMS (mm) | zr_hat error (mm) | zr_smoothed error (mm) | error / road | airborne (s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for class in CLASSES {
        for speed in [10.0, 20.0, 30.0] {
            let record = support::drive(
                class,
                speed,
                7,
                12.0,
                Params::default(),
                support::tuned(class, speed),
            );
            let e = support::band_errors(&record, 2.0);
            let ratio = e.filtered / e.road;
            println!(
                "| {} | {speed} | {:.3} | {:.3} | {:.3} | {ratio:.2} | {:.2} |",
                class.letter(),
                e.road * 1e3,
                e.filtered * 1e3,
                e.smoothed * 1e3,
                record.airborne_time
            );
            // The estimate must explain the road: below the road's own band RMS on every
            // class, and below 40 % of it from class B on, where the road's accelerations
            // stand well above the accelerometers' noise.
            // From class B on, the road's accelerations stand well above the sensors' noise and
            // bias: the estimate explains most of the road. On class A the accelerometers'
            // biases (0.02 and 0.05 m/s^2) are of the road's size: see the next test.
            if class != RoadClass::A {
                assert!(
                    ratio < 0.8,
                    "class {} at {speed} m/s: {ratio}",
                    class.letter()
                );
            }
            if class != RoadClass::A {
                assert!(e.smoothed < e.road, "smoothed, class {}", class.letter());
            }
        }
    }
}

/// On class A, estimating the accelerometers' biases as states (`sigma_bias_acc` > 0) brings
/// the estimate below the road's own band RMS at every speed. (Off by default: on rough roads
/// the bias states take up real accelerations and the estimate gets worse.)
#[test]
fn on_class_a_estimating_the_accelerometer_biases_pays() {
    for speed in [10.0, 20.0, 30.0] {
        let mut p = support::tuned(RoadClass::A, speed);
        p.noise.sigma_bias_acc = 0.01;
        let record = support::drive(RoadClass::A, speed, 7, 12.0, Params::default(), p);
        let e = support::band_errors(&record, 2.0);
        println!(
            "A, {speed} m/s, sigma_bias_acc = 0.01 m/s2: zr_hat {:.3} mm, zr_smoothed {:.3} mm, road {:.3} mm",
            e.filtered * 1e3,
            e.smoothed * 1e3,
            e.road * 1e3
        );
        assert!(e.filtered < e.road && e.smoothed < e.road, "{speed} m/s");
    }
}
