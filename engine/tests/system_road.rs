//! Road sources against their formulas, and the ISO 8608 road against its PSD.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod system_mocks;

use std::f64::consts::PI;

use engine::algorithm::{self, Method, Settings};
use engine::participant::{Participant, PortType};
use engine::road::{
    Profile, RandomRoad, RandomRoadSpec, Road, RoadClass, RoadError, Step, Table, TableAxis,
};
use engine::system::System;
use system_mocks::Collect;

fn thesis_steps() -> Profile {
    Profile::Steps {
        steps: vec![
            Step {
                time: 1.0,
                height: 0.1,
            },
            Step {
                time: 25.0,
                height: -0.1,
            },
        ],
    }
}

/// The value read at the communication point of a step is the value after the jump, also when
/// n*h is not exactly the step time (3 * 0.3 = 0.8999999999999999).
#[test]
fn a_step_shows_at_its_own_communication_point() {
    for (h, up, down) in [(0.01, 1.0, 25.0), (0.3, 0.9, 24.9), (0.1, 1.0, 25.0)] {
        let profile = Profile::Steps {
            steps: vec![
                Step {
                    time: up,
                    height: 0.1,
                },
                Step {
                    time: down,
                    height: -0.1,
                },
            ],
        };
        let mut system = System::new();
        system
            .add(Box::new(Road::new("road", profile).unwrap()))
            .unwrap();
        let mut collect = Collect::default();
        let settings = Settings::fixed(Method::GaussSeidel, 0.0, 30.0, h);
        algorithm::run(&mut system, &settings, &mut [&mut collect]).unwrap();
        let zr = collect.series("road.zr");
        for (n, &z) in zr.iter().enumerate() {
            let t = n as f64 * h;
            let expected = if (up - t) > h / 2.0 || (t - down) > -h / 2.0 {
                0.0
            } else {
                0.1
            };
            assert_eq!(z, expected, "h = {h} s, n = {n}, t = {t} s");
        }
        assert!(collect.series("road.zr_dot").iter().all(|&v| v == 0.0));
    }
}

#[test]
fn thesis_steps_add_up() {
    let p = thesis_steps();
    assert_eq!(p.height(0.999), 0.0);
    // +0, not -0 (an empty f64 sum is -0.0, which a CSV would show as "-0.0").
    assert_eq!(p.height(0.5).to_bits(), 0.0f64.to_bits());
    assert_eq!(p.height(1.0), 0.1);
    assert_eq!(p.height(24.99), 0.1);
    assert_eq!(p.height(25.0), 0.0);
    assert_eq!(p.height(50.0), 0.0);
}

fn central_difference(p: &Profile, t: f64) -> f64 {
    let d = 1e-6;
    (p.height(t + d) - p.height(t - d)) / (2.0 * d)
}

#[test]
fn ramp_bump_and_pothole_follow_their_formulas() {
    let ramp = Profile::Ramp {
        start: 2.0,
        duration: 4.0,
        height: 0.2,
    };
    assert_eq!(ramp.height(1.0), 0.0);
    assert!((ramp.height(3.0) - 0.05).abs() < 1e-15);
    assert_eq!(ramp.height(7.0), 0.2);
    assert!((ramp.rate(3.0) - 0.05).abs() < 1e-15);
    assert_eq!(ramp.rate(6.5), 0.0);

    let (start, duration, height) = (1.0, 0.5, 0.08);
    let bump = Profile::Bump {
        start,
        duration,
        height,
    };
    assert_eq!(bump.height(0.9), 0.0);
    assert!((bump.height(start + duration / 2.0) - height).abs() < 1e-15);
    assert!((bump.height(start + duration / 4.0) - height / 2.0).abs() < 1e-15);
    assert!(bump.height(start + duration).abs() < 1e-15);
    // The area under a raised cosine is height * duration / 2 (trapezoid rule, 1e4 panels).
    let panels = 10_000;
    let dt = duration / panels as f64;
    let area: f64 = (0..panels)
        .map(|i| {
            let t = start + i as f64 * dt;
            (bump.height(t) + bump.height(t + dt)) * dt / 2.0
        })
        .sum();
    assert!((area - height * duration / 2.0).abs() < 1e-9, "{area}");
    for t in [1.05, 1.2, 1.25, 1.4] {
        assert!(
            (bump.rate(t) - central_difference(&bump, t)).abs() < 1e-6,
            "t = {t}"
        );
    }

    let pothole = Profile::Pothole {
        start: 2.0,
        duration: 0.1,
        depth: 0.05,
    };
    assert_eq!(pothole.height(1.999), 0.0);
    assert_eq!(pothole.height(2.0), -0.05);
    assert_eq!(pothole.height(2.05), -0.05);
    assert_eq!(pothole.height(2.1), 0.0);
    assert_eq!(pothole.rate(2.05), 0.0);
}

#[test]
fn bad_parameters_are_refused() {
    let bump = Profile::Bump {
        start: 0.0,
        duration: 0.0,
        height: 0.1,
    };
    assert!(matches!(Road::new("r", bump), Err(RoadError::Parameter(_))));
    let table = Table::new(TableAxis::Time, vec![0.0, 1.0, 1.0], vec![0.0; 3]);
    assert!(table.unwrap_err().to_string().contains("increase strictly"));
    let table = Table::new(
        TableAxis::Distance { speed: 0.0 },
        vec![0.0, 1.0],
        vec![0.0; 2],
    );
    assert!(table.unwrap_err().to_string().contains("speed"));
}

#[test]
fn tables_interpolate_linearly_by_time_and_by_distance() {
    let x = vec![0.0, 10.0, 20.0, 40.0];
    let z = vec![0.0, 0.1, -0.1, 0.0];
    let by_time = Profile::Table(Table::new(TableAxis::Time, x.clone(), z.clone()).unwrap());
    assert!((by_time.height(5.0) - 0.05).abs() < 1e-15);
    assert!((by_time.height(30.0) - -0.05).abs() < 1e-15);
    assert_eq!(by_time.height(-1.0), 0.0);
    assert_eq!(by_time.height(100.0), 0.0);
    assert!((by_time.rate(15.0) - -0.02).abs() < 1e-15);
    // At 5 m/s, distance 30 m is reached at 6 s; the rate is slope * speed.
    let speed = 5.0;
    let by_distance = Profile::Table(Table::new(TableAxis::Distance { speed }, x, z).unwrap());
    assert!((by_distance.height(6.0) - -0.05).abs() < 1e-15);
    assert!((by_distance.rate(6.0) - 0.005 * speed).abs() < 1e-15);
}

#[test]
fn a_csv_profile_is_read_with_header_and_comments_and_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("road.csv");
    std::fs::write(
        &path,
        "# measured\ndistance,height\n0,0\n\n2.0, 0.02 # a kerb\n4,0\n",
    )
    .unwrap();
    let table = Profile::Table(Table::read(&path, TableAxis::Distance { speed: 2.0 }).unwrap());
    assert!((table.height(0.5) - 0.01).abs() < 1e-15);
    std::fs::write(&path, "t,z\n0,0\n1,abc\n").unwrap();
    let error = Table::read(&path, TableAxis::Time).unwrap_err().to_string();
    assert!(error.contains("road.csv:3:"), "{error}");
}

#[test]
fn the_road_participant_has_two_outputs_and_no_inputs() {
    let mut road = Road::new("road", thesis_steps()).unwrap();
    let names: Vec<&str> = road.ports().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["zr", "zr_dot"]);
    assert!(road.ports().iter().all(|p| p.kind == PortType::Real));
    assert!(road.set_real(&[0], &[1.0]).is_err());
    let mut value = [0.0];
    assert!(road.get_real(&[7], &mut value).is_err());
    road.initialize(0.0, None).unwrap();
    road.do_step(0.0, 1.5).unwrap();
    let saved = road.save_state().unwrap();
    road.do_step(1.5, 30.0).unwrap();
    road.get_real(&[0], &mut value).unwrap();
    assert_eq!(value[0], 0.0);
    road.restore_state(&saved).unwrap();
    road.get_real(&[0], &mut value).unwrap();
    assert_eq!(value[0], 0.1);
}

#[test]
fn class_values_are_iso_8608_geometric_means() {
    let expected = [
        16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
    ];
    for (class, gd0) in RoadClass::ALL.iter().zip(expected) {
        assert!((class.gd0() - gd0 * 1e-6).abs() < 1e-18, "{class:?}");
    }
    assert_eq!(RoadClass::from_letter("c"), Some(RoadClass::C));
    assert_eq!(RoadClass::from_letter("Z"), None);
}

/// In-place radix-2 FFT, written here so the PSD check does not rely on the road's own code.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let angle = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (wr, wi) = ((angle * k as f64).cos(), (angle * k as f64).sin());
                let (a, b) = (start + k, start + k + len / 2);
                let (xr, xi) = (re[b] * wr - im[b] * wi, re[b] * wi + im[b] * wr);
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
            }
        }
        len <<= 1;
    }
}

/// Welch estimate of the one-sided PSD (Hann windows, half overlap) of heights sampled every
/// `dx` m: returns (frequency in cycles/m, PSD in m^3).
fn welch(z: &[f64], dx: f64, segment: usize) -> Vec<(f64, f64)> {
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let mut psd = vec![0.0; segment / 2];
    let mut count = 0;
    let mut start = 0;
    while start + segment <= z.len() {
        let mean = z[start..start + segment].iter().sum::<f64>() / segment as f64;
        let mut re: Vec<f64> = (0..segment)
            .map(|i| (z[start + i] - mean) * window[i])
            .collect();
        let mut im = vec![0.0; segment];
        fft(&mut re, &mut im);
        for k in 1..segment / 2 {
            psd[k] += 2.0 * dx * (re[k] * re[k] + im[k] * im[k]) / power;
        }
        count += 1;
        start += segment / 2;
    }
    (1..segment / 2)
        .map(|k| (k as f64 / (segment as f64 * dx), psd[k] / count as f64))
        .collect()
}

/// The synthesised profile's Welch PSD, averaged over octave bands, matches Gd(n) = Gd(n0)
/// (n/n0)^-2 integrated over the same band within 5 %; its variance matches the integral of Gd
/// over the synthesis band within 10 % (few long waves carry most of it).
#[test]
fn iso_8608_profile_has_the_class_psd() {
    let spec = RandomRoadSpec::class(RoadClass::C, 20.0, 42);
    let road = RandomRoad::new(spec).unwrap();
    let dx = 0.1;
    let samples = 1 << 17;
    let z: Vec<f64> = (0..samples)
        .map(|i| road.height_at(i as f64 * dx))
        .collect();
    let estimate = welch(&z, dx, 4096);
    let gd = |n: f64| spec.gd0 * (n / 0.1).powi(-2);
    let mut band = 0.05;
    while band * 2.0 <= 2.5 {
        let bins: Vec<&(f64, f64)> = estimate
            .iter()
            .filter(|(n, _)| *n >= band && *n < 2.0 * band)
            .collect();
        let measured: f64 = bins.iter().map(|(_, p)| p).sum::<f64>() / bins.len() as f64;
        let expected: f64 = bins.iter().map(|(n, _)| gd(*n)).sum::<f64>() / bins.len() as f64;
        let ratio = measured / expected;
        eprintln!("band {band} cycles/m: PSD ratio {ratio}");
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "band {band} cycles/m: ratio {ratio}"
        );
        band *= 2.0;
    }
    let (low, high) = spec.band;
    let integral = spec.gd0 * 0.1 * 0.1 * (1.0 / low - 1.0 / high);
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let variance = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
    let ratio = variance / integral;
    eprintln!("variance ratio {ratio}");
    assert!((ratio - 1.0).abs() < 0.10, "variance ratio {ratio}");
}

#[test]
fn iso_8608_road_is_reproducible_from_its_seed_and_starts_at_zero() {
    let make = |seed| RandomRoad::new(RandomRoadSpec::class(RoadClass::B, 15.0, seed)).unwrap();
    let (a, b, c) = (make(7), make(7), make(8));
    assert_eq!(a.height(0.0), 0.0);
    for t in [0.3, 1.7, 12.0] {
        assert_eq!(a.height(t).to_bits(), b.height(t).to_bits());
        assert_ne!(a.height(t), c.height(t));
        let d = 1e-6;
        let numeric = (a.height(t + d) - a.height(t - d)) / (2.0 * d);
        assert!(
            (a.rate(t) - numeric).abs() < 1e-6 * numeric.abs().max(1e-3),
            "t = {t}"
        );
    }
}
