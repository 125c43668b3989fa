//! A vehicle in an experiment uploads its estimate of the road to the map through the same
//! client code whether the map is the file or the server (issue 16): the quarter car, its
//! sensors and RoadEstimator.fmu over 200 m of a class C road at 20 m/s, the `pass`
//! participant recording `zr_smoothed` and uploading it, high-passed at 20 m, at the end.
//!
//! Two runs over the same road, as two cars would drive it: different GNSS errors, different
//! sensor noise and sensor biases (so the estimates drift differently). The second pass must be
//! aligned to the first within one 5 cm cell of the true difference of their GNSS errors and
//! fused (`aligned`), into a file and through the server on 127.0.0.1.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use cross_tool_tests::fmus;
use engine::algorithm;
use engine::experiment::{Assembled, Environment, Experiment};
use engine::loader::Loader;
use engine::pass::high_pass::high_pass;
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};
use roadmap::evaluate::Truth;
use roadmap::{MapClient, PassStatus, PassSummary};

/// One car: its sensors' seed and biases (body, wheel m/s^2; deflection m) and its GNSS error.
struct Car {
    vehicle: &'static str,
    seed: u64,
    biases: [f64; 3],
    gnss_offset: f64,
}

const FIRST: Car = Car {
    vehicle: "car-1",
    seed: 7,
    biases: [0.02, 0.05, 5e-4],
    gnss_offset: 2.0,
};

const SECOND: Car = Car {
    vehicle: "car-2",
    seed: 8,
    biases: [-0.015, 0.03, -3e-4],
    gnss_offset: -1.5,
};

/// One cell of the map's default grid, m.
const CELL: f64 = 0.05;

/// experiments/estimate_upload_iso_c.toml, 200 m instead of 1 km (and on for the smoother's
/// 8 s lag: 18 s), for `car` into `map`.
fn experiment(car: &Car, map: &str, high_pass: f64, estimator_start: &str) -> String {
    let fmus = fmus();
    let plant = fmus
        .plant
        .as_ref()
        .expect("QuarterCar.fmu was not packaged");
    let [bs, bu, bd] = car.biases;
    format!(
        r#"
stop_time = 18.0
step = 1e-3
connections = [
    "road.zr -> plant.zr",
    "plant.zs_ddot -> sensors.zs_ddot",
    "plant.zu_ddot -> sensors.zu_ddot",
    "plant.susp_deflection -> sensors.susp_deflection",
    "sensors.zs_ddot_measured -> estimator.zs_ddot",
    "sensors.zu_ddot_measured -> estimator.zu_ddot",
    "sensors.susp_deflection_measured -> estimator.susp_deflection",
    "estimator.zr_smoothed -> pass.height",
    "estimator.zr_smoothed_sigma -> pass.sigma",
    "estimator.zr_smoothed_time -> pass.time",
]

[fmus.plant]
path = "{plant}"

[roads.road]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 2026

[participants.sensors]
kind = "sensors"
seed = {seed}
rate = 1000.0
signals = [
    {{ name = "zs_ddot", sigma = 0.048, bias = {bs}, resolution = 0.0096, range = [-19.6, 19.6] }},
    {{ name = "zu_ddot", sigma = 0.048, bias = {bu}, resolution = 0.0383, range = [-78.5, 78.5] }},
    {{ name = "susp_deflection", sigma = 2e-4, bias = {bd}, resolution = 2e-4, range = [-0.1, 0.1] }},
]

[fmus.estimator]
path = "{estimator}"

[fmus.estimator.start]
road_class = "C"
speed = 20.0
sigma_zs_ddot = 0.05
sigma_zu_ddot = 0.05
sigma_susp_deflection = 2e-4
{estimator_start}

[participants.pass]
kind = "pass"
map = "{map}"
road_id = "iso-c-2026"
vehicle_id = "{vehicle}"
speed = 20.0
sample_time = "input"
gnss_offset = {gnss}
high_pass = {high_pass}
skip = 1.0
started = 1800000000.0
"#,
        plant = plant.display(),
        estimator = fmus.estimator.display(),
        seed = car.seed,
        vehicle = car.vehicle,
        gnss = car.gnss_offset,
    )
}

/// Runs `car`'s experiment to its end (the pass uploads in `terminate`).
fn drive(car: &Car, map: &str, high_pass: f64, estimator_start: &str, folder: &Path) {
    let text = experiment(car, map, high_pass, estimator_start);
    let experiment = Experiment::parse(&text, &folder.join("upload.toml")).unwrap();
    let Assembled {
        mut system,
        settings,
    } = experiment
        .assemble(&Environment::new(&Loader::default()))
        .unwrap();
    algorithm::run(&mut system, &settings, &mut []).unwrap();
}

/// Both cars into `map` (a file or a server), read back through `client`.
fn two_passes(
    map: &str,
    client: &mut dyn MapClient,
    high_pass: f64,
    estimator_start: &str,
    folder: &Path,
) -> Vec<PassSummary> {
    drive(&FIRST, map, high_pass, estimator_start, folder);
    drive(&SECOND, map, high_pass, estimator_start, folder);
    let passes = client.passes("iso-c-2026").unwrap();
    for p in &passes {
        eprintln!(
            "high-pass {high_pass} m: pass {} by {}: {:?}, offset {:?} m, confidence {:?}, \
             {} samples {:.2}..{:.2} m",
            p.pass_id, p.vehicle_id, p.status, p.offset, p.confidence, p.samples, p.from, p.to
        );
    }
    passes
}

/// The second pass is aligned to the first within one cell of the true offset, and fused.
fn assert_aligned(passes: &[PassSummary]) {
    assert_eq!(passes.len(), 2);
    assert_eq!(passes[0].status, PassStatus::Reference);
    assert_eq!(passes[1].status, PassStatus::Aligned);
    // The first pass's GNSS frame is the map's: the second is laid on it by adding
    // (first error - second error) to its positions.
    let truth = FIRST.gnss_offset - SECOND.gnss_offset;
    let found = passes[1].offset.unwrap();
    assert!(
        (found - truth).abs() <= CELL,
        "offset found {found} m, true {truth} m: more than one cell ({CELL} m) off"
    );
    assert!(passes[1].confidence.unwrap() >= 0.5);
}

#[test]
fn two_cars_into_one_map_file_align_and_fuse() {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("map.sqlite");
    let map = path.to_str().unwrap();
    let mut client = roadmap::connect(map, &roadmap::store::Options::default()).unwrap();
    let passes = two_passes(map, client.as_mut(), 20.0, "", folder.path());
    assert_aligned(&passes);
    // The profile holds both passes where they overlap.
    let profile = client.profile("iso-c-2026", Some((50.0, 150.0))).unwrap();
    assert!(
        profile.counts.iter().all(|&c| c == 2),
        "every cell of 50-150 m has both passes"
    );
    // And it is the road, high-passed as the passes were: the true road of the experiment
    // (seed 2026) every 1 cm over 0-220 m through the same filter, compared in the middle.
    let road = RandomRoad::new(RandomRoadSpec::class(RoadClass::C, 20.0, 2026)).unwrap();
    let truth: Vec<f64> = (0..=22_000)
        .map(|i| road.height_at(i as f64 * 0.01))
        .collect();
    let truth = high_pass(&truth, 0.01, 20.0);
    let relief = (truth[5_000..15_000].iter().map(|h| h * h).sum::<f64>() / 10_000.0).sqrt();
    let at = |x: f64| truth[((x / 0.01).round().max(0.0) as usize).min(truth.len() - 1)];
    let errors = Truth::sample(&at, 0.0, 220.0, 0.01)
        .errors(&profile, (50.0, 150.0), 1.0)
        .unwrap();
    eprintln!(
        "map of 2 passes over 50-150 m: shape RMS {:.3} mm (best shift {:.2} m; the mean GNSS \
         error is {:.2} m), absolute RMS {:.3} mm, against {:.3} mm of high-passed road",
        errors.shape * 1e3,
        errors.shift,
        (FIRST.gnss_offset + SECOND.gnss_offset) / 2.0,
        errors.absolute * 1e3,
        relief * 1e3,
    );
    // The smoothed road's band error on class C at 20 m/s is 0.10 of the road's band relief
    // (README, accuracy table); the map of two passes stays within twice that.
    assert!(
        errors.shape < 0.2 * relief,
        "shape {} m, relief {relief} m",
        errors.shape
    );
}

#[test]
fn two_cars_through_the_server_align_and_fuse() {
    let folder = tempfile::tempdir().unwrap();
    let server = roadmap::server::RunningServer::start(
        &folder.path().join("served.sqlite"),
        "127.0.0.1:0".parse().unwrap(),
        &roadmap::store::Options::default(),
    )
    .unwrap();
    let url = server.url();
    let mut client = roadmap::connect(&url, &roadmap::store::Options::default()).unwrap();
    let passes = two_passes(&url, client.as_mut(), 20.0, "", folder.path());
    assert_aligned(&passes);
    server.stop().unwrap();
}

/// Why the high-pass: an estimator that does not estimate its accelerometers' biases
/// (`sigma_bias_acc = 0`) drifts with them, and uploaded raw, the two cars' estimates
/// correlate through their drifts (their biases differ in sign), not through the road: the
/// second pass is not fused. (RoadEstimator.fmu's default estimates the biases, and its raw
/// passes of 200 m align too; the high-pass keeps the map safe from any estimator's drift.)
#[test]
fn raw_estimates_that_drift_are_not_fused() {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("raw.sqlite");
    let map = path.to_str().unwrap();
    let mut client = roadmap::connect(map, &roadmap::store::Options::default()).unwrap();
    let passes = two_passes(
        map,
        client.as_mut(),
        0.0,
        "sigma_bias_acc = 0.0",
        folder.path(),
    );
    assert_eq!(passes[1].status, PassStatus::Weak);
    assert!(passes[1].confidence.unwrap() < 0.5);
}
