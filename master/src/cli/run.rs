//! `qcar run EXPERIMENT.toml`: read the experiment, load its FMUs, build the system, run it with
//! progress on stderr, and stream the results to CSV. On a failure mid-run the results up to the
//! last good communication point stay in the file, and the message says which participant, which
//! call and which time.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;

use engine::algorithm::{self, Layout, Observer, ObserverError, RunInfo, Values, Wanted};
use engine::experiment::{Assembled, Experiment, FmuSpec};
use engine::importer::Fmu;
use engine::importer::instance::InstanceOptions;
use engine::participant::Participant;
use engine::results::CsvWriter;

/// Arguments of `qcar run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment file (TOML).
    pub experiment: PathBuf,
    /// Where to write the results (default: the experiment's output.file, else the experiment
    /// file with the extension .csv).
    #[arg(long)]
    pub output_file: Option<PathBuf>,
    /// Stop time in s, instead of the experiment's stop_time.
    #[arg(long)]
    pub stop_time: Option<f64>,
}

/// Runs `qcar run`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut experiment = Experiment::read(&args.experiment)?;
    if let Some(stop) = args.stop_time {
        experiment.stop_time = stop;
    }
    let Assembled {
        mut system,
        settings,
    } = experiment.assemble(load_fmu)?;
    // Settings and schedule (an algebraic loop) are checked before the results file is touched.
    algorithm::prepare(&system, &settings)?;
    let output = args
        .output_file
        .clone()
        .unwrap_or_else(|| experiment.default_output_file());
    if let Some(folder) = output.parent().filter(|f| !f.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)
            .with_context(|| format!("cannot create the folder {}", folder.display()))?;
    }
    let mut writer = CsvWriter::create(&output, experiment.recorded(), experiment.output_interval)?;
    let mut progress = Progress::new();
    let started = Instant::now();
    let (result, cpu) = super::clock::cpu_time_of(|| {
        algorithm::run(&mut system, &settings, &mut [&mut writer, &mut progress])
    });
    let wall = started.elapsed().as_secs_f64();
    match result {
        Ok(summary) => {
            crate::eprintln_or_drop!(
                "simulated {} s to t = {} s in {wall:.3} s wall time{}; results in {}",
                summary.end_time - settings.start,
                summary.end_time,
                super::clock::cpu_suffix(cpu),
                output.display()
            );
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
        Err(error) => Err(error).with_context(|| kept_results(&output, progress.last_time)),
    }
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

/// The one place FMUs are loaded, so the experiment code stays independent of the importer.
fn load_fmu(spec: &FmuSpec) -> Result<Box<dyn Participant>, String> {
    let fmu = Fmu::open(&spec.path).map_err(|e| e.to_string())?;
    for warning in fmu.warnings() {
        crate::eprintln_or_drop!(
            "warning: {} ({}): {warning}",
            spec.name,
            spec.path.display()
        );
    }
    let instance = fmu
        .instantiate(&spec.name, &InstanceOptions::default())
        .map_err(|e| e.to_string())?;
    Ok(Box::new(instance))
}

/// Shows progress on stderr about once a second, for runs long enough to need it.
struct Progress {
    started: Instant,
    last_print: Instant,
    steps: u64,
    stop: f64,
    printed: bool,
    last_time: Option<f64>,
}

impl Progress {
    const EVERY: Duration = Duration::from_secs(1);

    fn new() -> Self {
        let now = Instant::now();
        Self {
            started: now,
            last_print: now,
            steps: 0,
            stop: 0.0,
            printed: false,
            last_time: None,
        }
    }
}

impl Observer for Progress {
    fn wants(&self) -> Wanted {
        Wanted::Only(Vec::new())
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
        if !step.is_multiple_of(4096) || self.last_print.elapsed() < Self::EVERY {
            return Ok(());
        }
        self.last_print = Instant::now();
        self.printed = true;
        let percent = 100.0 * step as f64 / self.steps as f64;
        crate::eprint_or_drop!(
            "\r{percent:5.1} %  t = {time:.3} s of {:.3} s  ({:.1} s wall time)",
            self.stop,
            self.started.elapsed().as_secs_f64()
        );
        Ok(())
    }

    fn finished(&mut self) -> Result<(), ObserverError> {
        if self.printed {
            crate::eprintln_or_drop!();
        }
        Ok(())
    }
}
