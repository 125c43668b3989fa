//! The `map` participant without FMUs: a map file filled with a known profile (the engine's
//! class C road, high-passed at 20 m as every uploaded pass is), read through the participant's
//! calls. The heights ahead equal the profile at the vehicle's GNSS position plus j * speed *
//! spacing; with no map the confidence is 0; aligned from the road it feels, the vehicle finds
//! its GNSS error.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use engine::map::follow::FollowSpec;
use engine::map::{MapReader, MapSpec};
use engine::participant::Participant;
use engine::pass::high_pass::high_pass;
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};

const SPEED: f64 = 20.0;
const STEP: f64 = 1e-3;
const CELL: f64 = 0.05;
const AHEAD: usize = 50;
const SPACING: f64 = 0.01;
const SIGMA: f64 = 0.002;
const LENGTH: f64 = 200.0;

fn road() -> RandomRoad {
    RandomRoad::new(RandomRoadSpec::class(RoadClass::C, SPEED, 2026)).unwrap()
}

/// The profile put into the map: one sample per cell centre, 0 .. 200 m.
fn known_profile() -> Vec<f64> {
    let road = road();
    let raw: Vec<f64> = (0..=(LENGTH / CELL).round() as usize)
        .map(|i| road.height_at(i as f64 * CELL))
        .collect();
    high_pass(&raw, CELL, 20.0)
}

fn filled_map() -> (tempfile::TempDir, String, Vec<f64>) {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("map.sqlite").display().to_string();
    fill(&path);
    (folder, path, known_profile())
}

/// Uploads the known profile as one pass into `map` (a file or a server).
fn fill(map: &str) {
    let heights = known_profile();
    let pass = roadmap::Pass {
        vehicle_id: "survey".into(),
        time: 1.0,
        speed: SPEED,
        positions: (0..heights.len()).map(|i| i as f64 * CELL).collect(),
        sigmas: vec![SIGMA; heights.len()],
        heights: heights.clone(),
    };
    let mut client = roadmap::connect(map, &roadmap::store::Options::default()).unwrap();
    client.upload("c", &pass).unwrap();
}

fn spec(map: &str, bias: f64, align: Option<FollowSpec>) -> MapSpec {
    MapSpec {
        map: map.to_owned(),
        road_id: "c".into(),
        speed: SPEED,
        ahead: AHEAD,
        spacing: SPACING,
        prefix: "zr_ahead_".into(),
        confidence: "preview_confidence".into(),
        gnss_bias: bias,
        gnss_walk: 0.0,
        gnss_seed: 0,
        align,
    }
}

/// Every output (heights ahead, confidence, position, alignment offset and confidence).
fn outputs(reader: &mut MapReader) -> Vec<f64> {
    let refs: Vec<u32> = (0..AHEAD as u32 + 4).collect();
    let mut values = vec![0.0; refs.len()];
    reader.get_real(&refs, &mut values).unwrap();
    values
}

/// The profile at x: linear between the cell centres (computed here from the samples).
fn profile_at(heights: &[f64], x: f64) -> f64 {
    let c = (x / CELL).floor() as usize;
    let w = x / CELL - c as f64;
    heights[c] + w * (heights[c + 1] - heights[c])
}

/// Steps the reader from 0 to `until` s, feeding it `height(true position)`, and calls `check`
/// at every communication point.
fn drive(
    reader: &mut MapReader,
    until: f64,
    height: &dyn Fn(f64) -> f64,
    check: &mut dyn FnMut(f64, &[f64]),
) {
    reader.initialize(0.0, Some(until)).unwrap();
    let steps = (until / STEP).round() as u64;
    for k in 0..=steps {
        let t = k as f64 * STEP;
        reader.communication_point(t);
        reader
            .set_real(&[AHEAD as u32 + 4], &[height(SPEED * t)])
            .unwrap();
        let values = outputs(reader);
        check(t, &values);
        if k < steps {
            reader.do_step(t, STEP).unwrap();
        }
    }
}

#[test]
fn the_heights_ahead_are_the_profile_at_the_shifted_positions() {
    let (_folder, map, heights) = filled_map();
    let mut reader = MapReader::new("map", spec(&map, 1.5, None));
    let names: Vec<&str> = reader.ports().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names[0], "zr_ahead_0");
    assert_eq!(names[49], "zr_ahead_49");
    assert_eq!(names[50], "preview_confidence");
    let n = heights.len() as f64;
    let mean = heights.iter().sum::<f64>() / n;
    let relief = heights.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / n;
    let wiener = relief / (relief + SIGMA * SIGMA);
    let mut checked = 0;
    drive(&mut reader, 9.6, &|_| 0.0, &mut |t, values| {
        let x = SPEED * t + 1.5;
        if x + (AHEAD - 1) as f64 * SPEED * SPACING <= LENGTH {
            for (j, &value) in values[..AHEAD].iter().enumerate() {
                let xj = x + j as f64 * SPEED * SPACING;
                let expected = profile_at(&heights, xj);
                assert!(
                    (value - expected).abs() < 1e-12,
                    "t {t} s, j {j}: {value} m, expected {expected} m"
                );
            }
            assert!(
                (values[AHEAD] - wiener).abs() < 1e-12,
                "confidence {}",
                values[AHEAD]
            );
            assert!((values[AHEAD + 1] - x).abs() < 1e-9);
            checked += 1;
        } else {
            assert_eq!(values[AHEAD], 0.0, "t {t} s: the horizon leaves the map");
        }
    });
    assert!(checked > 9000, "{checked}");
    // A check of the expectation itself: the 2 mm cells weigh about 0.8 against class C's
    // high-passed relief (about 5 mm RMS).
    assert!((0.7..0.95).contains(&wiener), "{wiener}");
}

/// The same reader through the V2I server on 127.0.0.1 (the one client of the file and the
/// server): the same heights ahead and confidence, bit for bit, as from the file.
#[test]
fn through_the_server_the_reader_gives_what_the_file_gives() {
    let (folder, file, _) = filled_map();
    let server = roadmap::server::RunningServer::start(
        &folder.path().join("served.sqlite"),
        "127.0.0.1:0".parse().unwrap(),
        &roadmap::store::Options::default(),
    )
    .unwrap();
    let url = server.url();
    fill(&url);
    let run = |map: &str| {
        let mut reader = MapReader::new("map", spec(map, 1.5, None));
        let mut rows = Vec::new();
        drive(&mut reader, 2.0, &|_| 0.0, &mut |_, values| {
            rows.push(values.to_vec())
        });
        rows
    };
    let (from_file, from_server) = (run(&file), run(&url));
    server.stop().unwrap();
    assert_eq!(from_file.len(), 2001);
    assert!(
        from_file.iter().any(|r| r[AHEAD] > 0.5),
        "the file's map is read"
    );
    assert_eq!(from_file, from_server);
}

#[test]
fn no_map_gives_confidence_0() {
    let folder = tempfile::tempdir().unwrap();
    let empty = folder.path().join("empty.sqlite").display().to_string();
    let mut reader = MapReader::new("map", spec(&empty, 0.0, None));
    drive(&mut reader, 1.0, &|_| 0.0, &mut |_, values| {
        assert_eq!(values[AHEAD], 0.0);
        assert!(values[..AHEAD].iter().all(|&h| h == 0.0));
    });
    assert!(reader.view().is_none());
    // A map with another road only.
    let (_folder, map, _) = filled_map();
    let mut other = spec(&map, 0.0, None);
    other.road_id = "d".into();
    let mut reader = MapReader::new("map", other);
    drive(&mut reader, 0.5, &|_| 0.0, &mut |_, values| {
        assert_eq!(values[AHEAD], 0.0)
    });
}

#[test]
fn aligned_from_the_road_it_feels_the_vehicle_finds_its_gnss_error() {
    let (_folder, map, heights) = filled_map();
    let follow = FollowSpec::default();
    let mut reader = MapReader::new("map", spec(&map, 3.0, Some(follow)));
    let road = road();
    let mut first_fix = None;
    let mut errors = Vec::new();
    drive(
        &mut reader,
        9.0,
        &|x| road.height_at(x),
        &mut |t, values| {
            let confidence = values[AHEAD];
            if t < follow.length / SPEED {
                assert_eq!(confidence, 0.0, "t {t} s: no alignment yet");
                return;
            }
            if confidence > 0.0 {
                first_fix.get_or_insert(t);
                let offset = values[AHEAD + 2];
                assert!(
                    (offset + 3.0).abs() <= CELL,
                    "t {t} s: offset {offset} m, true -3 m"
                );
                // Not 1: the 40 m stretch is high-passed on its own, the map over 200 m, and the
                // filter's start and end transients differ (measured 0.946 at the first fix).
                assert!(
                    values[AHEAD + 3] > 0.9,
                    "alignment confidence {}",
                    values[AHEAD + 3]
                );
                for (j, &value) in values[..AHEAD].iter().enumerate() {
                    let xj = SPEED * t + j as f64 * SPEED * SPACING;
                    errors.push(value - profile_at(&heights, xj));
                }
            }
        },
    );
    let first_fix = first_fix.expect("never aligned");
    assert!(
        first_fix <= follow.length / SPEED + 2.0 * follow.interval,
        "{first_fix}"
    );
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    let n = heights.len() as f64;
    let relief = (heights.iter().map(|h| h * h).sum::<f64>() / n).sqrt();
    assert!(
        rms < 0.05 * relief,
        "error {rms} m against a relief of {relief} m"
    );
}

fn parse(keys: &str) -> Result<engine::experiment::Experiment, String> {
    let text = format!(
        "stop_time = 1.0\nstep = 1e-3\n[participants.map]\nkind = \"map\"\nmap = \"maps/m.sqlite\"\n\
         road_id = \"r\"\nspeed = 20.0\n{keys}\n"
    );
    engine::experiment::Experiment::parse(&text, std::path::Path::new("/x/e.toml"))
        .map_err(|e| e.to_string())
}

#[test]
fn an_experiment_file_names_the_map_and_bad_keys_are_refused_with_their_names() {
    let experiment =
        parse("ahead = 3\nspacing = 0.01\nprefix = \"zr_ahead_\"\nalign = { length = 30.0 }")
            .unwrap();
    let entry = experiment
        .participants
        .iter()
        .find(|p| p.name == "map")
        .unwrap();
    let spec = entry.spec_as::<MapSpec>().unwrap();
    assert_eq!(spec.map, "/x/maps/m.sqlite");
    assert_eq!(spec.confidence, "confidence");
    assert_eq!(spec.align.unwrap().length, 30.0);
    assert_eq!(spec.align.unwrap().interval, 0.5);
    let refused = |keys: &str, needle: &str| {
        let message = parse(keys)
            .err()
            .unwrap_or_else(|| panic!("accepted: {keys}"));
        assert!(message.contains(needle), "{keys}: {message}");
    };
    refused("ahead = 3\nspacing = 0.0", "spacing = 0 s: must be > 0");
    refused("ahead = 0\nspacing = 0.01", "ahead = 0");
    refused("ahead = 3\nspacing = 0.01\ngnss_walk = -1.0", "gnss_walk");
    refused(
        "ahead = 3\nspacing = 0.01\nconfidence = \"zr_ahead_1\"\nprefix = \"zr_ahead_\"",
        "same name",
    );
    refused("ahead = 3\nspacing = 0.01\ncolour = 1", "colour");
    refused(
        "ahead = 3\nspacing = 0.01\nalign = { length = -1.0 }",
        "align.length",
    );
}
