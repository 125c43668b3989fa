//! Issue 15, item 6: the rig interface in real time. `qcar run` as DCP master (the controller
//! FMU in process, the plant behind DCP) against `qcar dcp-slave QuarterCar.fmu` over
//! 127.0.0.1, SRT at 1 kHz on the thesis's step road: how late each step started against its
//! deadline, how many outputs came late or not at all, and the loop from an input DAT to the
//! first output DAT computed with it; then the same pair in NRT, unpaced, for the round trip of
//! a step's exchange (the input DAT out, the output DAT back after STC_do_step and
//! STC_send_outputs). The figures are what `qcar run` and `qcar dcp-slave` print at the end.
//!
//! The SRT session runs twice: with the default scheduler, as anyone starting `qcar` gets it,
//! and with both processes under SCHED_FIFO (`chrt -f 50`, where allowed), as a rig PC would
//! run them: on a shared machine the difference is the neighbours' share of the cores. The
//! kernel's real-time throttling (95 % of each second by default) stays in force.

use anyhow::{Context, Result, bail};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::binaries::Binaries;
use super::measure::{Job, measure};
use super::table::{Row, Verdict};

/// `qcar dcp-slave --once` serving the plant on a free port of 127.0.0.1.
struct SlaveProcess {
    child: Child,
    dcpx: PathBuf,
}

/// How the processes are scheduled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scheduling {
    Default,
    /// SCHED_FIFO priority 50 through `chrt`.
    Fifo,
}

impl Scheduling {
    /// `program args...`, under `chrt -f 50` for [`Scheduling::Fifo`].
    fn command(self, program: &Path) -> Command {
        match self {
            Scheduling::Default => Command::new(program),
            Scheduling::Fifo => {
                let mut c = Command::new(CHRT);
                c.args(["-f", "50"]).arg(program);
                c
            }
        }
    }

    fn job(self, program: &Path, args: &[&str]) -> Job {
        match self {
            Scheduling::Default => Job::new(program, args),
            Scheduling::Fifo => {
                let mut job = Job::new(CHRT, &["-f", "50"]);
                job.args.push(program.display().to_string());
                job.args.extend(args.iter().map(|a| (*a).to_owned()));
                job
            }
        }
    }

    fn name(self) -> &'static str {
        match self {
            Scheduling::Default => "default scheduler",
            Scheduling::Fifo => "both under SCHED_FIFO 50",
        }
    }

    /// Whether this machine lets us use it.
    fn available(self) -> bool {
        self == Scheduling::Default
            || Command::new(CHRT)
                .args(["-f", "50", "true"])
                .status()
                .is_ok_and(|s| s.success())
    }
}

const CHRT: &str = "chrt";

impl SlaveProcess {
    fn start(binaries: &Binaries, dir: &Path, name: &str, scheduling: Scheduling) -> Result<Self> {
        let dcpx = dir.join(format!("{name}.dcpx"));
        let _ = std::fs::remove_file(&dcpx);
        let child = scheduling
            .command(&binaries.qcar)
            .arg("dcp-slave")
            .arg(&binaries.plant_fmu)
            .args(["--bind", "127.0.0.1:0", "--once", "--write-description"])
            .arg(&dcpx)
            .args([
                "--start-values",
                "tire_liftoff",
                "true",
                "spring_lift",
                "true",
            ])
            // The fail-safe ramps F to 0 N after 3 + 10 ms without input, as on the rig, but
            // does not stop the slave within the minute: a stall of the shared machine longer
            // than 100 ms (one of 164 ms ended a run) is counted, not fatal.
            .args(["--safe-value", "F", "0", "--stop-ms", "60000"])
            .stderr(Stdio::piped())
            .spawn()
            .context("cannot start qcar dcp-slave")?;
        let mut slave = Self { child, dcpx };
        let started = Instant::now();
        while !slave.dcpx.exists() {
            if started.elapsed() > Duration::from_secs(30) {
                let _ = slave.child.kill();
                bail!("qcar dcp-slave wrote no description in 30 s");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        // The description is written just before the socket serves.
        std::thread::sleep(Duration::from_millis(200));
        Ok(slave)
    }

    /// Waits (up to 30 s) for the end of its one session; its standard error.
    fn finish(mut self) -> Result<String> {
        let started = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait()? {
                let mut err = String::new();
                if let Some(mut pipe) = self.child.stderr.take() {
                    pipe.read_to_string(&mut err)?;
                }
                if !status.success() {
                    bail!("qcar dcp-slave failed ({status}):\n{err}");
                }
                return Ok(err);
            }
            if started.elapsed() > Duration::from_secs(30) {
                let _ = self.child.kill();
                bail!("qcar dcp-slave did not end its session");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// The rig experiment: the skyhook controller in process, the plant over DCP, 1 ms steps,
/// the road up 0.1 m at 1 s and down at 25 s, every step recorded. `max_missed` is raised
/// from 10 to 60000: on a shared machine a stall of more than 10 ms would end the run, and
/// the bench is to count such misses over the whole minute, not stop at the first.
fn experiment(dir: &Path, binaries: &Binaries, dcpx: &Path, mode: &str, stop: f64) -> PathBuf {
    let port = free_port();
    let text = format!(
        r#"stop_time = {stop:?}
step = 1e-3
connections = [
    "road.zr -> plant.zr",
    "plant.zs_dot -> controller.zs_dot",
    "controller.F -> plant.F",
]

[participants.plant]
kind = "dcp"
description = {dcpx:?}
bind = "127.0.0.1:{port}"
mode = "{mode}"
max_missed = 60000

[participants.controller]
kind = "fmu"
path = {controller:?}
start = {{ law = "skyhook", kb = -15000.0 }}

[participants.road]
kind = "road"
profile = {{ kind = "steps", steps = [{{ time = 1.0, height = 0.1 }}, {{ time = 25.0, height = -0.1 }}] }}

[output]
file = {results:?}
interval = 1e-3
variables = ["road.zr", "plant.zs", "plant.zu", "plant.susp_deflection", "controller.F"]
"#,
        dcpx = dcpx.display().to_string(),
        controller = binaries.controller_fmu.display().to_string(),
        results = dir.join(format!("rig_{mode}.csv")).display().to_string(),
    );
    let path = dir.join(format!("rig_{mode}.toml"));
    let _ = std::fs::write(&path, text);
    path
}

fn free_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map_or(8081, |a| a.port())
}

/// The numbers after `key` in `line`: `key 123 us` -> 123.
fn after(line: &str, key: &str) -> Option<f64> {
    let rest = &line[line.find(key)? + key.len()..];
    let word = rest.split_whitespace().next()?;
    word.trim_end_matches([',', ';', ')']).parse().ok()
}

/// p50, p99 and max in µs after `marker` in `line` (`... p50 94 us, p99 3953 us, max 4141 us`).
fn quantiles(line: &str, marker: &str) -> Option<(f64, f64, f64)> {
    let part = &line[line.find(marker)?..];
    Some((
        after(part, "p50 ")?,
        after(part, "p99 ")?,
        after(part, "max ")?,
    ))
}

fn us(q: (f64, f64, f64)) -> String {
    format!("p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs", q.0, q.1, q.2)
}

/// The master's summary line of a DCP participant.
fn line_of<'a>(stderr: &'a str, mark: &str) -> Result<&'a str> {
    stderr
        .lines()
        .find(|l| l.contains(mark))
        .with_context(|| format!("no `{mark}` line in qcar run's output:\n{stderr}"))
}

/// Runs the SRT session of `stop` s (under each scheduling) and the NRT one of `nrt_stop` s;
/// the rows.
pub fn rows(binaries: &Binaries, scratch: &Path, stop: f64, nrt_stop: f64) -> Result<Vec<Row>> {
    let dir = scratch.join("dcp");
    std::fs::create_dir_all(&dir)?;
    let mut rows = Vec::new();
    for scheduling in [Scheduling::Default, Scheduling::Fifo] {
        if !scheduling.available() {
            rows.push(Row {
                item: "15",
                figure: format!("DCP SRT 1 kHz, {}", scheduling.name()),
                measured: "not measured: `chrt -f 50` is not allowed here".into(),
                comparison: String::new(),
                ratio: String::new(),
                target: String::new(),
                verdict: Verdict::Info,
            });
            continue;
        }
        rows.extend(srt_rows(binaries, &dir, stop, scheduling)?);
    }
    rows.push(nrt_row(binaries, &dir, nrt_stop)?);
    Ok(rows)
}

fn srt_rows(
    binaries: &Binaries,
    dir: &Path,
    stop: f64,
    scheduling: Scheduling,
) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let slave = SlaveProcess::start(binaries, dir, "srt", scheduling)?;
    let srt = experiment(dir, binaries, &slave.dcpx, "SRT", stop);
    let run = scheduling.job(&binaries.qcar, &["run", &srt.display().to_string()]);
    let sample = measure(&run, dir);
    let slave_err = slave.finish()?;
    let sample = sample?;
    let line = line_of(&sample.stderr, "DCP SRT")?;
    let parse = || -> Option<_> {
        let steps = after(line, "real time: ")?;
        let lateness = quantiles(line, "lateness ")?;
        let missed = after(line, "; ")?;
        let late = after(line, "missing at ")?;
        let points = after(line, " of ")?;
        let loop_delay = quantiles(line, "to output DAT n+1")?;
        Some((steps, lateness, missed, late, points, loop_delay))
    };
    let (steps, lateness, missed, late, points, loop_delay) =
        parse().with_context(|| format!("cannot read the DCP SRT line:\n{line}"))?;
    let slave_line = slave_err
        .lines()
        .find(|l| l.contains("SRT ticks"))
        .unwrap_or_default()
        .trim_start_matches("qcar dcp-slave: ")
        .to_owned();
    // Each time the master fell silent long enough for the safe value: how long at most.
    let silences: Vec<f64> = slave_err
        .lines()
        .filter(|l| l.contains("the safe values are in force"))
        .filter_map(|l| after(l, "no input for "))
        .collect();
    let failsafe = match silences.iter().copied().reduce(f64::max) {
        Some(longest) => format!(
            "; the fail-safe brought F to 0 N {} times (master silent up to {longest} ms)",
            silences.len()
        ),
        None => "; the fail-safe never acted".to_owned(),
    };
    let reference = "DCPLib's SRT example: 10 ms steps, single intervals 6.1 to 13.8 ms \
                     (3.9 ms early to 3.8 ms late)";
    let how = scheduling.name();
    rows.push(Row {
        item: "15",
        figure: format!(
            "DCP SRT 1 kHz over 127.0.0.1, {stop} s, {how}: step start against its deadline \
             (`qcar run` master with the controller FMU, `qcar dcp-slave` plant)"
        ),
        measured: format!(
            "{}; {missed:.0} of {steps:.0} steps missed their deadline",
            us(lateness)
        ),
        comparison: reference.into(),
        ratio: format!("max {:.2} ms vs 3.8 ms", lateness.2 / 1e3),
        target: "far tighter than DCPLib's".into(),
        verdict: Verdict::of(lateness.2 < 3800.0),
    });
    rows.push(Row {
        item: "15",
        figure: format!(
            "DCP SRT, {stop} s, {how}: the slave's outputs read after their point's deadline (+ half a \
             step) or not at all (last value held)"
        ),
        measured: format!("{late:.0} of {points:.0} points"),
        comparison: format!("slave: {slave_line}{failsafe}"),
        ratio: String::new(),
        target: String::new(),
        verdict: Verdict::Info,
    });
    rows.push(Row {
        item: "15",
        figure: format!(
            "DCP SRT, {stop} s, {how}: loop from the input DAT of point n to the output DAT of point \
             n+1, the first the slave computed with it"
        ),
        measured: us(loop_delay),
        comparison: "one step: 1000 µs (the slave computes on its own clock)".into(),
        ratio: String::new(),
        target: String::new(),
        verdict: Verdict::Info,
    });

    Ok(rows)
}

/// The NRT session, default scheduler: the round trip of each step's exchange.
fn nrt_row(binaries: &Binaries, dir: &Path, nrt_stop: f64) -> Result<Row> {
    let slave = SlaveProcess::start(binaries, dir, "nrt", Scheduling::Default)?;
    let nrt = experiment(dir, binaries, &slave.dcpx, "NRT", nrt_stop);
    let sample = measure(
        &Job::new(&binaries.qcar, &["run", &nrt.display().to_string()]),
        dir,
    );
    slave.finish()?;
    let sample = sample?;
    let line = line_of(&sample.stderr, "DCP NRT")?;
    let exchange = quantiles(line, "output DAT back")
        .with_context(|| format!("cannot read the DCP NRT line:\n{line}"))?;
    Ok(Row {
        item: "15",
        figure: format!(
            "DCP NRT over 127.0.0.1, {nrt_stop} s of 1 ms steps unpaced: round trip of a step's \
             data (input DAT, STC_do_step, STC_send_outputs out; ACKs, NTFs, output DAT back)"
        ),
        measured: us(exchange),
        comparison: format!("{:.1} s wall for {:.0} steps", sample.wall, nrt_stop * 1e3),
        ratio: String::new(),
        target: String::new(),
        verdict: Verdict::Info,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_lines_are_read() {
        let line = "plant: DCP SRT real time: 60000 steps, lateness p50 61 us, p99 130 us, max \
                    2140 us; 3 missed deadlines; outputs late or missing at 7 of 60001 points \
                    (last value held); output sequence gaps 0, skipped 0, stale 0, dropped 0; \
                    resent requests 0; loop from input DAT n to output DAT n+1: 59990 points, \
                    p50 940 us, p99 990 us, max 1800 us";
        assert_eq!(after(line, "real time: "), Some(60000.0));
        assert_eq!(quantiles(line, "lateness "), Some((61.0, 130.0, 2140.0)));
        assert_eq!(after(line, "; "), Some(3.0));
        assert_eq!(after(line, "missing at "), Some(7.0));
        assert_eq!(after(line, " of "), Some(60001.0));
        assert_eq!(
            quantiles(line, "to output DAT n+1"),
            Some((940.0, 990.0, 1800.0))
        );
    }
}
