//! The command line as a user trips over it (issue 13, items 5 and 6): negative numbers as
//! values, exit codes, one message for a start value of an output, `run` given an FMU, a
//! missing experiment file, a missing output folder, progress without `\r` in a log, Ctrl-C.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../../engine/tests/importer_support/mod.rs"]
mod importer_support;

mod cli_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cli_support::{decay_fmu, qcar, text};
use importer_support::exact;

/// A road-only experiment (no FMU needed) of `stop` s at 10 ms, a row every `interval` s.
fn road_experiment(dir: &Path, stop: f64, interval: f64) -> PathBuf {
    let experiment = dir.join("road.toml");
    std::fs::write(
        &experiment,
        format!(
            "stop_time = {stop:?}\nstep = 0.01\n[roads.road]\nkind = \"steps\"\n\
             steps = [{{ time = 1.0, height = 0.1 }}]\n\
             [output]\ninterval = {interval:?}\nvariables = [\"road.zr\"]\n"
        ),
    )
    .unwrap();
    experiment
}

#[test]
fn negative_numbers_are_values_as_in_fmpy() {
    let (dir, fmu) = decay_fmu("negative");
    let csv = dir.join("out.csv");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--start-values",
        "u",
        "-2",
        "--stop-time",
        "-5e-1",
        "--start-time",
        "-1",
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let content = std::fs::read_to_string(&csv).unwrap();
    let mut lines = content.lines();
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let x = names.iter().position(|n| *n == "\"x\"").unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.first().unwrap()[0], -1.0);
    assert_eq!(rows.last().unwrap()[0], -0.5);
    for row in &rows {
        // x(0) = 1, k = 1, u = -2 from t = -1 s.
        let expected = exact(1.0, 1.0, -2.0, row[0] + 1.0);
        assert!((row[x] - expected).abs() < 1e-12, "{row:?} vs {expected}");
    }
}

#[test]
fn usage_errors_exit_64_and_help_lists_the_exit_codes() {
    let out = qcar(&["simulate", "x.fmu", "--no-such-flag"]);
    assert_eq!(out.status.code(), Some(64), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("--no-such-flag"));
    let help = qcar(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    let help = text(&help.stdout);
    for code in ["Exit codes:", "  0 ", "  1 ", "  2 ", "  64 ", "  130 "] {
        assert!(help.contains(code), "{code} missing in\n{help}");
    }
}

#[test]
fn a_start_value_for_a_calculated_output_is_refused_once() {
    let (_dir, fmu) = decay_fmu("output-start");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--start-values",
        "y",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert_eq!(stderr.matches("output").count(), 1, "{stderr}");
    assert!(stderr.contains("`y` is an output"), "{stderr}");
}

#[test]
fn run_given_an_fmu_points_to_simulate() {
    let (_dir, fmu) = decay_fmu("run-fmu");
    let out = qcar(&["run", fmu.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("is an FMU, not an experiment file"),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!("qcar simulate {}", fmu.display())),
        "{stderr}"
    );
}

#[test]
fn a_missing_experiment_file_is_named_without_a_line() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nothere.toml");
    let out = qcar(&["run", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("nothere.toml"), "{stderr}");
    assert!(stderr.contains("No such file"), "{stderr}");
    assert!(!stderr.contains(":0"), "{stderr}");
}

#[test]
fn run_and_simulate_create_a_missing_output_folder_and_say_so() {
    let (dir, fmu) = decay_fmu("folders");
    let simulated = dir.join("new/simulate/out.csv");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--output-file",
        simulated.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(simulated.is_file());
    let folder = simulated.parent().unwrap().display().to_string();
    assert!(
        text(&out.stderr).contains(&format!("created the folder {folder}")),
        "{}",
        text(&out.stderr)
    );

    let experiment = road_experiment(&dir, 2.0, 0.01);
    let ran = dir.join("new/run/out.csv");
    let out = qcar(&[
        "run",
        experiment.to_str().unwrap(),
        "--output-file",
        ran.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(ran.is_file());
    let folder = ran.parent().unwrap().display().to_string();
    assert!(text(&out.stderr).contains(&format!("created the folder {folder}")));

    // An existing folder is not announced.
    let again = qcar(&[
        "run",
        experiment.to_str().unwrap(),
        "--output-file",
        ran.to_str().unwrap(),
    ]);
    assert!(again.status.success());
    assert!(!text(&again.stderr).contains("created the folder"));
}

/// The progress of a run long enough to print some (over 5 s of wall time), read from a pipe:
/// plain lines, no carriage return.
#[test]
fn progress_in_a_log_is_plain_lines() {
    let dir = tempfile::tempdir().unwrap();
    let experiment = road_experiment(dir.path(), 2.0e6, 1000.0);
    let csv = dir.path().join("out.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(["run", experiment.to_str().unwrap(), "--output-file"])
        .arg(&csv)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains('\r'), "{stderr:?}");
    let progress: Vec<&str> = stderr.lines().filter(|l| l.contains(" %, t = ")).collect();
    if progress.is_empty() {
        // A machine fast enough to run 2e8 steps in under 5 s prints none; the summary is
        // then all, and still plain.
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
    for line in progress {
        assert!(line.starts_with("qcar: "), "{line}");
        assert!(line.ends_with("s wall time)"), "{line}");
    }
}

/// Ctrl-C (SIGINT) ends a run with 130, a message, and every row written so far complete.
#[cfg(unix)]
#[test]
fn ctrl_c_ends_a_run_with_130_and_complete_rows() {
    let dir = tempfile::tempdir().unwrap();
    let experiment = road_experiment(dir.path(), 1.0e7, 0.01);
    let csv = dir.path().join("out.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(["run", experiment.to_str().unwrap(), "--output-file"])
        .arg(&csv)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until rows are being written (the handler is installed before the first row).
    let deadline = Instant::now() + Duration::from_secs(30);
    while std::fs::metadata(&csv).map_or(0, |m| m.len()) < 100_000 {
        assert!(Instant::now() < deadline, "no rows after 30 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let deadline = Instant::now() + Duration::from_secs(30);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            panic!("qcar did not stop within 30 s of SIGINT");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted at t = "), "{stderr}");
    let content = std::fs::read_to_string(&csv).unwrap();
    assert!(content.ends_with('\n'));
    let mut times = Vec::new();
    for line in content.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 2, "{line}");
        times.push(fields[0].parse::<f64>().unwrap());
    }
    assert!(times.len() > 1000);
    assert!(times.windows(2).all(|w| w[1] > w[0]));
}
