//! `qcar simulate`: run one FMU alone, as `fmpy simulate` does, streaming its outputs to CSV.
//!
//! The run is a recipe: model description -> settings -> start values -> inputs -> recorder ->
//! loop. At each communication point `t_n = start + n*h` (never accumulated) the inputs for
//! `t_n` are set, the outputs are read and, on output points, written, then the FMU steps to
//! `t_{n+1}`; so a recorded output is consistent with the inputs recorded at the same time. The
//! last step is shortened to end exactly at the stop time. The CSV is streamed in 64 KiB blocks
//! and flushed also when the run fails, so it holds every row up to the last good
//! communication point.
//!
//! The rows are formatted by `results::csv`, as `qcar run`'s are; only the columns differ:
//! `results::CsvWriter` observes a coupled system (columns `instance.variable`), while fmpy's
//! files name plain variables.

use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use modeldesc::{Causality, ModelDescription, ScalarVariable, ValueType};

use engine::importer::ports::port_type;
use engine::importer::{Fmu, FmuInstance, InstanceOptions};
use engine::input::InputTable;
use engine::participant::{Direction, Participant, ParticipantError, PortType, StepOutcome};
use engine::results::csv::{Cell, CsvFile};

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
    pub wall: Duration,
    /// CPU time of the run itself (initialisation and stepping; not unpacking), where known.
    pub cpu: Option<Duration>,
}

/// Runs `qcar simulate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let summary = simulate(args)?;
    let target = args
        .output_file
        .as_ref()
        .map_or("standard output".to_owned(), |p| p.display().to_string());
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

/// Opens, runs and closes the FMU as `args` say.
pub fn simulate(args: &Args) -> anyhow::Result<Summary> {
    let started = Instant::now();
    let fmu = Fmu::open(&args.fmu)?;
    for warning in fmu.warnings() {
        crate::eprintln_or_drop!("qcar: {}: {warning}", args.fmu.display());
    }
    let md = fmu.description();
    let settings = Settings::new(args, md)?;
    let mut outputs = Outputs::select(md, &args.output_variables)?;
    let mut inputs = match &args.input_file {
        Some(path) => Some(Inputs::read(path, &fmu)?),
        None => None,
    };
    let name = fmu.co_simulation()?.model_identifier.clone();
    let options = InstanceOptions {
        logging_on: args.debug_logging,
        tolerance: args.relative_tolerance,
        ..InstanceOptions::default()
    };
    let mut instance = fmu.instantiate(&name, &options)?;
    apply_start_values(&mut instance, md, &args.start_values)?;
    let mut csv = Csv::create(args.output_file.as_deref(), &outputs)?;
    let (result, cpu) = super::clock::cpu_time_of(|| {
        run_loop(
            &mut instance,
            &settings,
            &mut outputs,
            inputs.as_mut(),
            &mut csv,
        )
    });
    let flushed = csv.finish();
    let terminated = instance.terminate();
    let mut summary = result.with_context(|| format!("simulating {}", args.fmu.display()))?;
    flushed?;
    terminated?;
    summary.wall = started.elapsed();
    summary.cpu = cpu;
    Ok(summary)
}

/// Start, stop, step and output interval, defaulted as fmpy does.
#[derive(Debug, Clone, Copy)]
struct Settings {
    start: f64,
    stop: f64,
    step: f64,
    steps: u64,
    /// Write a row every this many steps.
    every: u64,
}

impl Settings {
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
        // Rounding-safe count of steps: a last step shorter than 1e-9 h is dropped.
        let steps = ((stop - start) / step - 1e-9).ceil().max(1.0);
        if steps > 1e15 {
            bail!("{steps} steps of {step} s are too many");
        }
        Ok(Self {
            start,
            stop,
            step,
            steps: steps as u64,
            every: ratio as u64,
        })
    }

    /// The step from communication point `n`: the step size itself, so every step of a fixed-step
    /// run is the same number (an FMU that caches per step size, as QuarterCar.fmu does, then
    /// computes once), except a last step that the stop time cuts short.
    fn step_from(&self, n: u64) -> f64 {
        let rest = self.stop - self.time(n);
        let on_grid = (rest - self.step).abs() <= 1e-9 * self.step;
        if n + 1 >= self.steps && !on_grid {
            rest
        } else {
            self.step
        }
    }

    /// The time of communication point `n`: computed, never accumulated.
    fn time(&self, n: u64) -> f64 {
        if n >= self.steps {
            self.stop
        } else {
            self.start + n as f64 * self.step
        }
    }
}

/// The recorded variables and their batched value buffers (allocated once).
struct Outputs {
    names: Vec<String>,
    /// Per column: its type and index into that type's buffer.
    columns: Vec<(PortType, usize)>,
    real_refs: Vec<u32>,
    reals: Vec<f64>,
    integer_refs: Vec<u32>,
    integers: Vec<i32>,
    boolean_refs: Vec<u32>,
    booleans: Vec<bool>,
}

impl Outputs {
    /// `names`, or every output variable if empty.
    fn select(md: &ModelDescription, names: &[String]) -> anyhow::Result<Self> {
        let chosen: Vec<&ScalarVariable> = if names.is_empty() {
            let outputs = md.model_variables.iter();
            let outputs = outputs.filter(|v| v.effective_causality() == Causality::Output);
            outputs
                .filter(|v| v.value_type() != ValueType::String)
                .collect()
        } else {
            names
                .iter()
                .map(|name| md.variable_by_name(name).with_context(|| no_variable(name)))
                .collect::<anyhow::Result<_>>()?
        };
        let mut outputs = Self {
            names: Vec::new(),
            columns: Vec::new(),
            real_refs: Vec::new(),
            reals: Vec::new(),
            integer_refs: Vec::new(),
            integers: Vec::new(),
            boolean_refs: Vec::new(),
            booleans: Vec::new(),
        };
        for variable in chosen {
            let Some(kind) = port_type(variable.value_type()) else {
                bail!(
                    "cannot record {:?}: String variables are not recorded",
                    variable.name
                );
            };
            let refs = match kind {
                PortType::Real => &mut outputs.real_refs,
                PortType::Integer => &mut outputs.integer_refs,
                PortType::Boolean => &mut outputs.boolean_refs,
            };
            outputs.columns.push((kind, refs.len()));
            refs.push(variable.value_reference);
            outputs.names.push(variable.name.clone());
        }
        outputs.reals = vec![0.0; outputs.real_refs.len()];
        outputs.integers = vec![0; outputs.integer_refs.len()];
        outputs.booleans = vec![false; outputs.boolean_refs.len()];
        Ok(outputs)
    }

    fn read(&mut self, instance: &mut FmuInstance) -> Result<(), ParticipantError> {
        instance.get_real(&self.real_refs, &mut self.reals)?;
        instance.get_integer(&self.integer_refs, &mut self.integers)?;
        instance.get_boolean(&self.boolean_refs, &mut self.booleans)
    }
}

fn no_variable(name: &str) -> String {
    format!("the FMU has no variable named {name:?}")
}

/// The input table with, per signal, where its value goes (batched, buffers allocated once).
struct Inputs {
    table: InputTable,
    /// Per signal: its type and index into that type's buffer.
    targets: Vec<(PortType, usize)>,
    real_refs: Vec<u32>,
    reals: Vec<f64>,
    integer_refs: Vec<u32>,
    integers: Vec<i32>,
    boolean_refs: Vec<u32>,
    booleans: Vec<bool>,
}

impl Inputs {
    fn read(path: &Path, fmu: &Fmu) -> anyhow::Result<Self> {
        let ports = fmu.ports();
        let input = |name: &str| {
            ports
                .iter()
                .find(|p| p.direction == Direction::Input && p.name == name)
        };
        let table = InputTable::read(path, |name| input(name).map(|p| p.kind))?;
        let mut inputs = Self {
            table,
            targets: Vec::new(),
            real_refs: Vec::new(),
            reals: Vec::new(),
            integer_refs: Vec::new(),
            integers: Vec::new(),
            boolean_refs: Vec::new(),
            booleans: Vec::new(),
        };
        for signal in inputs.table.signals() {
            let Some(port) = input(&signal.name) else {
                continue;
            };
            let refs = match port.kind {
                PortType::Real => &mut inputs.real_refs,
                PortType::Integer => &mut inputs.integer_refs,
                PortType::Boolean => &mut inputs.boolean_refs,
            };
            inputs.targets.push((port.kind, refs.len()));
            refs.push(port.reference);
        }
        inputs.reals = vec![0.0; inputs.real_refs.len()];
        inputs.integers = vec![0; inputs.integer_refs.len()];
        inputs.booleans = vec![false; inputs.boolean_refs.len()];
        Ok(inputs)
    }

    /// Sets every input to its value at `t`.
    fn apply(&mut self, instance: &mut FmuInstance, t: f64) -> Result<(), ParticipantError> {
        for (signal, &(kind, slot)) in self.targets.iter().enumerate() {
            let value = self.table.value(signal, t);
            match kind {
                PortType::Real => self.reals[slot] = value,
                // Whole and in range: checked when the file was read.
                PortType::Integer => self.integers[slot] = value as i32,
                PortType::Boolean => self.booleans[slot] = value != 0.0,
            }
        }
        instance.set_real(&self.real_refs, &self.reals)?;
        instance.set_integer(&self.integer_refs, &self.integers)?;
        instance.set_boolean(&self.boolean_refs, &self.booleans)
    }
}

/// Sets `--start-values NAME VALUE ...` before initialisation, each parsed as its variable's type.
fn apply_start_values(
    instance: &mut FmuInstance,
    md: &ModelDescription,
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
        let variable = md
            .variable_by_name(name)
            .with_context(|| no_variable(name))?;
        let vr = [variable.value_reference];
        let bad = || {
            format!(
                "start value {text:?} for {name:?} is not a valid {}",
                variable.value_type()
            )
        };
        match variable.value_type() {
            ValueType::Real => {
                let value: f64 = text.trim().parse().with_context(bad)?;
                instance.set_real(&vr, &[value])?;
            }
            ValueType::Integer | ValueType::Enumeration => {
                let value: i32 = text.trim().parse().with_context(bad)?;
                instance.set_integer(&vr, &[value])?;
            }
            ValueType::Boolean => {
                let value = match text.trim() {
                    "1" | "true" | "True" => true,
                    "0" | "false" | "False" => false,
                    _ => bail!(bad()),
                };
                instance.set_boolean(&vr, &[value])?;
            }
            ValueType::String => instance.set_string(&vr, &[text.as_str()])?,
        }
    }
    Ok(())
}

/// The stepping loop; returns what was done, or the first error (the CSV keeps every row so far).
fn run_loop(
    instance: &mut FmuInstance,
    settings: &Settings,
    outputs: &mut Outputs,
    mut inputs: Option<&mut Inputs>,
    csv: &mut Csv,
) -> anyhow::Result<Summary> {
    if let Some(inputs) = inputs.as_deref_mut() {
        inputs.apply(instance, settings.start)?;
    }
    instance.initialize(settings.start, Some(settings.stop))?;
    let mut summary = Summary {
        start: settings.start,
        end: settings.start,
        step_size: settings.step,
        steps: 0,
        rows: 0,
        discarded: false,
        wall: Duration::ZERO,
        cpu: None,
    };
    let mut progress = Progress::new(settings);
    for n in 0..=settings.steps {
        let t = settings.time(n);
        summary.end = t;
        if let Some(inputs) = inputs.as_deref_mut() {
            inputs.apply(instance, t)?;
        }
        if n.is_multiple_of(settings.every) || n == settings.steps {
            outputs.read(instance)?;
            csv.row(t, outputs)?;
            summary.rows += 1;
        }
        if n == settings.steps {
            break;
        }
        match instance.do_step(t, settings.step_from(n))? {
            StepOutcome::Completed => summary.steps += 1,
            StepOutcome::Discarded => {
                summary.discarded = true;
                break;
            }
        }
        progress.tick(n, t);
    }
    Ok(summary)
}

/// Progress on standard error every few seconds of wall time, for long runs.
struct Progress {
    last: Instant,
    start: f64,
    stop: f64,
}

impl Progress {
    const EVERY: Duration = Duration::from_secs(3);

    fn new(settings: &Settings) -> Self {
        Self {
            last: Instant::now(),
            start: settings.start,
            stop: settings.stop,
        }
    }

    fn tick(&mut self, n: u64, t: f64) {
        // Reading the clock costs; look at it every 4096 steps only.
        if !n.is_multiple_of(4096) || self.last.elapsed() < Self::EVERY {
            return;
        }
        self.last = Instant::now();
        let percent = 100.0 * (t - self.start) / (self.stop - self.start);
        crate::eprintln_or_drop!("qcar: {percent:.0} % (t = {t} s of {} s)", self.stop);
    }
}

/// The result CSV as fmpy writes it (the format of `results::csv`, which `qcar run` writes too),
/// to a file or standard output.
struct Csv {
    out: CsvFile<Box<dyn Write>>,
    target: String,
}

impl Csv {
    fn create(path: Option<&Path>, outputs: &Outputs) -> anyhow::Result<Self> {
        let (writer, target): (Box<dyn Write>, String) = match path {
            Some(path) => {
                let file = File::create(path)
                    .with_context(|| format!("cannot create {}", path.display()))?;
                (Box::new(file), path.display().to_string())
            }
            None => (Box::new(io::stdout()), "standard output".to_owned()),
        };
        let mut csv = Self {
            out: CsvFile::new(writer),
            target,
        };
        let columns = outputs.names.iter().zip(&outputs.columns);
        let columns = columns.map(|(name, &(kind, slot))| (name.as_str(), Cell { kind, slot }));
        csv.out.header(columns).with_context(|| csv.context())?;
        Ok(csv)
    }

    fn context(&self) -> String {
        format!("cannot write {}", self.target)
    }

    fn row(&mut self, time: f64, outputs: &Outputs) -> anyhow::Result<()> {
        let written = self
            .out
            .row(time, &outputs.reals, &outputs.integers, &outputs.booleans);
        written.with_context(|| self.context())
    }

    fn finish(&mut self) -> anyhow::Result<()> {
        self.out.flush().with_context(|| self.context())
    }
}
