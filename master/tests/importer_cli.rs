//! `qcar info`, `validate` and `simulate` on an FMU made by another tool, run as a user would.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../../engine/tests/importer_support/mod.rs"]
mod importer_support;

mod cli_support;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

use cli_support::{decay_fmu, qcar, text};
use importer_support::{FmuFiles, GUID, Scratch, exact, scratch};

/// The CSV's header names and rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let content = fs::read_to_string(path).unwrap();
    assert!(content.ends_with('\n'), "the last row is complete");
    let mut lines = content.lines();
    let header = lines.next().unwrap();
    let names = header
        .split(',')
        .map(|n| n.trim_matches('"').to_owned())
        .collect();
    assert!(
        header
            .split(',')
            .all(|n| n.starts_with('"') && n.ends_with('"')),
        "{header}"
    );
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (names, rows)
}

#[test]
fn info_shows_the_model_its_capabilities_and_a_table_of_variables() {
    let (_dir, fmu) = decay_fmu("info");
    let out = qcar(&["info", fmu.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report = text(&out.stdout);
    for expected in [
        "  Model Name                decay\n",
        &format!("  GUID                      {GUID}\n"),
        "  FMI Type                  Co-Simulation\n",
        "  Platforms                 linux64\n",
        "  Generation Tool           gcc and a text editor\n",
        "  canGetAndSetFMUstate                     true\n",
        "  Stop Time                 2 s\n",
        "  Step Size                 0.01 s\n",
    ] {
        assert!(
            report.contains(expected),
            "{expected:?} missing from\n{report}"
        );
    }
    let row = |name: &str| {
        let line = report
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap();
        line.split_whitespace()
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        row("k"),
        ["k", "parameter", "Real", "1.0", "1/s", "decay", "rate"]
    );
    assert_eq!(row("n"), ["n", "input", "Integer", "0"]);
    assert_eq!(row("fail_time")[3], "1e300");
}

#[test]
fn validate_passes_a_good_fmu_and_lists_every_error_of_a_bad_one() {
    let (dir, fmu) = decay_fmu("validate");
    let out = qcar(&["validate", fmu.to_str().unwrap()]);
    assert!(out.status.success());
    assert_eq!(text(&out.stdout), "No problems found\n");

    let mut files = FmuFiles::decay();
    let xml = files.xml.take().unwrap();
    // y no longer listed among the outputs, and k is given an illegal initial.
    let xml = xml.replace("<Unknown index=\"4\" dependencies=\"3 8\"/>", "");
    let xml = xml.replace(
        "causality=\"parameter\" variability=\"fixed\" description=\"decay rate\"",
        "causality=\"parameter\" variability=\"fixed\" initial=\"calculated\" description=\"decay rate\"",
    );
    files.xml = Some(xml);
    let bad = files.write(&dir.join("bad.fmu"));
    let out = qcar(&["validate", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let report = text(&out.stdout);
    assert!(
        report
            .lines()
            .any(|l| l.starts_with("error [outputs]") && l.contains("\"y\"")),
        "{report}"
    );
    assert!(
        report
            .lines()
            .any(|l| l.starts_with("error [initial]") && l.contains("\"k\"")),
        "{report}"
    );
    assert!(text(&out.stderr).contains("error(s)"));
    // simulate runs it with a warning per rule, as fmpy would run it ...
    let out = qcar(&["simulate", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("warning [outputs] variable \"y\"")
            && stderr.contains("warning [initial] variable \"k\""),
        "{stderr}"
    );
    // ... and refuses it with --strict, with the errors listed.
    let out = qcar(&["simulate", bad.to_str().unwrap(), "--strict"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error [outputs]") && stderr.contains("error [initial]"),
        "{stderr}"
    );
}

#[test]
fn simulate_with_the_default_experiment_follows_the_exact_solution() {
    let (dir, fmu) = decay_fmu("simulate");
    let csv = dir.join("out.csv");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (names, rows) = read_csv(&csv);
    assert_eq!(names, ["time", "x", "y", "steps", "positive"]);
    // DefaultExperiment: 0 to 2 s in steps of 0.01 s.
    assert_eq!(rows.len(), 201);
    for (n, row) in rows.iter().enumerate() {
        let t = n as f64 * 0.01;
        assert_eq!(row[0], t, "time is start + n*h, not accumulated");
        assert!((row[1] - (-t).exp()).abs() < 1e-14, "x at {t}");
        assert!((row[2] - 2.0 * (-t).exp()).abs() < 1e-14);
        assert_eq!((row[3], row[4]), (n as f64, 1.0));
    }
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("in 200 steps of 0.01 s; 201 rows written to"),
        "{stderr}"
    );
}

#[test]
fn start_values_output_variables_and_intervals_are_honoured() {
    let (dir, fmu) = decay_fmu("start-values");
    let csv = dir.join("out.csv");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--start-time",
        "1",
        "--stop-time",
        "1.35",
        "--output-interval",
        "0.1",
        "--step-size",
        "0.025",
        "--start-values",
        "k",
        "3",
        "--output-variables",
        "steps",
        "k",
        "x",
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (names, rows) = read_csv(&csv);
    assert_eq!(names, ["time", "steps", "k", "x"]);
    // Rows every 4 steps, and the stop time itself (a shortened last step).
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(
        times,
        [
            1.0,
            1.0 + 4.0 * 0.025,
            1.0 + 8.0 * 0.025,
            1.0 + 12.0 * 0.025,
            1.35
        ]
    );
    assert_eq!(
        rows.iter().map(|r| r[1]).collect::<Vec<_>>(),
        [0.0, 4.0, 8.0, 12.0, 14.0]
    );
    for row in &rows {
        assert_eq!(row[2], 3.0);
        assert!((row[3] - (-3.0 * (row[0] - 1.0)).exp()).abs() < 1e-14);
    }
}

#[test]
fn input_files_drive_the_fmu_with_jumps_and_interpolation() {
    let (dir, fmu) = decay_fmu("inputs");
    let input = dir.join("in.csv");
    // u ramps from 0 to 1 over [0, 0.5] s, then jumps to 4; n holds 0 until 1 s, then 7.
    fs::write(
        &input,
        "\"time\",\"u\",\"n\"\n0,0,0\n0.5,1,0\n0.5,4,0\n1,4,7\n2,4,7\n",
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--output-interval",
        "0.05",
        "--input-file",
        input.to_str().unwrap(),
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (names, rows) = read_csv(&csv);
    assert_eq!(names[..3], ["time", "x", "y"]);
    for row in &rows {
        let (t, x, y) = (row[0], row[1], row[2]);
        // y = 2x + 3u + n: what the FMU was given at t.
        let given = y - 2.0 * x;
        let u = if t < 0.5 { 2.0 * t } else { 4.0 };
        let n = if t < 1.0 { 0.0 } else { 7.0 };
        assert!(
            (given - (3.0 * u + n)).abs() < 1e-12,
            "t = {t}: {given} vs {}",
            3.0 * u + n
        );
    }
    // After the jump the input is held over each step: closed form from t = 0.5 s on.
    let at = |t: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-12).unwrap()[1];
    let x_half = at(0.5);
    for t in [0.75, 1.0, 1.5, 2.0] {
        assert!(
            (at(t) - exact(x_half, 1.0, 4.0, t - 0.5)).abs() < 1e-13,
            "t = {t}"
        );
    }
}

fn failing_run(name: &str, mode: &str) -> (Output, PathBuf, Scratch) {
    let (dir, fmu) = decay_fmu(name);
    let csv = dir.join("out.csv");
    let out = qcar(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--output-interval",
        "0.1",
        "--start-values",
        "fail_mode",
        mode,
        "fail_time",
        "0.5",
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    (out, csv, dir)
}

#[test]
fn a_failing_step_ends_the_run_with_a_complete_csv_and_a_named_error() {
    let (out, csv, _dir) = failing_run("fail-error", "1");
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(
            "decay: fmi2DoStep failed at t = 0.5 s with status fmi2Error: \
             fmi2Error (logStatusError): failing on purpose at t = 0.5"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("decay.fmu"),
        "the FMU file is named: {stderr}"
    );
    let (_, rows) = read_csv(&csv);
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.1, 0.2, 0.30000000000000004, 0.4, 0.5]);
    for row in &rows {
        assert!((row[1] - (-row[0]).exp()).abs() < 1e-14);
    }

    let (out, csv, _dir) = failing_run("fail-fatal", "3");
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("with status fmi2Fatal"));
    assert_eq!(read_csv(&csv).1.len(), 6);
}

#[test]
fn a_discarded_step_ends_the_run_cleanly_at_the_last_good_time() {
    let (out, csv, _dir) = failing_run("fail-discard", "2");
    assert_eq!(
        out.status.code(),
        Some(2),
        "ended early: {}",
        text(&out.stderr)
    );
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("discarded the step at t = 0.5 s"),
        "{stderr}"
    );
    assert!(
        stderr.contains("[decay] fmi2Discard (logStatusError): failing on purpose"),
        "{stderr}"
    );
    assert_eq!(read_csv(&csv).1.last().unwrap()[0], 0.5);
}

#[test]
fn bad_arguments_are_named() {
    let (dir, fmu) = decay_fmu("bad-args");
    let fmu = fmu.to_str().unwrap();
    let error = |args: &[&str]| {
        let out = qcar(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        text(&out.stderr)
    };
    assert!(
        error(&["simulate", fmu, "--start-values", "k", "fast"]).contains("\"fast\" for \"k\"")
    );
    assert!(
        error(&["simulate", fmu, "--start-values", "zz", "1"]).contains("no variable named \"zz\"")
    );
    assert!(
        error(&["simulate", fmu, "--output-variables", "zz"]).contains("no variable named \"zz\"")
    );
    let interval = error(&[
        "simulate",
        fmu,
        "--output-interval",
        "0.1",
        "--step-size",
        "0.03",
    ]);
    assert!(interval.contains("not a whole multiple"), "{interval}");
    let input = dir.join("in.csv");
    fs::write(&input, "time,u\n0,0\n1,x\n").unwrap();
    let message = error(&["simulate", fmu, "--input-file", input.to_str().unwrap()]);
    assert!(
        message.contains("in.csv, line 3, column 2: \"x\" is not a number"),
        "{message}"
    );
    let missing = dir.join("missing.fmu");
    assert!(error(&["info", missing.to_str().unwrap()]).contains("missing.fmu"));
}

#[test]
fn without_a_default_experiment_the_run_is_one_second_in_500_intervals_to_standard_output() {
    let dir = scratch("no-experiment");
    let mut files = FmuFiles::decay();
    files.xml = files.xml.map(|xml| {
        xml.replace(
            r#"<DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>"#,
            "",
        )
    });
    let fmu = files.write(&dir.join("decay.fmu"));
    let out = qcar(&["simulate", fmu.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    assert_eq!(
        lines.next(),
        Some("\"time\",\"x\",\"y\",\"steps\",\"positive\"")
    );
    let times: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 501);
    for (n, t) in times.iter().enumerate() {
        assert_eq!(*t, n as f64 * (1.0 / 500.0));
    }
    assert!(text(&out.stderr).contains("rows written to standard output"));
}
