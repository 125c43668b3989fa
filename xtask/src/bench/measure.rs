//! Running one measured child process: wall time and peak RSS from GNU time, CPU time from
//! this process's children's resource usage (microseconds; GNU time prints only hundredths),
//! and the `key value` lines the bench programs print.
//!
//! Every figure comes from a separate process so that the runs being compared can be
//! interleaved (A B A B ...) and share whatever the other users of the machine do to them.

use anyhow::{Context, Result, bail};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::Command;

/// A command line to measure.
#[derive(Debug, Clone)]
pub struct Job {
    pub program: PathBuf,
    pub args: Vec<String>,
}

impl Job {
    pub fn new(program: impl Into<PathBuf>, args: &[&str]) -> Self {
        Job {
            program: program.into(),
            args: args.iter().map(|a| (*a).to_owned()).collect(),
        }
    }

    fn describe(&self) -> String {
        format!("{} {}", self.program.display(), self.args.join(" "))
    }
}

/// What one run of a job gave.
#[derive(Debug, Clone, Default)]
pub struct Sample {
    /// Wall time of the whole process, s.
    pub wall: f64,
    /// User + system CPU time of the whole process, s.
    pub cpu: f64,
    /// Peak resident set size, KiB.
    pub max_rss_kib: f64,
    /// The program's `key value` lines (first number after the key).
    pub values: BTreeMap<String, f64>,
    pub stdout: String,
    pub stderr: String,
}

impl Sample {
    /// The CPU time `qcar run` or `qcar simulate` reports for the run itself (`... and 0.012345
    /// s CPU time` in its summary on standard error), s: without the unpacking and loading,
    /// whose file writes make the process's own CPU time vary from run to run.
    pub fn run_cpu(&self) -> Result<f64> {
        self.summary_seconds(" s CPU time")
    }

    /// The wall time `qcar run` or `qcar simulate` reports for the run itself (`... in 0.023 s
    /// wall time`), s: the steps alone, without unpacking, loading or starting child processes,
    /// and measured by the run's own clock (GNU time's has 10 ms steps).
    pub fn run_wall(&self) -> Result<f64> {
        self.summary_seconds(" s wall time")
    }

    /// The number before `mark` in the last summary on standard error, s.
    fn summary_seconds(&self, mark: &str) -> Result<f64> {
        let end = self
            .stderr
            .rfind(mark)
            .with_context(|| format!("no{mark} in the summary:\n{}", self.stderr))?;
        let start = self.stderr[..end].rfind(' ').map_or(0, |i| i + 1);
        let text = &self.stderr[start..end];
        text.parse()
            .with_context(|| format!("cannot read {text:?} s in:\n{}", self.stderr))
    }

    /// A value the program printed.
    pub fn value(&self, key: &str) -> Result<f64> {
        self.values
            .get(key)
            .copied()
            .with_context(|| format!("no `{key}` in the output:\n{}", self.stdout))
    }
}

/// GNU time reports the child's own figures, so no wrapper cost is counted.
const TIME: &str = "/usr/bin/time";

/// Runs `job` under GNU time.
pub fn measure(job: &Job, scratch: &std::path::Path) -> Result<Sample> {
    let report = scratch.join("time.txt");
    let cpu_before = children_cpu()?;
    let output = Command::new(TIME)
        .arg("-o")
        .arg(&report)
        .args(["-f", "%e %U %S %M"])
        .arg(&job.program)
        .args(&job.args)
        .output()
        .with_context(|| format!("cannot run {TIME} (GNU time is needed)"))?;
    if !output.status.success() {
        bail!(
            "`{}` failed ({}):\n{}",
            job.describe(),
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    // The child has been waited for, so its usage (and its own children's) is in ours now.
    let cpu = children_cpu()? - cpu_before;
    let times = std::fs::read_to_string(&report)?;
    // GNU time may put a "Command exited..." line first; the figures are the last line.
    let figures: Vec<f64> = times
        .lines()
        .last()
        .unwrap_or_default()
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .with_context(|| format!("cannot read GNU time's report {times:?}"))?;
    let [wall, _user, _system, rss] = figures[..] else {
        bail!("GNU time reported {times:?}");
    };
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    Ok(Sample {
        wall,
        cpu,
        max_rss_kib: rss,
        values: key_values(&stdout),
        stdout,
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    })
}

/// User + system CPU time of every waited-for child so far, s.
fn children_cpu() -> Result<f64> {
    use nix::sys::resource::{UsageWho, getrusage};
    let usage = getrusage(UsageWho::RUSAGE_CHILDREN).context("getrusage(RUSAGE_CHILDREN)")?;
    let seconds = |t: nix::sys::time::TimeVal| t.tv_sec() as f64 + t.tv_usec() as f64 * 1e-6;
    Ok(seconds(usage.user_time()) + seconds(usage.system_time()))
}

/// `key number ...` lines; the first number counts.
fn key_values(text: &str) -> BTreeMap<String, f64> {
    text.lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            let key = words.next()?;
            let value = words.next()?.parse().ok()?;
            Some((key.to_owned(), value))
        })
        .collect()
}

/// Runs every job `repeats` times, interleaved: round r runs job 0, 1, 2, ... once each.
/// Returns the samples per job.
pub fn interleaved(
    jobs: &[Job],
    repeats: usize,
    scratch: &std::path::Path,
) -> Result<Vec<Vec<Sample>>> {
    let mut samples = vec![Vec::with_capacity(repeats); jobs.len()];
    for _ in 0..repeats {
        for (job, out) in jobs.iter().zip(samples.iter_mut()) {
            out.push(measure(job, scratch)?);
        }
    }
    Ok(samples)
}

/// The median of `f` over the samples (the upper one of an even count).
pub fn median(samples: &[Sample], f: impl Fn(&Sample) -> Result<f64>) -> Result<f64> {
    let mut values = samples.iter().map(f).collect::<Result<Vec<f64>>>()?;
    if values.is_empty() {
        bail!("no samples");
    }
    values.sort_by(f64::total_cmp);
    Ok(values[values.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_values_take_the_first_number_and_skip_text() {
        let v = key_values("steps 50000\nwall_s 0.5\nlinear_error h 0.001 x 3\nnote\n");
        assert_eq!(v.get("steps"), Some(&50000.0));
        assert_eq!(v.get("wall_s"), Some(&0.5));
        assert!(!v.contains_key("linear_error"));
        assert!(!v.contains_key("note"));
    }

    #[test]
    fn the_run_cpu_and_wall_times_are_read_from_the_summary() {
        let sample = Sample {
            stderr: "progress\nsimulated 50 s to t = 50 s in 0.023 s wall time and 0.022923 s \
                     CPU time; results in x.csv\n"
                .to_owned(),
            ..Sample::default()
        };
        assert_eq!(sample.run_cpu().unwrap(), 0.022923);
        assert_eq!(sample.run_wall().unwrap(), 0.023);
        assert!(Sample::default().run_cpu().is_err());
        assert!(Sample::default().run_wall().is_err());
    }

    #[test]
    fn median_is_the_middle_of_the_sorted_values() {
        let s = |w| Sample {
            wall: w,
            ..Sample::default()
        };
        let samples = [s(5.0), s(1.0), s(3.0), s(4.0), s(2.0)];
        assert_eq!(median(&samples, |x| Ok(x.wall)).unwrap(), 3.0);
    }
}
