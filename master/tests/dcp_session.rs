//! `qcar run` as a DCP master of `qcar dcp-slave` over 127.0.0.1: in NRT the results equal the
//! same experiment with the plant FMU in process, bit for bit, for every output the FMU declares
//! free of direct feedthrough (zs, zu, zs_dot, susp_deflection; not zu_dot, which depends on zr:
//! the tire-damper impulse of a road jump); the controller's force too; in SRT the session runs on the slave's clock and says how it kept time.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod thesis_support;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn qcar() -> Command {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
}

/// A `qcar dcp-slave --once` serving the plant on a free port, and its description.
struct SlaveProcess {
    child: Child,
    dcpx: PathBuf,
}

impl SlaveProcess {
    fn start(dir: &Path, extra: &[&str]) -> Self {
        let dcpx = dir.join("rig.dcpx");
        let child = qcar()
            .arg("dcp-slave")
            .arg(&thesis_support::fmus().plant)
            .args(["--bind", "127.0.0.1:0", "--once", "--write-description"])
            .arg(&dcpx)
            .args([
                "--start-values",
                "tire_liftoff",
                "true",
                "spring_lift",
                "true",
            ])
            .args(extra)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let started = Instant::now();
        while !dcpx.exists() {
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "the slave wrote no description"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        // The description is written just before the socket serves: give it a moment.
        std::thread::sleep(Duration::from_millis(100));
        Self { child, dcpx }
    }

    /// Waits (bounded) for the slave to end its one session; its stderr.
    fn finish(mut self) -> (bool, String) {
        let started = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                let mut err = String::new();
                use std::io::Read;
                self.child
                    .stderr
                    .take()
                    .unwrap()
                    .read_to_string(&mut err)
                    .unwrap();
                return (status.success(), err);
            }
            if started.elapsed() > Duration::from_secs(20) {
                let _ = self.child.kill();
                panic!("the slave did not end its session");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

const CONNECTIONS: &str = r#"connections = [
    "road.zr -> plant.zr",
    "plant.zs_dot -> controller.zs_dot",
    "controller.F -> plant.F",
]
"#;

fn experiment(dir: &Path, name: &str, step: f64, stop: f64, plant: &str) -> PathBuf {
    let fmus = thesis_support::fmus();
    let text = format!(
        "stop_time = {stop}\nstep = {step}\n{CONNECTIONS}\n{plant}\n\
         [participants.controller]\nkind = \"fmu\"\npath = {:?}\nstart = {{ law = \"skyhook\", kb = -15000.0 }}\n\n\
         [participants.road]\nkind = \"road\"\nprofile = {{ kind = \"steps\", steps = [{{ time = 0.5, height = 0.1 }}] }}\n\n\
         [output]\ninterval = {step}\nvariables = [\"plant.zs\", \"plant.zu\", \"plant.zs_dot\", \"plant.susp_deflection\", \"controller.F\"]\n",
        fmus.controller.display()
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn in_process(fmu: &Path) -> String {
    format!(
        "[participants.plant]\nkind = \"fmu\"\npath = {:?}\nstart = {{ tire_liftoff = true, spring_lift = true }}\n",
        fmu.display()
    )
}

fn over_dcp(dcpx: &Path, mode: &str, port: u16) -> String {
    format!(
        "[participants.plant]\nkind = \"dcp\"\ndescription = {:?}\nbind = \"127.0.0.1:{port}\"\nmode = \"{mode}\"\n",
        dcpx.display()
    )
}

fn run(experiment: &Path, csv: &Path) -> (bool, String) {
    let out = qcar()
        .arg("run")
        .arg(experiment)
        .arg("--output-file")
        .arg(csv)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn free_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn nrt_over_loopback_equals_the_fmu_in_process_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let fmus = thesis_support::fmus();
    let reference = experiment(dir.path(), "local", 1e-3, 2.0, &in_process(&fmus.plant));
    let (ok, err) = run(&reference, &dir.path().join("local.csv"));
    assert!(ok, "{err}");

    let slave = SlaveProcess::start(dir.path(), &[]);
    let remote = experiment(
        dir.path(),
        "remote",
        1e-3,
        2.0,
        &over_dcp(&slave.dcpx, "NRT", free_port()),
    );
    let (ok, err) = run(&remote, &dir.path().join("remote.csv"));
    let (slave_ok, slave_err) = slave.finish();
    assert!(ok, "{err}\nslave: {slave_err}");
    assert!(slave_ok, "{slave_err}");
    assert!(slave_err.contains("0 NACKs sent"), "{slave_err}");
    let local = std::fs::read_to_string(dir.path().join("local.csv")).unwrap();
    let remote = std::fs::read_to_string(dir.path().join("remote.csv")).unwrap();
    assert_eq!(local.lines().count(), 2002);
    // Every value written with round-trip precision: equal text is equal bits.
    for (i, (a, b)) in local.lines().zip(remote.lines()).enumerate() {
        assert_eq!(a, b, "row {i}");
    }
    // The road step at 0.5 s moved the body.
    let last: Vec<f64> = local
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(last[1] > 0.05, "{last:?}");
}

#[test]
fn the_step_must_be_one_of_the_slaves_time_resolutions() {
    let dir = tempfile::tempdir().unwrap();
    let slave = SlaveProcess::start(dir.path(), &[]);
    let remote = experiment(
        dir.path(),
        "remote",
        3e-3,
        1.0,
        &over_dcp(&slave.dcpx, "NRT", free_port()),
    );
    let (ok, err) = run(&remote, &dir.path().join("remote.csv"));
    assert!(!ok);
    assert!(
        err.contains("the step 0.003 s is none of the slave's time resolutions"),
        "{err}"
    );
    assert!(err.contains("remote.toml:"), "{err}");
    let mut child = slave.child;
    let _ = child.kill();
    let _ = child.wait();
}

#[test]
fn srt_over_loopback_runs_on_the_slaves_clock() {
    let dir = tempfile::tempdir().unwrap();
    // 50 Hz for 2 s: the master waits up to 10 ms past each deadline for the slave's outputs.
    let slave = SlaveProcess::start(dir.path(), &["--safe-value", "F", "0"]);
    let nrt = experiment(
        dir.path(),
        "nrt",
        0.02,
        2.0,
        &in_process(&thesis_support::fmus().plant),
    );
    let (ok, err) = run(&nrt, &dir.path().join("nrt.csv"));
    assert!(ok, "{err}");
    let remote = experiment(
        dir.path(),
        "srt",
        0.02,
        2.0,
        &over_dcp(&slave.dcpx, "SRT", free_port()),
    );
    let started = Instant::now();
    let (ok, err) = run(&remote, &dir.path().join("srt.csv"));
    let wall = started.elapsed();
    let (slave_ok, slave_err) = slave.finish();
    assert!(ok, "{err}\nslave: {slave_err}");
    assert!(slave_ok, "{slave_err}");
    // Paced: 100 steps of 20 ms take 2 s of wall time.
    assert!(wall >= Duration::from_millis(1990), "{wall:?}");
    let line = err
        .lines()
        .find(|l| l.contains("DCP SRT"))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(line.contains("real time: 100 steps"), "{line}");
    // On time, SRT computes what NRT computes: the slave's tick n uses the inputs the master
    // sent at point n-1, as NRT's step does.
    let on_time = line.contains("outputs late or missing at 0 of")
        && slave_err.contains(" (0 late, 0 without the input");
    if on_time {
        let nrt = std::fs::read_to_string(dir.path().join("nrt.csv")).unwrap();
        let srt = std::fs::read_to_string(dir.path().join("srt.csv")).unwrap();
        assert_eq!(nrt, srt);
    } else {
        eprintln!("late points on this machine, results not compared: {line}\n{slave_err}");
    }
}
