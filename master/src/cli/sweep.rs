//! `qcar sweep EXPERIMENT.toml --vary NAME=SPEC ... --output DIR`: a design study, one row of
//! metrics per run in DIR/runs.csv and DIR/runs.parquet (see [`crate::sweep`]).
//!
//! DIR also gets `study.json`, the study's identity: a rerun into the same DIR checks it and
//! runs only what is not in the table yet, and `qcar sweep-merge` checks that shards belong
//! together. Ctrl-C starts no further runs; the ones going on end and are written, the table
//! is finished, and a rerun continues.

pub mod merge;
pub mod plot;
mod progress;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;

use engine::loader::Loader;

use crate::sweep::design::Design;
use crate::sweep::metric;
use crate::sweep::plan::{self, Plan, Shard, StudyFile};
use crate::sweep::runner::{self, Study};
use crate::sweep::spec::Axis;
use crate::sweep::table::{self, RowWriter};
use crate::sweep::variant::Base;

/// Arguments of `qcar sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment file (TOML) every run starts from.
    pub experiment: PathBuf,
    /// NAME=SPEC, NAME an FMU's variable (controller.kb) or a road's key (road.class,
    /// road.speed); SPEC a list (A,B,C), a range with a count (-15000:-1000:57) or a log range
    /// (1e3..1e5:log:20). Repeat for more axes.
    #[arg(long, value_name = "NAME=SPEC", num_args = 1.., required = true)]
    pub vary: Vec<String>,
    /// grid: every combination; lhs: a Latin hypercube of --samples runs; random: --samples
    /// independent uniform runs (ranges as intervals, lists as levels).
    #[arg(long, value_enum, default_value_t = Design::Grid)]
    pub design: Design,
    /// Runs of an lhs or random design.
    #[arg(long)]
    pub samples: Option<usize>,
    /// Seed of an lhs or random design.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Metric columns (default: all): peak_zs_ddot_m_s2, rms_zs_ddot_m_s2, wk_rms_m_s2,
    /// vdv_m_s1_75, rms_dynamic_tire_load_n, dynamic_tire_load_ratio, min_tire_force_n,
    /// time_unloaded_s, peak_travel_m, rms_travel_m (the unit suffix may be left out).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub metrics: Vec<String>,
    /// Runs at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// The study's folder: runs.csv, runs.parquet, study.json (and series/).
    #[arg(long)]
    pub output: PathBuf,
    /// Also write every run's time series (the experiment's output variables) to
    /// DIR/series/run-NNNNNN.csv.
    #[arg(long)]
    pub keep_series: bool,
    /// Run only the I-th (from 0) of N disjoint slices: the runs whose number is I modulo N.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Refuse FMUs whose model description breaks any rule.
    #[arg(long)]
    pub strict: bool,
}

/// Runs `qcar sweep`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let bytes = std::fs::read(&args.experiment)
        .with_context(|| format!("cannot read {}", args.experiment.display()))?;
    let text = String::from_utf8(bytes.clone())
        .with_context(|| format!("{} is not UTF-8 text", args.experiment.display()))?;
    let axes = args
        .vary
        .iter()
        .map(|a| Axis::parse(a))
        .collect::<Result<Vec<_>, _>>()?;
    let metrics = metric::select(&args.metrics).map_err(anyhow::Error::msg)?;
    let names = metrics.iter().map(|m| m.column.to_owned()).collect();
    let plan = Plan::new(&bytes, axes, args.design, args.samples, args.seed, names)?;
    let base = Base::new(&text, &args.experiment, &plan.axes)?;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let study_file = StudyFile {
        identity: plan.identity.clone(),
        shard: args.shard,
        experiment: args.experiment.display().to_string(),
    };
    prepare_folder(&args.output, &study_file)?;
    let schema = plan::schema(&plan.identity)?;
    let csv = args.output.join("runs.csv");
    let done = table::done_runs(&csv, &schema)?;
    let mine = plan.runs_of(shard);
    let pending = without(&mine, &done);
    let series = args.keep_series.then(|| args.output.join("series"));
    if let Some(folder) = &series {
        std::fs::create_dir_all(folder)
            .with_context(|| format!("cannot create {}", folder.display()))?;
    }
    let loader = Loader::default().strict(args.strict);
    let study = Study {
        base: &base,
        plan: &plan,
        metrics: &metrics,
        series,
        loader: &loader,
    };
    say_plan(args, &plan, mine.len(), mine.len() - pending.len());
    super::interrupt::install();
    let progress = progress::Progress::new(pending.len());
    let started = Instant::now();
    let writer = RowWriter::open(&csv, schema.clone())?;
    let jobs = args.jobs.unwrap_or_else(default_jobs);
    runner::run_all(&study, &pending, jobs, writer, &progress)?;
    progress.finish();
    let wall = started.elapsed().as_secs_f64();
    let rows = table::write_sorted(std::slice::from_ref(&csv), &csv, &schema)?;
    crate::sweep::parquet::write(&csv, &args.output.join("runs.parquet"), &schema)?;
    let (ran, failed) = progress.counts();
    crate::eprintln_or_drop!(
        "qcar sweep: {ran} runs in {wall:.2} s wall time ({:.2} runs/s on {jobs} threads), \
         {failed} failed; {rows} of {} rows in {} and runs.parquet",
        ran as f64 / wall.max(f64::MIN_POSITIVE),
        mine.len(),
        csv.display()
    );
    if super::interrupt::interrupted() {
        return Err(super::Interrupted(format!(
            "stopped by Ctrl-C: {rows} of {} runs are in {}; the same command continues",
            mine.len(),
            csv.display()
        ))
        .into());
    }
    Ok(())
}

/// Creates the folder, or checks that it holds this study; writes `study.json`.
fn prepare_folder(folder: &Path, study: &StudyFile) -> anyhow::Result<()> {
    std::fs::create_dir_all(folder)
        .with_context(|| format!("cannot create the study folder {}", folder.display()))?;
    if let Some(found) = plan::read_study(folder)? {
        plan::same_study(folder, &found, study)?;
    }
    plan::write_study(folder, study)?;
    Ok(())
}

/// The runs of `mine` not in `done`.
fn without(mine: &[usize], done: &[usize]) -> Vec<usize> {
    let done: std::collections::HashSet<usize> = done.iter().copied().collect();
    mine.iter().copied().filter(|r| !done.contains(r)).collect()
}

fn say_plan(args: &Args, plan: &Plan, mine: usize, skipped: usize) {
    let shard = args.shard.map_or(String::new(), |s| {
        format!(", shard {}/{}", s.index, s.count)
    });
    let skipped = if skipped > 0 {
        format!(", {skipped} already in {} (skipped)", args.output.display())
    } else {
        String::new()
    };
    crate::eprintln_or_drop!(
        "qcar sweep: {} design of {} runs{shard}: {mine} to run here{skipped}",
        plan.identity.design.name(),
        plan.identity.runs
    );
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}
