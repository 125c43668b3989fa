//! The Modelica Association's FMI 3 Reference FMUs (`tests/data/reference-fmus/fmi3`): `qcar
//! simulate` runs every one but Clocks, and its rows equal fmpy's on the same grid to 1e-9;
//! Clocks is refused, naming its clocks. fmpy writes an array output as one column of
//! space-separated values ("1 2 3"); it is compared element by element with qcar's `y[1]`,
//! `y[2]`, ... columns.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use cross_tool_tests::{python, qcar, run, script};

fn reference(name: &str) -> PathBuf {
    xtask::workspace_root()
        .join("tests/data/reference-fmus/fmi3")
        .join(format!("{name}.fmu"))
}

/// The numeric columns of a result CSV by name, time apart.
type Columns = (Vec<f64>, HashMap<String, Vec<f64>>);

fn number(field: &str) -> Option<f64> {
    match field {
        "True" => Some(1.0),
        "False" => Some(0.0),
        text => text.parse().ok(),
    }
}

/// A result CSV by column name; Booleans as 1.0/0.0, an array column `y` ("1 2 3") as `y[1]`,
/// `y[2]`, ...; text columns left out.
fn columns(path: &Path) -> Result<Columns> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().context("no header")?;
    let names: Vec<String> = header
        .split(',')
        .map(|n| n.trim_matches('"').to_owned())
        .collect();
    let mut values: Vec<Vec<Option<Vec<f64>>>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (column, field) in values.iter_mut().zip(line.split(',')) {
            let items: Option<Vec<f64>> = field.split_whitespace().map(number).collect();
            column.push(items.filter(|i| !i.is_empty()));
        }
    }
    let mut by_name = HashMap::new();
    for (name, column) in names.iter().zip(values) {
        let Some(rows) = column.into_iter().collect::<Option<Vec<Vec<f64>>>>() else {
            continue;
        };
        let width = rows.first().map_or(0, Vec::len);
        if width == 1 {
            by_name.insert(name.clone(), rows.iter().map(|r| r[0]).collect());
        } else {
            for k in 0..width {
                let element = rows.iter().map(|r| r.get(k).copied().unwrap_or(f64::NAN));
                by_name.insert(format!("{name}[{}]", k + 1), element.collect());
            }
        }
    }
    let time = by_name.remove("time").context("no time column")?;
    Ok((time, by_name))
}

fn qcar_simulate(fmu: &Path, stop: f64, interval: f64, extra: &[&str], out: &Path) -> String {
    let output = Command::new(qcar())
        .arg("simulate")
        .arg(fmu)
        .args(["--stop-time", &stop.to_string()])
        .args(["--output-interval", &interval.to_string()])
        .args(extra)
        .arg("--output-file")
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(0), "{}: {stderr}", fmu.display());
    stderr
}

fn fmpy(script_name: &str, fmu: &Path, stop: f64, interval: f64, out: &Path, extra: &[&str]) {
    let mut command = Command::new(python().unwrap());
    command
        .arg(script(script_name))
        .arg(fmu)
        .args([stop.to_string(), interval.to_string()])
        .arg(out)
        .args(extra);
    run(&mut command).unwrap();
}

/// Every numeric column fmpy recorded equals qcar's, row for row, to 1e-9 relative; returns
/// how many columns were compared.
fn same_rows(ours: &Path, fmpy: &Path) -> Result<usize> {
    let (our_time, our_columns) = columns(ours)?;
    let (fmpy_time, fmpy_columns) = columns(fmpy)?;
    if our_time.len() != fmpy_time.len() {
        bail!("{} rows against fmpy's {}", our_time.len(), fmpy_time.len());
    }
    for (a, b) in our_time.iter().zip(&fmpy_time) {
        if (a - b).abs() > 1e-9 * a.abs().max(1.0) {
            bail!("time {a} against fmpy's {b}");
        }
    }
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300);
    for (name, theirs) in &fmpy_columns {
        let mine = our_columns
            .get(name)
            .with_context(|| format!("no column {name}"))?;
        for (row, (&a, &b)) in mine.iter().zip(theirs).enumerate() {
            if !close(a, b) {
                bail!("{name} at t = {} s: {a} against fmpy's {b}", our_time[row]);
            }
        }
    }
    Ok(fmpy_columns.len())
}

/// (FMU, stop time s, output interval s, columns fmpy records): the DefaultExperiments' grids
/// (Feedthrough, Resource and StateSpace give no step: fmpy's 500 intervals).
const RUNS: [(&str, f64, f64, usize); 7] = [
    ("BouncingBall", 3.0, 0.01, 3),
    ("Dahlquist", 10.0, 0.1, 1),
    ("Feedthrough", 2.0, 0.004, 14),
    ("Resource", 1.0, 0.002, 1),
    ("Stair", 10.0, 0.2, 1),
    ("StateSpace", 10.0, 0.02, 3),
    ("VanDerPol", 20.0, 0.01, 2),
];

#[test]
fn every_fmi3_reference_fmu_runs_as_in_fmpy() {
    python().expect("fmpy is needed (run bash .ci/run)");
    let dir = tempfile::tempdir().unwrap();
    for (name, stop, interval, expected) in RUNS {
        let fmu = reference(name);
        let ours = dir.path().join(format!("{name}_qcar.csv"));
        let theirs = dir.path().join(format!("{name}_fmpy.csv"));
        let stderr = qcar_simulate(&fmu, stop, interval, &[], &ours);
        fmpy("reference_fmpy.py", &fmu, stop, interval, &theirs, &[]);
        let compared = same_rows(&ours, &theirs).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(compared, expected, "{name}: columns compared");
        match name {
            "Stair" => {
                assert!(
                    stderr.contains("ended the simulation at t = 9 s"),
                    "{stderr}"
                );
                assert_eq!(columns(&ours).unwrap().0.last(), Some(&9.0));
            }
            "Feedthrough" => {
                let text = std::fs::read_to_string(&ours).unwrap();
                let first = text.lines().nth(1).unwrap();
                // String_output and Binary_output (hexadecimal) copy their inputs' starts.
                assert!(first.ends_with(",\"Set me!\",\"666f6f\",1"), "{first}");
            }
            _ => {}
        }
    }
}

/// Roberts has a fixed internal step of 1 ms: with fmpy's simulate_fmu, which passes
/// t_(n+1) - t_n as the step (off from 0.01 s in the last bits), it takes different internal
/// steps and differs by 2.5e-5 relative (measured, y3 at 0.04001 s). Driven through fmpy's
/// FMI 3 importer with the step lengths qcar passes, it equals qcar's to 1e-9.
#[test]
fn roberts_runs_as_in_fmpy_with_the_same_step_lengths() {
    python().expect("fmpy is needed (run bash .ci/run)");
    let dir = tempfile::tempdir().unwrap();
    let fmu = reference("Roberts");
    let (ours, theirs) = (dir.path().join("qcar.csv"), dir.path().join("fmpy.csv"));
    // 100 steps of 0.01 s from the DefaultExperiment's start, 1e-5 s.
    let stop = 1e-5 + 1.0;
    qcar_simulate(&fmu, stop, 0.01, &[], &ours);
    fmpy("fmpy_fixed_steps.py", &fmu, stop, 0.01, &theirs, &[]);
    assert_eq!(same_rows(&ours, &theirs).unwrap(), 3);
}

/// With --use-event-mode, the FMUs that support Event Mode handle their events there, as
/// fmpy's use_event_mode does: BouncingBall's bounces, Stair's counter. fmpy samples an event
/// time twice (its script keeps the row after the event, the one qcar records). Stair asks to
/// terminate at 9 s from fmi3UpdateDiscreteStates; qcar stops there, fmpy takes one more step
/// (to 9.2 s) before it stops, so that last row of fmpy's is not compared.
#[test]
fn event_mode_runs_as_in_fmpy() {
    python().expect("fmpy is needed (run bash .ci/run)");
    let dir = tempfile::tempdir().unwrap();
    for (name, stop, interval, expected) in [
        ("BouncingBall", 3.0, 0.01, 3),
        ("Feedthrough", 2.0, 0.004, 14),
        ("StateSpace", 10.0, 0.02, 3),
    ] {
        let fmu = reference(name);
        let ours = dir.path().join(format!("{name}_qcar.csv"));
        let theirs = dir.path().join(format!("{name}_fmpy.csv"));
        qcar_simulate(&fmu, stop, interval, &["--use-event-mode"], &ours);
        fmpy(
            "reference_fmpy.py",
            &fmu,
            stop,
            interval,
            &theirs,
            &["--use-event-mode"],
        );
        let compared = same_rows(&ours, &theirs).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(compared, expected, "{name}");
    }
    let fmu = reference("Stair");
    let ours = dir.path().join("Stair_qcar.csv");
    let theirs = dir.path().join("Stair_fmpy.csv");
    let stderr = qcar_simulate(&fmu, 10.0, 0.2, &["--use-event-mode"], &ours);
    assert!(
        stderr.contains("ended the simulation at t = 9 s"),
        "{stderr}"
    );
    fmpy(
        "reference_fmpy.py",
        &fmu,
        10.0,
        0.2,
        &theirs,
        &["--use-event-mode"],
    );
    let (our_time, our_values) = columns(&ours).unwrap();
    let (fmpy_time, fmpy_values) = columns(&theirs).unwrap();
    assert_eq!(our_time.len(), 46);
    assert_eq!(fmpy_time.len(), 47);
    assert_eq!(our_time[..], fmpy_time[..46]);
    assert_eq!(our_values["counter"][..], fmpy_values["counter"][..46]);
}

#[test]
fn clocks_is_refused_naming_its_clocks() {
    let output = Command::new(qcar())
        .arg("simulate")
        .arg(reference("Clocks"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "the FMU has Clock variables (inClock1, inClock2, inClock3, outClock); qcar does not \
             support FMI 3 clocks, so it refuses the FMU"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("offers only Scheduled Execution"),
        "{stderr}"
    );
}
