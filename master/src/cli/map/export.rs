//! `qcar map export`: a road's fused profile as CSV.

use std::path::PathBuf;

use anyhow::{Context, Result};

use super::{MapAddress, MapOptions, csv, range};

/// Arguments of `qcar map export`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub map: MapAddress,
    #[command(flatten)]
    pub options: MapOptions,
    #[arg(long)]
    pub road: String,
    /// Start of the stretch, m.
    #[arg(long)]
    pub from: Option<f64>,
    /// End of the stretch, m.
    #[arg(long)]
    pub to: Option<f64>,
    /// The CSV file (columns position_m, height_m, sigma_m, passes); standard output if absent.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Runs `qcar map export`.
pub fn run(args: &Args) -> Result<()> {
    let mut client = args.map.connect(&args.options)?;
    let profile = client.profile(&args.road, range(args.from, args.to)?)?;
    let text = csv::profile_csv(&profile);
    match &args.output {
        Some(path) => {
            std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
            crate::eprintln_or_drop!(
                "wrote {}: {} cells of {} m",
                path.display(),
                profile.positions.len(),
                profile.cell_size
            );
        }
        None => print!("{text}"),
    }
    Ok(())
}
