//! `qcar fleet` on a short road (100 m, K = 3, GNSS 0 and 5 m): two runs give the same
//! summary.csv byte for byte; every number of the summary is recomputed here from its run's CSV
//! (RMS, peak, VDV, tire load, travel by hand; Wk RMS through the Wk filter, tested against ISO
//! 2631-1 in metrics_wk.rs); vehicle 1, which finds an empty map, drives exactly as lqr does
//! (confidence 0 is the lqr force bit for bit, through the whole pipeline); the preview of the
//! true road beats lqr on every vehicle; the learned map gives vehicle 3 a positive confidence.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod thesis_support;

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

use master::metrics::{Trace, WkFilter};

fn study_file(dir: &Path) -> std::path::PathBuf {
    let fmus = thesis_support::fmus();
    let estimator = fmus.plant.with_file_name("RoadEstimator.fmu");
    let text = format!(
        "vehicles = 3\nseed = 2026\nmass_variation = 0.2\nroad_class = \"C\"\nroad_seed = 2026\n\
         length = 100.0\nspeed = 20.0\ngnss_errors = [0.0, 5.0]\ngnss_walk = 0.02\nstep = 1e-3\n\
         output_interval = 2e-3\nplant = {:?}\ncontroller = {:?}\nestimator = {:?}\n",
        fmus.plant.display().to_string(),
        fmus.controller.display().to_string(),
        estimator.display().to_string()
    );
    let path = dir.join("fleet_short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run_fleet(file: &Path, out: &Path) {
    let output = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args([
            "fleet",
            &file.display().to_string(),
            "--output-dir",
            &out.display().to_string(),
            "--jobs",
            "2",
        ])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("[18/18]"), "progress: {stderr}");
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1e-9),
        "{what}: summary {a}, recomputed {b}"
    );
}

#[test]
fn the_short_fleet_is_deterministic_and_its_summary_is_its_csvs() {
    let scratch = tempfile::tempdir().unwrap();
    let file = study_file(scratch.path());
    let (one, two) = (scratch.path().join("one"), scratch.path().join("two"));
    run_fleet(&file, &one);
    run_fleet(&file, &two);
    let summary = std::fs::read_to_string(one.join("summary.csv")).unwrap();
    assert_eq!(
        summary,
        std::fs::read_to_string(two.join("summary.csv")).unwrap()
    );
    for name in ["learning_curve.svg", "comfort_handling.svg", "report.md"] {
        assert!(one.join(name).is_file(), "{name}");
    }

    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..10],
        &[
            "vehicle",
            "controller",
            "road_class",
            "gnss_error_m",
            "wk_rms_m_s2",
            "vdv_m_s1_75",
            "rms_zs_ddot_m_s2",
            "peak_zs_ddot_m_s2",
            "rms_dynamic_tire_load_n",
            "peak_susp_travel_m"
        ]
    );
    let rows: Vec<HashMap<&str, &str>> = lines
        .map(|l| header.iter().copied().zip(l.split(',')).collect())
        .collect();
    assert_eq!(rows.len(), 3 * 5 * 2);
    let value = |r: &HashMap<&str, &str>, k: &str| r[k].parse::<f64>().unwrap();
    let mut wk = HashMap::new();
    for r in &rows {
        // The road is 100 m at 20 m/s: 5 s (a learning run drives on for its smoother).
        let trace = Trace::read_csv(&one.join(r["csv"])).unwrap().until(5.0);
        let a = trace.column("plant.zs_ddot").unwrap();
        let h = trace.uniform_step().unwrap();
        assert!((h - 2e-3).abs() < 1e-12);
        let weighted = WkFilter::apply(a, h).unwrap();
        let vdv = (weighted.iter().map(|x| x.powi(4)).sum::<f64>() * h).powf(0.25);
        let tire = trace.column("plant.tire_force").unwrap();
        let dynamic: Vec<f64> = tire.iter().map(|f| f - tire[0]).collect();
        let travel = trace.column("plant.susp_deflection").unwrap();
        close(value(r, "wk_rms_m_s2"), rms(&weighted), "wk_rms_m_s2");
        close(value(r, "vdv_m_s1_75"), vdv, "vdv");
        close(value(r, "rms_zs_ddot_m_s2"), rms(a), "rms zs''");
        close(value(r, "peak_zs_ddot_m_s2"), peak(a), "peak zs''");
        close(
            value(r, "rms_dynamic_tire_load_n"),
            rms(&dynamic),
            "tire load",
        );
        close(value(r, "peak_susp_travel_m"), peak(travel), "travel");
        wk.insert(
            (r["vehicle"], r["controller"], r["gnss_error_m"]),
            value(r, "wk_rms_m_s2"),
        );
    }

    for v in ["1", "2", "3"] {
        let lqr = wk[&(v, "lqr", "0.0")];
        let limit = wk[&(v, "preview_true", "0.0")];
        assert!(
            limit < 0.9 * lqr,
            "vehicle {v}: preview of the true road {limit} m/s^2, lqr {lqr} m/s^2"
        );
    }
    // Vehicle 1 has no map: the same force as lqr at every sample.
    let lqr = Trace::read_csv(&one.join("runs/v01_lqr.csv")).unwrap();
    for gnss in ["0", "5"] {
        let first = Trace::read_csv(&one.join(format!("runs/v01_preview_map_gnss{gnss}m.csv")))
            .unwrap()
            .until(5.0);
        assert_eq!(
            first.column("controller.F").unwrap(),
            lqr.column("controller.F").unwrap()
        );
        assert!(
            first
                .column("map.preview_confidence")
                .unwrap()
                .iter()
                .all(|&c| c == 0.0)
        );
    }
    // Vehicle 3 previews with the map of two passes, aligned from its own estimate.
    let third = rows
        .iter()
        .find(|r| {
            r["vehicle"] == "3" && r["controller"] == "preview_map" && r["gnss_error_m"] == "5.0"
        })
        .unwrap();
    assert!(value(third, "mean_preview_confidence") > 0.1, "{third:?}");
}
