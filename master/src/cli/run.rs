//! `qcar run EXPERIMENT.toml`: read the experiment, load its FMUs, build the system, run it with
//! progress on stderr, and stream the results to CSV. On a failure mid-run the results up to the
//! last good communication point stay in the file, and the message says which participant, which
//! call and which time. With `--real-time`, every communication point waits for its wall-clock
//! deadline, and the run ends with how well it kept time.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;

use engine::algorithm::{self, Layout, Method, Observer, ObserverError, RunInfo, Values, Wanted};
use engine::experiment::{Assembled, Environment, Experiment};
use engine::isolate::Isolation;
use engine::loader::Loader;
use engine::pacer::Pacer;
use engine::results::CsvWriter;
use engine::system_file;

/// Arguments of `qcar run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment: a TOML file, an SSP system (`.ssp` archive, `.ssd`, or a folder holding
    /// `SystemStructure.ssd`) or an OSP system structure (`OspSystemStructure.xml`, or its folder).
    pub experiment: PathBuf,
    /// Where to write the results (default: the experiment's output.file, else the experiment
    /// file with the extension .csv).
    #[arg(long)]
    pub output_file: Option<PathBuf>,
    /// Stop time in s, instead of the experiment's stop_time.
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// Base communication step in s, instead of the experiment's.
    #[arg(long)]
    pub step: Option<f64>,
    /// Coupling algorithm, instead of the experiment's.
    #[arg(long, value_enum)]
    pub algorithm: Option<Algorithm>,
    /// Pace the run by the wall clock: each communication point waits for its deadline,
    /// FACTOR times real time (default 1; 2 runs twice as fast as the clock).
    #[arg(long, value_name = "FACTOR", num_args = 0..=1, default_missing_value = "1")]
    pub real_time: Option<f64>,
    /// Refuse FMUs whose model description breaks any rule (by default only what makes the run
    /// impossible is refused, the rest is a warning).
    #[arg(long)]
    pub strict: bool,
    /// Run every FMU in a child process (as `isolate = true` on each): one that crashes or hangs
    /// ends the run with a report (exit code 3) and the rows so far.
    #[arg(long)]
    pub isolate: bool,
    /// The longest wait for one call of an isolated FMU in s, unless its `call_timeout` says
    /// otherwise (off with --real-time: the pacer owns the deadline).
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub call_timeout: f64,
}

/// `--algorithm`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Algorithm {
    GaussSeidel,
    Jacobi,
}

/// Runs `qcar run`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    refuse_an_fmu(&args.experiment)?;
    // An SSP or OSP file is read into the same experiment; its archive stays unpacked until the
    // run ends.
    let loader = Loader::default().strict(args.strict);
    let (mut experiment, _system_file) = read_experiment(args, &loader)?;
    if let Some(stop) = args.stop_time {
        experiment.stop_time = stop;
    }
    if let Some(step) = args.step {
        anyhow::ensure!(
            step.is_finite() && step > 0.0,
            "--step must be > 0 s, not {step}"
        );
        experiment.step = step;
    }
    if let Some(algorithm) = args.algorithm {
        experiment.method = match algorithm {
            Algorithm::GaussSeidel => Method::GaussSeidel,
            Algorithm::Jacobi => Method::Jacobi,
        };
    }
    let Assembled {
        mut system,
        settings,
    } = experiment.assemble(&environment(args, &loader)?)?;
    // Settings and schedule (an algebraic loop) are checked before the results file is touched.
    algorithm::prepare(&system, &settings)?;
    let output = args
        .output_file
        .clone()
        .unwrap_or_else(|| experiment.default_output_file());
    super::output_folder::ensure(&output)?;
    let mut writer = CsvWriter::create(&output, experiment.recorded(), experiment.output_interval)?;
    let mut progress = Progress::new();
    let mut pacer = args.real_time.map(Pacer::real_time).transpose()?;
    let started = Instant::now();
    let (result, cpu) = super::clock::cpu_time_of(|| {
        let mut interrupt = super::interrupt::Interrupt;
        let observers: &mut [&mut dyn Observer] = &mut [&mut writer, &mut progress, &mut interrupt];
        match pacer.as_mut() {
            Some(pacer) => algorithm::run_paced(&mut system, &settings, observers, pacer),
            None => algorithm::run(&mut system, &settings, observers),
        }
    });
    let wall = started.elapsed().as_secs_f64();
    if let Some(pacer) = &pacer {
        crate::eprintln_or_drop!("{}", pacer.report());
    }
    match result {
        Ok(summary) => {
            crate::eprintln_or_drop!(
                "simulated {} s to t = {} s in {wall:.3} s wall time{}; results in {}",
                summary.end_time - settings.start,
                summary.end_time,
                super::clock::cpu_suffix(cpu),
                output.display()
            );
            if let Some(who) = &summary.terminated_by {
                crate::eprintln_or_drop!(
                    "qcar: `{who}` ended the simulation at t = {} s",
                    summary.end_time
                );
            }
            match &summary.discarded_by {
                Some(who) => Err(super::EndedEarly(format!(
                    "`{who}` discarded the step from t = {} s: the run ends there, with the \
                     results up to that time in {}",
                    summary.end_time,
                    output.display()
                ))
                .into()),
                None => Ok(()),
            }
        }
        Err(error) if super::interrupt::is_interruption(&error) => {
            let time = progress.last_time.unwrap_or(settings.start);
            Err(super::interrupt::stopped(time, &output.display().to_string()).into())
        }
        Err(error) => Err(error).with_context(|| kept_results(&output, progress.last_time)),
    }
}

/// The experiment at `args.experiment`, whichever of the three spellings it is in.
fn read_experiment(
    args: &Args,
    loader: &Loader,
) -> anyhow::Result<(Experiment, Option<system_file::SystemFile>)> {
    if system_file::format_of(&args.experiment).is_none() {
        return Ok((Experiment::read(&args.experiment)?, None));
    }
    let defaults = system_file::Defaults {
        stop_time: args.stop_time,
        step: args.step,
    };
    let file = system_file::read(&args.experiment, &defaults, loader)?;
    for warning in &file.warnings {
        crate::eprintln_or_drop!("warning: {warning}");
    }
    if args.strict && !file.warnings.is_empty() {
        anyhow::bail!(
            "--strict: {} warning(s) about {} (above)",
            file.warnings.len(),
            args.experiment.display()
        );
    }
    Ok((file.experiment.clone(), Some(file)))
}

/// Where the FMUs come from and which run in a child process.
fn environment<'a>(args: &Args, loader: &'a Loader) -> anyhow::Result<Environment<'a>> {
    let call_timeout = engine::isolate::timeout_from_seconds(args.call_timeout)
        .map_err(|e| anyhow::anyhow!("--call-timeout: {e}"))?;
    Ok(Environment::new(loader).with_isolation(Isolation {
        all: args.isolate,
        call_timeout: Some(call_timeout),
        real_time: args.real_time.is_some(),
    }))
}

/// `qcar run X.fmu` is a natural first try; say which command runs one FMU instead of failing
/// to parse a zip archive as TOML.
fn refuse_an_fmu(path: &Path) -> anyhow::Result<()> {
    let is_fmu = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    if is_fmu {
        anyhow::bail!(
            "{} is an FMU, not an experiment file: `qcar simulate {}` runs one FMU alone; \
             `qcar run` takes an experiment file (TOML) that couples FMUs (see experiments/)",
            path.display(),
            path.display()
        );
    }
    Ok(())
}

fn kept_results(output: &Path, last_time: Option<f64>) -> String {
    match last_time {
        Some(t) => format!(
            "the run failed; results up to t = {t} s are in {}",
            output.display()
        ),
        None => format!(
            "the run failed before the first result; {}",
            output.display()
        ),
    }
}

/// Shows progress on stderr for runs long enough to need it: a line rewritten in place about
/// once a second on a terminal, else a plain line every five seconds (for logs and CI).
struct Progress {
    started: Instant,
    last_print: Instant,
    steps: u64,
    stop: f64,
    printed: bool,
    last_time: Option<f64>,
    terminal: bool,
}

impl Progress {
    fn new() -> Self {
        let now = Instant::now();
        Self {
            started: now,
            last_print: now,
            steps: 0,
            stop: 0.0,
            printed: false,
            last_time: None,
            terminal: std::io::stderr().is_terminal(),
        }
    }

    fn every(&self) -> Duration {
        Duration::from_secs(if self.terminal { 1 } else { 5 })
    }
}

impl Observer for Progress {
    fn wants(&self) -> Wanted {
        Wanted::Only(Vec::new())
    }

    fn samples(&self, _step: u64) -> bool {
        false
    }

    fn started(&mut self, _layout: &Layout, info: &RunInfo) -> Result<(), ObserverError> {
        self.steps = info.steps.max(1);
        self.stop = info.stop;
        self.started = Instant::now();
        self.last_print = self.started;
        Ok(())
    }

    fn observed(&mut self, step: u64, time: f64, _values: &Values) -> Result<(), ObserverError> {
        self.last_time = Some(time);
        // Reading the clock costs more than a master step: look only every 4096 steps.
        if !step.is_multiple_of(4096) || self.last_print.elapsed() < self.every() {
            return Ok(());
        }
        self.last_print = Instant::now();
        let percent = 100.0 * step as f64 / self.steps as f64;
        let wall = self.started.elapsed().as_secs_f64();
        let stop = self.stop;
        if self.terminal {
            self.printed = true;
            crate::eprint_or_drop!(
                "\r{percent:5.1} %  t = {time:.3} s of {stop:.3} s  ({wall:.1} s wall time)"
            );
        } else {
            crate::eprintln_or_drop!(
                "qcar: {percent:.1} %, t = {time:.3} s of {stop:.3} s ({wall:.1} s wall time)"
            );
        }
        Ok(())
    }

    fn finished(&mut self) -> Result<(), ObserverError> {
        if self.printed {
            crate::eprintln_or_drop!();
        }
        Ok(())
    }
}
