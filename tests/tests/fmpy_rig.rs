//! The virtual rig through other tools: fmpy's FMU2Slave sets `actuator` and `road_actuator` to
//! hydraulic (Enumeration value 2) and drives QuarterCar.fmu with a force and a road step; the
//! outputs equal the plant library with the same parameters bit for bit, and every way of
//! resuming the run (FMU state, serialized state, reset) continues bit-identically. `qcar
//! simulate` takes the same start values by item name and gives the same numbers.

use std::process::Command;

use cross_tool_tests::{fmus, python_json};
use fmu_plant::model::{ActuatorModel, Params, Plant};
use serde_json::Value;

const H: f64 = 1e-3;
const STEPS: usize = 1500;
const FORCE_AT: usize = 200;
const ROAD_AT: usize = 500;
const WATCH: [&str; 6] = [
    "zs",
    "zu",
    "zs_ddot",
    "actuator_force",
    "pan_position",
    "tire_force",
];

fn params() -> Params {
    Params {
        actuator: ActuatorModel::Hydraulic,
        road_actuator: ActuatorModel::Hydraulic,
        ..Params::default()
    }
}

fn library_run() -> Vec<[f64; 6]> {
    let mut plant = Plant::new(params(), 0.0).unwrap();
    (0..STEPS)
        .map(|n| {
            if n == FORCE_AT {
                plant.set_force(6000.0).unwrap();
            }
            if n == ROAD_AT {
                plant.set_road(0.1).unwrap();
            }
            plant.step(H).unwrap();
            let o = plant.outputs();
            [
                o.zs,
                o.zu,
                o.zs_ddot,
                o.actuator_force,
                o.pan_position,
                o.tire_force,
            ]
        })
        .collect()
}

#[test]
fn fmpy_drives_the_hydraulic_rig_as_the_library_does_and_resumes_identically() {
    let fmu = fmus().plant.clone().unwrap().to_string_lossy().into_owned();
    let steps = STEPS.to_string();
    let force = format!("@{FORCE_AT}:F=6000");
    let road = format!("@{ROAD_AT}:zr=0.1");
    let mut args = vec![
        fmu.as_str(),
        steps.as_str(),
        "0.001",
        "actuator=2",
        "road_actuator=2",
        force.as_str(),
        road.as_str(),
        "--watch",
    ];
    args.extend_from_slice(&WATCH);
    let out: Value = python_json("call_sequence.py", &args).unwrap();
    let expected = library_run();
    let plain = out["plain"].as_array().unwrap();
    assert_eq!(plain.len(), STEPS);
    for (n, (row, want)) in plain.iter().zip(&expected).enumerate() {
        for (i, name) in WATCH.iter().enumerate() {
            let got = row[i].as_f64().unwrap();
            assert_eq!(got.to_bits(), want[i].to_bits(), "{name} at step {n}");
        }
    }
    for key in ["resumed", "restored", "deserialized", "after_reset"] {
        assert_eq!(&out[key], &out["plain"], "{key} differs from the plain run");
    }
    // The rig shaped the run: the 6 kN command is cut at 2000 psi x 3.35 cm2 = 4.62 kN and
    // the pan arrives late.
    let peak = expected.iter().map(|r| r[3]).fold(0.0, f64::max);
    assert!((peak - params().rig.force_limit()).abs() < 1e-6, "{peak} N");
    assert!(expected[ROAD_AT][4] < 0.01, "{} m", expected[ROAD_AT][4]);
}

#[test]
fn qcar_simulate_takes_the_rig_by_item_name() {
    let fmu = fmus().plant.clone().unwrap();
    let dir = std::env::temp_dir().join(format!("qcar-rig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("in.csv");
    let output = dir.join("out.csv");
    // Inputs at the communication points, as the library run sets them.
    let t = |n: usize| n as f64 * H;
    std::fs::write(
        &input,
        format!(
            "time,zr,F\n0,0,0\n{f0},0,0\n{f0},0,6000\n{r0},0,6000\n{r0},0.1,6000\n{end},0.1,6000\n",
            f0 = t(FORCE_AT),
            r0 = t(ROAD_AT),
            end = t(STEPS)
        ),
    )
    .unwrap();
    let qcar = cross_tool_tests::qcar();
    let status = Command::new(qcar)
        .arg("simulate")
        .arg(&fmu)
        .args(["--start-values", "actuator", "hydraulic"])
        .args(["--start-values", "road_actuator", "hydraulic"])
        .args(["--stop-time", &t(STEPS).to_string(), "--step-size", "0.001"])
        .args(["--output-interval", "0.001"])
        .arg("--input-file")
        .arg(&input)
        .arg("--output-file")
        .arg(&output)
        .args(["--output-variables", "actuator_force", "pan_position"])
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&output).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let expected = library_run();
    assert_eq!(rows.len(), STEPS + 1);
    for (n, want) in expected.iter().enumerate() {
        let row = &rows[n + 1];
        assert!(
            (row[1] - want[3]).abs() <= 1e-9 * 5000.0,
            "F at {n}: {row:?}"
        );
        assert!((row[2] - want[4]).abs() <= 1e-12, "pan at {n}: {row:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
