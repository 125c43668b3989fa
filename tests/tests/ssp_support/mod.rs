//! What the SSP and container cross-tool tests share: the coupled skyhook system as an
//! experiment file, `qcar` subcommands called as on the command line, results as columns, and
//! the agreement figures (relative error and the FMI cross-check band score).

// Each test binary that includes this module uses a part of it.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::Parser;
use cross_tool_tests::fmus;
use engine::crosscheck::{BandScore, band_score};
use serde_json::Value;

pub const STEP: f64 = 1e-3;
/// The thesis road (up 0.1 m at 1 s, down at 25 s), cut at 30 s: both steps and the lift-off.
pub const STOP: f64 = 30.0;
pub const UP: f64 = 1.0;
pub const DOWN: f64 = 25.0;
pub const HEIGHT: f64 = 0.1;

/// The coupled nonlinear plant + skyhook controller of thesis experiment 4.4 with `algorithm`.
pub fn write_experiment(folder: &Path, algorithm: &str) -> PathBuf {
    write_experiment_with(folder, algorithm, true)
}

/// As `write_experiment`, on the linear plant (`tire_liftoff` and `spring_lift` false) when
/// `nonlinear` is false.
pub fn write_experiment_with(folder: &Path, algorithm: &str, nonlinear: bool) -> PathBuf {
    let fmus = fmus();
    let plant = fmus.plant.clone().unwrap();
    let text = format!(
        r#"stop_time = {STOP:?}
step = {STEP:?}
algorithm = "{algorithm}"
connections = [
    "road.zr -> plant.zr",
    "plant.susp_deflection -> controller.susp_deflection",
    "plant.zs_dot -> controller.zs_dot",
    "plant.tire_deflection -> controller.tire_deflection",
    "plant.zu_dot -> controller.zu_dot",
    "plant.zs -> controller.zs",
    "controller.F -> plant.F",
]
[fmus.plant]
path = {plant:?}
[fmus.plant.start]
tire_liftoff = {nonlinear}
spring_lift = {nonlinear}
[fmus.controller]
path = {controller:?}
[fmus.controller.start]
law = 3
kb = -15000.0
[roads.road]
kind = "steps"
steps = [{{ time = {UP:?}, height = {HEIGHT:?} }}, {{ time = {DOWN:?}, height = {down:?} }}]
"#,
        controller = fmus.controller,
        down = -HEIGHT,
    );
    let variant = if nonlinear { "nonlinear" } else { "linear" };
    let path = folder.join(format!("skyhook_{variant}_{algorithm}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[derive(Debug, Parser)]
#[command(name = "qcar")]
enum Qcar {
    Run(master::cli::run::Args),
    Simulate(master::cli::simulate::Args),
    ExportSsp(master::cli::export_ssp::Args),
}

/// Runs `qcar ARGS...` as the command line would, in this process.
pub fn qcar(args: &[&str]) {
    let command = Qcar::try_parse_from(std::iter::once("qcar").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("qcar {args:?}: {e}"));
    let result = match &command {
        Qcar::Run(a) => master::cli::run::run(a),
        Qcar::Simulate(a) => master::cli::simulate::run(a),
        Qcar::ExportSsp(a) => master::cli::export_ssp::run(a),
    };
    if let Err(error) = result {
        panic!("qcar {args:?} failed: {error:#}");
    }
}

/// A results CSV (quoted header, time first) as columns by name.
pub struct Columns {
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl Columns {
    pub fn read_csv(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let names: Vec<String> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_owned())
            .collect();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        for line in lines.filter(|l| !l.trim().is_empty()) {
            for (column, field) in columns.iter_mut().zip(line.split(',')) {
                column.push(field.trim().parse().unwrap());
            }
        }
        Self {
            columns: names.into_iter().zip(columns).collect(),
        }
    }

    /// The JSON the test scripts print: `{"names": [...], "time": [...], "rows": [[...]]}`.
    pub fn from_json(value: &Value) -> Self {
        let f = |v: &Value| v.as_f64().unwrap();
        let names: Vec<String> = value["names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap().to_owned())
            .collect();
        let rows = value["rows"].as_array().unwrap();
        let mut columns = BTreeMap::new();
        columns.insert(
            "time".to_owned(),
            value["time"].as_array().unwrap().iter().map(f).collect(),
        );
        for (i, name) in names.iter().enumerate() {
            let column = rows.iter().map(|r| f(&r[i])).collect();
            columns.insert(name.clone(), column);
        }
        Self { columns }
    }

    pub fn get(&self, name: &str) -> &[f64] {
        self.columns
            .get(name)
            .unwrap_or_else(|| panic!("no column `{name}`"))
    }
}

/// How far `result` is from `reference`, sample by sample.
#[derive(Debug, Clone, Copy)]
pub struct Agreement {
    /// Largest |result - reference|.
    pub max_abs: f64,
    /// `max_abs` over the largest |reference| (the signal's scale).
    pub max_rel: f64,
    /// Samples that differ at all (bitwise).
    pub differing: usize,
    pub band: BandScore,
}

pub fn agreement(time: &[f64], reference: &[f64], result: &[f64]) -> Agreement {
    assert_eq!(
        reference.len(),
        result.len(),
        "different numbers of samples"
    );
    let scale = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let max_abs = reference
        .iter()
        .zip(result)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    let differing = reference
        .iter()
        .zip(result)
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    Agreement {
        max_abs,
        max_rel: if scale > 0.0 {
            max_abs / scale
        } else {
            max_abs
        },
        differing,
        band: band_score(time, reference, time, result).unwrap(),
    }
}

/// A fresh folder under the workspace's target directory, removed when dropped.
pub fn scratch(name: &str) -> tempfile::TempDir {
    let parent = xtask::workspace_root().join("target").join("test-scratch");
    std::fs::create_dir_all(&parent).unwrap();
    tempfile::Builder::new()
        .prefix(name)
        .tempdir_in(parent)
        .unwrap()
}

/// The system inputs `qcar export-ssp` sampled into the archive, `resources/inputs.csv`.
pub fn archive_inputs(ssp: &Path) -> String {
    let file = std::fs::File::open(ssp).unwrap();
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let mut entry = zip.by_name("resources/inputs.csv").unwrap();
    let mut text = String::new();
    std::io::Read::read_to_string(&mut entry, &mut text).unwrap();
    text
}
