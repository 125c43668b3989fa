//! Running a study's runs on a pool of threads, each to one row.
//!
//! As in the bench's sweep ([`super::one_value`]), every FMU archive is unpacked once by the
//! one [`Loader`] and every run instantiates its own FMUs on the thread that runs it. A run's
//! quarter-car signals are kept in memory at every communication point until its metrics are
//! computed and then dropped, so no time series is written unless `--keep-series` asks. Any
//! failure of a run (its values, its FMUs, a step, even a panic) becomes that run's row with
//! the error; only a row that cannot be written stops the study.

use std::error::Error;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::Mutex;

use rayon::prelude::*;

use engine::algorithm::{self, Observer};
use engine::experiment::{Assembled, Environment};
use engine::loader::Loader;
use engine::results::CsvWriter;

use super::metric::{self, Metric};
use super::plan::Plan;
use super::table::{Row, RowWriter, TableError};
use super::variant::Base;

/// What the runs of a study share.
pub struct Study<'a> {
    pub base: &'a Base,
    pub plan: &'a Plan,
    pub metrics: &'a [Metric],
    /// Where each run's time series goes (`run-000042.csv`), with `--keep-series`.
    pub series: Option<PathBuf>,
    pub loader: &'a Loader,
}

/// Told of every run that ends, from whichever thread ran it.
pub trait Progress: Sync {
    fn ended(&self, row: &Row);

    /// Whether to start no more runs (Ctrl-C): the runs going on end and are written, the
    /// rest is left for a rerun.
    fn stop(&self) -> bool {
        false
    }
}

/// Why the study stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunnerError {
    #[error("cannot build a pool of {threads} threads: {message}")]
    Pool { threads: usize, message: String },
    #[error(transparent)]
    Table(#[from] TableError),
}

/// Runs `runs` (run numbers of `study.plan`) on `jobs` threads, each row into `writer`.
pub fn run_all(
    study: &Study<'_>,
    runs: &[usize],
    jobs: usize,
    writer: RowWriter,
    progress: &dyn Progress,
) -> Result<(), RunnerError> {
    let threads = jobs.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunnerError::Pool {
            threads,
            message: e.to_string(),
        })?;
    let writer = Mutex::new(writer);
    pool.install(|| {
        runs.par_iter().try_for_each(|&run| {
            if progress.stop() {
                return Ok(());
            }
            let row = run_one(study, run);
            progress.ended(&row);
            match writer.lock() {
                Ok(mut w) => w.write(&row),
                Err(poisoned) => poisoned.into_inner().write(&row),
            }
        })
    })?;
    Ok(())
}

/// Run `run` of the study, start to end on this thread.
pub fn run_one(study: &Study<'_>, run: usize) -> Row {
    let values = study.plan.points[run].clone();
    let mut seed = None;
    let outcome = catch_unwind(AssertUnwindSafe(|| measure(study, run, &mut seed))).unwrap_or_else(
        |payload| {
            let said = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(format!("the run panicked: {said}"))
        },
    );
    Row {
        run,
        values,
        outcome,
        seed,
    }
}

/// The metrics of run `run`; `seed` is set as soon as the run's experiment is known.
fn measure(study: &Study<'_>, run: usize, seed: &mut Option<i64>) -> Result<Vec<f64>, String> {
    let variant = study
        .base
        .variant(&study.plan.axes, &study.plan.points[run])
        .map_err(|e| chain(&e))?;
    *seed = variant.seed;
    let experiment = variant.experiment;
    let Assembled {
        mut system,
        settings,
    } = experiment
        .assemble(&Environment::new(study.loader))
        .map_err(|e| chain(&e))?;
    let mut recorder = metric_recorder();
    let summary = match &study.series {
        Some(folder) => {
            let path = folder.join(format!("run-{run:06}.csv"));
            let mut csv =
                CsvWriter::create(&path, experiment.recorded(), experiment.output_interval)
                    .map_err(|e| chain(&e))?;
            let observers: &mut [&mut dyn Observer] = &mut [&mut recorder, &mut csv];
            algorithm::run(&mut system, &settings, observers)
        }
        None => algorithm::run(&mut system, &settings, &mut [&mut recorder]),
    }
    .map_err(|e| chain(&e))?;
    if let Some(who) = summary.discarded_by {
        return Err(format!(
            "`{who}` discarded the step at t = {} s",
            summary.end_time
        ));
    }
    metric::compute(&recorder.into_trace(), study.metrics).map_err(|e| chain(&e))
}

/// Records the metrics' signals at every communication point.
fn metric_recorder() -> crate::metrics::TraceRecorder {
    crate::metrics::TraceRecorder::new(metric::recorded(), 1)
}

/// The error and its causes, each said once.
fn chain(error: &dyn Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        let message = c.to_string();
        if !text.contains(&message) {
            text.push_str(": ");
            text.push_str(&message);
        }
        cause = c.source();
    }
    text
}
