//! The sensors participant: noise of the declared standard deviation around the true value plus
//! the bias, quantization to the LSB, the range, sample and hold at the rate, and the same bits
//! from the same seed.

#![allow(clippy::unwrap_used)]

use engine::participant::Participant;
use engine::sensors::{Sensors, SensorsSpec, SignalSpec};

fn signal(name: &str) -> SignalSpec {
    SignalSpec {
        name: name.to_owned(),
        output: None,
        sigma: 0.0,
        bias: 0.0,
        resolution: 0.0,
        rate: None,
        range: None,
    }
}

/// Sets the true value at each of `n` points (1 ms apart) and reads the measurement.
fn run(spec: SensorsSpec, n: usize, truth: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut s = Sensors::new("sensors", spec).unwrap();
    s.initialize(0.0, None).unwrap();
    (0..n)
        .map(|k| {
            s.communication_point(k as f64 * 1e-3);
            s.set_real(&[0], &[truth(k)]).unwrap();
            let mut y = [0.0];
            s.get_real(&[1], &mut y).unwrap();
            s.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            y[0]
        })
        .collect()
}

#[test]
fn white_noise_has_the_declared_sigma_around_truth_plus_bias() {
    let spec = SensorsSpec {
        seed: 3,
        rate: None,
        signals: vec![SignalSpec {
            sigma: 0.05,
            bias: 0.02,
            ..signal("a")
        }],
    };
    let n = 40_000;
    let y = run(spec, n, |k| (k as f64 * 0.01).sin());
    let e: Vec<f64> = y
        .iter()
        .enumerate()
        .map(|(k, v)| v - (k as f64 * 0.01).sin())
        .collect();
    let mean = e.iter().sum::<f64>() / n as f64;
    let sd = (e.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    // Standard errors: mean 0.05/200 = 2.5e-4, sd 0.05/sqrt(2n) = 1.8e-4; bounds at 4 of them.
    assert!((mean - 0.02).abs() < 1e-3, "mean {mean}");
    assert!((sd - 0.05).abs() < 7e-4, "sd {sd}");
    // White: the lag-1 correlation is within 4/sqrt(n) of 0.
    let r1 = e
        .windows(2)
        .map(|w| (w[0] - mean) * (w[1] - mean))
        .sum::<f64>()
        / (n as f64 * sd * sd);
    assert!(r1.abs() < 4.0 / (n as f64).sqrt(), "lag-1 correlation {r1}");
}

#[test]
fn quantization_range_and_sample_and_hold() {
    let spec = SensorsSpec {
        seed: 1,
        rate: Some(100.0),
        signals: vec![SignalSpec {
            resolution: 0.01,
            range: Some([-0.5, 0.5]),
            ..signal("a")
        }],
    };
    let y = run(spec, 100, |k| k as f64 * 0.0123 - 0.3);
    // 100 Hz against 1 kHz points: each sample is held for 10 points, taken at k = 0, 10, ...
    for (k, v) in y.iter().enumerate() {
        let sample = k / 10 * 10;
        let truth = (sample as f64 * 0.0123 - 0.3).clamp(-0.5, 0.5);
        assert!(
            (v - (truth / 0.01).round() * 0.01).abs() < 1e-12,
            "point {k}: {v}"
        );
        assert!(((v / 0.01).round() * 0.01 - v).abs() < 1e-12);
    }
    assert_eq!(*y.last().unwrap(), 0.5, "clipped to the range");
}

#[test]
fn the_same_seed_gives_the_same_bits_and_another_seed_other_noise() {
    let spec = |seed| SensorsSpec {
        seed,
        rate: None,
        signals: vec![SignalSpec {
            sigma: 1.0,
            ..signal("a")
        }],
    };
    let a = run(spec(5), 500, |_| 0.0);
    let b = run(spec(5), 500, |_| 0.0);
    let c = run(spec(6), 500, |_| 0.0);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.iter().zip(&c).filter(|(x, y)| x == y).count() < 5);
}

#[test]
fn a_restored_state_continues_bit_for_bit() {
    let spec = SensorsSpec {
        seed: 9,
        rate: Some(250.0),
        signals: vec![SignalSpec {
            sigma: 0.1,
            ..signal("a")
        }],
    };
    let mut s = Sensors::new("sensors", spec).unwrap();
    s.initialize(0.0, None).unwrap();
    let read = |s: &mut Sensors, k: usize| {
        s.communication_point(k as f64 * 1e-3);
        s.set_real(&[0], &[k as f64]).unwrap();
        let mut y = [0.0];
        s.get_real(&[1], &mut y).unwrap();
        s.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        y[0]
    };
    for k in 0..7 {
        read(&mut s, k);
    }
    let snapshot = s.save_state().unwrap();
    let first: Vec<f64> = (7..30).map(|k| read(&mut s, k)).collect();
    s.restore_state(&snapshot).unwrap();
    let again: Vec<f64> = (7..30).map(|k| read(&mut s, k)).collect();
    assert_eq!(first, again);
    assert!(
        s.restore_state(&engine::participant::Snapshot(vec![1, 2, 3]))
            .is_err()
    );
}

#[test]
fn bad_sensor_descriptions_are_refused_with_their_name() {
    let bad = SensorsSpec {
        seed: 1,
        rate: None,
        signals: vec![SignalSpec {
            sigma: -1.0,
            ..signal("zs_ddot")
        }],
    };
    let message = Sensors::new("s", bad).unwrap_err().to_string();
    assert!(
        message.contains("zs_ddot") && message.contains("sigma"),
        "{message}"
    );
}

#[test]
fn an_experiment_file_names_the_sensors_kind() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("exp.toml");
    std::fs::write(
        &path,
        "stop_time = 1.0\nstep = 1e-3\n[participants.sensors]\nkind = \"sensors\"\nseed = 1\n\
         signals = [{ name = \"x\", sigma = 0.1, colour = 1 }]\n",
    )
    .unwrap();
    let error = engine::experiment::Experiment::read(&path)
        .unwrap_err()
        .to_string();
    assert!(error.contains("colour") && error.contains(":6"), "{error}");
}
