//! `qcar plot` end to end: real results of `qcar run` and `qcar simulate` plotted, and the
//! files checked as a reader would: the PNG decoded (size, anti-aliased line pixels), the SVG
//! parsed (sub-pixel coordinates, one width and a dash pattern of its own per series, a
//! subscript, the coincidence note, units on the axes), and the errors a user trips on.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod thesis_support;

use std::io::BufReader;
use std::path::Path;
use std::process::{Command, Output};

use master::plot::{LINE_WIDTH, SIZE, hex, series_colour, series_dash};

fn qcar(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(args)
        .output()
        .unwrap()
}

macro_rules! args {
    ($($a:expr),* $(,)?) => { &[$(std::ffi::OsStr::new(&$a)),*] };
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Width, height and RGB bytes of a PNG.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

/// Pixels that are `colour` laid over white at a coverage strictly between 10 % and 90 %:
/// the edge pixels of an anti-aliased line (a line drawn without anti-aliasing has none).
fn blended(rgb: &[u8], colour: [u8; 3]) -> usize {
    rgb.chunks_exact(3)
        .filter(|p| {
            // Coverage from the channel that differs most from white, checked on the others.
            let (i, _) = (0..3)
                .map(|i| (i, 255 - i32::from(colour[i])))
                .max_by_key(|(_, d)| *d)
                .unwrap();
            let a = f64::from(255 - i32::from(p[i])) / f64::from(255 - i32::from(colour[i]));
            (0.1..0.9).contains(&a)
                && (0..3).all(|k| {
                    let expected = a * f64::from(colour[k]) + (1.0 - a) * 255.0;
                    (f64::from(p[k]) - expected).abs() <= 3.0
                })
        })
        .count()
}

/// The data lines of an SVG (those clipped to a panel), as their attribute text.
fn data_lines(svg: &str) -> Vec<&str> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("/>").next())
        .filter(|p| p.contains("clip-path"))
        .collect()
}

fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    element
        .split(&format!(" {name}=\""))
        .nth(1)
        .and_then(|s| s.split('"').next())
}

/// The SVG's text content, tags removed.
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

/// A 3 s run of the nonlinear plant with skyhook over a 1 cm step: small enough that neither
/// the tire nor the spring lifts, so each "raw" force equals its clipped one.
fn skyhook_run(dir: &Path) -> std::path::PathBuf {
    let fmus = thesis_support::fmus();
    let experiment = dir.join("skyhook.toml");
    std::fs::write(
        &experiment,
        format!(
            "stop_time = 3.0\nstep = 1e-3\nconnections = [\"road.zr -> plant.zr\", \
             \"plant.zs_dot -> controller.zs_dot\", \"controller.F -> plant.F\"]\n\
             [fmus.plant]\npath = {:?}\n[fmus.plant.start]\ntire_liftoff = true\n\
             spring_lift = true\n[fmus.controller]\npath = {:?}\n[fmus.controller.start]\n\
             law = 3\nkb = -15000.0\n[roads.road]\nkind = \"steps\"\n\
             steps = [{{ time = 0.5, height = 0.01 }}]\n[output]\ninterval = 1e-3\n\
             variables = [\"road.zr\", \"plant.zs\", \"plant.zu\", \"plant.zs_ddot\", \
             \"plant.tire_force\", \"plant.tire_force_raw\", \"plant.spring_force\", \
             \"plant.spring_force_raw\", \"plant.in_contact\", \"controller.F\"]\n",
            fmus.plant, fmus.controller
        ),
    )
    .unwrap();
    let output = qcar(args!["run", experiment]);
    assert!(output.status.success(), "{}", stderr(&output));
    dir.join("skyhook.csv")
}

/// The columns of a result CSV by name.
fn column(csv: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| n.trim_matches('"').to_owned())
        .collect();
    let at = header.iter().position(|n| n == name).unwrap();
    lines
        .map(|l| l.split(',').nth(at).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn a_run_result_is_plotted_beside_it_with_the_units_of_its_experiment() {
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let csv = skyhook_run(dir.path());

    // No flags: every column, the PNG beside the CSV, units from skyhook.toml beside it.
    let output = qcar(args!["plot", csv]);
    let message = stderr(&output);
    assert!(output.status.success(), "{message}");
    assert!(
        message.contains("plotted 10 variables in 4 panels"),
        "{message}"
    );
    assert!(message.contains("skyhook.toml"), "{message}");
    assert!(!message.contains("no unit known"), "{message}");

    // Panels m, m/s2, N, no unit: two more than the base size's two, 240 px each.
    let (width, height, rgb) = decode(&dir.path().join("skyhook.png"));
    assert_eq!((width, height), (SIZE.0, SIZE.1 + 2 * 240));
    for i in 0..3 {
        let exact = rgb
            .chunks_exact(3)
            .filter(|p| **p == series_colour(i))
            .count();
        let edges = blended(&rgb, series_colour(i));
        assert!(exact > 100, "series {i}: {exact} pixels of its colour");
        assert!(edges > 300, "series {i}: {edges} anti-aliased edge pixels");
    }

    let svg_path = dir.path().join("skyhook.svg");
    let output = qcar(args!["plot", csv, "--output", svg_path]);
    assert!(output.status.success(), "{}", stderr(&output));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    resvg::usvg::Tree::from_str(
        &svg,
        &resvg::usvg::Options::default(),
        &resvg::usvg::Resolvers::default(),
    )
    .unwrap();
    let text = text_of(&svg);
    for label in [
        "displacement (m)",
        "acceleration (m/s2)",
        "force (N)",
        "value (no unit)",
        "time (s)",
        "skyhook.csv",
    ] {
        assert!(text.contains(label), "{label}");
    }

    let lines = data_lines(&svg);
    assert_eq!(lines.len(), 10);
    let mut fractional = 0;
    for line in &lines {
        assert_eq!(
            attribute(line, "stroke-width"),
            Some(&*LINE_WIDTH.to_string())
        );
        let points = attribute(line, "points").unwrap();
        fractional += points
            .split([' ', ','])
            .filter(|n| n.parse::<f64>().unwrap().fract() != 0.0)
            .count();
    }
    assert!(fractional > 1000, "{fractional} sub-pixel coordinates");
    // The force panel: road.zr, zs, zu (m); zs_ddot (m/s2); then five forces in CSV order,
    // each with its own colour and dash pattern.
    let forces = &lines[4..9];
    for (i, line) in forces.iter().enumerate() {
        assert_eq!(attribute(line, "stroke"), Some(&*hex(series_colour(i))));
        let dash: Vec<String> = series_dash(i).iter().map(|d| d.to_string()).collect();
        let expected = (!dash.is_empty()).then(|| dash.join(" "));
        assert_eq!(
            attribute(line, "stroke-dasharray").map(str::to_owned),
            expected
        );
    }

    // No lift at 1 cm: the raw forces equal the clipped ones, and the legend says so.
    let csv_path = csv.as_path();
    assert_eq!(
        column(csv_path, "plant.tire_force"),
        column(csv_path, "plant.tire_force_raw")
    );
    assert!(text.contains("plant.tire_force_raw (coincides with plant.tire_force)"));
    assert!(text.contains("plant.spring_force_raw (coincides with plant.spring_force)"));
    assert_eq!(text.matches("coincides").count(), 2, "{text}");
}

#[test]
fn a_title_s_subscript_is_a_tspan() {
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let csv = dir.path().join("r.csv");
    std::fs::write(&csv, "\"time\",\"F [N]\"\n0,0\n1,1\n2,0.5\n").unwrap();
    let svg_path = dir.path().join("r.svg");
    let output = qcar(args![
        "plot",
        csv,
        "--output",
        svg_path,
        "--title",
        "skyhook k_b = -15000 N s/m"
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let after_k = svg.split("skyhook k<tspan").nth(1).unwrap();
    let tspan = after_k.split("</tspan>").next().unwrap();
    assert!(tspan.ends_with(">b"), "{tspan}");
    let dy: f64 = attribute(tspan, "dy").unwrap().parse().unwrap();
    assert!(
        dy > 0.0,
        "a subscript is lowered (SVG y grows downwards): {dy}"
    );
    assert!(text_of(&svg).contains("skyhook kb = -15000 N s/m"));
    // The header's unit labels the axis.
    assert!(text_of(&svg).contains("force (N)"));
}

#[test]
fn a_simulate_result_takes_its_units_from_the_fmu() {
    let fmus = thesis_support::fmus();
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let input = dir.path().join("road.csv");
    std::fs::write(&input, "time,zr\n0,0\n0.5,0\n0.6,0.05\n2,0.05\n").unwrap();
    let csv = dir.path().join("sim.csv");
    let output = qcar(args![
        "simulate",
        fmus.plant,
        "--stop-time",
        "2",
        "--output-interval",
        "0.001",
        "--input-file",
        input,
        "--output-file",
        csv
    ]);
    assert!(output.status.success(), "{}", stderr(&output));

    let svg_path = dir.path().join("sim.svg");
    let output = qcar(args![
        "plot",
        csv,
        "--variables",
        "tire_force",
        "zs",
        "zu",
        "--fmu",
        fmus.plant,
        "--output",
        svg_path
    ]);
    let message = stderr(&output);
    assert!(output.status.success(), "{message}");
    assert!(
        message.contains("plotted 3 variables in 2 panels"),
        "{message}"
    );
    let text = text_of(&std::fs::read_to_string(&svg_path).unwrap());
    // Panels in the order their units first appear among the variables named.
    let force = text.find("force (N)").unwrap();
    let displacement = text.find("displacement (m)").unwrap();
    assert!(force < displacement);

    // Without the FMU the unit is not known, and the message says how to give it.
    let output = qcar(args![
        "plot",
        csv,
        "--variables",
        "zs",
        "--output",
        svg_path
    ]);
    let message = stderr(&output);
    assert!(output.status.success(), "{message}");
    assert!(message.contains("no unit known for zs"), "{message}");
    assert!(message.contains("--fmu"), "{message}");
    let text = text_of(&std::fs::read_to_string(&svg_path).unwrap());
    assert!(text.contains("value (unit not known)"));
}

#[test]
fn more_than_eight_series_of_a_unit_fill_another_panel() {
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let csv = dir.path().join("many.csv");
    let names: Vec<String> = (0..11).map(|i| format!("\"f{i} [N]\"")).collect();
    let mut text = format!("\"time\",{}\n", names.join(","));
    for t in 0..50 {
        let row: Vec<String> = (0..11).map(|i| (i * t).to_string()).collect();
        text.push_str(&format!("{},{}\n", f64::from(t) * 0.1, row.join(",")));
    }
    std::fs::write(&csv, text).unwrap();
    let output = qcar(args!["plot", csv]);
    let message = stderr(&output);
    assert!(output.status.success(), "{message}");
    assert!(
        message.contains("plotted 11 variables in 2 panels"),
        "{message}"
    );
    let (width, height, _) = decode(&dir.path().join("many.png"));
    assert_eq!((width, height), SIZE);
}

#[test]
fn errors_name_the_problem() {
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let csv = dir.path().join("r.csv");
    std::fs::write(&csv, "\"time\",\"a\",\"b\"\n0,1,2\n1,2,3\n").unwrap();

    let output = qcar(args!["plot", csv, "--variables", "a", "c"]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(message.contains("unknown variable `c`"), "{message}");
    assert!(message.contains("time, a, b"), "{message}");

    let output = qcar(args!["plot", csv, "--output", dir.path().join("r.pdf")]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(message.contains("`.pdf` is not supported"), "{message}");
    assert!(message.contains(".png or .svg"), "{message}");

    let other = dir.path().join("other.csv");
    std::fs::write(&other, "x,y\n1,2\n").unwrap();
    let output = qcar(args!["plot", other]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(
        message.contains("is not a result of `qcar run` or `qcar simulate`"),
        "{message}"
    );
    assert!(message.contains("`x`, not `time`"), "{message}");

    let output = qcar(args!["plot", dir.path().join("missing.csv")]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("missing.csv"),
        "{}",
        stderr(&output)
    );
    assert!(!dir.path().join("r.png").exists());
}
