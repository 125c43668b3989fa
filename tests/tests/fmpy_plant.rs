//! fmpy's FMU2Slave drives QuarterCar.fmu with a road set by the test: the outputs equal, bit
//! for bit, the plant library driven with the same inputs in Rust (same code, same call order),
//! and every way of resuming the run continues bit-identically.

use cross_tool_tests::{fmus, python_json};
use fmu_plant::model::{Params, Plant};
use serde_json::Value;

const H: f64 = 1e-3;
const STEPS: usize = 3000;
const UP: usize = 1000;
const DOWN: usize = 2000;
const WATCH: [&str; 6] = [
    "zs",
    "zu",
    "zs_ddot",
    "tire_force",
    "spring_force_raw",
    "airborne_time",
];

fn fmpy_run() -> Value {
    let fmu = fmus().plant.clone().unwrap().to_string_lossy().into_owned();
    let steps = STEPS.to_string();
    let up = format!("@{UP}:zr=0.1");
    let down = format!("@{DOWN}:zr=0");
    let mut args = vec![
        fmu.as_str(),
        steps.as_str(),
        "0.001",
        up.as_str(),
        down.as_str(),
        "--watch",
    ];
    args.extend_from_slice(&WATCH);
    python_json("call_sequence.py", &args).unwrap()
}

fn library_run() -> Vec<[f64; 6]> {
    let mut plant = Plant::new(Params::default(), 0.0).unwrap();
    let mut rows = Vec::new();
    for n in 0..STEPS {
        if n == UP {
            plant.set_road(0.1).unwrap();
        }
        if n == DOWN {
            plant.set_road(0.0).unwrap();
        }
        plant.step(H).unwrap();
        let o = plant.outputs();
        rows.push([
            o.zs,
            o.zu,
            o.zs_ddot,
            o.tire_force,
            o.spring_force_raw,
            o.airborne_time,
        ]);
    }
    rows
}

#[test]
fn fmpy_reproduces_the_library_bit_for_bit_and_resumes_identically() {
    let out = fmpy_run();
    let expected = library_run();
    let plain = out["plain"].as_array().unwrap();
    assert_eq!(plain.len(), STEPS);
    for (n, (row, want)) in plain.iter().zip(&expected).enumerate() {
        for (i, name) in WATCH.iter().enumerate() {
            let got = row[i].as_f64().unwrap();
            assert_eq!(
                got.to_bits(),
                want[i].to_bits(),
                "{name} at step {n}: {got} vs {}",
                want[i]
            );
        }
    }
    for key in ["resumed", "restored", "deserialized", "after_reset"] {
        assert_eq!(&out[key], &out["plain"], "{key} differs from the plain run");
    }
    let airborne = expected.last().unwrap()[5];
    assert!(
        airborne > 0.0,
        "the wheel leaves the road at the 0.1 m down-step"
    );
    assert!(expected.iter().all(|r| r[3] >= 0.0), "the road only pushes");
}

/// Bad parameters and inputs are refused with fmi2Error and a message naming them (at the set
/// when the declared range excludes the value, else at fmi2ExitInitializationMode); the
/// directional derivatives are the physics' partials at rest in contact (physics.md):
/// d zs''/dF = 1/ms, d zu''/dF = -1/mu, d zu''/d zr = kt/mu, d Ft/d zr = kt.
#[test]
fn fmpy_sees_bad_values_refused_by_name_and_exact_directional_derivatives() {
    let fmu = fmus().plant.clone().unwrap().to_string_lossy().into_owned();
    let out = python_json("plant_checks.py", &[&fmu]).unwrap();
    for (case, result) in out["bad"].as_object().unwrap() {
        let name = case.split('=').next().unwrap();
        assert!(!result["failed"].is_null(), "{case} was accepted");
        let messages: Vec<&str> = result["messages"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m.as_str().unwrap())
            .collect();
        assert!(
            messages
                .iter()
                .any(|m| m.contains(&format!("{name} ")) || m.contains(&format!("`{name}`"))),
            "{case}: no message names it: {messages:?}"
        );
    }
    let j = &out["jacobian"];
    let p = Params::default();
    let close = |key: &str, want: f64| {
        let got = j[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{key}: {got} vs {want}"
        );
    };
    close("dzs_ddot/dF", 1.0 / p.vehicle.ms);
    close("dzu_ddot/dF", -1.0 / p.vehicle.mu);
    close("dzu_ddot/dzr", p.vehicle.kt / p.vehicle.mu);
    close("dzs_ddot/dzr", 0.0);
    close("dtire_force/dzr", p.vehicle.kt);
    close("dtire_force/dF", 0.0);
    close("dzs/dzr", 0.0);
}
