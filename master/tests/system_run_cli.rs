//! `qcar run` end to end on experiments that need no FMU (road sources only), and its errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

use std::process::Command;

fn qcar() -> Command {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
}

#[test]
fn a_road_only_experiment_runs_and_writes_its_csv() {
    let dir = tempfile::tempdir().unwrap();
    let experiment = dir.path().join("road.toml");
    std::fs::write(
        &experiment,
        "stop_time = 50.0\nstep = 0.01\n[roads.road]\nkind = \"steps\"\n\
         steps = [{ time = 1.0, height = 0.1 }, { time = 25.0, height = -0.1 }]\n\
         [output]\ninterval = 0.5\nvariables = [\"road.zr\"]\n",
    )
    .unwrap();
    let csv = dir.path().join("results/out.csv");
    let output = qcar()
        .arg("run")
        .arg(&experiment)
        .arg("--output-file")
        .arg(&csv)
        .args(["--stop-time", "30"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("to t = 30 s"), "{stderr}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], r#""time","road.zr""#);
    // 0, 0.5, ..., 30 s.
    assert_eq!(lines.len(), 1 + 61);
    assert_eq!(lines[2], "0.5,0.0");
    assert_eq!(lines[3], "1.0,0.1");
    assert_eq!(lines[50], "24.5,0.1");
    assert_eq!(lines[51], "25.0,0.0");
}

#[test]
fn a_missing_fmu_is_reported_with_the_experiment_line() {
    let dir = tempfile::tempdir().unwrap();
    let experiment = dir.path().join("bad.toml");
    std::fs::write(
        &experiment,
        "stop_time = 1.0\nstep = 0.01\n\n[fmus.plant]\npath = \"missing.fmu\"\n",
    )
    .unwrap();
    let output = qcar().arg("run").arg(&experiment).output().unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("bad.toml:4:"), "{stderr}");
    assert!(stderr.contains("cannot load FMU `plant`"), "{stderr}");
    assert!(stderr.contains("missing.fmu"), "{stderr}");
}

#[test]
fn a_closed_standard_error_ends_no_run() {
    // `qcar run ... 2>&1 | head -1`: once the reader has gone, every message qcar writes to
    // standard error fails. The run must still finish and write all its results.
    let dir = tempfile::tempdir().unwrap();
    let experiment = dir.path().join("road.toml");
    std::fs::write(
        &experiment,
        "stop_time = 20.0\nstep = 0.001\n[roads.road]\nkind = \"steps\"\n\
         steps = [{ time = 1.0, height = 0.1 }]\n\
         [output]\ninterval = 0.001\nvariables = [\"road.zr\"]\n",
    )
    .unwrap();
    let csv = dir.path().join("out.csv");
    let mut child = qcar()
        .arg("run")
        .arg(&experiment)
        .arg("--output-file")
        .arg(&csv)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 20_001);
    assert_eq!(text.lines().last(), Some("20.0,0.1"));
}
