//! Throughput figures for `cargo xtask bench`, one measurement per process so the orchestrator
//! can interleave them with `qcar` runs:
//!
//! - `throughput sweep EXPERIMENT RUNS THREADS STOP`: `RUNS` runs of the experiment through the
//!   real FMUs, the controller gain kb spread over [-15000, -1000], on `THREADS` threads.
//!
//! It prints `key value` lines. Run by `cargo bench` without arguments it does nothing (it
//! needs the packaged FMUs, which `cargo xtask bench` builds).

// A benchmark is no FMI entry point: a failure here may unwrap.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use engine::experiment::Experiment;
use master::sweep::{Variation, sweep};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    match words.as_slice() {
        ["sweep", experiment, runs, threads, stop] => run_sweep(
            Path::new(experiment),
            runs.parse().expect("RUNS"),
            threads.parse().expect("THREADS"),
            stop.parse().expect("STOP in s"),
        ),
        _ => eprintln!("usage: throughput sweep EXPERIMENT RUNS THREADS STOP"),
    }
}

fn run_sweep(experiment: &Path, runs: usize, threads: usize, stop: f64) {
    let mut experiment = Experiment::read(experiment).unwrap();
    experiment.stop_time = stop;
    let values: Vec<f64> = (0..runs)
        .map(|i| -15000.0 + 14000.0 * i as f64 / (runs.max(2) - 1) as f64)
        .collect();
    let variation = Variation {
        instance: "controller".to_owned(),
        variable: "kb".to_owned(),
        values,
    };
    let report = sweep(&experiment, &variation, "plant.zs_ddot", threads).unwrap();
    let best = report
        .runs
        .iter()
        .min_by(|a, b| a.rms.total_cmp(&b.rms))
        .expect("at least one run");
    println!("runs {}", report.runs.len());
    println!("threads {}", report.threads);
    println!("wall_s {}", report.wall.as_secs_f64());
    println!("runs_per_s {}", report.runs_per_second());
    println!("best_kb {} rms_zs_ddot {}", best.value, best.rms);
}
