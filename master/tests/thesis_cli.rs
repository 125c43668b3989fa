//! `qcar thesis` end to end: every CSV, figure, summary and report it promises, checked as
//! files a person would open.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod thesis_support;

use std::path::Path;
use std::process::Command;

use master::cli::thesis::{FIGURES, RUNS};
use master::plot::{SIZE, Text, series_colour};

fn qcar() -> Command {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
}

/// Text as the SVG carries it.
fn escaped(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('\'', "&apos;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn hex(colour: [u8; 3]) -> String {
    format!("#{:02X}{:02X}{:02X}", colour[0], colour[1], colour[2])
}

/// Decodes a PNG and counts the pixels of each colour asked for.
fn png_colour_counts(path: &Path, colours: &[[u8; 3]]) -> Vec<usize> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let decoder = png::Decoder::new(file);
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((info.width, info.height), SIZE, "{}", path.display());
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
    let rgb = &pixels[..info.buffer_size()];
    colours
        .iter()
        .map(|c| rgb.chunks_exact(3).filter(|p| p == c).count())
        .collect()
}

/// The SVG's text content, tags removed (a subscript is a `<tspan>` inside its text).
fn text_of(svg: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for c in svg.chars() {
        match c {
            '<' => inside = true,
            '>' => inside = false,
            _ if !inside => out.push(c),
            _ => {}
        }
    }
    out
}

/// Markup (`k_b`, `m/s^2`) as the SVG's text content reads.
fn shown(markup: &str) -> String {
    escaped(&Text::markup(markup).to_plain_string())
}

/// The column `name` of a run CSV at the times inside `window`.
fn windowed(csv: &Path, name: &str, window: (f64, f64)) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| n.trim_matches('"'))
        .collect();
    let at = header.iter().position(|n| *n == name).unwrap();
    lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap())
                .collect::<Vec<f64>>()
        })
        .filter(|row| row[0] >= window.0 && row[0] <= window.1)
        .map(|row| row[at])
        .collect()
}

/// The stroke colours of the SVG's polylines and how often each occurs.
fn svg_polyline_strokes(svg: &str) -> Vec<String> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("stroke=\"").nth(1))
        .filter_map(|s| s.split('"').next())
        .map(str::to_owned)
        .collect()
}

#[test]
fn qcar_thesis_writes_every_run_figure_and_the_report() {
    let fmus = thesis_support::fmus();
    let out = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let status = qcar()
        .arg("thesis")
        .arg("--output-dir")
        .arg(out.path())
        .arg("--plant")
        .arg(&fmus.plant)
        .arg("--controller")
        .arg(&fmus.controller)
        .status()
        .unwrap();
    assert!(status.success());

    for run in RUNS {
        let csv = std::fs::read_to_string(out.path().join(format!("{}.csv", run.id))).unwrap();
        assert!(
            csv.starts_with("\"time\",\"road.zr\",\"plant.zs\""),
            "{}",
            run.id
        );
        // 0 to 50 s at 1 ms, and the header.
        assert_eq!(csv.lines().count(), 50_002, "{}", run.id);
    }

    for figure in FIGURES {
        let n = figure.series.len();
        let used: Vec<[u8; 3]> = (0..n).map(series_colour).collect();
        let unused = series_colour(n);

        let png = out.path().join(format!("{}.png", figure.stem()));
        let mut colours = used.clone();
        colours.push(unused);
        let counts = png_colour_counts(&png, &colours);
        for (i, count) in counts[..n].iter().enumerate() {
            assert!(
                *count > 50,
                "{}: series {i} has {count} pixels",
                png.display()
            );
        }
        assert_eq!(counts[n], 0, "{}: a line too many", png.display());

        let svg_path = out.path().join(format!("{}.svg", figure.stem()));
        let svg = std::fs::read_to_string(&svg_path).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(
            svg.contains(&format!("Figure {}", figure.number)),
            "{}",
            svg_path.display()
        );
        let text = text_of(&svg);
        assert!(text.contains("time (s)") && text.contains(&shown(figure.y_label)));
        let strokes = svg_polyline_strokes(&svg);
        for (i, colour) in used.iter().enumerate() {
            // One data line and its legend sample.
            let lines = strokes.iter().filter(|s| **s == hex(*colour)).count();
            assert_eq!(lines, 2, "{}: series {i}", svg_path.display());
            let legend = shown(figure.series[i].2);
            assert!(text.contains(&legend), "{}: legend", svg_path.display());
        }
        assert!(!strokes.contains(&hex(unused)), "{}", svg_path.display());

        // A signal equal to an earlier one over the window (within 0.1 % of the figure's
        // range, read from the run CSVs here) is marked in the legend, and only then.
        let signals: Vec<Vec<f64>> = figure
            .series
            .iter()
            .map(|(run, column, _)| {
                windowed(
                    &out.path().join(format!("{run}.csv")),
                    column,
                    figure.window,
                )
            })
            .collect();
        let (lo, hi) = signals
            .iter()
            .flatten()
            .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
        for (j, later) in signals.iter().enumerate() {
            let twin = (0..j).find(|&i| {
                signals[i].len() == later.len()
                    && signals[i]
                        .iter()
                        .zip(later)
                        .all(|(a, b)| (a - b).abs() <= 1e-3 * (hi - lo))
            });
            let note = twin.map(|i| format!("(coincides with {})", shown(figure.series[i].2)));
            let entry = format!("{} (coincides with", shown(figure.series[j].2));
            match note {
                Some(note) => assert!(text.contains(&note), "{}: {note}", svg_path.display()),
                None => assert!(!text.contains(&entry), "{}: {entry}", svg_path.display()),
            }
        }
        // k_b in captions and legends: b as a subscript.
        if figure.caption.contains("k_b") {
            assert!(svg.contains("k<tspan dy=\""), "{}", svg_path.display());
        }
    }
    // Spring lift never happens in the passive nonlinear run's window: figure 4-4 has a note.
    let four_four = std::fs::read_to_string(out.path().join("figure_4_04.svg")).unwrap();
    assert!(text_of(&four_four).contains("(coincides with into the detection (raw spring law))"));

    let summary = std::fs::read_to_string(out.path().join("summary.csv")).unwrap();
    let mut lines = summary.lines();
    let header = lines.next().unwrap();
    for column in [
        "peak_abs_zs_ddot_down_m_s2",
        "rms_dynamic_tire_force_N",
        "time_unloaded_s",
    ] {
        assert!(header.split(',').any(|c| c == column), "{column}");
    }
    assert_eq!(lines.count(), RUNS.len());

    let report = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    for needle in [
        "| 9.721 |",
        "| 6.86 |",
        "## Experiment 4.1",
        "## Experiment 4.5",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
    assert!(!report.contains("not confirmed"), "{report}");
    assert!(report.matches("**confirmed**").count() >= 6);
}

#[test]
fn missing_fmus_say_how_to_build_them() {
    let out = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let output = qcar()
        .arg("thesis")
        .arg("--output-dir")
        .arg(out.path())
        .arg("--plant")
        .arg(out.path().join("nowhere.fmu"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("cargo xtask fmu"), "{stderr}");
    assert!(stderr.contains("nowhere.fmu"), "{stderr}");
}
