//! The text files of a cross-check folder: the input signals, the options, the scripts that
//! reproduce the reference and the ReadMe.

use anyhow::{Context, Result, bail};
use std::path::Path;

use super::{Model, REL_TOL, START_TIME, STEP_SIZE, STOP_TIME, TOOL};
use crate::platform::Platform;

/// The plant's inputs: the thesis's road step, 0.1 m at 1 s (two rows at the same time are a
/// jump, for fmpy and qcar alike), and no actuator force: the passive car.
pub fn road_step_input() -> String {
    format!("time,zr,F\n{START_TIME},0,0\n1,0,0\n1,0.1,0\n{STOP_TIME},0.1,0\n")
}

/// `time` and `names` from a CSV whose header names its columns (qcar's result files).
pub fn select_columns(csv: &Path, names: &[&str]) -> Result<String> {
    let text =
        std::fs::read_to_string(csv).with_context(|| format!("reading {}", csv.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .with_context(|| format!("{} is empty", csv.display()))?
        .split(',')
        .map(|name| name.trim_matches('"'))
        .collect();
    let mut wanted = vec![column(&header, "time", csv)?];
    for name in names {
        wanted.push(column(&header, name, csv)?);
    }
    let mut out = std::iter::once("time")
        .chain(names.iter().copied())
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for line in lines.filter(|l| !l.is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        let row: Option<Vec<&str>> = wanted.iter().map(|&i| cells.get(i).copied()).collect();
        let row = row.with_context(|| format!("{}: a short row: {line}", csv.display()))?;
        out.push_str(&row.join(","));
        out.push('\n');
    }
    Ok(out)
}

fn column(header: &[&str], name: &str, csv: &Path) -> Result<usize> {
    match header.iter().position(|h| *h == name) {
        Some(index) => Ok(index),
        None => bail!("{} has no column {name} ({header:?})", csv.display()),
    }
}

/// `<Model>_ref.opt`.
pub fn options() -> String {
    format!(
        "StartTime, {START_TIME:?}\nStopTime, {STOP_TIME:?}\nStepSize, {STEP_SIZE:?}\nRelTol, \
         {REL_TOL:e}\n"
    )
}

/// The arguments of `qcar simulate` that write `<Model>_ref.csv` in the model's folder.
pub fn simulate_args(model: &Model) -> Vec<String> {
    let mut args: Vec<String> = [
        "simulate".to_owned(),
        format!("{}.fmu", model.name),
        "--start-time".to_owned(),
        format!("{START_TIME:?}"),
        "--stop-time".to_owned(),
        format!("{STOP_TIME:?}"),
        "--step-size".to_owned(),
        format!("{STEP_SIZE:?}"),
        "--output-interval".to_owned(),
        format!("{STEP_SIZE:?}"),
        "--relative-tolerance".to_owned(),
        format!("{REL_TOL:e}"),
        "--input-file".to_owned(),
        format!("{}_in.csv", model.name),
        "--output-file".to_owned(),
        format!("{}_ref.csv", model.name),
        "--output-variables".to_owned(),
    ]
    .into();
    args.extend(model.outputs.iter().map(|o| o.to_string()));
    args
}

/// `<Model>_cc.sh`: the reference again, with the `qcar` on PATH.
pub fn cc_sh(model: &Model) -> String {
    format!(
        "#!/bin/sh\n# Reproduces {name}_ref.csv with qcar (cargo install --path master, or \
         target/release/qcar).\ncd \"$(dirname \"$0\")\" && qcar {args}\n",
        name = model.name,
        args = simulate_args(model).join(" ")
    )
}

/// `<Model>_cc.bat`: the same on Windows, with `qcar.exe` on PATH.
pub fn cc_bat(model: &Model) -> String {
    format!(
        "@echo off\r\nrem Reproduces {name}_ref.csv with qcar.exe.\r\ncd /d \"%~dp0\"\r\n\
         qcar.exe {args}\r\n",
        name = model.name,
        args = simulate_args(model).join(" ")
    )
}

/// `ReadMe.txt`: what the FMU is, how the reference was made, and how far that was checked.
pub fn readme(model: &Model, platform: Platform, version: &str) -> String {
    let scenario = match model.name {
        "QuarterCar" => {
            "The quarter-car plant with its default parameters, passive (F = 0), on a road step \
             of 0.1 m at t = 1 s (QuarterCar_in.csv)."
        }
        _ => {
            "The suspension controller with its default law (skyhook, kb = -4000 N s/m), fed \
             with the QuarterCar reference's response to the road step \
             (SuspensionController_in.csv)."
        }
    };
    let checked = match platform {
        Platform::Linux64 => {
            "This folder's reference is what the linux64 binary computes; fmpy's simulation of \
             this folder stays inside the cross-check band at every sample (the project's \
             cross-check test)."
        }
        Platform::Win64 => {
            "The reference was computed with the linux64 binary; the project's tests run both \
             win64 binaries under wine (qcar.exe on the coupled skyhook_step experiment) and \
             find the Linux results to 1e-12 relative."
        }
        Platform::Darwin64 => {
            "The reference was computed with the linux64 binary; the darwin64 binary \
             (universal x86_64 + arm64) is built from the same sources but was not run by the \
             project's tests, which have no Mac."
        }
    };
    format!(
        "{name}.fmu, FMI 2.0 Co-Simulation, exported by {TOOL} {version}.\r\n\r\n\
         {scenario}\r\n\r\n\
         The reference {name}_ref.csv was computed by `qcar simulate` ({TOOL} {version}) with \
         communication steps of {STEP_SIZE} s from {START_TIME} s to {STOP_TIME} s, inputs \
         interpolated linearly between the rows of {name}_in.csv; {name}_cc.sh and \
         {name}_cc.bat repeat that run. {checked}\r\n",
        name = model.name
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_give_every_entry_fmpy_requires() {
        let text = options();
        for key in [
            "StartTime, 0.0",
            "StopTime, 5.0",
            "StepSize, 0.01",
            "RelTol, 1e-6",
        ] {
            assert!(text.lines().any(|l| l == key), "{key} missing in {text}");
        }
    }

    #[test]
    fn columns_are_chosen_by_name_after_time() {
        let dir = std::env::temp_dir().join(format!("xtask-columns-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let csv = dir.join("r.csv");
        std::fs::write(&csv, "\"time\",\"a\",\"b\"\n0,1,2\n0.5,3,4\n").unwrap();
        assert_eq!(
            select_columns(&csv, &["b"]).unwrap(),
            "time,b\n0,2\n0.5,4\n"
        );
        assert!(select_columns(&csv, &["c"]).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
