//! `qcar sweep-plot` on a table written by hand: which runs are ringed as the Pareto front,
//! which are dots, that a failed run is left out and said so, and the carpet's two families
//! of lines.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

use std::path::{Path, PathBuf};
use std::process::Command;

const HEADER: &str =
    "run,controller.kb,road.class,wk_rms_m_s2,rms_dynamic_tire_load_n,seed,experiment_hash,error\n";

fn study(name: &str, rows: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-plot-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("runs.csv"), format!("{HEADER}{rows}")).unwrap();
    dir
}

fn plot(dir: &Path, extra: &[&str]) -> String {
    let out = dir.join("figure.svg");
    let output = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .arg("sweep-plot")
        .arg(dir)
        .args([
            "--x",
            "wk_rms",
            "--y",
            "rms_dynamic_tire_load_n",
            "--output",
        ])
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read_to_string(out).unwrap()
}

/// Centres of the circles with `fill`, in pixels.
fn circles(svg: &str, ring: bool) -> Vec<(f64, f64)> {
    svg.lines()
        .filter(|l| l.starts_with("<circle") && l.contains("fill=\"none\"") == ring)
        .map(|l| {
            let get = |key: &str| -> f64 {
                let rest = &l[l.find(&format!("{key}=\"")).unwrap() + key.len() + 2..];
                rest[..rest.find('"').unwrap()].parse().unwrap()
            };
            (get("cx"), get("cy"))
        })
        .collect()
}

#[test]
fn the_runs_no_other_run_beats_on_both_metrics_are_ringed() {
    // (wk, tire): (1, 5), (2, 3), (2.5, 2.9) and (4, 1) are beaten by none; (3, 4) by (2, 3).
    let rows = "0,-1,B,1,5,,h,\n1,-2,B,2,3,,h,\n2,-3,B,3,4,,h,\n3,-4,C,4,1,,h,\n4,-5,C,2.5,2.9,,h,\n\
                5,-6,C,,,,h,the run failed\n";
    let dir = study("front", rows);
    let svg = plot(&dir, &["--color", "road.class"]);
    let dots = circles(&svg, false);
    let rings = circles(&svg, true);
    // 5 runs and the two legend samples (B, C); 4 runs on the front and the legend's ring.
    assert_eq!(dots.len(), 5 + 2);
    assert_eq!(rings.len(), 4 + 1);
    // The ringed runs are the dots of runs 0, 1, 3, 4 (same pixels), not run 2's.
    let run = |i: usize| dots[i];
    for i in [0, 1, 3, 4] {
        assert!(
            rings.contains(&run(i)),
            "run {i} at {:?} not ringed",
            run(i)
        );
    }
    assert!(!rings.contains(&run(2)));
    // Pixels grow right and down: run 0 (wk 1) left of run 3 (wk 4), and above it (5 N > 1 N).
    assert!(run(0).0 < run(3).0 && run(0).1 < run(3).1);
    assert!(svg.contains("Pareto front (4 runs)"));
    assert!(svg.contains("1 failed runs left out."));
    assert!(svg.contains("road.class = B") && svg.contains("wk_rms_m_s2 (m/s^2)"));
}

#[test]
fn the_carpet_joins_equal_values_of_each_variable() {
    let mut rows = String::new();
    for (i, (kb, class)) in [
        (-1, "B"),
        (-1, "C"),
        (-2, "B"),
        (-2, "C"),
        (-3, "B"),
        (-3, "C"),
    ]
    .iter()
    .enumerate()
    {
        let scale = if *class == "B" { 1.0 } else { 2.0 };
        rows += &format!(
            "{i},{kb},{class},{},{},,h,\n",
            scale * f64::from(4 + kb),
            scale * f64::from(-kb)
        );
    }
    let dir = study("carpet", &rows);
    let svg = plot(&dir, &["--carpet", "controller.kb,road.class"]);
    let lines: Vec<&str> = svg.lines().filter(|l| l.starts_with("<polyline")).collect();
    let grey = lines.iter().filter(|l| l.contains("#9A9A9A")).count();
    // Three grey lines of constant kb (B to C) and two coloured ones of constant class (3
    // points each), plus the legend's two samples.
    assert_eq!(grey, 3);
    let coloured: Vec<&&str> = lines.iter().filter(|l| !l.contains("#9A9A9A")).collect();
    assert_eq!(coloured.len(), 2 + 2);
    let points = |l: &str| {
        l.split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .count()
    };
    assert_eq!(coloured.iter().filter(|l| points(l) == 3).count(), 2);
    // The note wraps over lines of the legend column.
    assert!(
        svg.contains("Grey lines: controller.kb constant, 3"),
        "{svg}"
    );
    assert!(svg.contains("values from -3 to -1."), "{svg}");
}
