//! The summary of the fleet study: one row per vehicle, controller and GNSS level, the metrics
//! computed from each run's CSV (`master::metrics`), and the summary's CSV.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::metrics::signal::peak_abs;
use crate::metrics::{RunMetrics, Trace};

/// The summary's columns, in order; units in the names.
pub const COLUMNS: [&str; 13] = [
    "vehicle",
    "controller",
    "road_class",
    "gnss_error_m",
    "wk_rms_m_s2",
    "vdv_m_s1_75",
    "rms_zs_ddot_m_s2",
    "peak_zs_ddot_m_s2",
    "rms_dynamic_tire_load_n",
    "peak_susp_travel_m",
    "ms_kg",
    "mean_preview_confidence",
    "csv",
];

/// The figures of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// m/s^2, ISO 2631-1 Wk-weighted.
    pub wk_rms: f64,
    /// m/s^1.75.
    pub vdv: f64,
    /// m/s^2.
    pub rms_zs_ddot: f64,
    /// m/s^2.
    pub peak_zs_ddot: f64,
    /// N.
    pub rms_dynamic_tire_load: f64,
    /// m.
    pub peak_susp_travel: f64,
    /// Mean of `map.preview_confidence` over the run (preview runs only).
    pub mean_confidence: Option<f64>,
}

impl Figures {
    /// From the run's CSV, over its first `end` s (the road of the study; a learning run
    /// drives on while its smoother finishes).
    pub fn from_csv(path: &Path, end: f64) -> anyhow::Result<Self> {
        let trace = Trace::read_csv(path)
            .with_context(|| format!("reading {}", path.display()))?
            .until(end);
        let metrics = RunMetrics::compute(&trace, &crate::cli::thesis::columns(), &[])
            .with_context(|| format!("metrics of {}", path.display()))?;
        let accel = trace.column("plant.zs_ddot")?;
        let mean_confidence = trace
            .column("map.preview_confidence")
            .ok()
            .map(|c| c.iter().sum::<f64>() / c.len().max(1) as f64);
        Ok(Self {
            wk_rms: metrics.wk_rms_zs_ddot,
            vdv: metrics.vdv_zs_ddot,
            rms_zs_ddot: metrics.rms_zs_ddot,
            peak_zs_ddot: peak_abs(accel),
            rms_dynamic_tire_load: metrics.rms_dynamic_tire_force,
            peak_susp_travel: metrics.peak_susp_travel,
            mean_confidence,
        })
    }
}

/// One row of the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub vehicle: usize,
    pub controller: &'static str,
    pub road_class: String,
    /// m: the level of the GNSS error (the baselines, which read no map, repeat their one run
    /// at every level).
    pub gnss_error: f64,
    pub figures: Figures,
    /// kg.
    pub ms: f64,
    /// The run's CSV, relative to the output folder.
    pub csv: PathBuf,
}

/// The summary as CSV text, rows in the order given; reals in shortest round-trip form.
pub fn to_csv(rows: &[Row]) -> String {
    let mut text = COLUMNS.join(",");
    text.push('\n');
    for r in rows {
        let f = &r.figures;
        let confidence = f.mean_confidence.map_or(String::new(), real);
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.vehicle,
            r.controller,
            r.road_class,
            real(r.gnss_error),
            real(f.wk_rms),
            real(f.vdv),
            real(f.rms_zs_ddot),
            real(f.peak_zs_ddot),
            real(f.rms_dynamic_tire_load),
            real(f.peak_susp_travel),
            real(r.ms),
            confidence,
            r.csv.display()
        );
    }
    text
}

fn real(x: f64) -> String {
    ryu::Buffer::new().format(x).to_owned()
}

/// The rows of `controller` at `gnss` m, by vehicle.
pub fn select<'a>(rows: &'a [Row], controller: &str, gnss: f64) -> Vec<&'a Row> {
    let mut picked: Vec<&Row> = rows
        .iter()
        .filter(|r| r.controller == controller && r.gnss_error == gnss)
        .collect();
    picked.sort_by_key(|r| r.vehicle);
    picked
}
