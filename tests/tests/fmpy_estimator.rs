//! fmpy simulates RoadEstimator.fmu alone, with measurements from an input table: the outputs
//! equal, bit for bit, the estimator library fed the same measurements in Rust, and the whole
//! call sequence (FMU state, serialized state, reset) resumes bit-identically.

use cross_tool_tests::{fmus, python_json};
use fmu_estimator::model::{Estimator, EstimatorParams, Measurement};
use serde_json::Value;

const STEPS: usize = 400;
const WATCH: [&str; 4] = ["zr_hat", "zr_sigma", "zr_smoothed", "zr_smoothed_time"];

fn fmpy_run() -> Value {
    let fmu = fmus().estimator.to_string_lossy().into_owned();
    let steps = STEPS.to_string();
    let mut args = vec![
        fmu.as_str(),
        steps.as_str(),
        "0.001",
        "smoother_lag=0.1",
        "@0:zu_ddot=0.5",
        "@100:zu_ddot=-1.0",
        "@100:susp_deflection=0.002",
        "@250:zs_ddot=0.3",
        "--watch",
    ];
    args.extend_from_slice(&WATCH);
    python_json("call_sequence.py", &args).unwrap()
}

#[test]
fn fmpy_drives_the_estimator_as_the_library_runs() {
    let out = fmpy_run();
    let plain = &out["plain"];
    for key in ["resumed", "restored", "deserialized", "after_reset"] {
        assert_eq!(&out[key], plain, "{key} differs from the plain run");
    }
    let params = EstimatorParams {
        smoother_lag: 0.1,
        ..EstimatorParams::default()
    };
    let mut estimator = Estimator::new(params, 0.0).unwrap();
    let mut m = Measurement::default();
    for (n, row) in plain.as_array().unwrap().iter().enumerate() {
        match n {
            0 => m.zu_ddot = 0.5,
            100 => {
                m.zu_ddot = -1.0;
                m.susp_deflection = 0.002;
            }
            250 => m.zs_ddot = 0.3,
            _ => {}
        }
        estimator.set_measurement(m).unwrap();
        estimator.step(1e-3).unwrap();
        let e = estimator.estimate().unwrap();
        let expected = [e.x[4], e.sigma[4], e.smoothed, e.smoothed_time];
        for (k, want) in expected.iter().enumerate() {
            assert_eq!(
                row[k].as_f64().unwrap().to_bits(),
                want.to_bits(),
                "{} after step {n}",
                WATCH[k]
            );
        }
    }
    // The smoother runs 100 steps behind once it has them.
    let last = plain.as_array().unwrap().last().unwrap();
    assert!((last[3].as_f64().unwrap() - 0.3).abs() < 1e-9, "{last:?}");
}

#[test]
fn fmpy_simulate_runs_the_estimator() {
    let fmu = fmus().estimator.to_string_lossy().into_owned();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("estimator.csv");
    cross_tool_tests::run(
        std::process::Command::new(cross_tool_tests::venv_tool("fmpy").unwrap())
            .args([
                "simulate",
                &fmu,
                "--stop-time",
                "0.5",
                "--output-interval",
                "0.001",
            ])
            .arg("--output-file")
            .arg(&csv),
    )
    .unwrap();
    let (header, rows) = cross_tool_tests::read_csv(&csv).unwrap();
    assert!(header.iter().any(|h| h == "zr_hat"), "{header:?}");
    // 0 to 0.5 s every 1 ms; with no measurement the estimate stays at rest.
    assert_eq!(rows.len(), 501);
    let last = rows.last().unwrap();
    assert!((last[0] - 0.5).abs() < 1e-12);
    assert_eq!(last[1], 0.0, "zr_hat");
}
