//! The accuracy tests' rig: an ISO 8608 road (the engine's) drives the plant library, the
//! engine's sensors participant measures it, and the estimator estimates the road from those
//! measurements, one communication point at a time as `qcar run` couples them.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, dead_code)]

pub mod band;
pub mod model_truth;

use engine::participant::Participant;
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass as EngineClass};
use engine::sensors::{Sensors, SensorsSpec, SignalSpec};
use fmu_estimator::model::{Estimator, EstimatorParams, Measurement, RoadClass};
use fmu_plant::model::{Params, Plant};

pub const H: f64 = 1e-3;

/// The sensors of `experiments/estimate_iso_c.toml`, sampled at every point (1 kHz).
pub fn car_sensors(seed: u64) -> SensorsSpec {
    let exact = std::env::var("EXACT").is_ok();
    let signal = |name: &str, sigma: f64, bias: f64, resolution: f64, range| SignalSpec {
        name: name.to_owned(),
        output: None,
        sigma: if exact { 0.0 } else { sigma },
        bias: if exact { 0.0 } else { bias },
        resolution: if exact { 0.0 } else { resolution },
        rate: None,
        range: Some(range),
    };
    SensorsSpec {
        seed,
        rate: None,
        signals: vec![
            signal(
                "zs_ddot",
                0.048,
                std::env::var("NOBIAS").map_or(0.02, |_| 0.0),
                0.0096,
                [-19.6, 19.6],
            ),
            signal("zu_ddot", 0.048, 0.05, 0.0383, [-78.5, 78.5]),
            signal("susp_deflection", 2e-4, 5e-4, 2e-4, [-0.1, 0.1]),
        ],
    }
}

pub fn engine_class(class: RoadClass) -> EngineClass {
    EngineClass::ALL[class.index()]
}

/// One run's record at every communication point.
pub struct Record {
    pub zr: Vec<f64>,
    pub zr_hat: Vec<f64>,
    pub zr_sigma: Vec<f64>,
    /// (index of the point it is for, value, sigma).
    pub smoothed: Vec<(usize, f64, f64)>,
    pub airborne_time: f64,
}

/// Drives plant + sensors + estimator over `duration` s on a random road.
pub fn drive(
    class: RoadClass,
    speed: f64,
    seed: u64,
    duration: f64,
    plant: Params,
    estimator: EstimatorParams,
) -> Record {
    let road = RandomRoad::new(RandomRoadSpec::class(engine_class(class), speed, seed)).unwrap();
    let mut plant = Plant::new(plant, 0.0).unwrap();
    let mut sensors = Sensors::new("sensors", car_sensors(seed ^ 0x5eed)).unwrap();
    sensors.initialize(0.0, None).unwrap();
    let mut estimator = Estimator::new(estimator, 0.0).unwrap();
    let steps = (duration / H).round() as usize;
    let mut record = Record {
        zr: Vec::with_capacity(steps),
        zr_hat: Vec::with_capacity(steps),
        zr_sigma: Vec::with_capacity(steps),
        smoothed: Vec::with_capacity(steps),
        airborne_time: 0.0,
    };
    for n in 0..steps {
        let t = n as f64 * H;
        let zr = road.height(t);
        plant.set_road(zr).unwrap();
        let o = plant.outputs();
        sensors.communication_point(t);
        sensors
            .set_real(&[0, 1, 2], &[o.zs_ddot, o.zu_ddot, o.susp_deflection])
            .unwrap();
        let mut measured = [0.0; 3];
        sensors.get_real(&[3, 4, 5], &mut measured).unwrap();
        estimator
            .set_measurement(Measurement {
                zs_ddot: measured[0],
                zu_ddot: measured[1],
                susp_deflection: measured[2],
                force: 0.0,
            })
            .unwrap();
        let estimate = estimator.estimate().unwrap();
        record.zr.push(zr);
        record.zr_hat.push(estimate.x[4]);
        record.zr_sigma.push(estimate.sigma[4]);
        let index = (estimate.smoothed_time / H).round() as usize;
        record
            .smoothed
            .push((index, estimate.smoothed, estimate.smoothed_sigma));
        plant.step(H).unwrap();
        sensors.do_step(t, H).unwrap();
        estimator.step(H).unwrap();
    }
    record.airborne_time = plant.outputs().airborne_time;
    record
}

/// The estimator's parameters for a class and speed, everything else default.
pub fn tuned(class: RoadClass, speed: f64) -> EstimatorParams {
    let mut p = EstimatorParams::default();
    p.road.class = class;
    p.road.speed = speed;
    p
}

/// RMS errors in the 0.5-20 Hz band after the first `skip` s: filtered and smoothed, and the
/// band RMS of the road itself.
pub struct Errors {
    pub filtered: f64,
    pub smoothed: f64,
    pub road: f64,
}

pub fn band_errors(record: &Record, skip: f64) -> Errors {
    let first = (skip / H) as usize;
    let filtered: Vec<f64> = record
        .zr_hat
        .iter()
        .zip(&record.zr)
        .map(|(e, t)| e - t)
        .collect();
    // The smoothed estimate of point k arrives later; line it up with the truth at k.
    let last = record.smoothed.last().map_or(0, |s| s.0);
    let smoothed: Vec<f64> = record
        .smoothed
        .iter()
        .filter(|s| s.0 >= first)
        .scan(first, |expected, s| {
            let keep = s.0 == *expected;
            if keep {
                *expected += 1;
            }
            Some(keep.then(|| s.1 - record.zr[s.0]))
        })
        .flatten()
        .collect();
    let end = last.min(record.zr.len());
    Errors {
        filtered: band::rms(&band::band_pass(&filtered[first..end], H)),
        smoothed: band::rms(&band::band_pass(&smoothed[..end - first], H)),
        road: band::rms(&band::band_pass(&record.zr[first..end], H)),
    }
}
