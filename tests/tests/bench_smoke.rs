//! The bench runs (tiny sizes, one repetition: it measures nothing here, it only has to work),
//! and the sweep it measures gives, on any number of threads, exactly the runs one gets one at a
//! time through the ordinary master loop and its CSV writer.

use std::path::{Path, PathBuf};

use cross_tool_tests::fmus;
use engine::algorithm;
use engine::experiment::{Environment, Experiment};
use engine::importer::{Fmu, InstanceOptions};
use engine::participant::Participant;
use engine::results::CsvWriter;
use master::sweep::{Variation, sweep};
use xtask::bench::{BenchOptions, Verdict};

#[test]
fn the_bench_runs_every_item_at_tiny_sizes() {
    let options = BenchOptions {
        quick: true,
        repeats: 1,
        // The Python half needs the venv; without it the rows say "not measured".
        no_python: cross_tool_tests::python().is_err(),
        markdown: None,
        only: Vec::new(),
    };
    let table = xtask::bench::run(&options).unwrap();
    for item in ["1", "2", "3", "4", "5", "6", "15"] {
        assert!(
            table.rows.iter().any(|r| r.item == item),
            "no row for item {item}:\n{}",
            table.text()
        );
    }
    // The figures that do not depend on timing hold even at tiny sizes.
    let heap: Vec<_> = table
        .rows
        .iter()
        .filter(|r| r.figure.starts_with("heap held"))
        .collect();
    assert_eq!(heap.len(), 2);
    assert!(heap.iter().all(|r| r.verdict == Verdict::Met), "{heap:?}");
    let markdown = table.markdown();
    assert!(markdown.contains("| # | figure |"), "{markdown}");
    assert!(markdown.contains(&table.machine.cpu));
}

/// experiments/skyhook_step.toml, pointed at this test run's FMUs, 2 s long.
fn experiment(dir: &Path) -> PathBuf {
    let fmus = fmus();
    let source = xtask::workspace_root().join("experiments/skyhook_step.toml");
    let text = std::fs::read_to_string(source).unwrap();
    let plant = fmus.plant.as_ref().unwrap().display().to_string();
    let controller = fmus.controller.display().to_string();
    let text = text
        .replace("\"../target/fmu/QuarterCar.fmu\"", &format!("{plant:?}"))
        .replace(
            "\"../target/fmu/SuspensionController.fmu\"",
            &format!("{controller:?}"),
        )
        .replace("stop_time = 50.0", "stop_time = 2.0");
    let path = dir.join("skyhook.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// RMS and peak of `plant.zs_ddot` of one ordinary run, read back from its CSV.
fn single_run(experiment: &Experiment, kb: f64) -> (f64, f64, usize) {
    let mut variant = experiment.clone();
    let variation = Variation {
        instance: "controller".into(),
        variable: "kb".into(),
        values: vec![kb],
    };
    variant = master::sweep::with_start_value(&variant, &variation, kb);
    // Each FMU opened here, not through the sweep's loader.
    let open = |name: &str, path: &Path| {
        let fmu = Fmu::open(path).map_err(|e| e.to_string())?;
        let instance = fmu
            .instantiate(name, &InstanceOptions::default())
            .map_err(|e| e.to_string())?;
        Ok(Box::new(instance) as Box<dyn Participant>)
    };
    let assembled = variant.assemble(&Environment::new(&open)).unwrap();
    let (mut system, settings) = (assembled.system, assembled.settings);
    let mut writer = CsvWriter::new(Vec::new(), "memory".into(), vec!["plant.zs_ddot".into()], 1);
    algorithm::run(&mut system, &settings, &mut [&mut writer]).unwrap();
    let text = String::from_utf8(writer.into_inner().unwrap()).unwrap();
    let values: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let mean_square = values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64;
    let peak = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    (mean_square.sqrt(), peak, values.len())
}

#[test]
fn a_sweep_on_two_threads_gives_the_single_runs() {
    let dir = tempfile::tempdir().unwrap();
    let experiment = Experiment::read(&experiment(dir.path())).unwrap();
    let values = vec![-15000.0, -9000.0, -4000.0, -1000.0, 0.0];
    let variation = Variation {
        instance: "controller".into(),
        variable: "kb".into(),
        values: values.clone(),
    };
    let one = sweep(&experiment, &variation, "plant.zs_ddot", 1).unwrap();
    let two = sweep(&experiment, &variation, "plant.zs_ddot", 2).unwrap();
    assert_eq!(one.runs, two.runs, "the thread count changed a result");
    assert_eq!(two.threads, 2);
    for (run, kb) in two.runs.iter().zip(&values) {
        assert_eq!(run.value, *kb, "runs out of order");
        let (rms, peak, points) = single_run(&experiment, *kb);
        assert_eq!(run.points as usize, points);
        // The CSV holds the shortest text that reads back to the same f64: exact.
        assert_eq!(run.peak, peak, "kb = {kb}");
        assert!(
            (run.rms - rms).abs() <= 1e-12 * rms,
            "kb = {kb}: {} vs {rms}",
            run.rms
        );
    }
    // Skyhook damps the body: the largest gain gives the least body acceleration, and the
    // runs really differ (each one got its own gain).
    assert!(two.runs[0].rms < two.runs[4].rms, "{:?}", two.runs);
}
