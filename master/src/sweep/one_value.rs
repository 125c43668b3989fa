//! The thread-pool sweep of one start value that the bench measures (`throughput sweep`).
//!
//! The runs share nothing, so they scale with cores as long as nothing is shared while they
//! step. Each FMU archive is unpacked once (by the one [`Loader`]), but every run instantiates
//! its own FMUs on the worker thread that runs it and drops them there: no instance ever
//! crosses a thread, and no lock is taken in the step loop. A run records no file; an observer
//! reduces one output to its RMS and peak.

use std::time::{Duration, Instant};

use rayon::prelude::*;
use thiserror::Error;

use engine::algorithm::{self, Column, Layout, Observer, ObserverError, RunInfo, Values, Wanted};
use engine::experiment::{Environment, Experiment, ExperimentError, StartValue};
use engine::loader::Loader;
use engine::participant::PortType;

/// Which start value a sweep varies, and over which values.
#[derive(Debug, Clone, PartialEq)]
pub struct Variation {
    /// The FMU instance of the experiment (`controller`).
    pub instance: String,
    /// Its variable (`kb`): a Real parameter or input.
    pub variable: String,
    pub values: Vec<f64>,
}

/// What one run of the sweep gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// The varied start value of this run.
    pub value: f64,
    /// RMS of the observed output over every communication point.
    pub rms: f64,
    /// Largest absolute value of the observed output.
    pub peak: f64,
    /// Communication points observed.
    pub points: u64,
}

/// Every run of a sweep, in the order of [`Variation::values`], and how long it took.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    pub runs: Vec<RunSummary>,
    pub threads: usize,
    pub wall: Duration,
}

impl SweepReport {
    /// Runs per second of wall time.
    pub fn runs_per_second(&self) -> f64 {
        self.runs.len() as f64 / self.wall.as_secs_f64().max(f64::MIN_POSITIVE)
    }
}

/// Why a sweep could not run.
#[derive(Debug, Error)]
pub enum SweepError {
    #[error("the experiment has no instance `{0}` to vary")]
    UnknownInstance(String),
    #[error("cannot build a pool of {threads} threads: {message}")]
    Pool { threads: usize, message: String },
    #[error("run with {variable} = {value}: {source}")]
    Assemble {
        variable: String,
        value: f64,
        #[source]
        source: ExperimentError,
    },
    #[error("run with {variable} = {value}: {source}")]
    Run {
        variable: String,
        value: f64,
        #[source]
        source: algorithm::RunError,
    },
}

/// Runs `experiment` once per value of `variation` on `threads` threads and reduces the output
/// `observed` (`plant.zs_ddot`) of each run. The experiment's own output file is not written.
pub fn sweep(
    experiment: &Experiment,
    variation: &Variation,
    observed: &str,
    threads: usize,
) -> Result<SweepReport, SweepError> {
    if experiment.participant(&variation.instance).is_none() {
        return Err(SweepError::UnknownInstance(variation.instance.clone()));
    }
    let loader = Loader::default();
    let threads = threads.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Pool {
            threads,
            message: e.to_string(),
        })?;
    let started = Instant::now();
    let runs = pool.install(|| {
        variation
            .values
            .par_iter()
            .map(|&value| run_one(experiment, &loader, variation, value, observed))
            .collect::<Result<Vec<_>, _>>()
    })?;
    Ok(SweepReport {
        runs,
        threads,
        wall: started.elapsed(),
    })
}

/// One run, start to end on the calling thread.
fn run_one(
    experiment: &Experiment,
    loader: &Loader,
    variation: &Variation,
    value: f64,
    observed: &str,
) -> Result<RunSummary, SweepError> {
    let variant = with_start_value(experiment, variation, value);
    let assembled = variant
        .assemble(&Environment::new(loader))
        .map_err(|source| SweepError::Assemble {
            variable: variation.variable.clone(),
            value,
            source,
        })?;
    let (mut system, settings) = (assembled.system, assembled.settings);
    let mut reducer = Reducer::new(observed);
    algorithm::run(&mut system, &settings, &mut [&mut reducer]).map_err(|source| {
        SweepError::Run {
            variable: variation.variable.clone(),
            value,
            source,
        }
    })?;
    Ok(reducer.summary(value))
}

/// The experiment with `instance.variable = value` as a start value (replacing the file's).
pub fn with_start_value(experiment: &Experiment, variation: &Variation, value: f64) -> Experiment {
    let mut variant = experiment.clone();
    if let Some(entry) = variant.participant_mut(&variation.instance) {
        entry.set_start(&variation.variable, StartValue::Real(value));
    }
    variant
}

/// Reduces one Real output to its RMS and peak as the run goes.
struct Reducer {
    name: String,
    slot: Option<usize>,
    sum_squares: f64,
    peak: f64,
    points: u64,
}

impl Reducer {
    fn new(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            slot: None,
            sum_squares: 0.0,
            peak: 0.0,
            points: 0,
        }
    }

    fn summary(&self, value: f64) -> RunSummary {
        let mean = self.sum_squares / (self.points.max(1) as f64);
        RunSummary {
            value,
            rms: mean.sqrt(),
            peak: self.peak,
            points: self.points,
        }
    }
}

impl Observer for Reducer {
    fn wants(&self) -> Wanted {
        Wanted::Only(vec![self.name.clone()])
    }

    fn started(&mut self, layout: &Layout, _info: &RunInfo) -> Result<(), ObserverError> {
        match layout.find(&self.name) {
            Some(Column {
                kind: PortType::Real,
                slot,
                ..
            }) => {
                self.slot = Some(*slot);
                Ok(())
            }
            Some(_) => Err(ObserverError::Other(format!(
                "`{}` is not a Real output",
                self.name
            ))),
            None => Err(ObserverError::Other(format!(
                "no output `{}` to observe",
                self.name
            ))),
        }
    }

    fn observed(&mut self, _step: u64, _time: f64, values: &Values) -> Result<(), ObserverError> {
        if let Some(&v) = self.slot.and_then(|slot| values.reals.get(slot)) {
            self.sum_squares += v * v;
            self.peak = self.peak.max(v.abs());
            self.points += 1;
        }
        Ok(())
    }
}
