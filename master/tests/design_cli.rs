//! `qcar design preview` prints the gains the controller FMU's preview law runs with.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use fmu_controller::laws::preview::design_preview;
use fmu_controller::lqr::{LqrWeights, Vehicle};

fn qcar(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The value after `name = ` on the line that starts with it, and its unit.
fn value(text: &str, name: &str) -> (f64, String) {
    let line = text
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("no line `{name} = ` in\n{text}"));
    let mut words = line[name.len() + 3..].split_whitespace();
    let v = words.next().unwrap().parse().unwrap();
    (v, words.next().unwrap().to_owned())
}

#[test]
fn design_preview_prints_the_library_gains_with_units() {
    let (ok, out, err) = qcar(&[
        "design",
        "preview",
        "--horizon",
        "7",
        "--preview-dt",
        "0.02",
        "--ms",
        "300",
    ]);
    assert!(ok, "{err}");
    let vehicle = Vehicle {
        ms: 300.0,
        ..Vehicle::DEFAULT
    };
    let design = design_preview(&vehicle, &LqrWeights::DEFAULT, 7, 0.02).unwrap();
    for (i, (k, unit)) in design
        .lqr
        .k
        .iter()
        .zip(["N/m", "N.s/m", "N/m", "N.s/m"])
        .enumerate()
    {
        let (printed, printed_unit) = value(&out, &format!("k{}", i + 1));
        assert!((printed - k).abs() <= 1e-6 * k.abs(), "k{}", i + 1);
        assert_eq!(printed_unit, unit);
    }
    for (j, kp) in design.gains.iter().enumerate() {
        let (printed, unit) = value(&out, &format!("kp_{j}"));
        assert!((printed - kp).abs() <= 1e-6 * kp.abs(), "kp_{j}");
        assert_eq!(unit, "N/m");
    }
    assert!(
        out.contains("7 road samples spaced 0.02 s (0.1200 s ahead)"),
        "{out}"
    );
    assert!(!out.contains("kp_7"), "{out}");
}

#[test]
fn design_preview_refuses_a_bad_spacing() {
    let (ok, _, err) = qcar(&["design", "preview", "--preview-dt", "0"]);
    assert!(!ok);
    assert!(err.contains("preview_dt"), "{err}");
    let (ok, _, err) = qcar(&["design", "preview", "--horizon", "0"]);
    assert!(!ok);
    assert!(err.contains("horizon"), "{err}");
}
