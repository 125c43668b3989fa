//! `qcar simulate` against broken FMUs, one case per fault a colleague's archive can have. A
//! fault that makes the run impossible ends it with exit code 1 (not a signal, not a panic) and
//! a message that names the fault and the variable or entry; a broken rule that does not matter
//! for the run is one warning line naming the rule and the variable, and the run goes on
//! (`--strict` refuses it with exit code 1). The tables printed here are the README's.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../../engine/tests/importer_support/mod.rs"]
mod importer_support;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use importer_support::{DECAY_XML, FmuFiles, library, scratch};
use zip::write::SimpleFileOptions;

/// How a case builds its broken FMU in `dir`.
enum Build {
    /// The decay FMU with its modelDescription.xml edited: `(from, to)` replacements.
    Xml(&'static [(&'static str, &'static str)]),
    /// The decay FMU with some other change to its files.
    Files(fn(&mut FmuFiles)),
    /// Raw bytes written as the .fmu file.
    Raw(fn(&Path) -> Vec<u8>),
    /// A zip with these extra entries besides the good ones.
    Entries(&'static [(&'static str, &'static [u8])]),
    /// The decay FMU run with these start values (faults the FMU reports while stepping).
    Start(&'static [&'static str]),
}

struct Case {
    fault: &'static str,
    build: Build,
    /// Pieces the message must contain (the fault and the variable, entry or function).
    message: &'static [&'static str],
    /// A finding of the validator that does not stop a run: a warning unless `--strict`.
    finding: bool,
}

const OUTPUT: &str = r#"<ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="calculated">
      <Real/>"#;

fn cases() -> Vec<Case> {
    vec![
        Case {
            fault: "not a zip",
            build: Build::Raw(|_| b"this is a text file, not an archive\n".to_vec()),
            message: &["not a zip archive"],
            finding: false,
        },
        Case {
            fault: "truncated zip",
            build: Build::Raw(|dir| {
                let good = FmuFiles::decay().write(&dir.join("good.fmu"));
                let bytes = fs::read(good).unwrap();
                bytes[..bytes.len() / 2].to_vec()
            }),
            message: &["decay.fmu is truncated or damaged"],
            finding: false,
        },
        Case {
            fault: "entry with `..` (zip-slip)",
            build: Build::Entries(&[("../escaped.txt", b"outside")]),
            message: &["../escaped.txt"],
            finding: false,
        },
        Case {
            fault: "entry with an absolute path",
            build: Build::Entries(&[("/tmp/qcar-robust-absolute.txt", b"outside")]),
            message: &["/tmp/qcar-robust-absolute.txt"],
            finding: false,
        },
        Case {
            fault: "entry with backslashes",
            build: Build::Entries(&[("..\\escaped.txt", b"outside")]),
            message: &["escaped.txt", "backslashes are not allowed"],
            finding: false,
        },
        Case {
            fault: "no modelDescription.xml",
            build: Build::Files(|f| f.xml = None),
            message: &["modelDescription.xml"],
            finding: false,
        },
        Case {
            fault: "malformed XML",
            build: Build::Xml(&[("</ModelVariables>", "</ModelVariable>")]),
            message: &["modelDescription.xml", "line"],
            finding: false,
        },
        Case {
            fault: "XSD: unknown attribute",
            build: Build::Xml(&[(
                r#"name="k" valueReference="2""#,
                r#"name="k" colour="red" valueReference="2""#,
            )]),
            message: &["colour"],
            finding: false,
        },
        Case {
            fault: "XSD: bad enumeration value",
            build: Build::Xml(&[(
                r#"name="u" valueReference="3" causality="input""#,
                r#"name="u" valueReference="3" causality="sideways""#,
            )]),
            message: &["sideways"],
            finding: false,
        },
        Case {
            fault: "XSD: missing guid",
            build: Build::Xml(&[(r#"guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}""#, "")]),
            message: &["guid"],
            finding: false,
        },
        Case {
            fault: "duplicate variable names",
            build: Build::Xml(&[(r#"name="fail_time""#, r#"name="k""#)]),
            message: &["\"k\""],
            finding: true,
        },
        Case {
            fault: "duplicate value reference of one type",
            build: Build::Xml(&[(
                r#"name="fail_time" valueReference="5""#,
                r#"name="fail_time" valueReference="2""#,
            )]),
            message: &["fail_time"],
            finding: true,
        },
        Case {
            fault: "value reference shared by an input and an output",
            build: Build::Xml(&[(
                r#"name="u" valueReference="3""#,
                r#"name="u" valueReference="4""#,
            )]),
            message: &["value-reference", "\"u\""],
            finding: false,
        },
        Case {
            fault: "illegal causality/variability",
            build: Build::Xml(&[(
                r#"name="k" valueReference="2" causality="parameter" variability="fixed""#,
                r#"name="k" valueReference="2" causality="parameter" variability="continuous""#,
            )]),
            message: &["\"k\""],
            finding: true,
        },
        Case {
            fault: "illegal initial",
            build: Build::Xml(&[(
                r#"variability="fixed" description="decay rate""#,
                r#"variability="fixed" initial="calculated" description="decay rate""#,
            )]),
            message: &["\"k\""],
            finding: true,
        },
        Case {
            fault: "calculated variable with a start value",
            build: Build::Xml(&[(
                OUTPUT,
                r#"<ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="calculated">
      <Real start="1"/>"#,
            )]),
            message: &["\"y\""],
            finding: true,
        },
        Case {
            fault: "output missing from ModelStructure/Outputs",
            build: Build::Xml(&[(r#"<Unknown index="4" dependencies="3 8"/>"#, "")]),
            message: &["\"y\""],
            finding: true,
        },
        Case {
            fault: "derivative index that does not exist",
            build: Build::Xml(&[(
                OUTPUT,
                r#"<ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="calculated">
      <Real derivative="42"/>"#,
            )]),
            message: &["42"],
            finding: true,
        },
        Case {
            fault: "GUID does not match the binary",
            build: Build::Xml(&[(
                "{8c4e810f-3df3-4a00-8276-176fa3c9f000}",
                "{00000000-0000-0000-0000-000000000000}",
            )]),
            message: &["fmi2Instantiate", "wrong GUID"],
            finding: false,
        },
        Case {
            fault: "no binary for this platform",
            build: Build::Files(|f| f.platform = "win64"),
            message: &["binaries/linux64/decay.so", "win64"],
            finding: false,
        },
        Case {
            fault: "binary lacks a required function",
            build: Build::Files(|f| f.library = Some(library(&["-DOMIT_CANCEL_STEP"]))),
            message: &["fmi2CancelStep"],
            finding: false,
        },
        Case {
            fault: "fmi2DoStep returns fmi2Error",
            build: Build::Start(&["fail_mode", "1", "fail_time", "0.5"]),
            message: &["fmi2DoStep failed at t = 0.5 s with status fmi2Error"],
            finding: false,
        },
        Case {
            fault: "fmi2DoStep returns fmi2Fatal",
            build: Build::Start(&["fail_mode", "3", "fail_time", "0.5"]),
            message: &["fmi2DoStep failed at t = 0.5 s with status fmi2Fatal"],
            finding: false,
        },
    ]
}

fn zip_with_extra(path: &Path, extra: &[(&str, &[u8])]) {
    let good = FmuFiles::decay();
    let file = fs::File::create(path).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(good.xml.unwrap().as_bytes()).unwrap();
    zip.start_file("binaries/linux64/decay.so", options)
        .unwrap();
    zip.write_all(&fs::read(good.library.unwrap()).unwrap())
        .unwrap();
    for (name, bytes) in extra {
        zip.start_file(*name, options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// Builds the case's FMU in `dir` and runs `qcar simulate` on it, writing `out.csv` there.
fn run(case: &Case, dir: &Path, strict: bool) -> (Output, PathBuf) {
    let fmu = dir.join("decay.fmu");
    let mut start: &[&str] = &[];
    match &case.build {
        Build::Xml(edits) => {
            let mut files = FmuFiles::decay();
            let mut xml = DECAY_XML.to_owned();
            for (from, to) in *edits {
                assert!(xml.contains(from), "{}: {from}", case.fault);
                xml = xml.replace(from, to);
            }
            files.xml = Some(xml);
            files.write(&fmu);
        }
        Build::Files(change) => {
            let mut files = FmuFiles::decay();
            change(&mut files);
            files.write(&fmu);
        }
        Build::Raw(bytes) => fs::write(&fmu, bytes(dir)).unwrap(),
        Build::Entries(extra) => zip_with_extra(&fmu, extra),
        Build::Start(values) => {
            FmuFiles::decay().write(&fmu);
            start = values;
        }
    }
    let csv = dir.join("out.csv");
    let mut command = Command::new(env!("CARGO_BIN_EXE_qcar"));
    command
        .arg("simulate")
        .arg(&fmu)
        .args(["--output-interval", "0.1", "--output-file"]);
    command.arg(&csv);
    if !start.is_empty() {
        command.arg("--start-values").args(start);
    }
    if strict {
        command.arg("--strict");
    }
    (command.output().unwrap(), csv)
}

/// One row of the README's table and what is wrong with the outcome, if anything.
fn check(case: &Case, strict: bool, failures: &mut Vec<String>) -> String {
    let dir = scratch("robust");
    let (out, csv) = run(case, &dir, strict);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let shown = stderr
        .trim()
        .replace(dir.to_str().unwrap(), "…")
        .replace('\n', " ⏎ ");
    let runs = case.finding && !strict;
    let expected = if runs { 0 } else { 1 };
    if out.status.code() != Some(expected) {
        failures.push(format!(
            "{} (strict: {strict}): exit {:?}, expected {expected}\n{stderr}",
            case.fault, out.status
        ));
    }
    if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
        failures.push(format!("{}: a panic\n{stderr}", case.fault));
    }
    if let Some(missing) = case.message.iter().find(|m| !stderr.contains(*m)) {
        failures.push(format!("{}: no `{missing}` in\n{stderr}", case.fault));
    }
    if case.finding {
        let (grade, rows) = if strict {
            ("error [", 0)
        } else {
            ("warning [", 21)
        };
        if !stderr.contains(grade) {
            failures.push(format!("{}: no `{grade}` in\n{stderr}", case.fault));
        }
        let written = fs::read_to_string(&csv).map_or(0, |t| t.lines().count().saturating_sub(1));
        if written != rows {
            failures.push(format!("{}: {written} rows, expected {rows}", case.fault));
        }
    }
    // Nothing was written outside the extraction folder.
    assert!(!dir.parent().unwrap().join("escaped.txt").exists());
    assert!(!Path::new("/tmp/qcar-robust-absolute.txt").exists());
    format!("| {} | `{shown}` |", case.fault)
}

#[test]
fn each_broken_fmu_is_refused_or_warned_about_and_named() {
    let header = [
        "| Fault | qcar's message |".to_owned(),
        "|---|---|".to_owned(),
    ];
    let (mut refused, mut warned) = (header.to_vec(), header.to_vec());
    let mut failures = Vec::new();
    for case in cases() {
        let row = check(&case, false, &mut failures);
        if case.finding {
            warned.push(row);
            check(&case, true, &mut failures);
        } else {
            refused.push(row);
        }
    }
    eprintln!(
        "refused:\n{}\n\nwarned:\n{}",
        refused.join("\n"),
        warned.join("\n")
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// `qcar run` (an experiment file) with an FMU that fails mid-run: exit code 1, the message
/// names the FMU, the call and the time, and the CSV holds every row up to the last good step,
/// each complete.
#[test]
fn a_failure_mid_run_keeps_every_row_up_to_the_last_good_step() {
    for (mode, status) in [("1", "fmi2Error"), ("3", "fmi2Fatal")] {
        let dir = scratch("robust-run");
        let fmu = FmuFiles::decay().write(&dir.join("decay.fmu"));
        let experiment = dir.join("fails.toml");
        let text = format!(
            "stop_time = 2.0\nstep = 0.1\nconnections = []\n[fmus.decay]\npath = \"{}\"\n\
             [fmus.decay.start]\nfail_mode = {mode}\nfail_time = 0.5\n[output]\ninterval = 0.1\n",
            fmu.display()
        );
        fs::write(&experiment, text).unwrap();
        let csv = dir.join("out.csv");
        let out = Command::new(env!("CARGO_BIN_EXE_qcar"))
            .arg("run")
            .arg(&experiment)
            .arg("--output-file")
            .arg(&csv)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            stderr.contains(&format!(
                "fmi2DoStep failed at t = 0.5 s with status {status}"
            )),
            "{stderr}"
        );
        assert!(stderr.contains("results up to t = 0.5 s"), "{stderr}");
        let text = fs::read_to_string(&csv).unwrap();
        assert!(text.ends_with('\n'), "the last row is complete");
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(times.len(), 6, "t = 0 .. 0.5 s: {text}");
        assert!((times[5] - 0.5).abs() < 1e-12, "{text}");
        let width = rows[0].len();
        assert!(rows.iter().all(|r| r.len() == width), "{text}");
    }
}
