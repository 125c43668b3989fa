//! `cargo xtask bench`: the figures of issue 7 (and issue 3's ns per step), each against its
//! comparison measured in the same invocation.
//!
//! Every figure is a separate process, and the processes being compared run interleaved (one
//! of each per round, `repeats` rounds) so that whatever else the machine does falls on both;
//! the median of the rounds counts. Rates come from CPU time (user + system), not wall time:
//! on a shared machine wall time measures the neighbours. A `qcar` rate uses the CPU time that
//! `qcar` reports for the run itself (not the unpacking and loading of the FMUs, whose file
//! writes vary by milliseconds from process to process), minus that of a one-step run of the
//! same command (initialisation), so a rate is the stepping alone, as it is for the in-process
//! figures of the Rust loop and of fmpy.

mod binaries;
mod dcp;
mod machine;
mod measure;
mod scenarios;
mod sweep;
mod table;

pub use scenarios::CONTAINER as SKYHOOK_CONTAINER;

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

pub use binaries::Binaries;
pub use machine::Machine;
pub use measure::{Job, Sample};
pub use table::{Row, Table, Verdict};

use measure::{interleaved, median};
use scenarios::STEP;

/// How big a bench run is.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Tiny sizes and one repetition: checks that every part runs, measures nothing.
    pub quick: bool,
    /// Rounds of interleaved repetitions (the issue asks for at least 5).
    pub repeats: usize,
    /// Leave out fmpy and fmucontainer (items 2 and 3's comparisons).
    pub no_python: bool,
    /// Also write the Markdown table here.
    pub markdown: Option<PathBuf>,
    /// Only these parts ([`PARTS`]); all when empty.
    pub only: Vec<String>,
}

/// The parts of a bench run, in order, as `--only` names them.
pub const PARTS: [&str; 8] = [
    "coupled", "alone", "sweeps", "memory", "plant", "dcp", "sweep", "isolate",
];

impl Default for BenchOptions {
    fn default() -> Self {
        BenchOptions {
            quick: false,
            repeats: 5,
            no_python: false,
            markdown: None,
            only: Vec::new(),
        }
    }
}

/// Simulated spans in s.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    short: f64,
    long: f64,
    rss_short: f64,
    rss_long: f64,
    sweep_runs: usize,
    sweep_stop: f64,
    python: f64,
    /// The DCP sessions: SRT and NRT.
    dcp_srt: f64,
    dcp_nrt: f64,
    /// The isolated run against the in-process one.
    isolate: f64,
}

impl Sizes {
    fn of(options: &BenchOptions) -> Self {
        if options.quick {
            Sizes {
                short: 0.5,
                long: 2.0,
                rss_short: 0.2,
                rss_long: 1.0,
                sweep_runs: 4,
                sweep_stop: 0.2,
                python: 0.2,
                dcp_srt: 2.0,
                dcp_nrt: 1.0,
                isolate: 0.5,
            }
        } else {
            Sizes {
                short: 50.0,
                long: 1000.0,
                rss_short: 10.0,
                rss_long: 1000.0,
                sweep_runs: 256,
                sweep_stop: 10.0,
                python: 50.0,
                dcp_srt: 60.0,
                dcp_nrt: 10.0,
                isolate: 50.0,
            }
        }
    }
}

fn steps(span: f64) -> f64 {
    (span / STEP).round()
}

/// Builds everything, measures every figure and returns the table.
pub fn run(options: &BenchOptions) -> Result<Table> {
    let machine = Machine::now();
    let sizes = Sizes::of(options);
    let scratch = target_dir().join("bench");
    std::fs::create_dir_all(&scratch)?;
    let binaries = binaries::build(&scratch.join("fmu"))?;
    let repeats = options.repeats.max(1);
    let python = if options.no_python {
        None
    } else {
        scenarios::python()
    };
    let bench = Bench {
        binaries,
        scratch,
        sizes,
        repeats,
        python,
        quick: options.quick,
    };
    let mut rows = Vec::new();
    let wanted = |part: &str| options.only.is_empty() || options.only.iter().any(|o| o == part);
    if wanted("coupled") {
        eprintln!("bench: 1-2 coupled runs ...");
        rows.extend(bench.coupled()?);
    }
    if wanted("alone") {
        eprintln!("bench: 3 one FMU alone ...");
        rows.extend(bench.alone()?);
    }
    if wanted("sweeps") {
        eprintln!("bench: 4 sweeps ...");
        rows.extend(bench.sweeps()?);
    }
    if wanted("memory") {
        eprintln!("bench: 5 memory ...");
        rows.extend(bench.memory()?);
    }
    if wanted("plant") {
        eprintln!("bench: 6 plant cost and accuracy ...");
        rows.extend(bench.plant()?);
    }
    if wanted("dcp") {
        eprintln!(
            "bench: issue 15 DCP in real time ({} s SRT, {} s NRT) ...",
            bench.sizes.dcp_srt, bench.sizes.dcp_nrt
        );
        rows.extend(dcp::rows(
            &bench.binaries,
            &bench.scratch,
            bench.sizes.dcp_srt,
            bench.sizes.dcp_nrt,
        )?);
    }
    if wanted("sweep") {
        eprintln!("bench: issue 18 qcar sweep on 1 and 2 threads ...");
        rows.extend(bench.sweep_command()?);
    }
    if wanted("isolate") {
        eprintln!(
            "bench: issue 20 isolated FMUs ({} s skyhook) ...",
            bench.sizes.isolate
        );
        rows.extend(bench.isolate()?);
    }
    let table = Table {
        machine,
        repeats,
        rows,
        load_end: machine::load_average(),
    };
    if let Some(path) = &options.markdown {
        std::fs::write(path, table.markdown())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(table)
}

struct Bench {
    binaries: Binaries,
    scratch: PathBuf,
    sizes: Sizes,
    repeats: usize,
    python: Option<PathBuf>,
    quick: bool,
}

/// Where cargo builds: `$CARGO_TARGET_DIR` (relative to the workspace) or `target`, as the
/// packager has it.
fn target_dir() -> PathBuf {
    let root = crate::workspace::workspace_root();
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map_or_else(|| root.join("target"), |dir| root.join(dir))
}

fn millions(rate: f64) -> String {
    format!("{:.2} M steps/s", rate / 1e6)
}

fn path(p: &Path) -> String {
    p.display().to_string()
}

impl Bench {
    fn qcar_run(&self, experiment: &Path, stop: f64) -> Job {
        let mut job = Job::new(&self.binaries.qcar, &["run"]);
        job.args.push(path(experiment));
        job.args
            .extend(["--stop-time".to_owned(), format!("{stop:?}")]);
        job
    }

    fn python_job(&self, args: &[String]) -> Option<Job> {
        let python = self.python.as_ref()?;
        let mut job = Job::new(python, &[]);
        job.args.push(path(&scenarios::fmpy_script()));
        job.args.extend(args.iter().cloned());
        Some(job)
    }

    /// Issue 20: skyhook_step with both FMUs isolated (`qcar run --isolate`) against the same
    /// run in process, interleaved. By CPU: steps per CPU second of the whole process tree
    /// (the FMUs' host process is waited for by qcar, so its CPU time is in it), minus a
    /// one-step run of the same command (unpacking, loading, starting the host); by wall time:
    /// the run's own clock. Both count: a side that spins while the other works costs CPU time
    /// but saves wall time.
    fn isolate(&self) -> Result<Vec<Row>> {
        let span = self.sizes.isolate;
        let quiet = scenarios::experiment(&self.scratch, &self.binaries, span, false)?;
        let isolated = |stop: f64| {
            let mut job = self.qcar_run(&quiet, stop);
            job.args.push("--isolate".to_owned());
            job
        };
        let jobs = [
            self.qcar_run(&quiet, STEP),
            self.qcar_run(&quiet, span),
            isolated(STEP),
            isolated(span),
        ];
        let samples = interleaved(&jobs, self.repeats, &self.scratch)?;
        let rate = |base: usize, run: usize, f: fn(&Sample) -> f64| -> Result<f64> {
            let (b, r) = (
                median(&samples[base], |s| Ok(f(s)))?,
                median(&samples[run], |s| Ok(f(s)))?,
            );
            Ok(steps(span) / (r - b).max(1e-9))
        };
        let (inside, outside) = (rate(0, 1, |s| s.cpu)?, rate(2, 3, |s| s.cpu)?);
        // By the run's own clock, which starts after the children are up: no one-step run to
        // subtract.
        let wall = |run: usize| -> Result<f64> {
            Ok(steps(span) / median(&samples[run], Sample::run_wall)?.max(1e-9))
        };
        let (inside_wall, outside_wall) = (wall(1)?, wall(3)?);
        let thousands = |r: f64| format!("{:.1} k steps/s", r / 1e3);
        Ok(vec![
            Row {
                item: "20",
                figure: format!(
                    "`qcar run --isolate` skyhook, {span} s, both FMUs in one host process (CPU time of qcar and its host)"
                ),
                measured: thousands(outside),
                comparison: format!("in process: {}", thousands(inside)),
                ratio: format!("{:.1}x the time per step", inside / outside),
                target: "<= 3x".into(),
                verdict: Verdict::of(inside / outside <= 3.0),
            },
            Row {
                item: "20",
                figure: format!(
                    "`qcar run --isolate` skyhook, {span} s, by wall time (the run's own clock)"
                ),
                measured: thousands(outside_wall),
                comparison: format!("in process: {}", thousands(inside_wall)),
                ratio: format!("{:.1}x the time per step", inside_wall / outside_wall),
                target: "<= 3x".into(),
                verdict: Verdict::of(inside_wall / outside_wall <= 3.0),
            },
        ])
    }

    /// Items 1 and 2: the coupled system through qcar, the plain Rust loop, fmpy.
    fn coupled(&self) -> Result<Vec<Row>> {
        let Sizes {
            short,
            long,
            python,
            ..
        } = self.sizes;
        let quiet = scenarios::experiment(&self.scratch, &self.binaries, short, false)?;
        let quiet_long = scenarios::experiment(&self.scratch, &self.binaries, long, false)?;
        let csv = scenarios::experiment(&self.scratch, &self.binaries, short, true)?;
        let direct = |stop: f64| Job::new(&self.binaries.direct, &["direct", &format!("{stop:?}")]);
        let mut jobs = vec![
            self.qcar_run(&quiet, STEP),
            self.qcar_run(&quiet, short),
            self.qcar_run(&quiet_long, long),
            self.qcar_run(&csv, short),
            direct(short),
            direct(long),
        ];
        let fmus = [
            path(&self.binaries.plant_fmu),
            path(&self.binaries.controller_fmu),
        ];
        let stop = format!("{python:?}");
        let fmpy_loop = self.python_job(&[
            "loop".into(),
            fmus[0].clone(),
            fmus[1].clone(),
            stop.clone(),
        ]);
        let container = match &self.python {
            Some(_) => {
                let venv_bin = self
                    .python
                    .as_ref()
                    .and_then(|p| p.parent())
                    .unwrap_or(Path::new("."));
                Some(scenarios::container(
                    &self.scratch,
                    &self.binaries,
                    venv_bin,
                )?)
            }
            None => None,
        };
        let fmpy_container =
            container.and_then(|c| self.python_job(&["container".into(), path(&c), stop]));
        jobs.extend(fmpy_loop.iter().cloned());
        jobs.extend(fmpy_container.iter().cloned());
        let samples = interleaved(&jobs, self.repeats, &self.scratch)?;
        let base_cpu = median(&samples[0], Sample::run_cpu)?;
        let qcar_rate = |i: usize, span: f64| -> Result<f64> {
            Ok(steps(span) / (median(&samples[i], Sample::run_cpu)? - base_cpu).max(1e-9))
        };
        let direct_rate = |i: usize| -> Result<f64> {
            median(&samples[i], |s| {
                Ok(s.value("steps")? / s.value("cpu_s")?.max(1e-9))
            })
        };
        let mut rows = Vec::new();
        for (figure, q, d, span) in [("50 s", 1, 4, short), ("1000 s", 2, 5, long)] {
            let (q, d) = (qcar_rate(q, span)?, direct_rate(d)?);
            let overhead = d / q;
            rows.push(Row {
                item: "1",
                figure: format!("`qcar run` skyhook, {span} s, no CSV rows ({figure} case)"),
                measured: millions(q),
                comparison: format!("Rust loop of the model crates: {}", millions(d)),
                ratio: format!("overhead {overhead:.2}"),
                target: "<= 1.5 and >= 5 M steps/s".into(),
                verdict: Verdict::of(overhead <= 1.5 && q >= 5e6),
            });
        }
        let (with_csv, without) = (qcar_rate(3, short)?, qcar_rate(1, short)?);
        rows.push(Row {
            item: "1",
            figure: format!("`qcar run` skyhook, {short} s, 7 columns every step"),
            measured: millions(with_csv),
            comparison: format!("no CSV rows: {}", millions(without)),
            ratio: format!("{:.2}x the time", without / with_csv),
            target: String::new(),
            verdict: Verdict::Info,
        });
        let qcar_short = qcar_rate(1, short)?;
        let python_rows = [
            ("FMU2Slave loop", fmpy_loop.is_some(), Some(100.0)),
            (
                "container FMU (fmucontainer), FMU2Slave loop",
                fmpy_container.is_some(),
                None,
            ),
        ];
        // The fmpy jobs follow the six Rust ones, those present in this order.
        let mut next = 6;
        for (name, present, target) in python_rows {
            if !present {
                rows.push(not_measured(
                    "2",
                    &format!("fmpy {name}"),
                    "no Python venv with fmpy",
                ));
                continue;
            }
            let rate = direct_rate(next)?;
            next += 1;
            let speedup = qcar_short / rate;
            rows.push(Row {
                item: "2",
                figure: format!("fmpy {name}, {python} s"),
                measured: format!("{:.0} steps/s", rate),
                comparison: format!("`qcar run` {short} s: {}", millions(qcar_short)),
                ratio: format!("qcar {speedup:.0}x faster"),
                target: target.map_or(String::new(), |t| format!("qcar >= {t}x")),
                verdict: target.map_or(Verdict::Info, |t| Verdict::of(speedup >= t)),
            });
        }
        Ok(rows)
    }

    /// Item 3: QuarterCar.fmu alone with a road CSV, qcar simulate against fmpy simulate.
    fn alone(&self) -> Result<Vec<Row>> {
        let span = self.sizes.python;
        let road = scenarios::road_csv(&self.scratch, span)?;
        let out = |name: &str| path(&self.scratch.join(name));
        let simulate = |stop: f64, interval: f64, file: &str| {
            let mut job = Job::new(&self.binaries.qcar, &["simulate"]);
            job.args.push(path(&self.binaries.plant_fmu));
            for (flag, value) in [
                ("--input-file", path(&road)),
                ("--stop-time", format!("{stop:?}")),
                ("--step-size", format!("{STEP:?}")),
                ("--output-interval", format!("{interval:?}")),
                ("--output-file", out(file)),
            ] {
                job.args.extend([flag.to_owned(), value]);
            }
            job
        };
        let mut jobs = vec![
            simulate(STEP, STEP, "alone_base.csv"),
            simulate(span, STEP, "alone_csv.csv"),
            simulate(span, span, "alone_quiet.csv"),
        ];
        let fmu = path(&self.binaries.plant_fmu);
        let stop = format!("{span:?}");
        let fmpy_csv = self.python_job(&[
            "simulate".into(),
            fmu.clone(),
            path(&road),
            stop.clone(),
            out("alone_fmpy.csv"),
        ]);
        let fmpy_mem = self.python_job(&["simulate".into(), fmu, path(&road), stop]);
        jobs.extend(fmpy_csv.iter().cloned());
        jobs.extend(fmpy_mem.iter().cloned());
        let samples = interleaved(&jobs, self.repeats, &self.scratch)?;
        let base = median(&samples[0], Sample::run_cpu)?;
        let rate = |i: usize| -> Result<f64> {
            Ok(steps(span) / (median(&samples[i], Sample::run_cpu)? - base).max(1e-9))
        };
        let (csv, quiet) = (rate(1)?, rate(2)?);
        let cost = quiet / csv;
        let mut rows = vec![Row {
            item: "3",
            figure: format!("`qcar simulate` QuarterCar.fmu + road CSV, {span} s, CSV every step"),
            measured: millions(csv),
            comparison: format!("no CSV rows: {}", millions(quiet)),
            ratio: format!("CSV costs {cost:.2}x"),
            target: "<= 2x".into(),
            verdict: Verdict::of(cost <= 2.0),
        }];
        if fmpy_csv.is_none() {
            rows.push(not_measured(
                "3",
                "fmpy simulate",
                "no Python venv with fmpy",
            ));
            return Ok(rows);
        }
        for (i, what, ours, target) in [
            (3, "every step to CSV", csv, Some(20.0)),
            (4, "every step kept in memory, no file", quiet, None),
        ] {
            let fmpy = median(&samples[i], |s| {
                Ok(s.value("steps")? / s.value("cpu_s")?.max(1e-9))
            })?;
            let speedup = ours / fmpy;
            rows.push(Row {
                item: "3",
                figure: format!("`fmpy simulate` (simulate_fmu), {span} s, {what}"),
                measured: format!("{fmpy:.0} steps/s"),
                comparison: format!("`qcar simulate`: {}", millions(ours)),
                ratio: format!("qcar {speedup:.0}x faster"),
                target: target.map_or(String::new(), |t| format!("qcar >= {t}x")),
                verdict: target.map_or(Verdict::Info, |t| Verdict::of(speedup >= t)),
            });
        }
        Ok(rows)
    }

    /// Item 4: a kb sweep through master::sweep on 1 and 2 threads.
    fn sweeps(&self) -> Result<Vec<Row>> {
        let Sizes {
            sweep_runs,
            sweep_stop,
            ..
        } = self.sizes;
        let experiment = scenarios::experiment(&self.scratch, &self.binaries, sweep_stop, false)?;
        let job = |threads: usize| {
            Job::new(
                &self.binaries.throughput,
                &[
                    "sweep",
                    &path(&experiment),
                    &sweep_runs.to_string(),
                    &threads.to_string(),
                    &format!("{sweep_stop:?}"),
                ],
            )
        };
        let samples = interleaved(&[job(1), job(2)], self.repeats, &self.scratch)?;
        let rate = |i: usize| median(&samples[i], |s| s.value("runs_per_s"));
        // Cores the process got: CPU time over wall time. Below the thread count, the
        // machine (or the process's CPU share) did not give the threads their cores.
        let cores = |i: usize| median(&samples[i], |s| Ok(s.cpu / s.wall.max(1e-9)));
        let (one, two) = (rate(0)?, rate(1)?);
        let speedup = two / one;
        Ok(vec![Row {
            item: "4",
            figure: format!("sweep of kb over {sweep_runs} values, {sweep_stop} s each, 2 threads"),
            measured: format!("{two:.1} runs/s on {:.2} cores", cores(1)?),
            comparison: format!("1 thread: {one:.1} runs/s on {:.2} cores", cores(0)?),
            ratio: format!("speedup {speedup:.2}"),
            target: ">= 1.9".into(),
            verdict: Verdict::of(speedup >= 1.9),
        }])
    }

    /// Item 5: peak RSS of qcar run, short and long, and the heap per FMU instance.
    fn memory(&self) -> Result<Vec<Row>> {
        let Sizes {
            rss_short,
            rss_long,
            ..
        } = self.sizes;
        let short = scenarios::experiment(&self.scratch, &self.binaries, rss_short, true)?;
        let long = scenarios::experiment(&self.scratch, &self.binaries, rss_long, true)?;
        let jobs = [
            self.qcar_run(&short, rss_short),
            self.qcar_run(&long, rss_long),
        ];
        let samples = interleaved(&jobs, self.repeats, &self.scratch)?;
        let rss = |i: usize| median(&samples[i], |s| Ok(s.max_rss_kib));
        let (a, b) = (rss(0)?, rss(1)?);
        let growth = b / a;
        let mut rows = vec![Row {
            item: "5",
            figure: format!("peak RSS of `qcar run`, {rss_long} s, CSV every step"),
            measured: format!("{b:.0} KiB"),
            comparison: format!("{rss_short} s: {a:.0} KiB"),
            ratio: format!("{growth:.3}"),
            target: "<= 1.10".into(),
            verdict: Verdict::of(growth <= 1.10),
        }];
        for (name, program) in [
            ("QuarterCar", &self.binaries.plant_heap),
            ("SuspensionController", &self.binaries.controller_heap),
        ] {
            let sample = measure::measure(&Job::new(program, &[]), &self.scratch)?;
            let bytes = sample.value("bytes_per_instance")?;
            let allocations = sample.value("allocations_per_point")?;
            rows.push(Row {
                item: "5",
                figure: format!("heap held per {name} instance (after 1000 steps)"),
                measured: format!(
                    "{:.1} KiB; {allocations} allocations per point",
                    bytes / 1024.0
                ),
                comparison: "64 KiB budget".into(),
                ratio: format!("{:.2}", bytes / 65536.0),
                target: "<= 64 KiB".into(),
                verdict: Verdict::of(bytes <= 65536.0),
            });
        }
        Ok(rows)
    }

    /// Item 6 (and issue 3): plant cost per step and error against the exact solution.
    fn plant(&self) -> Result<Vec<Row>> {
        let args: &[&str] = if self.quick { &["--quick"] } else { &[] };
        let sample = measure::measure(&Job::new(&self.binaries.plant_cost, args), &self.scratch)?;
        let mut rows = Vec::new();
        for (key, what, budget) in [
            ("ns_per_step_linear", "linear", Some(100.0)),
            ("ns_per_step_nonlinear", "nonlinear, no event", Some(250.0)),
            (
                "ns_per_step_event",
                "nonlinear, a tire lift-off inside the step",
                None,
            ),
        ] {
            let ns = sample.value(key)?;
            rows.push(Row {
                item: "6",
                figure: format!("plant step at 1 ms (set inputs, step, outputs), {what}"),
                measured: format!("{ns:.0} ns"),
                comparison: budget.map_or("-".into(), |b| format!("budget {b} ns")),
                ratio: budget.map_or(String::new(), |b| format!("{:.2}", ns / b)),
                target: budget.map_or(String::new(), |b| format!("<= {b} ns")),
                verdict: budget.map_or(Verdict::Info, |b| Verdict::of(ns <= b)),
            });
        }
        for line in sample.stdout.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            match words.as_slice() {
                ["linear_error", "h", h, "max_abs_zs", e, "ns_per_step", ns] => rows.push(Row {
                    item: "6",
                    figure: format!("linear plant, 0.1 m step, 2 s, communication step {h} s"),
                    measured: format!("max zs error {e} m"),
                    comparison: "RK4 at 1 us (independent)".into(),
                    ratio: format!("{ns} ns/step"),
                    target: String::new(),
                    verdict: Verdict::Info,
                }),
                ["nonlinear_difference", "h", h, "max_abs_zs", e] => rows.push(Row {
                    item: "6",
                    figure: format!("nonlinear plant, 0.1 m down-step (lift-off), 3 s, step {h} s"),
                    measured: format!("max zs difference {e} m"),
                    comparison: "the plant itself at 10 us".into(),
                    ratio: String::new(),
                    target: String::new(),
                    verdict: Verdict::Info,
                }),
                _ => {}
            }
        }
        Ok(rows)
    }
}

fn not_measured(item: &'static str, figure: &str, why: &str) -> Row {
    Row {
        item,
        figure: figure.to_owned(),
        measured: format!("not measured: {why}"),
        comparison: String::new(),
        ratio: String::new(),
        target: String::new(),
        verdict: Verdict::Info,
    }
}

const USAGE: &str = "\
usage: cargo xtask bench [--quick] [--repeats N] [--no-python] [--markdown FILE] [--only PART,...]

Builds the FMUs, qcar and the bench binaries (release), runs every figure of BENCHMARKS.md with
interleaved repetitions and prints each against its comparison.
  --quick          tiny sizes, one repetition: checks that everything runs
  --repeats N      rounds of interleaved repetitions, median counts (default 5)
  --no-python      leave out fmpy and fmucontainer
  --markdown FILE  also write the table as Markdown
  --only PART,...  only these parts: coupled (items 1-2), alone (3), sweeps (4), memory (5),
                   plant (6), dcp (issue 15: SRT at 1 kHz over loopback, once, not repeated),
                   sweep (issue 18: the qcar sweep command on 1 and 2 threads),
                   isolate (issue 20: both FMUs in one host process against in-process)";

/// `cargo xtask bench ARGS`: parses the arguments, runs, prints; fails if a target is missed
/// only in the sense of saying so (the exit status stays 0: a missed target is a finding).
pub fn main(mut args: impl Iterator<Item = String>) -> Result<()> {
    let mut options = BenchOptions::default();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--quick" => {
                options.quick = true;
                options.repeats = 1;
            }
            "--repeats" => {
                options.repeats = args
                    .next()
                    .context("--repeats needs a number")?
                    .parse()
                    .context("--repeats needs a whole number")?;
            }
            "--no-python" => options.no_python = true,
            "--markdown" => {
                options.markdown = Some(PathBuf::from(
                    args.next().context("--markdown needs a file")?,
                ));
            }
            "--only" => {
                let list = args.next().context("--only needs a list of parts")?;
                for part in list.split(',').map(str::trim) {
                    if !PARTS.contains(&part) {
                        anyhow::bail!("--only: no part `{part}` (the parts: {})", PARTS.join(", "));
                    }
                    options.only.push(part.to_owned());
                }
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => anyhow::bail!("unknown option `{other}`\n\n{USAGE}"),
        }
    }
    let table = run(&options)?;
    println!("{}", table.text());
    let missed: Vec<&Row> = table.missed().collect();
    if missed.is_empty() {
        println!("every target met");
    } else {
        println!("targets missed (see BENCHMARKS.md for why):");
        for row in missed {
            println!(
                "  {}: {} ({}, target {})",
                row.item, row.figure, row.ratio, row.target
            );
        }
    }
    Ok(())
}
