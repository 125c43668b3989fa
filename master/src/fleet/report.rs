//! The fleet study's findings, computed from the summary's rows: the learned map's comfort
//! against lqr and passive once the map holds 10 passes, its tire load against skyhook's, how
//! much of the benefit survives the GNSS error, and whether it is ever worse than lqr.

use std::fmt::Write as _;

use super::spec::FleetSpec;
use super::summary::{Row, select};

/// The vehicles that preview with a map of at least `passes` passes (k >= passes + 1); if the
/// fleet is smaller, its last vehicle.
pub fn late_vehicles(k: usize, passes: usize) -> Vec<usize> {
    if k > passes {
        (passes + 1..=k).collect()
    } else {
        vec![k]
    }
}

/// Mean over `vehicles` of `value(row)` for `controller` at `gnss`.
fn mean(
    rows: &[Row],
    controller: &str,
    gnss: f64,
    vehicles: &[usize],
    value: fn(&Row) -> f64,
) -> f64 {
    let picked: Vec<f64> = select(rows, controller, gnss)
        .into_iter()
        .filter(|r| vehicles.contains(&r.vehicle))
        .map(value)
        .collect();
    picked.iter().sum::<f64>() / picked.len().max(1) as f64
}

fn wk(r: &Row) -> f64 {
    r.figures.wk_rms
}

fn tire(r: &Row) -> f64 {
    r.figures.rms_dynamic_tire_load
}

/// The findings as one number each.
#[derive(Debug, Clone, PartialEq)]
pub struct Findings {
    pub gnss: f64,
    /// 1 - Wk(preview_map)/Wk(lqr) over the late vehicles.
    pub vs_lqr: f64,
    pub vs_passive: f64,
    /// The limit: preview with the true road against lqr, and against passive.
    pub true_vs_lqr: f64,
    pub true_vs_passive: f64,
    /// lqr against passive.
    pub lqr_vs_passive: f64,
    /// N.
    pub tire_map: f64,
    pub tire_skyhook: f64,
    /// Largest Wk(preview_map)/Wk(lqr) over every vehicle.
    pub worst_ratio: f64,
    pub worst_vehicle: usize,
    pub mean_confidence: f64,
}

pub fn findings(rows: &[Row], gnss: f64, late: &[usize]) -> Findings {
    let lqr = mean(rows, "lqr", gnss, late, wk);
    let map = mean(rows, "preview_map", gnss, late, wk);
    let (mut worst_ratio, mut worst_vehicle) = (f64::NEG_INFINITY, 0);
    for r in select(rows, "preview_map", gnss) {
        if let Some(l) = select(rows, "lqr", gnss)
            .into_iter()
            .find(|l| l.vehicle == r.vehicle)
        {
            let ratio = wk(r) / wk(l);
            if ratio > worst_ratio {
                (worst_ratio, worst_vehicle) = (ratio, r.vehicle);
            }
        }
    }
    Findings {
        gnss,
        vs_lqr: 1.0 - map / lqr,
        vs_passive: 1.0 - map / mean(rows, "passive", gnss, late, wk),
        true_vs_lqr: 1.0 - mean(rows, "preview_true", gnss, late, wk) / lqr,
        true_vs_passive: 1.0
            - mean(rows, "preview_true", gnss, late, wk) / mean(rows, "passive", gnss, late, wk),
        lqr_vs_passive: 1.0 - lqr / mean(rows, "passive", gnss, late, wk),
        tire_map: mean(rows, "preview_map", gnss, late, tire),
        tire_skyhook: mean(rows, "skyhook", gnss, late, tire),
        worst_ratio,
        worst_vehicle,
        mean_confidence: mean(rows, "preview_map", gnss, late, |r| {
            r.figures.mean_confidence.unwrap_or(0.0)
        }),
    }
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

fn verdict(ok: bool) -> &'static str {
    if ok { "met" } else { "**missed**" }
}

/// report.md.
pub fn report(spec: &FleetSpec, rows: &[Row], wall: f64, runs: usize) -> String {
    let late = late_vehicles(spec.vehicles, 10);
    let all: Vec<Findings> = spec
        .gnss_errors
        .iter()
        .map(|&g| findings(rows, g, &late))
        .collect();
    let mut t = String::new();
    let _ = writeln!(t, "# Fleet study: learning the road\n");
    let _ = writeln!(
        t,
        "{} vehicles (body mass {:.0} % around the default, seed {}), {}, {} m at {} m/s, GNSS error levels {:?} m (each vehicle's bias is the level, \
         its sign drawn; random walk {} m/sqrt(s) per m of level). {runs} runs in {wall:.0} s wall \
         time. Figures: `learning_curve.svg`, `comfort_handling.svg`; every number below is in \
         `summary.csv`, each computed from its run's CSV in `runs/`.\n",
        spec.vehicles,
        100.0 * spec.mass_variation,
        spec.seed,
        spec.road_description(),
        spec.length,
        spec.speed,
        spec.gnss_errors,
        spec.gnss_walk,
    );
    let which = if spec.vehicles > 10 {
        format!(
            "vehicles {}..{} (a map of at least 10 passes)",
            late[0], spec.vehicles
        )
    } else {
        format!(
            "vehicle {} only (the fleet is too small for a map of 10 passes: the targets are for 10)",
            spec.vehicles
        )
    };
    let _ = writeln!(t, "## After 10 vehicles\n\nMeans over {which}.\n");
    let _ = writeln!(
        t,
        "| GNSS error (m) | Wk RMS vs lqr | vs passive | true road vs lqr (the limit) | dynamic tire load, preview_map / skyhook (N) | worst preview_map / lqr, any vehicle | mean preview confidence |"
    );
    let _ = writeln!(t, "|---|---|---|---|---|---|---|");
    for f in &all {
        let _ = writeln!(
            t,
            "| {} | {} lower | {} lower | {} lower | {:.1} / {:.1} | {:.3} (vehicle {}) | {:.3} |",
            f.gnss,
            pct(f.vs_lqr),
            pct(f.vs_passive),
            pct(f.true_vs_lqr),
            f.tire_map,
            f.tire_skyhook,
            f.worst_ratio,
            f.worst_vehicle,
            f.mean_confidence
        );
    }
    let _ = writeln!(t, "\n## Targets\n");
    let _ = writeln!(t, "| target | measured | |\n|---|---|---|");
    if let Some(f0) = all.first() {
        let _ = writeln!(
            t,
            "| Wk RMS >= 20 % below lqr (GNSS {} m) | {} | {} |",
            f0.gnss,
            pct(f0.vs_lqr),
            verdict(f0.vs_lqr >= 0.2)
        );
        let _ = writeln!(
            t,
            "| Wk RMS >= 40 % below passive (GNSS {} m) | {} | {} |",
            f0.gnss,
            pct(f0.vs_passive),
            verdict(f0.vs_passive >= 0.4)
        );
        let _ = writeln!(
            t,
            "| RMS dynamic tire load no higher than skyhook's | {:.1} N against {:.1} N | {} |",
            f0.tire_map,
            f0.tire_skyhook,
            verdict(f0.tire_map <= f0.tire_skyhook)
        );
        if let Some(f5) = all.iter().find(|f| f.gnss == 5.0) {
            let keep = f5.vs_lqr / f0.vs_lqr;
            let _ = writeln!(
                t,
                "| at 5 m GNSS error >= 80 % of the 0 m benefit over lqr | {} ({} against {}) | {} |",
                pct(keep),
                pct(f5.vs_lqr),
                pct(f0.vs_lqr),
                verdict(keep >= 0.8)
            );
        }
        let worst = all
            .iter()
            .max_by(|a, b| a.worst_ratio.total_cmp(&b.worst_ratio));
        if let Some(w) = worst {
            let _ = writeln!(
                t,
                "| never worse than lqr (any vehicle, any GNSS level) | worst Wk ratio {:.4} (vehicle {}, GNSS {} m) | {} |",
                w.worst_ratio,
                w.worst_vehicle,
                w.gnss,
                verdict(w.worst_ratio <= 1.0)
            );
        }
    }
    if let Some(f0) = all.first() {
        let _ = writeln!(
            t,
            "\nWhere the passive target stands: lqr itself is {} below passive, and the preview \
             of the true road, the limit of any map, {} below passive ({} below lqr). A map can \
             at best close the gap to that limit; the rest is the design of the state feedback \
             (the lqr weights of SuspensionController.fmu: 1 m/s² body acceleration, 0.05 m \
             travel, 5 mm tire deflection, 2000 N force), not the map.",
            pct(f0.lqr_vs_passive),
            pct(f0.true_vs_passive),
            pct(f0.true_vs_lqr)
        );
    }
    let _ = writeln!(t, "\n## Learning curve (Wk RMS, m/s²)\n");
    let mut header = "| vehicle | ms (kg) | passive | skyhook | lqr | preview_true |".to_owned();
    for g in &spec.gnss_errors {
        let _ = write!(header, " preview_map {g} m |");
    }
    let _ = writeln!(t, "{header}");
    let _ = writeln!(t, "|{}", "---|".repeat(6 + spec.gnss_errors.len()));
    let first = spec.gnss_errors.first().copied().unwrap_or(0.0);
    for k in 1..=spec.vehicles {
        let cell = |c: &str, g: f64| {
            select(rows, c, g)
                .into_iter()
                .find(|r| r.vehicle == k)
                .map_or("-".to_owned(), |r| format!("{:.4}", r.figures.wk_rms))
        };
        let ms = select(rows, "lqr", first)
            .into_iter()
            .find(|r| r.vehicle == k)
            .map_or(0.0, |r| r.ms);
        let mut line = format!(
            "| {k} | {ms:.1} | {} | {} | {} | {} |",
            cell("passive", first),
            cell("skyhook", first),
            cell("lqr", first),
            cell("preview_true", first)
        );
        for &g in &spec.gnss_errors {
            let _ = write!(line, " {} |", cell("preview_map", g));
        }
        let _ = writeln!(t, "{line}");
    }
    let _ = writeln!(
        t,
        "\nVehicle 1 finds an empty map: its preview confidence is 0 throughout and it drives as \
         lqr does. The preview runs' confidence is 0 for the first 2 s (40 m of road felt \
         before the first alignment) and over the last 0.5 s (the horizon leaves the map)."
    );
    t
}
