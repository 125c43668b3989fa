//! `qcar sweep` and `qcar sweep-merge` end to end with the real FMUs: the sharded study merged
//! is the unsharded one byte for byte, a rerun continues where a study stopped, a run that
//! fails is a row with its error, a row's metrics are those of the same run through `qcar run`,
//! and the linear car's response scales with the road class as ISO 8608 defines the classes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod thesis_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use master::metrics::Trace;

fn qcar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(output: &Output) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "qcar failed: {stderr}");
    stderr
}

/// A 2 s skyhook experiment over an ISO 8608 road in a new folder; `linear` for the linear
/// plant (the road may pull the wheel, the coil never lifts).
fn experiment(name: &str, linear: bool) -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fmus = thesis_support::fmus();
    let nonlinear = !linear;
    let text = format!(
        r#"stop_time = 2.0
step = 1e-3
connections = ["road.zr -> plant.zr", "plant.zs_dot -> controller.zs_dot", "controller.F -> plant.F"]

[fmus.plant]
path = '{}'

[fmus.plant.start]
tire_liftoff = {nonlinear}
spring_lift = {nonlinear}

[fmus.controller]
path = '{}'

[fmus.controller.start]
law = 3
kb = -4000.0

[roads.road]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 2026

[output]
interval = 1e-3
variables = ["plant.zs", "plant.zs_ddot", "plant.tire_force", "plant.susp_deflection"]
"#,
        fmus.plant.display(),
        fmus.controller.display()
    );
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    (dir, file)
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The table's rows as (header, rows of fields).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn column<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    let i = header.iter().position(|h| h == name).unwrap();
    &row[i]
}

/// runs.parquet, read by the parquet crate's own reader, holds the rows of runs.csv: the same
/// numbers to the bit, strings as strings, empty fields as nulls.
fn parquet_matches_csv(study: &Path) {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let file = std::fs::File::open(study.join("runs.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let (header, rows) = table(&study.join("runs.csv"));
    let mut read = 0;
    for (row, expected) in reader.get_row_iter(None).unwrap().zip(&rows) {
        let row = row.unwrap();
        let fields: Vec<(&String, &Field)> = row.get_column_iter().collect();
        let names: Vec<&String> = fields.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, header.iter().collect::<Vec<_>>());
        for ((name, field), text) in fields.iter().zip(expected) {
            match field {
                Field::Null => assert_eq!(text, "", "{name}"),
                Field::Double(v) => assert_eq!(*v, text.parse::<f64>().unwrap(), "{name}"),
                Field::Long(v) => assert_eq!(v.to_string(), *text, "{name}"),
                Field::Str(v) => assert_eq!(v, text, "{name}"),
                other => panic!("{name}: {other:?}"),
            }
        }
        read += 1;
    }
    assert_eq!(read, rows.len());
}

const KB: &str = "controller.kb=-15000:-1000:4";
const CLASS: &str = "road.class=B,C";

#[test]
fn the_shards_merged_are_the_unsharded_study_byte_for_byte() {
    let (dir, file) = experiment("shards", false);
    let whole = dir.join("whole");
    let args = ["sweep", s(&file), "--vary", KB, "--vary", CLASS];
    ok(&qcar(
        &[&args[..], &["--jobs", "2", "--output", s(&whole)]].concat(),
    ));
    let mut shards = Vec::new();
    for i in 0..3 {
        let folder = dir.join(format!("shard-{i}"));
        let shard = format!("{i}/3");
        ok(&qcar(
            &[
                &args[..],
                &["--jobs", "1", "--shard", &shard, "--output", s(&folder)],
            ]
            .concat(),
        ));
        shards.push(folder);
    }
    let merged = dir.join("merged");
    let mut merge = vec!["sweep-merge"];
    merge.extend(shards.iter().rev().map(|p| s(p)));
    merge.extend(["--output", s(&merged)]);
    ok(&qcar(&merge));

    let read = |p: PathBuf| std::fs::read(p).unwrap();
    assert_eq!(read(merged.join("runs.csv")), read(whole.join("runs.csv")));
    assert_eq!(
        read(merged.join("runs.parquet")),
        read(whole.join("runs.parquet"))
    );
    let (header, rows) = table(&whole.join("runs.csv"));
    assert_eq!(rows.len(), 8);
    // The grid: kb slowest, then the class; the runs numbered in that order.
    let kb: Vec<&str> = rows
        .iter()
        .map(|r| column(&header, r, "controller.kb"))
        .collect();
    assert_eq!(
        kb,
        [
            "-15000",
            "-15000",
            "-10333.333333333334",
            "-10333.333333333334",
            "-5666.666666666668",
            "-5666.666666666668",
            "-1000",
            "-1000"
        ]
    );
    parquet_matches_csv(&whole);
    // Each shard holds the runs I mod 3 only.
    let (_, first) = table(&shards[1].join("runs.csv"));
    let runs: Vec<&str> = first.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(runs, ["1", "4", "7"]);

    // A shard of another study is refused.
    let other = dir.join("other");
    ok(&qcar(&[
        "sweep",
        s(&file),
        "--vary",
        "controller.kb=-1,-2",
        "--shard",
        "2/3",
        "--output",
        s(&other),
    ]));
    let refused = qcar(&[
        "sweep-merge",
        s(&shards[0]),
        s(&other),
        "--output",
        s(&dir.join("m2")),
    ]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("the --vary arguments differ"));
}

#[test]
fn a_rerun_runs_only_what_is_missing_and_gives_the_same_table() {
    let (dir, file) = experiment("resume", false);
    let out = dir.join("out");
    let args = [
        "sweep",
        s(&file),
        "--vary",
        KB,
        "--vary",
        CLASS,
        "--jobs",
        "2",
        "--output",
        s(&out),
    ];
    ok(&qcar(&args));
    let complete = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    // As if killed: three rows never written, a fourth cut off mid-line.
    let lines: Vec<&str> = complete.lines().collect();
    let mut cut: String = lines[..6].iter().map(|l| format!("{l}\n")).collect();
    cut.push_str(&lines[6][..20]);
    std::fs::write(out.join("runs.csv"), cut).unwrap();
    let stderr = ok(&qcar(&args));
    assert!(stderr.contains("8 to run here, 5 already in"), "{stderr}");
    assert!(stderr.contains("qcar sweep: 3 runs in"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(out.join("runs.csv")).unwrap(),
        complete
    );
    // Another study into the same folder is refused.
    let other = qcar(&["sweep", s(&file), "--vary", KB, "--output", s(&out)]);
    assert!(!other.status.success());
}

#[test]
fn a_run_that_fails_is_a_row_with_its_error() {
    let (dir, file) = experiment("failing", false);
    let out = dir.join("out");
    let stderr = ok(&qcar(&[
        "sweep",
        s(&file),
        "--vary",
        "road.class=B,Z",
        "--output",
        s(&out),
    ]));
    assert!(stderr.contains("1 failed"), "{stderr}");
    let (header, rows) = table(&out.join("runs.csv"));
    assert_eq!(column(&header, &rows[0], "error"), "");
    assert!(!column(&header, &rows[0], "wk_rms_m_s2").is_empty());
    let error = column(&header, &rows[1], "error");
    assert!(
        error.contains("road class `Z` is not one of A to H"),
        "{error}"
    );
    assert_eq!(column(&header, &rows[1], "wk_rms_m_s2"), "");
}

#[test]
fn a_row_has_the_metrics_of_the_same_run_through_qcar_run() {
    let (dir, file) = experiment("same", false);
    let out = dir.join("out");
    ok(&qcar(&[
        "sweep",
        s(&file),
        "--vary",
        "controller.kb=-8000",
        "--vary",
        "road.speed=15",
        "--keep-series",
        "--output",
        s(&out),
    ]));
    // The same run by hand: the values written into the file, `qcar run`, the metrics of its CSV.
    let text = std::fs::read_to_string(&file)
        .unwrap()
        .replace("kb = -4000.0", "kb = -8000.0")
        .replace("speed = 20.0", "speed = 15.0");
    let edited = dir.join("edited.toml");
    std::fs::write(&edited, text).unwrap();
    let csv = dir.join("edited.csv");
    ok(&qcar(&["run", s(&edited), "--output-file", s(&csv)]));
    let trace = Trace::read_csv(&csv).unwrap();
    let all = master::sweep::metric::ALL;
    let expected = master::sweep::metric::compute(&trace, &all).unwrap();
    let (header, rows) = table(&out.join("runs.csv"));
    for (metric, value) in all.iter().zip(&expected) {
        let got: f64 = column(&header, &rows[0], metric.column).parse().unwrap();
        assert_eq!(got, *value, "{}", metric.column);
    }
    assert_eq!(column(&header, &rows[0], "seed"), "2026");
    // --keep-series: the run's series as `qcar run` writes it.
    assert_eq!(
        std::fs::read(out.join("series/run-000000.csv")).unwrap(),
        std::fs::read(&csv).unwrap()
    );
}

#[test]
fn the_linear_car_responds_twice_as_much_one_road_class_up() {
    // ISO 8608: each class has four times the displacement PSD of the one before, so the same
    // seed (frequencies and phases) gives the same profile twice as high; a linear car's every
    // response is then twice as large.
    let (dir, file) = experiment("linear", true);
    let out = dir.join("out");
    ok(&qcar(&[
        "sweep",
        s(&file),
        "--vary",
        "road.class=B,C",
        "--vary",
        "controller.kb=-15000,-1000",
        "--output",
        s(&out),
    ]));
    let (header, rows) = table(&out.join("runs.csv"));
    for metric in [
        "peak_zs_ddot_m_s2",
        "rms_zs_ddot_m_s2",
        "wk_rms_m_s2",
        "vdv_m_s1_75",
        "rms_dynamic_tire_load_n",
        "peak_travel_m",
        "rms_travel_m",
    ] {
        for kb in 0..2 {
            let b: f64 = column(&header, &rows[kb], metric).parse().unwrap();
            let c: f64 = column(&header, &rows[2 + kb], metric).parse().unwrap();
            assert!(
                (c / b - 2.0).abs() < 1e-9,
                "{metric}: class C {c}, class B {b}"
            );
        }
    }
    // The skyhook trade-off: more damping of the body, less body acceleration (comfort) ...
    let wk = |row: usize| -> f64 { column(&header, &rows[row], "wk_rms_m_s2").parse().unwrap() };
    assert!(
        wk(0) < wk(1),
        "kb = -15000 N s/m: {} m/s^2, -1000: {} m/s^2",
        wk(0),
        wk(1)
    );
}

#[test]
fn bad_arguments_are_named() {
    let (dir, file) = experiment("bad", false);
    let out = dir.join("out");
    for (args, said) in [
        (vec!["--vary", "nope.x=1"], "no instance `nope`"),
        (
            vec!["--vary", "controller.kb=-1:-2"],
            "a grid needs the count",
        ),
        (
            vec!["--vary", "controller.kb=-1:-2", "--design", "lhs"],
            "needs --samples",
        ),
        (
            vec!["--vary", "controller.kb=1", "--shard", "3/3"],
            "is not I/N",
        ),
        (
            vec!["--vary", "controller.kb=1", "--metrics", "comfort"],
            "no metric `comfort`",
        ),
    ] {
        let output = qcar(&[&["sweep", s(&file)][..], &args, &["--output", s(&out)]].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            !output.status.success() && stderr.contains(said),
            "{args:?}: {stderr}"
        );
    }
}
