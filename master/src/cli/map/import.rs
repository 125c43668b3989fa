//! `qcar map import`: upload passes from files, through the same client a vehicle uses.

use std::path::PathBuf;

use anyhow::{Context, Result};
use roadmap::Pass;

use super::{MapAddress, MapOptions, csv};

/// Arguments of `qcar map import`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub map: MapAddress,
    #[command(flatten)]
    pub options: MapOptions,
    /// The road the passes drove.
    #[arg(long)]
    pub road: String,
    /// Pass files: .json (the body of POST /roads/{id}/passes) or .csv (columns position_m,
    /// height_m, sigma_m; the rest from --vehicle, --speed, --time).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Vehicle id of CSV passes.
    #[arg(long, default_value = "import")]
    pub vehicle: String,
    /// Speed of CSV passes, m/s.
    #[arg(long, default_value_t = 20.0)]
    pub speed: f64,
    /// Start time of CSV passes, s since 1970.
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
}

/// Runs `qcar map import`.
pub fn run(args: &Args) -> Result<()> {
    let mut client = args.map.connect(&args.options)?;
    for file in &args.files {
        let pass = read(file, args)?;
        let receipt = client
            .upload(&args.road, &pass)
            .with_context(|| format!("uploading {}", file.display()))?;
        println!(
            "{}: pass {} {}, offset {}, confidence {}, {} cells fused{}",
            file.display(),
            receipt.pass_id,
            receipt.status.as_str(),
            receipt
                .offset
                .map_or("none".to_owned(), |o| format!("{o:.3} m")),
            receipt
                .confidence
                .map_or("none".to_owned(), |c| format!("{c:.3}")),
            receipt.cells_fused,
            receipt.reason.map_or(String::new(), |r| format!(" ({r})"))
        );
    }
    Ok(())
}

fn read(file: &std::path::Path, args: &Args) -> Result<Pass> {
    if file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        let bytes = std::fs::read(file).with_context(|| format!("reading {}", file.display()))?;
        return roadmap::json::parse_object(&bytes)
            .with_context(|| format!("reading {}", file.display()));
    }
    let mut columns = csv::read_columns(file, &["position_m", "height_m", "sigma_m"])?.into_iter();
    let mut next = || columns.next().unwrap_or_default();
    Ok(Pass {
        vehicle_id: args.vehicle.clone(),
        time: args.time,
        speed: args.speed,
        positions: next(),
        heights: next(),
        sigmas: next(),
    })
}
