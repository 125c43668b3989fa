//! Isolation (issue 20): an FMU run with `--isolate` that dereferences NULL, calls abort() or
//! loops forever in fmi2DoStep from t = 0.5 s ends the run with exit code 3 and a report naming
//! the FMU, the call, the time and the signal; the CSV holds every row up to the last completed
//! step, equal to the bytes of a well-behaved build of the same model; no child process is left
//! behind, also when qcar is killed or interrupted; an isolated well-behaved FMU writes the
//! bytes the in-process one does (the decay model, and the quarter car with its controller);
//! in a sweep, a run whose FMU crashes is a failed row while the study goes on; and the
//! isolated FMUs of a run share one host process.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "cli_support/mod.rs"]
mod cli_support;
#[path = "../../engine/tests/importer_support/mod.rs"]
mod importer_support;

use std::fs;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use cli_support::{qcar, text};
use importer_support::{FmuFiles, library, scratch};

/// The crash exit code, as the README lists it.
const CRASHED: i32 = 3;

/// The decay model built with `defines`, unpacked into `dir/name` (an unpacked folder, so the
/// child's command line names a path of this test, by which a left-behind child is found).
fn decay_folder(dir: &Path, name: &str, defines: &[&str]) -> PathBuf {
    let folder = dir.join(name);
    let files = FmuFiles {
        library: Some(library(defines)),
        ..FmuFiles::decay()
    };
    files.unpack_into(&folder);
    folder
}

/// `qcar simulate` of the decay FMU at `fmu` from 0 to 1 s in steps of 0.01 s into `csv`.
fn simulate(fmu: &Path, csv: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "simulate",
        fmu.to_str().unwrap(),
        "--stop-time",
        "1",
        "--step-size",
        "0.01",
        "--output-interval",
        "0.01",
        "--output-file",
        csv.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    qcar(&args)
}

/// Processes whose command line mentions `needle` (our children name their FMU folder).
fn processes_naming(needle: &str) -> Vec<String> {
    let mut found = Vec::new();
    for entry in fs::read_dir("/proc").unwrap().flatten() {
        let Ok(cmdline) = fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let line = String::from_utf8_lossy(&cmdline).replace('\0', " ");
        if line.contains("__fmu-host") && line.contains(needle) {
            found.push(format!("{}: {line}", entry.file_name().to_string_lossy()));
        }
    }
    found
}

/// Waits (bounded) until no process names `needle`; the kernel may take a moment to reap.
fn assert_no_child(needle: &str) {
    let deadline = Instant::now() + Duration::from_secs(5);
    loop {
        let left = processes_naming(needle);
        if left.is_empty() {
            return;
        }
        assert!(Instant::now() < deadline, "children left behind: {left:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The rows of the reference run (a build without the fault, in process) up to t = 0.5 s.
fn reference_rows(dir: &Path) -> String {
    let good = decay_folder(dir, "good", &[]);
    let csv = dir.join("good.csv");
    let out = simulate(&good, &csv, &[]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let all = fs::read_to_string(&csv).unwrap();
    // Header and the rows t = 0, 0.01, ..., 0.5: the last completed step ends at 0.5 s.
    let lines: Vec<&str> = all.lines().collect();
    assert_eq!(lines.len(), 1 + 101, "the reference run has its 101 rows");
    lines[..1 + 51].join("\n") + "\n"
}

/// One faulty build, isolated: exit code 3, the report, the rows before the fault, no child.
fn crashes(define: &str, extra: &[&str], cause: &str) {
    crashes_in(define, extra, "fmi2DoStep at t = 0.5 s", cause);
}

/// One faulty build, isolated, whose fault is in `call_at` (`fmi2DoStep at t = 0.5 s`).
fn crashes_in(define: &str, extra: &[&str], call_at: &str, cause: &str) {
    let dir = scratch(&format!("isolate-{}", define.trim_start_matches("-D")));
    let expected = reference_rows(&dir);
    let fmu = decay_folder(&dir, "faulty", &[define]);
    let csv = dir.join("faulty.csv");
    let mut args = vec!["--isolate"];
    args.extend_from_slice(extra);
    let out = simulate(&fmu, &csv, &args);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(CRASHED), "{stderr}");
    let report = format!("Crash: {call_at}: {cause}");
    assert!(stderr.contains(&report), "{report:?} not in {stderr}");
    assert!(stderr.contains("decay"), "the FMU is named: {stderr}");
    assert!(
        stderr.contains(fmu.to_str().unwrap()),
        "the FMU's path: {stderr}"
    );
    let written = fs::read_to_string(&csv).unwrap();
    assert_eq!(
        written, expected,
        "every row up to t = 0.5 s, as the good build"
    );
    assert_no_child(dir.to_str().unwrap());
}

#[test]
fn null_dereference_is_a_crash_report_with_sigsegv() {
    crashes("-DCRASH_NULL", &[], "killed by SIGSEGV");
}

/// The outputs read after a step travel with the step (the child reads them before it
/// answers): a crash in that read is still reported as the read, at the step's end, as the
/// read of an FMU in process would be, and the row of that time is not written.
#[test]
fn a_crash_in_the_read_after_a_step_names_the_read_and_its_time() {
    crashes_in(
        "-DCRASH_GET",
        &[],
        "fmi2GetReal at t = 0.51 s",
        "killed by SIGSEGV",
    );
}

#[test]
fn abort_is_a_crash_report_with_sigabrt() {
    crashes("-DCRASH_ABORT", &[], "killed by SIGABRT");
}

#[test]
fn an_endless_loop_is_killed_after_the_call_timeout() {
    let started = Instant::now();
    crashes(
        "-DCRASH_HANG",
        &["--call-timeout", "1"],
        "no answer within 1 s (call_timeout): killed",
    );
    // Bounded: the timeout, not the test harness, ended it.
    assert!(started.elapsed() < Duration::from_secs(60));
}

#[test]
fn an_isolated_well_behaved_fmu_writes_the_same_bytes() {
    let dir = scratch("isolate-same");
    let fmu = decay_folder(&dir, "good", &[]);
    let (inside, isolated) = (dir.join("in.csv"), dir.join("isolated.csv"));
    let start = ["--start-values", "k", "2.5", "u", "0.75"];
    let a = simulate(&fmu, &inside, &start);
    let mut args = vec!["--isolate"];
    args.extend_from_slice(&start);
    let b = simulate(&fmu, &isolated, &args);
    assert!(
        a.status.success() && b.status.success(),
        "{}",
        text(&b.stderr)
    );
    let (a, b) = (fs::read(&inside).unwrap(), fs::read(&isolated).unwrap());
    assert_eq!(text(&a).lines().count(), 102);
    assert_eq!(a, b);
    assert_no_child(dir.to_str().unwrap());
}

#[test]
fn a_killed_qcar_leaves_no_child_behind() {
    let dir = scratch("isolate-killed");
    let fmu = decay_folder(&dir, "hang", &["-DCRASH_HANG"]);
    let csv = dir.join("hang.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(["simulate", fmu.to_str().unwrap(), "--isolate"])
        .args([
            "--call-timeout",
            "100",
            "--stop-time",
            "1",
            "--step-size",
            "0.01",
        ])
        .arg("--output-file")
        .arg(&csv)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait (bounded) until the child hosts the FMU, then kill qcar the hard way.
    let deadline = Instant::now() + Duration::from_secs(30);
    while processes_naming(dir.to_str().unwrap()).is_empty() {
        assert!(Instant::now() < deadline, "the FMU's process never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_no_child(dir.to_str().unwrap());
}

#[test]
fn ctrl_c_ends_an_isolated_run_cleanly_and_its_children() {
    let dir = scratch("isolate-ctrl-c");
    let fmu = decay_folder(&dir, "good", &[]);
    let csv = dir.join("long.csv");
    // A run of a million steps, in its own process group, as a terminal's foreground job.
    let child = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(["simulate", fmu.to_str().unwrap(), "--isolate"])
        .args(["--stop-time", "10000", "--step-size", "0.01"])
        .arg("--output-file")
        .arg(&csv)
        .stderr(Stdio::piped())
        .process_group(0)
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(30);
    while fs::metadata(&csv).map_or(0, |m| m.len()) < 10_000 {
        assert!(Instant::now() < deadline, "the run never wrote rows");
        std::thread::sleep(Duration::from_millis(20));
    }
    // Ctrl-C reaches the whole group: qcar and the FMU's process.
    let group = format!("-{}", child.id());
    let status = Command::new("kill")
        .args(["-INT", "--", &group])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    let written = fs::read_to_string(&csv).unwrap();
    assert!(
        written.ends_with('\n'),
        "the last row is complete after Ctrl-C"
    );
    assert_no_child(dir.to_str().unwrap());
}

/// QuarterCar.fmu and SuspensionController.fmu, packaged (debug builds) once per process.
fn fmus() -> &'static (PathBuf, PathBuf) {
    static FMUS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    FMUS.get_or_init(|| {
        let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("isolate-fmus-{}", std::process::id()));
        let options = xtask::Options {
            release: false,
            out_dir: Some(out_dir),
            // The FMI 2.0 archives are all these tests run; the FMI 3.0 ones would only cost
            // build time.
            fmi: vec![xtask::FmiVersion::Fmi2],
            ..xtask::Options::default()
        };
        let paths = xtask::build_fmus(&options).expect("packaging the FMUs");
        let find = |stem: &str| {
            paths
                .iter()
                .find(|p| p.file_stem().is_some_and(|s| s == stem))
                .cloned()
                .unwrap()
        };
        (find("QuarterCar"), find("SuspensionController"))
    })
}

#[test]
fn the_quarter_car_with_its_controller_isolated_writes_the_same_bytes() {
    let dir = scratch("isolate-skyhook");
    let text_of = |isolate: bool| {
        let paths = skyhook_experiment(50.0, "");
        // The participant's own key, as a user writes it (not --isolate).
        match isolate {
            true => paths
                .replace(
                    "[fmus.plant]\n",
                    "[fmus.plant]\nisolate = true\ncall_timeout = 30\n",
                )
                .replace("[fmus.controller]\n", "[fmus.controller]\nisolate = true\n"),
            false => paths,
        }
    };
    let mut outputs = Vec::new();
    for isolate in [false, true] {
        let experiment = dir.join(format!("skyhook-{isolate}.toml"));
        fs::write(&experiment, text_of(isolate)).unwrap();
        let csv = dir.join(format!("skyhook-{isolate}.csv"));
        let out = qcar(&[
            "run",
            experiment.to_str().unwrap(),
            "--stop-time",
            "3",
            "--output-file",
            csv.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        outputs.push(fs::read(&csv).unwrap());
    }
    assert!(text(&outputs[0]).lines().count() > 1000);
    assert_eq!(outputs[0], outputs[1]);
}

/// `skyhook_step.toml` with the packaged FMUs, cut to `stop` s, with `extra` appended.
fn skyhook_experiment(stop: f64, extra: &str) -> String {
    let (plant, controller) = fmus();
    let template = fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../experiments/skyhook_step.toml"
    ))
    .unwrap();
    let text = template
        .replace("../target/fmu/QuarterCar.fmu", plant.to_str().unwrap())
        .replace(
            "../target/fmu/SuspensionController.fmu",
            controller.to_str().unwrap(),
        )
        .replace("stop_time = 50.0", &format!("stop_time = {stop:?}"));
    text + extra
}

/// Issue 20 item 3: a study whose runs share the experiment, all three FMUs isolated (so the
/// run's FMUs share one host process), the decay model crashing in the run with k = 3: that
/// run is a failed row naming the FMU, the call, the time and the signal, the other run's
/// metrics are those of the same run without the decay model, and no host is left.
#[test]
fn in_a_sweep_a_crashing_run_is_a_failed_row_and_the_study_goes_on() {
    let dir = scratch("isolate-sweep");
    let decay = decay_folder(&dir, "decay", &["-DCRASH_NULL_IF_K_ABOVE=2"]);
    let isolated = |text: String| {
        text.replace("[fmus.plant]\n", "[fmus.plant]\nisolate = true\n")
            .replace("[fmus.controller]\n", "[fmus.controller]\nisolate = true\n")
    };
    let with_decay = format!(
        "\n[fmus.decay]\npath = '{}'\nisolate = true\n\n[fmus.decay.start]\nk = 1.0\n",
        decay.display()
    );
    let study = dir.join("study.toml");
    fs::write(&study, isolated(skyhook_experiment(1.0, &with_decay))).unwrap();
    let out = dir.join("out");
    let sweep = qcar(&[
        "sweep",
        study.to_str().unwrap(),
        "--vary",
        "decay.k=1,3",
        "--output",
        out.to_str().unwrap(),
    ]);
    let stderr = text(&sweep.stderr);
    assert!(sweep.status.success(), "{stderr}");
    assert!(stderr.contains("1 failed"), "{stderr}");
    let rows = runs(&out);
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert_eq!(rows[0]["error"], "", "k = 1 finishes: {rows:?}");
    let error = &rows[1]["error"];
    assert!(
        error.contains("decay")
            && error.contains("Crash: fmi2DoStep at t = 0.5 s: killed by SIGSEGV"),
        "k = 3 is a crash row: {error}"
    );
    assert_eq!(rows[1]["wk_rms_m_s2"], "", "a failed run has no metrics");

    // The finished row is the run without the decay model (which is connected to nothing).
    let alone = dir.join("alone.toml");
    fs::write(&alone, skyhook_experiment(1.0, "")).unwrap();
    let alone_out = dir.join("alone");
    let single = qcar(&[
        "sweep",
        alone.to_str().unwrap(),
        "--vary",
        "controller.kb=-15000",
        "--output",
        alone_out.to_str().unwrap(),
    ]);
    assert!(single.status.success(), "{}", text(&single.stderr));
    let wk = &rows[0]["wk_rms_m_s2"];
    assert!(!wk.is_empty());
    assert_eq!(wk, &runs(&alone_out)[0]["wk_rms_m_s2"]);
    assert_no_child(dir.to_str().unwrap());
}

/// The rows of a study's runs.csv, by column name.
fn runs(study: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut reader = csv::Reader::from_path(study.join("runs.csv")).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.unwrap().iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

/// The hosts `qcar` process `parent` started (`__fmu-host ... --parent PID`).
fn hosts_of(parent: u32) -> Vec<String> {
    let flag = format!("--parent {parent} ");
    processes_naming("__fmu-host")
        .into_iter()
        .filter(|line| line.contains(&flag))
        .collect()
}

/// The isolated FMUs of one run share one host process: two decay models, one of which hangs
/// in its step from t = 0.5 s, are both served by the single host qcar started, and killing
/// qcar leaves none behind.
#[test]
fn the_isolated_fmus_of_a_run_share_one_host() {
    let dir = scratch("isolate-shared");
    let good = decay_folder(&dir, "good", &[]);
    let hang = decay_folder(&dir, "hang", &["-DCRASH_HANG"]);
    let experiment = dir.join("two.toml");
    let fmu = |name: &str, folder: &Path| {
        format!(
            "[fmus.{name}]\npath = '{}'\nisolate = true\ncall_timeout = 100\n\n",
            folder.display()
        )
    };
    let text = format!(
        "stop_time = 1.0\nstep = 0.01\nconnections = []\n\n{}{}",
        fmu("a", &good),
        fmu("b", &hang)
    );
    fs::write(&experiment, text).unwrap();
    let mut run = Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(["run", experiment.to_str().unwrap(), "--output-file"])
        .arg(dir.join("two.csv"))
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait (bounded) until the run hangs in b's step, both FMUs built by then.
    let deadline = Instant::now() + Duration::from_secs(30);
    while hosts_of(run.id()).is_empty() {
        assert!(Instant::now() < deadline, "no host started");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    let hosts = hosts_of(run.id());
    run.kill().unwrap();
    run.wait().unwrap();
    assert_eq!(hosts.len(), 1, "one host for the run's two FMUs: {hosts:?}");
    assert_no_child(dir.to_str().unwrap());
}
