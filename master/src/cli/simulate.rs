//! `qcar simulate`: run one FMU alone, as `fmpy simulate` does, streaming its outputs to CSV.
//!
//! The run is a recipe: model description -> settings -> start values -> inputs -> recorder ->
//! run. It goes through the engine like any coupled system: the FMU is one participant, the
//! input file another (a [`TableSource`] whose columns feed the inputs of the same names), and
//! the CSV an observer. At each communication point `t_n = start + n*h` (never accumulated)
//! the inputs for `t_n` are set, the outputs are read and, on output points, written, then the
//! FMU steps to `t_{n+1}`; so a recorded output is consistent with the inputs recorded at the
//! same time. The inputs at the start are the FMU's initial inputs. The last step is shortened
//! to end exactly at the stop time. The CSV names plain variables, as fmpy's does, and is
//! flushed also when the run fails, so it holds every row up to the last good point.

use std::fs::File;
use std::io::{self, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use modeldesc::{ModelDescription, Variability};

use engine::algorithm::{self, Layout, Method, Observer, ObserverError, RunInfo, Settings, Values};
use engine::experiment::{StartValue, set_start_value};
use engine::importer::InstanceOptions;
use engine::input::{InputTable, TableSource};
use engine::loader::{FmuLoader, Loader};
use engine::participant::{Direction, Participant};
use engine::results::CsvWriter;
use engine::system::System;

/// Number of output points when neither the arguments nor the FMU give an interval (as fmpy).
const DEFAULT_POINTS: f64 = 500.0;

/// Arguments of `qcar simulate` (flags as `fmpy simulate`'s).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The FMU: a .fmu archive or an unpacked FMU folder.
    pub fmu: PathBuf,
    /// Start time in s (default: DefaultExperiment startTime, else 0).
    #[arg(long)]
    pub start_time: Option<f64>,
    /// Stop time in s (default: DefaultExperiment stopTime, else start + 1 s).
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// Interval between output rows in s (default: DefaultExperiment stepSize, else
    /// (stop - start) / 500).
    #[arg(long)]
    pub output_interval: Option<f64>,
    /// Communication step size in s (default: the output interval); the output interval must
    /// be a whole multiple of it.
    #[arg(long)]
    pub step_size: Option<f64>,
    /// Start values as NAME VALUE pairs.
    #[arg(long, num_args = 2.., value_names = ["NAME", "VALUE"])]
    pub start_values: Vec<String>,
    /// Input CSV: time first, then one column per input variable.
    #[arg(long)]
    pub input_file: Option<PathBuf>,
    /// Result CSV (default: standard output).
    #[arg(long)]
    pub output_file: Option<PathBuf>,
    /// Variables to record (default: every output).
    #[arg(long, num_args = 1..)]
    pub output_variables: Vec<String>,
    /// Relative tolerance passed to fmi2SetupExperiment.
    #[arg(long)]
    pub relative_tolerance: Option<f64>,
    /// Ask the FMU to log its debug categories (fmi2Instantiate loggingOn).
    #[arg(long)]
    pub debug_logging: bool,
    /// Refuse an FMU whose model description breaks any rule (by default only what makes the
    /// run impossible is refused, the rest is a warning).
    #[arg(long)]
    pub strict: bool,
    /// FMI 3: handle events in Event Mode (eventModeUsed) if the FMU has hasEventMode, as
    /// fmpy's use_event_mode; by default the FMU handles them inside fmi3DoStep.
    #[arg(long)]
    pub use_event_mode: bool,
    /// Run the FMU in a child process: if it crashes or hangs, the run ends with a report (exit
    /// code 3) and the rows so far, instead of taking qcar down.
    #[arg(long)]
    pub isolate: bool,
    /// With --isolate: the longest wait for one FMI call in s, after which the FMU's process is
    /// killed and the run ends as after a crash.
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub call_timeout: f64,
}

/// What a finished run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Start time in s.
    pub start: f64,
    /// Time of the last communication point reached, in s.
    pub end: f64,
    /// Communication step in s.
    pub step_size: f64,
    /// Steps taken.
    pub steps: u64,
    /// Rows written.
    pub rows: u64,
    /// Whether the FMU discarded a step and the run ended early.
    pub discarded: bool,
    /// Whether the FMU ended the simulation itself (fmi2Terminated), at `end`.
    pub terminated: bool,
    pub wall: Duration,
    /// CPU time of the run itself (initialisation and stepping; not unpacking), where known.
    pub cpu: Option<Duration>,
}

/// Runs `qcar simulate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let summary = simulate(args)?;
    let target = target(args);
    crate::eprintln_or_drop!(
        "qcar: simulated t = {} s to {} s in {} steps of {} s; {} rows written to {target}; \
         wall time {:.3} s{}",
        summary.start,
        summary.end,
        summary.steps,
        summary.step_size,
        summary.rows,
        summary.wall.as_secs_f64(),
        super::clock::cpu_suffix(summary.cpu)
    );
    if summary.terminated {
        crate::eprintln_or_drop!(
            "qcar: the FMU ended the simulation at t = {} s",
            summary.end
        );
    }
    if summary.discarded {
        return Err(super::EndedEarly(format!(
            "the FMU discarded the step at t = {} s; the run ends there, with the results up \
             to that time in {target}",
            summary.end
        ))
        .into());
    }
    Ok(())
}

/// The instance name of the input file's participant: not a C identifier, so it cannot be the
/// FMU's.
const INPUTS: &str = "input-file";

/// Opens, runs and closes the FMU as `args` say.
pub fn simulate(args: &Args) -> anyhow::Result<Summary> {
    let started = Instant::now();
    let options = InstanceOptions {
        logging_on: args.debug_logging,
        tolerance: args.relative_tolerance,
        event_mode: args.use_event_mode,
        ..InstanceOptions::default()
    };
    let loader = Loader::new(options.clone()).strict(args.strict);
    let fmu = loader.open(&args.fmu)?;
    let md = fmu.description();
    let grid = Grid::new(args, md)?;
    let name = fmu.co_simulation()?.model_identifier.clone();
    let mut instance: Box<dyn Participant> = match args.isolate {
        true => {
            let timeout = engine::isolate::timeout_from_seconds(args.call_timeout)
                .map_err(|e| anyhow::anyhow!("--call-timeout: {e}"))?;
            loader
                .load_isolated(&name, &args.fmu, Some(timeout))
                .map_err(anyhow::Error::msg)?
        }
        false => fmu.instantiate_participant(&name, &options)?,
    };
    let recorded = recorded_variables(instance.as_ref(), &args.output_variables)?;
    apply_start_values(instance.as_mut(), &name, &args.start_values)?;
    let mut system = System::new();
    system.add(instance)?;
    if let Some(path) = &args.input_file {
        let source = input_source(&system, md, &name, path)?;
        let signals: Vec<String> = source.ports().iter().map(|p| p.name.clone()).collect();
        system.add(Box::new(source))?;
        for signal in signals {
            system.connect_names(&format!("{INPUTS}.{signal}"), &format!("{name}.{signal}"))?;
        }
    }
    let settings = Settings::fixed(Method::GaussSeidel, grid.start, grid.stop, grid.step);
    algorithm::prepare(&system, &settings)?;
    let qualified = recorded.iter().map(|v| format!("{name}.{v}")).collect();
    let (out, shown) = output(args)?;
    let mut writer = CsvWriter::new(out, shown, qualified, grid.every).with_plain_names();
    let mut progress = Progress::default();
    let (result, cpu) = super::clock::cpu_time_of(|| {
        let mut interrupt = super::interrupt::Interrupt;
        let observers: &mut [&mut dyn Observer] = &mut [&mut writer, &mut progress, &mut interrupt];
        algorithm::run(&mut system, &settings, observers)
    });
    if let Err(error) = &result
        && super::interrupt::is_interruption(error)
    {
        let time = match error {
            algorithm::RunError::Observer { time, .. } => *time,
            _ => grid.start,
        };
        return Err(super::interrupt::stopped(time, &target(args)).into());
    }
    let run = result.with_context(|| format!("simulating {}", args.fmu.display()))?;
    Ok(Summary {
        start: grid.start,
        end: run.end_time,
        step_size: grid.step,
        steps: run.last_step,
        rows: writer.rows(),
        discarded: run.discarded_by.is_some(),
        terminated: run.terminated_by.is_some(),
        wall: started.elapsed(),
        cpu,
    })
}

/// What the results go to, for messages.
fn target(args: &Args) -> String {
    args.output_file
        .as_ref()
        .map_or("standard output".to_owned(), |p| p.display().to_string())
}

/// Where the CSV goes: the output file, or standard output.
fn output(args: &Args) -> anyhow::Result<(Box<dyn Write>, String)> {
    let out: Box<dyn Write> = match &args.output_file {
        Some(path) => {
            super::output_folder::ensure(path)?;
            Box::new(
                File::create(path).with_context(|| format!("cannot create {}", path.display()))?,
            )
        }
        None => Box::new(io::stdout()),
    };
    Ok((out, target(args)))
}

/// Start, stop, step and output interval, defaulted as fmpy does.
#[derive(Debug, Clone, Copy)]
struct Grid {
    start: f64,
    stop: f64,
    step: f64,
    /// Write a row every this many steps.
    every: u64,
}

impl Grid {
    fn new(args: &Args, md: &ModelDescription) -> anyhow::Result<Self> {
        let experiment = md.default_experiment.clone().unwrap_or_default();
        let start = args.start_time.or(experiment.start_time).unwrap_or(0.0);
        let stop = args
            .stop_time
            .or(experiment.stop_time)
            .unwrap_or(start + 1.0);
        if !(start.is_finite() && stop.is_finite() && stop > start) {
            bail!("the stop time {stop} s must be after the start time {start} s");
        }
        let interval = args
            .output_interval
            .or(experiment.step_size)
            .unwrap_or((stop - start) / DEFAULT_POINTS);
        let step = args.step_size.unwrap_or(interval);
        if !(step.is_finite() && step > 0.0 && interval.is_finite() && interval > 0.0) {
            bail!("the step size {step} s and the output interval {interval} s must be positive");
        }
        let ratio = (interval / step).round();
        if ratio < 1.0 || (ratio * step - interval).abs() > 1e-9 * interval {
            bail!(
                "the output interval {interval} s is not a whole multiple of the step size {step} s"
            );
        }
        Ok(Self {
            start,
            stop,
            step,
            every: ratio as u64,
        })
    }
}

fn no_variable(name: &str) -> String {
    format!("the FMU has no variable named {name:?}")
}

/// `names`, or every output if empty; each must be a variable with a port.
fn recorded_variables(fmu: &dyn Participant, names: &[String]) -> anyhow::Result<Vec<String>> {
    let ports = fmu.ports();
    if names.is_empty() {
        let outputs = ports.iter().filter(|p| p.direction == Direction::Output);
        return Ok(outputs.map(|p| p.name.clone()).collect());
    }
    for name in names {
        ports
            .iter()
            .find(|p| &p.name == name)
            .with_context(|| no_variable(name))?;
    }
    Ok(names.to_vec())
}

/// The input file as a participant, its columns typed by the FMU inputs they drive; those that
/// drive discrete inputs are held, not interpolated.
fn input_source(
    system: &System,
    md: &ModelDescription,
    fmu: &str,
    path: &std::path::Path,
) -> anyhow::Result<TableSource> {
    let ports = system
        .index_of(fmu)
        .map(|i| system.participants()[i].ports())
        .unwrap_or_default();
    let kind_of = |name: &str| {
        ports
            .iter()
            .find(|p| p.direction == Direction::Input && p.name == name)
            .map(|p| p.kind)
    };
    let mut table = InputTable::read(path, kind_of)?;
    table.hold(|name| {
        let variable = md.variable_by_name(name);
        variable.is_some_and(|v| v.effective_variability() != Variability::Continuous)
    });
    Ok(TableSource::new(INPUTS, table))
}

/// Sets `--start-values NAME VALUE ...` before initialisation, each read as its variable's type
/// asks (an enumeration also by item name).
pub(crate) fn apply_start_values(
    instance: &mut dyn Participant,
    fmu: &str,
    pairs: &[String],
) -> anyhow::Result<()> {
    if !pairs.len().is_multiple_of(2) {
        bail!(
            "--start-values takes NAME VALUE pairs, got {} words",
            pairs.len()
        );
    }
    for pair in pairs.chunks_exact(2) {
        let (name, text) = (&pair[0], &pair[1]);
        let port = instance
            .ports()
            .iter()
            .position(|p| &p.name == name)
            .with_context(|| no_variable(name))?;
        let value = StartValue::Word(text.clone());
        set_start_value(instance, port, name, &value)
            .with_context(|| format!("start value {text:?} for {name:?} of {fmu}"))?;
    }
    Ok(())
}

/// Progress on standard error every few seconds of wall time, for long runs.
struct Progress {
    last: Instant,
    start: f64,
    stop: f64,
}

impl Default for Progress {
    fn default() -> Self {
        Self {
            last: Instant::now(),
            start: 0.0,
            stop: 0.0,
        }
    }
}

impl Observer for Progress {
    fn wants(&self) -> algorithm::Wanted {
        algorithm::Wanted::Only(Vec::new())
    }

    fn samples(&self, _step: u64) -> bool {
        false
    }

    fn started(&mut self, _layout: &Layout, info: &RunInfo) -> Result<(), ObserverError> {
        self.start = info.start;
        self.stop = info.stop;
        self.last = Instant::now();
        Ok(())
    }

    fn observed(&mut self, step: u64, t: f64, _values: &Values) -> Result<(), ObserverError> {
        // Reading the clock costs; look at it every 4096 steps only.
        if !step.is_multiple_of(4096) || self.last.elapsed() < Duration::from_secs(3) {
            return Ok(());
        }
        self.last = Instant::now();
        let percent = 100.0 * (t - self.start) / (self.stop - self.start);
        crate::eprintln_or_drop!("qcar: {percent:.0} % (t = {t} s of {} s)", self.stop);
        Ok(())
    }
}
