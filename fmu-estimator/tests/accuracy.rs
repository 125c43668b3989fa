//! The estimator against the true road: ISO 8608 classes A to E at 10, 20 and 30 m/s, the
//! nonlinear plant (tire lift-off, spring lift) measured by the car's sensors (noise, bias,
//! quantization, range: `experiments/estimate_iso_c.toml`). The error is the RMS of
//! zr_hat - zr in the 0.5-20 Hz band of the body's excitation, after a 2 s start; the table
//! is printed (`cargo test -p fmu-estimator --release --test accuracy -- --nocapture`).

#![allow(clippy::unwrap_used)]

mod support;

use fmu_estimator::model::RoadClass;
use fmu_plant::model::Params;

/// s per run: the smoother's 8 s lag plus 20 s of smoothed road after the 2 s start.
const DURATION: f64 = 30.0;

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
                DURATION,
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
            // The filter, from the past alone, shrinks the road towards its prior (see the
            // smoother's documentation); still, from class B on, where the road's
            // accelerations stand well above the sensors' noise, it explains most of it.
            // Where the wheel leaves the road for seconds, see the next test.
            if class != RoadClass::A && record.airborne_time < 0.5 {
                assert!(
                    ratio < 0.8,
                    "class {} at {speed} m/s: {ratio}",
                    class.letter()
                );
            }
            // The smoothed road, what a car uploads, is within a fifth of the road wherever
            // the linear model holds: the wheel on the road (on class D at 20 m/s and E it
            // leaves the road for seconds, and neither estimate is asserted there).
            if record.airborne_time < 0.5 {
                let smoothed = e.smoothed / e.road;
                assert!(
                    smoothed < 0.2 && e.smoothed < e.filtered,
                    "class {} at {speed} m/s: smoothed {smoothed}",
                    class.letter()
                );
            }
        }
    }
}

/// Where the wheel leaves the road for seconds (class D from 20 m/s, class E), the linear model
/// no longer holds, and the bias states of the default take up the lift-offs' accelerations:
/// there the filter does better without them, and with them it is not asserted above.
#[test]
fn where_the_wheel_leaves_the_road_the_filter_without_bias_states_explains_it() {
    for (class, speed) in [
        (RoadClass::D, 20.0),
        (RoadClass::D, 30.0),
        (RoadClass::E, 10.0),
        (RoadClass::E, 20.0),
        (RoadClass::E, 30.0),
    ] {
        let mut p = support::tuned(class, speed);
        p.noise.sigma_bias_acc = 0.0;
        p.smoother_lag = 0.0;
        let record = support::drive(class, speed, 7, 12.0, Params::default(), p);
        let e = support::band_errors(&record, 2.0);
        let ratio = e.filtered / e.road;
        println!(
            "{} at {speed} m/s, sigma_bias_acc = 0: zr_hat {:.3} mm against a road of {:.3} mm ({ratio:.2}), airborne {:.2} s",
            class.letter(),
            e.filtered * 1e3,
            e.road * 1e3,
            record.airborne_time
        );
        assert!(record.airborne_time > 0.5, "the wheel leaves the road");
        assert!(
            ratio < 0.8,
            "class {} at {speed} m/s: {ratio}",
            class.letter()
        );
    }
}

/// On class A the accelerometers' biases (0.02 and 0.05 m/s^2) are of the road's size:
/// estimating them as states (the default `sigma_bias_acc` = 0.01 m/s^2) pays at every speed,
/// in the filter and in the smoothed road.
#[test]
fn on_class_a_estimating_the_accelerometer_biases_pays() {
    for speed in [10.0, 20.0, 30.0] {
        let with = support::tuned(RoadClass::A, speed);
        let mut without = with;
        without.noise.sigma_bias_acc = 0.0;
        let [w, wo] = [with, without].map(|p| {
            let record = support::drive(RoadClass::A, speed, 7, DURATION, Params::default(), p);
            support::band_errors(&record, 2.0)
        });
        println!(
            "A, {speed} m/s: zr_hat {:.3} mm with bias states, {:.3} mm without; zr_smoothed {:.3} mm and {:.3} mm; road {:.3} mm",
            w.filtered * 1e3,
            wo.filtered * 1e3,
            w.smoothed * 1e3,
            wo.smoothed * 1e3,
            w.road * 1e3
        );
        assert!(
            w.filtered < wo.filtered && w.smoothed < wo.smoothed,
            "{speed} m/s"
        );
        assert!(w.smoothed < 0.2 * w.road, "{speed} m/s");
    }
}
