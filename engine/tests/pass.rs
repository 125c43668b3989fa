//! The `pass` participant without FMUs: an estimate made here from the engine's class C road
//! plus a low-frequency drift of its own per car (what an estimator from accelerations has below
//! 0.5 Hz) and white noise, driven through the participant's calls, uploaded to a map file.
//! What it records (positions from speed x time or the `time` input, the GNSS error), that the
//! high-pass makes two drifting passes align where the raw ones do not, and the file's errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::f64::consts::PI;

use engine::experiment::Experiment;
use engine::participant::Participant;
use engine::pass::{PassRecorder, PassSpec, PositionSource, TimeSource};
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};
use engine::sensors::standard_normal;
use roadmap::PassStatus;

const SPEED: f64 = 20.0;
const STEP: f64 = 1e-3;
const CELL: f64 = 0.05;

fn spec(map: &str, vehicle: &str, gnss_offset: f64, high_pass: f64) -> PassSpec {
    PassSpec {
        map: map.to_owned(),
        road_id: "c".to_owned(),
        vehicle_id: vehicle.to_owned(),
        speed: SPEED,
        position: PositionSource::Speed,
        sample_time: TimeSource::Clock,
        gnss_offset: Some(gnss_offset),
        gnss_sigma: None,
        gnss_seed: None,
        high_pass,
        skip: 0.0,
        started: Some(1.0),
    }
}

/// One car's estimate at true position x: the road, the car's drift (two sines of 70 and 160 m,
/// 60 and 120 mm, its own phases: far above the road's 10 mm), 2 mm white noise.
fn estimate(road: &RandomRoad, car: u64, k: u64, x: f64) -> f64 {
    let phase = car as f64;
    let drift = 0.06 * (2.0 * PI * x / 70.0 + phase).sin()
        + 0.12 * (2.0 * PI * x / 160.0 + 2.0 * phase).sin();
    road.height_at(x) + drift + 2e-3 * standard_normal(car, 1, k)
}

/// Drives `spec` for `seconds` through the participant's calls; uploads in `terminate`.
fn drive(spec: PassSpec, car: u64, seconds: f64) -> PassRecorder {
    let road = RandomRoad::new(RandomRoadSpec::class(RoadClass::C, SPEED, 2026)).unwrap();
    let mut pass = PassRecorder::new("pass", spec);
    pass.initialize(0.0, Some(seconds)).unwrap();
    let steps = (seconds / STEP).round() as u64;
    for k in 0..steps {
        let t = k as f64 * STEP;
        pass.set_real(&[0, 1], &[estimate(&road, car, k, SPEED * t), 0.005])
            .unwrap();
        pass.do_step(t, STEP).unwrap();
    }
    pass.terminate().unwrap();
    pass
}

fn map_file() -> (tempfile::TempDir, String) {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("map.sqlite").display().to_string();
    (folder, path)
}

#[test]
fn positions_are_speed_times_time_plus_the_gnss_error() {
    let (_folder, map) = map_file();
    let pass = drive(spec(&map, "car-1", 2.5, 20.0), 1, 2.0);
    let recorded = pass.recorded();
    assert_eq!(recorded.positions.len(), 2000);
    for (k, &p) in recorded.positions.iter().enumerate() {
        assert!((p - (SPEED * k as f64 * STEP + 2.5)).abs() < 1e-9);
    }
    let mut client = roadmap::connect(&map, &roadmap::store::Options::default()).unwrap();
    let passes = client.passes("c").unwrap();
    assert_eq!(passes.len(), 1);
    assert_eq!(passes[0].status, PassStatus::Reference);
    assert_eq!(passes[0].vehicle_id, "car-1");
    assert!((passes[0].from - 2.5).abs() < 1e-9);
}

#[test]
fn the_time_input_records_a_sample_only_when_it_advances() {
    let (_folder, map) = map_file();
    let mut s = spec(&map, "car-1", 0.0, 0.0);
    s.sample_time = TimeSource::Input;
    s.skip = 0.1;
    let mut pass = PassRecorder::new("pass", s);
    pass.initialize(0.0, Some(1.0)).unwrap();
    for k in 0..1000u64 {
        let t = k as f64 * STEP;
        // A smoother 0.5 s behind: its time stays at the start until its window is full.
        let lagged = (k as f64 - 500.0).max(0.0) * STEP;
        pass.set_real(&[0, 1, 2], &[lagged, 0.005, lagged]).unwrap();
        pass.do_step(t, STEP).unwrap();
    }
    let recorded = pass.recorded();
    // Times 0.1 .. 0.499 s, each once, at its own position; the height is the time here.
    assert_eq!(recorded.positions.len(), 400);
    for (&p, &h) in recorded.positions.iter().zip(&recorded.heights) {
        assert!((p - SPEED * h).abs() < 1e-9);
    }
}

#[test]
fn a_random_gnss_error_is_one_reproducible_draw_of_its_sigma() {
    let draw = |seed| {
        let mut s = spec("unused.sqlite", "car", 0.0, 20.0);
        s.gnss_offset = None;
        s.gnss_sigma = Some(3.0);
        s.gnss_seed = Some(seed);
        s.gnss_error()
    };
    assert_eq!(draw(4), draw(4));
    let draws: Vec<f64> = (0..2000).map(draw).collect();
    let mean = draws.iter().sum::<f64>() / 2000.0;
    let sd = (draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / 1999.0).sqrt();
    // 2000 draws: the mean within 4 standard errors of 0, the sd within 5 % of 3 m.
    assert!(mean.abs() < 4.0 * 3.0 / 2000f64.sqrt(), "mean {mean} m");
    assert!((sd - 3.0).abs() < 0.15, "sd {sd} m");
}

/// Two cars, 200 m, GNSS errors +2 and -1.5 m, their own drifts: high-passed at 20 m the second
/// aligns within a cell of the true 3.5 m; raw, the drifts decide and it does not.
#[test]
fn the_high_pass_makes_drifting_passes_align() {
    for (high_pass, should_align) in [(20.0, true), (0.0, false)] {
        let (_folder, map) = map_file();
        drive(spec(&map, "car-1", 2.0, high_pass), 1, 10.0);
        drive(spec(&map, "car-2", -1.5, high_pass), 2, 10.0);
        let mut client = roadmap::connect(&map, &roadmap::store::Options::default()).unwrap();
        let passes = client.passes("c").unwrap();
        let second = &passes[1];
        eprintln!(
            "high-pass {high_pass} m: {:?}, offset {:?} m (true 3.5 m), confidence {:?}",
            second.status, second.offset, second.confidence
        );
        let within = second.offset.is_some_and(|o| (o - 3.5).abs() <= CELL);
        let aligned = second.status == PassStatus::Aligned && within;
        assert_eq!(aligned, should_align, "high-pass {high_pass} m: {second:?}");
    }
}

#[test]
fn a_run_that_stops_early_uploads_nothing() {
    let (_folder, map) = map_file();
    let mut pass = PassRecorder::new("pass", spec(&map, "car-1", 0.0, 20.0));
    pass.initialize(0.0, Some(1.0)).unwrap();
    for k in 0..500u64 {
        pass.set_real(&[0, 1], &[0.0, 0.005]).unwrap();
        pass.do_step(k as f64 * STEP, STEP).unwrap();
    }
    pass.terminate().unwrap();
    assert!(!std::path::Path::new(&map).exists(), "no map file made");
}

#[test]
fn an_unusable_map_is_an_error_naming_it() {
    let mut pass = PassRecorder::new(
        "pass",
        spec("/no/such/folder/map.sqlite", "car-1", 0.0, 20.0),
    );
    pass.initialize(0.0, Some(0.01)).unwrap();
    for k in 0..10u64 {
        pass.set_real(&[0, 1], &[0.0, 0.005]).unwrap();
        pass.do_step(k as f64 * STEP, STEP).unwrap();
    }
    let message = pass.terminate().unwrap_err().to_string();
    assert!(message.contains("/no/such/folder/map.sqlite"), "{message}");
}

fn parse_error(keys: &str) -> String {
    let text = format!(
        "stop_time = 1.0\nstep = 1e-3\n[participants.pass]\nkind = \"pass\"\nmap = \"m.sqlite\"\n\
         road_id = \"r\"\nvehicle_id = \"v\"\n{keys}\n"
    );
    match Experiment::parse(&text, std::path::Path::new("/x/e.toml")) {
        Ok(_) => panic!("accepted: {keys}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_keys_are_refused_with_their_names() {
    assert!(parse_error("speed = 0.0").contains("speed = 0 m/s"));
    assert!(parse_error("speed = 20.0\nhigh_pass = -1.0").contains("high_pass"));
    assert!(parse_error("speed = 20.0\ngnss_offset = 1.0\ngnss_sigma = 1.0").contains("not both"));
    assert!(parse_error("speed = 20.0\ngnss_sigma = 1.0").contains("gnss_seed"));
    assert!(parse_error("speed = 20.0\ncolour = 1").contains("colour"));
    assert!(parse_error("speed = 20.0\nposition = \"radar\"").contains("radar"));
}

#[test]
fn a_file_map_is_relative_to_the_experiment_and_a_server_is_not() {
    let read = |map: &str| {
        let text = format!(
            "stop_time = 1.0\nstep = 1e-3\n[participants.pass]\nkind = \"pass\"\nmap = \"{map}\"\n\
             road_id = \"r\"\nvehicle_id = \"v\"\nspeed = 20.0\n"
        );
        let experiment = Experiment::parse(&text, std::path::Path::new("/x/e.toml")).unwrap();
        let participant = experiment
            .participants
            .iter()
            .find(|p| p.name == "pass")
            .unwrap();
        participant.spec_as::<PassSpec>().unwrap().map.clone()
    };
    assert_eq!(read("maps/m.sqlite"), "/x/maps/m.sqlite");
    assert_eq!(read("http://127.0.0.1:8608"), "http://127.0.0.1:8608");
}
