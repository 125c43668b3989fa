//! `qcar fleet EXP.toml --output-dir DIR`: the fleet study (see [`crate::fleet`]): K vehicles
//! learn the road one after another; summary.csv, the learning curve, comfort against handling
//! and report.md in DIR, every run's experiment file and CSV in DIR/runs.

use std::path::PathBuf;

use anyhow::Context;

use crate::fleet::{self, figures, report, spec::FleetSpec, summary};

/// Arguments of `qcar fleet`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The fleet study file (TOML), e.g. experiments/fleet_iso_c.toml.
    pub experiment: PathBuf,
    /// Where the summary, the figures, the report and the runs go.
    #[arg(long)]
    pub output_dir: PathBuf,
    /// Threads (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Vehicles, instead of the file's `vehicles`.
    #[arg(long)]
    pub vehicles: Option<usize>,
    /// Road length in m, instead of the file's `length`.
    #[arg(long)]
    pub length: Option<f64>,
}

/// Runs `qcar fleet`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut spec = FleetSpec::read(&args.experiment)?;
    if let Some(k) = args.vehicles {
        spec.vehicles = k;
    }
    if let Some(length) = args.length {
        spec.length = length;
    }
    spec.validate()?;
    let dir = &args.output_dir;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot make {}", dir.display()))?;
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.clone());
    let threads = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    crate::eprintln_or_drop!(
        "fleet: {} vehicles, {} m of the {} at {} m/s, GNSS {:?} m, {} threads, into {}",
        spec.vehicles,
        spec.length,
        spec.road_description(),
        spec.speed,
        spec.gnss_errors,
        threads,
        dir.display()
    );
    let result = fleet::run(&spec, &dir, threads)?;
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
    };
    write("summary.csv", &summary::to_csv(&result.rows))?;
    figures::write(&result.rows, &spec.gnss_errors, &dir)?;
    let text = report::report(&spec, &result.rows, result.wall, result.runs);
    write("report.md", &text)?;
    crate::eprintln_or_drop!(
        "fleet: {} runs in {:.1} s wall time; summary.csv, learning_curve.svg, comfort_handling.svg, report.md in {}",
        result.runs,
        result.wall,
        dir.display()
    );
    Ok(())
}
