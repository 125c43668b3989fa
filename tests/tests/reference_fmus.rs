//! The Modelica Association's Reference FMUs (FMI 2.0, `tests/data/reference-fmus/fmi2`), FMUs
//! nobody here wrote: `qcar simulate` runs every one, and its rows equal fmpy's on the same grid
//! to 1e-9. BouncingBall declares a derivative depending on a parameter (a warning, not a
//! refusal), Stair ends the simulation itself at 9 s, Feedthrough is driven by an input file with
//! continuous and discrete columns and a jump.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use cross_tool_tests::{python, qcar, run, script};

fn reference(name: &str) -> PathBuf {
    xtask::workspace_root()
        .join("tests/data/reference-fmus/fmi2")
        .join(format!("{name}.fmu"))
}

/// The numeric columns of a result CSV by name, time apart.
type Columns = (Vec<f64>, HashMap<String, Vec<f64>>);

/// A result CSV by column name; Booleans (`1`/`True`) as 1.0, Strings left out.
fn columns(path: &Path) -> Result<Columns> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().context("no header")?;
    let names: Vec<String> = header
        .split(',')
        .map(|n| n.trim_matches('"').to_owned())
        .collect();
    let mut values: Vec<Vec<Option<f64>>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (column, field) in values.iter_mut().zip(line.split(',')) {
            column.push(match field {
                "True" => Some(1.0),
                "False" => Some(0.0),
                text => text.parse().ok(),
            });
        }
    }
    let mut by_name = HashMap::new();
    for (name, column) in names.iter().zip(values) {
        if let Some(numbers) = column.into_iter().collect::<Option<Vec<f64>>>() {
            by_name.insert(name.clone(), numbers);
        }
    }
    let time = by_name.remove("time").context("no time column")?;
    Ok((time, by_name))
}

fn qcar_simulate(fmu: &Path, stop: f64, interval: f64, input: Option<&Path>, out: &Path) -> String {
    let mut command = Command::new(qcar());
    command
        .arg("simulate")
        .arg(fmu)
        .args(["--stop-time", &stop.to_string()])
        .args(["--output-interval", &interval.to_string()])
        .arg("--output-file")
        .arg(out);
    if let Some(input) = input {
        command.arg("--input-file").arg(input);
    }
    let output = command.output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(0), "{}: {stderr}", fmu.display());
    stderr
}

fn fmpy_simulate(
    fmu: &Path,
    stop: f64,
    interval: f64,
    input: Option<&Path>,
    out: &Path,
) -> Result<()> {
    let mut command = Command::new(python()?);
    command
        .arg(script("reference_fmpy.py"))
        .arg(fmu)
        .args([stop.to_string(), interval.to_string()])
        .arg(out);
    if let Some(input) = input {
        command.arg(input);
    }
    run(&mut command).map(|_| ())
}

/// Every column fmpy recorded equals qcar's, `shift` rows later in fmpy's file (fmpy records a
/// point after the step from it, so an output with direct feedthrough shows the inputs of the
/// point before; see the README's recording convention).
fn same_rows(ours: &Path, fmpy: &Path, shift: usize) -> Result<usize> {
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
        for row in 0..mine.len() - shift {
            let (a, b) = (mine[row], theirs[row + shift]);
            if !close(a, b) {
                bail!("{name} at t = {} s: {a} against fmpy's {b}", our_time[row]);
            }
        }
    }
    Ok(fmpy_columns.len())
}

#[test]
fn every_reference_fmu_runs_as_in_fmpy() {
    if let Err(missing) = python() {
        panic!("fmpy is needed (run bash .ci/run): {missing}");
    }
    let dir = tempfile::tempdir().unwrap();
    // (FMU, stop time s, output interval s): the DefaultExperiments' grids.
    for (name, stop, interval) in [
        ("BouncingBall", 3.0, 0.01),
        ("Dahlquist", 10.0, 0.1),
        ("Feedthrough", 2.0, 0.004),
        ("Resource", 1.0, 0.002),
        ("Stair", 10.0, 0.2),
        ("VanDerPol", 20.0, 0.01),
    ] {
        let fmu = reference(name);
        let ours = dir.path().join(format!("{name}_qcar.csv"));
        let theirs = dir.path().join(format!("{name}_fmpy.csv"));
        let stderr = qcar_simulate(&fmu, stop, interval, None, &ours);
        fmpy_simulate(&fmu, stop, interval, None, &theirs).unwrap();
        let compared = same_rows(&ours, &theirs, 0).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(compared >= 1, "{name}: no column compared");
        match name {
            "BouncingBall" => assert!(
                stderr.contains("warning [dependencies] variable \"der(v)\""),
                "{stderr}"
            ),
            "Stair" => {
                assert!(
                    stderr.contains("ended the simulation at t = 9 s"),
                    "{stderr}"
                );
                let (time, _) = columns(&ours).unwrap();
                assert_eq!(time.last(), Some(&9.0));
            }
            _ => {}
        }
    }
}

/// Feedthrough copies its inputs to its outputs: a continuous Real input is interpolated, the
/// discrete Real, Integer and Boolean inputs hold their last sample (1 between the samples 1 and
/// 1.5, not 1.2 at t = 0.6), and at t = 1 s, which the file has twice, the values after the jump
/// apply from 1 s on.
#[test]
fn feedthrough_follows_an_input_file_as_fmpy_does() {
    python().expect("fmpy is needed (run bash .ci/run)");
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "time,Float64_continuous_input,Float64_discrete_input,Int32_input,Boolean_input\n\
         0,0,1,0,0\n1,2,1.5,3,1\n1,5,4,7,0\n2,6,4,7,1\n",
    )
    .unwrap();
    let fmu = reference("Feedthrough");
    let ours = dir.path().join("qcar.csv");
    let theirs = dir.path().join("fmpy.csv");
    qcar_simulate(&fmu, 2.0, 0.1, Some(&input), &ours);
    fmpy_simulate(&fmu, 2.0, 0.1, Some(&input), &theirs).unwrap();
    assert_eq!(same_rows(&ours, &theirs, 1).unwrap(), 5);
    let (time, values) = columns(&ours).unwrap();
    let at = |name: &str, t: f64| {
        let row = time.iter().position(|&x| (x - t).abs() < 1e-9).unwrap();
        values[name][row]
    };
    assert!((at("Float64_continuous_output", 0.6) - 1.2).abs() < 1e-12);
    assert_eq!(at("Float64_discrete_output", 0.6), 1.0);
    assert_eq!(at("Float64_discrete_output", 1.0), 4.0);
    assert_eq!(at("Int32_output", 0.9), 0.0);
    assert_eq!(at("Int32_output", 1.0), 7.0);
    assert_eq!(at("Boolean_output", 1.0), 0.0);
    assert_eq!(at("Float64_continuous_output", 1.0), 5.0);
}
