//! `qcar map show`: what the map knows of a road, and a plot of its profile.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use roadmap::{PassStatus, Profile};

use super::{MapAddress, MapOptions, csv, range};
use crate::plot::{Figure, Panel, Series, Text};

/// Arguments of `qcar map show`.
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
    /// The true road, a CSV with columns position_m and height_m, drawn beside the map.
    #[arg(long, value_name = "CSV")]
    pub truth: Option<PathBuf>,
    /// The figure: .png or .svg.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Runs `qcar map show`.
pub fn run(args: &Args) -> Result<()> {
    let mut client = args.map.connect(&args.options)?;
    let range = range(args.from, args.to)?;
    let profile = client.profile(&args.road, range)?;
    let passes = client.passes(&args.road)?;
    let count = |s: PassStatus| passes.iter().filter(|p| p.status == s).count();
    println!("road {}: {} passes stored", args.road, passes.len());
    for status in [
        PassStatus::Reference,
        PassStatus::Aligned,
        PassStatus::Weak,
        PassStatus::NoOverlap,
    ] {
        println!("  {:<10} {}", status.as_str(), count(status));
    }
    print!("{}", summary(&profile));
    if let Some(output) = &args.output {
        let truth = match &args.truth {
            Some(path) => Some(read_truth(path)?),
            None => None,
        };
        let title = format!(
            "Road {}: the map after {} passes",
            args.road, profile.fused_passes
        );
        write_figure(&figure(&profile, truth.as_deref(), &title, range), output)?;
        println!("wrote {}", output.display());
    }
    Ok(())
}

/// Cells, extent, datum and sigmas of a profile, one fact a line.
pub fn summary(profile: &Profile) -> String {
    let n = profile.positions.len();
    if n == 0 {
        return "  no cells in this stretch\n".to_owned();
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let counts: Vec<f64> = profile.counts.iter().map(|&c| f64::from(c)).collect();
    format!(
        "  {n} cells of {} m from {:.2} m to {:.2} m, datum {:.3} m\n  sigma: mean {:.3} mm, largest {:.3} mm; passes per cell: mean {:.2}\n",
        profile.cell_size,
        profile.positions[0],
        profile.positions[n - 1],
        profile.datum,
        mean(&profile.sigmas) * 1e3,
        profile.sigmas.iter().copied().fold(0.0, f64::max) * 1e3,
        mean(&counts),
    )
}

/// (position m, height m) from a CSV with columns position_m and height_m.
pub fn read_truth(path: &Path) -> Result<Vec<(f64, f64)>> {
    let columns = csv::read_columns(path, &["position_m", "height_m"])?;
    Ok(columns[0]
        .iter()
        .copied()
        .zip(columns[1].iter().copied())
        .collect())
}

/// The profile plot: the true road (if given), the map and its +-2 sigma band, heights in mm.
pub fn figure(
    profile: &Profile,
    truth: Option<&[(f64, f64)]>,
    title: &str,
    range: Option<(f64, f64)>,
) -> Figure {
    let mm = |v: f64| v * 1e3;
    let line = |label: &str, k: f64| Series {
        label: Text::plain(label),
        points: profile
            .positions
            .iter()
            .zip(profile.heights.iter().zip(&profile.sigmas))
            .map(|(&x, (&h, &s))| (x, mm(h + k * s)))
            .collect(),
    };
    let mut series = Vec::new();
    if let Some(truth) = truth {
        let inside = |x: f64| range.is_none_or(|(a, b)| x >= a && x <= b);
        series.push(Series {
            label: Text::plain("true road"),
            points: truth
                .iter()
                .filter(|p| inside(p.0))
                .map(|&(x, h)| (x, mm(h)))
                .collect(),
        });
    }
    series.push(line("map", 0.0));
    series.push(line("map + 2 sigma", 2.0));
    series.push(line("map - 2 sigma", -2.0));
    Figure {
        title: Text::plain(title),
        x_label: Text::plain("distance along the road (m)"),
        panels: vec![Panel {
            y_label: Text::plain("road height (mm)"),
            series,
        }],
        x_range: range,
    }
}

/// Writes the figure as PNG or SVG by the file's extension.
pub fn write_figure(figure: &Figure, path: &Path) -> Result<()> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("png") => figure.write_png(path),
        Some("svg") => figure.write_svg(path),
        _ => bail!("{}: the figure is a .png or an .svg file", path.display()),
    }
    .with_context(|| format!("drawing {}", path.display()))
}
