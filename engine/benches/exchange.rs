//! The master's hot paths besides the models: one communication point of the plant through the
//! C ABI (set the two inputs, read every Real output, fmi2DoStep), the same through the
//! `Participant` trait object the algorithms use, one CSV row of the skyhook experiment's seven
//! columns and one of `qcar simulate`'s 17 numbers.
//!
//! Needs the packaged plant: `cargo xtask fmu` first.

// A benchmark is no FMI entry point: a failure here may unwrap.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use engine::algorithm::{Column, Layout, Observer, RunInfo, Values};
use engine::importer::{Fmu, InstanceOptions};
use engine::participant::{Direction, Participant, PortType};
use engine::results::CsvWriter;
use engine::results::csv::{Cell, CsvFile};
use engine::system::PortId;

/// The plant FMU as `cargo xtask fmu` writes it: `$QCAR_BENCH_FMU`, else `fmu/QuarterCar.fmu`
/// in the target folder. (Packaging it from here would link both model crates, whose fmi2*
/// symbols clash in one optimised binary.)
fn plant_fmu() -> Fmu {
    let path = std::env::var_os("QCAR_BENCH_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            let target = std::env::var_os("CARGO_TARGET_DIR")
                .map_or_else(|| root.join("target"), |dir| root.join(dir));
            target.join("fmu").join("QuarterCar.fmu")
        });
    Fmu::open(&path)
        .unwrap_or_else(|e| panic!("{e} (run `cargo xtask fmu` first, or set QCAR_BENCH_FMU)"))
}

fn c_abi_point(c: &mut Criterion) {
    let fmu = plant_fmu();
    let mut plant = fmu
        .instantiate("plant", &InstanceOptions::default())
        .unwrap();
    let ports = plant.ports().to_vec();
    let reference = |name: &str| ports.iter().find(|p| p.name == name).unwrap().reference;
    let inputs = [reference("zr"), reference("F")];
    let outputs: Vec<u32> = ports
        .iter()
        .filter(|p| p.direction == Direction::Output && p.kind == PortType::Real)
        .map(|p| p.reference)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    // Long enough for every iteration criterion takes (1 ms steps, about 1e8 of them).
    plant.initialize(0.0, Some(1e6)).unwrap();
    let mut time = 0.0;
    c.bench_function(
        &format!(
            "plant point through the C ABI: set 2, get {}, fmi2DoStep 1 ms",
            outputs.len()
        ),
        |b| {
            b.iter(|| {
                plant.set_real(&inputs, &[0.01, 0.0]).unwrap();
                plant.get_real(&outputs, &mut values).unwrap();
                plant.do_step(time, 1e-3).unwrap();
                time += 1e-3;
                black_box(values[0])
            })
        },
    );
    let mut boxed: Box<dyn Participant> = Box::new(
        fmu.instantiate("plant2", &InstanceOptions::default())
            .unwrap(),
    );
    boxed.initialize(0.0, Some(1e6)).unwrap();
    let mut time = 0.0;
    c.bench_function(
        "plant fmi2DoStep 1 ms alone, through dyn Participant",
        |b| {
            b.iter(|| {
                boxed.do_step(time, 1e-3).unwrap();
                time += 1e-3;
            })
        },
    );
}

/// Rows of `reals` full-precision values, computed before timing, different every row.
fn csv_values(reals: usize) -> Vec<Vec<f64>> {
    (0..1024)
        .map(|k| {
            (0..reals)
                .map(|i| (k as f64 * 1e-3 * (i + 1) as f64).sin() * 0.1)
                .collect()
        })
        .collect()
}

/// The skyhook experiment's seven columns through `results::CsvWriter`, as `qcar run` writes
/// them (bench names start with `csv_row`: `cargo bench -p engine --bench exchange -- csv_row`).
fn csv_row(c: &mut Criterion) {
    let names = [
        "road.zr",
        "plant.zs",
        "plant.zu",
        "plant.zs_ddot",
        "plant.tire_force",
        "plant.susp_deflection",
        "controller.F",
    ];
    let layout = Layout {
        columns: names
            .iter()
            .enumerate()
            .map(|(slot, name)| Column {
                name: (*name).to_owned(),
                id: PortId {
                    participant: 0,
                    port: slot,
                },
                kind: PortType::Real,
                slot,
            })
            .collect(),
    };
    let mut writer = CsvWriter::new(std::io::sink(), "sink".to_owned(), Vec::new(), 1);
    let info = RunInfo {
        start: 0.0,
        stop: 1e6,
        step: 1e-3,
        steps: 1_000_000_000,
    };
    writer.started(&layout, &info).unwrap();
    let mut values = Values {
        reals: vec![0.0; names.len()],
        ..Values::default()
    };
    let rows = csv_values(names.len());
    let mut step = 0u64;
    c.bench_function(
        "csv_row: time and 7 Real columns, results::CsvWriter",
        |b| {
            b.iter(|| {
                step += 1;
                values
                    .reals
                    .copy_from_slice(&rows[step as usize % rows.len()]);
                writer
                    .observed(step, step as f64 * 1e-3, black_box(&values))
                    .unwrap();
            })
        },
    );
}

/// The row `qcar simulate QuarterCar.fmu` writes: time, the plant's 14 Real outputs and its 2
/// Boolean outputs (17 numbers), through the shared formatter `results::csv`.
fn csv_row_simulate(c: &mut Criterion) {
    let mut cells: Vec<Cell> = (0..14)
        .map(|slot| Cell {
            kind: PortType::Real,
            slot,
        })
        .collect();
    cells.extend((0..2).map(|slot| Cell {
        kind: PortType::Boolean,
        slot,
    }));
    let names: Vec<String> = (0..cells.len()).map(|i| format!("y{i}")).collect();
    let mut csv = CsvFile::new(std::io::sink());
    csv.header(names.iter().map(String::as_str).zip(cells.iter().copied()))
        .unwrap();
    let rows: Vec<Values> = csv_values(14)
        .into_iter()
        .map(|reals| Values {
            reals,
            booleans: vec![true, true],
            ..Values::default()
        })
        .collect();
    let mut step = 0u64;
    c.bench_function(
        "csv_row: time, 14 Real and 2 Boolean columns, qcar simulate's row",
        |b| {
            b.iter(|| {
                step += 1;
                let values = black_box(&rows[step as usize % rows.len()]);
                csv.row(step as f64 * 1e-3, values).unwrap();
            })
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = c_abi_point, csv_row, csv_row_simulate
}
criterion_main!(benches);
