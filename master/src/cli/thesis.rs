//! `qcar thesis [--output-dir DIR]`: reproduce Chapter 4 of the thesis in one command.
//!
//! Every run of the five experiments (4.1 to 4.5, one experiment file each under
//! `experiments/thesis_*.toml`, compiled in so the command works from any folder) is run with
//! the packaged FMUs, two at a time. Each run leaves a CSV; from the runs in memory come one
//! figure per thesis figure (4-1 to 4-15, PNG and SVG), `summary.csv` (one row of metrics per
//! run) and `report.md` (tables per experiment, the thesis's numbers beside ours, and each
//! conclusion of Chapter 6 checked against our numbers).

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, bail};

use crate::metrics::run::WindowMetrics;
use crate::metrics::{Columns, RunMetrics, StepWindow, Trace, TraceRecorder};
use crate::plot::{Figure, Panel, Series, Text};
use crate::report::{self, Detection, ReportRun};
use engine::algorithm::{self, Observer};
use engine::experiment::{Assembled, Environment, Experiment};
use engine::loader::{FmuLoader, Loader};
use engine::results::CsvWriter;

/// Arguments of `qcar thesis`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder for the CSVs, figures, summary.csv and report.md.
    #[arg(long, default_value = "results/thesis")]
    pub output_dir: PathBuf,
    /// The plant FMU (default: QuarterCar.fmu in $CARGO_TARGET_DIR/fmu, else in the
    /// workspace's target/fmu, where `cargo xtask fmu` writes it).
    #[arg(long)]
    pub plant: Option<PathBuf>,
    /// The controller FMU (default: SuspensionController.fmu beside the default plant).
    #[arg(long)]
    pub controller: Option<PathBuf>,
    /// Runs at the same time.
    #[arg(long, default_value_t = 2)]
    pub jobs: usize,
}

/// The two FMUs every run uses, by instance name (`plant`, `controller`).
#[derive(Debug, Clone, PartialEq)]
pub struct Fmus {
    pub plant: PathBuf,
    pub controller: PathBuf,
}

impl Fmus {
    /// A loader that gives `plant` and `controller` these FMUs, each unpacked once for all
    /// runs.
    pub fn loader(&self) -> Loader {
        Loader::default()
            .with_override("plant", &self.plant)
            .with_override("controller", &self.controller)
    }
}

/// One run of an experiment: its experiment file and what it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunDef {
    /// Also the CSV's name.
    pub id: &'static str,
    /// Thesis section, "4.1" ...
    pub experiment: &'static str,
    /// Legend text.
    pub label: &'static str,
    /// Road step height, m.
    pub height: f64,
    /// The file under `experiments/`, and its text.
    pub file: &'static str,
    pub text: &'static str,
}

macro_rules! run {
    ($id:literal, $exp:literal, $label:literal, $h:literal) => {
        RunDef {
            id: $id,
            experiment: $exp,
            label: $label,
            height: $h,
            file: concat!($id, ".toml"),
            text: include_str!(concat!("../../../experiments/", $id, ".toml")),
        }
    };
}

/// Every run of the five experiments.
pub const RUNS: &[RunDef] = &[
    run!("thesis_4_1_passive_linear", "4.1", "passive linear", 0.1),
    run!(
        "thesis_4_1_passive_nonlinear",
        "4.1",
        "passive nonlinear",
        0.1
    ),
    run!(
        "thesis_4_2_full_active_linear",
        "4.2",
        "full active linear",
        0.1
    ),
    run!(
        "thesis_4_2_full_active_nonlinear",
        "4.2",
        "full active nonlinear",
        0.1
    ),
    run!(
        "thesis_4_3_full_active_nonlinear_0_07",
        "4.3",
        "full active, 0.07 m",
        0.07
    ),
    run!(
        "thesis_4_3_full_active_nonlinear_0_04",
        "4.3",
        "full active, 0.04 m",
        0.04
    ),
    run!(
        "thesis_4_3_full_active_nonlinear_0_01",
        "4.3",
        "full active, 0.01 m",
        0.01
    ),
    run!(
        "thesis_4_3_passive_nonlinear_0_07",
        "4.3",
        "passive, 0.07 m",
        0.07
    ),
    run!(
        "thesis_4_3_passive_nonlinear_0_04",
        "4.3",
        "passive, 0.04 m",
        0.04
    ),
    run!(
        "thesis_4_3_passive_nonlinear_0_01",
        "4.3",
        "passive, 0.01 m",
        0.01
    ),
    run!(
        "thesis_4_4_skyhook_nonlinear",
        "4.4",
        "skyhook kb = -15000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_nonlinear_kb7000",
        "4.5",
        "skyhook kb = -7000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_nonlinear_kb4000",
        "4.5",
        "skyhook kb = -4000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_nonlinear_kb1000",
        "4.5",
        "skyhook kb = -1000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_linear_kb15000",
        "4.5",
        "linear, kb = -15000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_linear_kb7000",
        "4.5",
        "linear, kb = -7000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_linear_kb4000",
        "4.5",
        "linear, kb = -4000 N s/m",
        0.1
    ),
    run!(
        "thesis_4_5_skyhook_linear_kb1000",
        "4.5",
        "linear, kb = -1000 N s/m",
        0.1
    ),
];

/// The run called `id`.
pub fn run_def(id: &str) -> Option<&'static RunDef> {
    RUNS.iter().find(|r| r.id == id)
}

/// The quarter car's signal names, as the thesis experiment files record them.
pub fn columns() -> Columns {
    Columns {
        zs_ddot: "plant.zs_ddot".to_owned(),
        zs: "plant.zs".to_owned(),
        tire_force: "plant.tire_force".to_owned(),
        susp_deflection: "plant.susp_deflection".to_owned(),
    }
}

/// The up-step window [1 s, 25 s) and the down-step window [25 s, end].
pub fn step_windows(height: f64) -> [StepWindow; 2] {
    [
        StepWindow {
            start: 1.0,
            end: 25.0,
            height,
        },
        StepWindow {
            start: 25.0,
            end: f64::INFINITY,
            height: -height,
        },
    ]
}

/// The run's experiment, read from its compiled-in text as if from `experiments/` of this
/// workspace (which only matters for relative paths; the FMU paths are replaced at load).
pub fn experiment(def: &RunDef) -> anyhow::Result<Experiment> {
    let path = workspace().join("experiments").join(def.file);
    Ok(Experiment::parse(def.text, &path)?)
}

/// The workspace this binary was built in: the parent of the `master` crate, spelled without
/// `..` so that reports show a plain path.
fn workspace() -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    crate_dir
        .parent()
        .map_or_else(|| crate_dir.join(".."), Path::to_path_buf)
}

/// The FMUs: the flags, else `QuarterCar.fmu` and `SuspensionController.fmu` in
/// `$CARGO_TARGET_DIR/fmu` or this workspace's `target/fmu` (where `cargo xtask fmu` writes).
pub fn locate_fmus(plant: Option<&Path>, controller: Option<&Path>) -> anyhow::Result<Fmus> {
    let folder = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join("target"))
        .join("fmu");
    let pick = |given: Option<&Path>, name: &str| -> anyhow::Result<PathBuf> {
        let path = given.map_or_else(|| folder.join(name), Path::to_path_buf);
        if !path.is_file() {
            bail!(
                "{name} not found at {}: build the FMUs with `cargo xtask fmu` (from the \
                 workspace), or pass --plant and --controller",
                path.display()
            );
        }
        Ok(path)
    };
    Ok(Fmus {
        plant: pick(plant, "QuarterCar.fmu")?,
        controller: pick(controller, "SuspensionController.fmu")?,
    })
}

/// Runs `experiment` with the FMUs of `fmus` (see [`Fmus::loader`]), recording its output
/// variables at every output point in memory and, if `csv` is given, in that file.
pub fn run_experiment(
    experiment: &Experiment,
    fmus: &dyn FmuLoader,
    csv: Option<&Path>,
) -> anyhow::Result<Trace> {
    let Assembled {
        mut system,
        settings,
    } = experiment.assemble(&Environment::new(fmus))?;
    algorithm::prepare(&system, &settings)?;
    let mut recorder = TraceRecorder::new(experiment.recorded(), experiment.output_interval);
    let summary = match csv {
        Some(path) => {
            let mut writer =
                CsvWriter::create(path, experiment.recorded(), experiment.output_interval)?;
            let observers: &mut [&mut dyn Observer] = &mut [&mut writer, &mut recorder];
            algorithm::run(&mut system, &settings, observers)?
        }
        None => algorithm::run(&mut system, &settings, &mut [&mut recorder])?,
    };
    if let Some(who) = summary.discarded_by {
        bail!("`{who}` discarded the step at t = {} s", summary.end_time);
    }
    Ok(recorder.into_trace())
}

/// A finished run: its trace and metrics.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub def: &'static RunDef,
    pub trace: Trace,
    pub metrics: RunMetrics,
    /// s of wall time.
    pub wall: f64,
}

/// Runs `def`, writing its CSV into `out_dir` if given.
pub fn run_one(
    def: &'static RunDef,
    fmus: &dyn FmuLoader,
    out_dir: Option<&Path>,
) -> anyhow::Result<RunResult> {
    let experiment = experiment(def)?;
    let csv = out_dir.map(|d| d.join(format!("{}.csv", def.id)));
    let started = Instant::now();
    let trace = run_experiment(&experiment, fmus, csv.as_deref())
        .with_context(|| format!("run {}", def.id))?;
    let wall = started.elapsed().as_secs_f64();
    let metrics = RunMetrics::compute(&trace, &columns(), &step_windows(def.height))
        .with_context(|| format!("metrics of {}", def.id))?;
    Ok(RunResult {
        def,
        trace,
        metrics,
        wall,
    })
}

/// Runs `defs` on `jobs` threads (each builds its own system), in the order given.
pub fn run_all(
    defs: &[&'static RunDef],
    fmus: &Fmus,
    jobs: usize,
    out_dir: Option<&Path>,
) -> anyhow::Result<Vec<RunResult>> {
    let loader = fmus.loader();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<anyhow::Result<RunResult>>>> =
        Mutex::new((0..defs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, defs.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::SeqCst);
                    let Some(def) = defs.get(index) else { break };
                    let result = run_one(def, &loader, out_dir);
                    let count = done.fetch_add(1, Ordering::SeqCst) + 1;
                    progress(count, defs.len(), def, &result);
                    if let Ok(mut slots) = results.lock() {
                        slots[index] = Some(result);
                    }
                }
            });
        }
    });
    let slots = results
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a run thread failed"))?;
    slots
        .into_iter()
        .zip(defs)
        .map(|(slot, def)| slot.unwrap_or_else(|| bail!("run {} did not finish", def.id)))
        .collect()
}

fn progress(count: usize, total: usize, def: &RunDef, result: &anyhow::Result<RunResult>) {
    match result {
        Ok(run) => {
            let down = run
                .metrics
                .windows
                .get(1)
                .map_or(0.0, |w| w.peak_abs_zs_ddot);
            crate::eprintln_or_drop!(
                "[{count}/{total}] {}: {:.1} s simulated in {:.2} s wall time; peak |zs''| at \
                 the down-step {down:.3} m/s^2",
                def.id,
                run.trace.time.last().unwrap_or(&0.0),
                run.wall
            );
        }
        Err(error) => crate::eprintln_or_drop!("[{count}/{total}] {}: failed: {error:#}", def.id),
    }
}

/// One thesis figure: which signal of which runs, over which time window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureDef {
    /// "4-1" ...
    pub number: &'static str,
    /// The thesis's caption (reconstructed where its text lost it, see `reconstructed`).
    pub caption: &'static str,
    pub reconstructed: bool,
    pub y_label: &'static str,
    /// s.
    pub window: (f64, f64),
    /// (run id, column, legend); the legend is markup (`k_b`: b as a subscript).
    pub series: &'static [(&'static str, &'static str, &'static str)],
}

impl FigureDef {
    /// The file name without extension.
    pub fn stem(&self) -> String {
        let (chapter, number) = self.number.split_once('-').unwrap_or((self.number, ""));
        format!("figure_{chapter}_{number:0>2}")
    }
}

const TIRE: &str = "tire force on the wheel (N, + pushes the wheel up)";
const SPRING: &str = "suspension spring force (N, + pushes the body up)";
const ACCEL: &str = "sprung mass acceleration zs'' (m/s^2)";
const DISPLACEMENT: &str = "sprung mass displacement zs (m)";
const DOWN: (f64, f64) = (24.5, 28.5);

const P_LIN: &str = "thesis_4_1_passive_linear";
const P_NL: &str = "thesis_4_1_passive_nonlinear";
const FA_LIN: &str = "thesis_4_2_full_active_linear";
const FA_NL: &str = "thesis_4_2_full_active_nonlinear";
const SKY: &str = "thesis_4_4_skyhook_nonlinear";

/// The fifteen figures of Chapter 4.
pub const FIGURES: &[FigureDef] = &[
    FigureDef {
        number: "4-1",
        caption: "Tire vertical force of Passive Suspension linear and nonlinear model at 0.1m \
                  downward input",
        reconstructed: false,
        y_label: TIRE,
        window: DOWN,
        series: &[
            (P_LIN, "plant.tire_force", "linear"),
            (P_NL, "plant.tire_force", "nonlinear"),
        ],
    },
    FigureDef {
        number: "4-2",
        caption: "Tire vertical force into and out of the \"Tire Lift Detection\" block of \
                  Passive Suspension nonlinear model",
        reconstructed: false,
        y_label: TIRE,
        window: DOWN,
        series: &[
            (
                P_NL,
                "plant.tire_force_raw",
                "into the detection (raw tire law)",
            ),
            (P_NL, "plant.tire_force", "out of the detection (clipped)"),
        ],
    },
    FigureDef {
        number: "4-3",
        caption: "Spring force of Passive Suspension linear and nonlinear model at 0.1m downward \
                  input",
        reconstructed: false,
        y_label: SPRING,
        window: DOWN,
        series: &[
            (P_LIN, "plant.spring_force", "linear"),
            (P_NL, "plant.spring_force", "nonlinear"),
        ],
    },
    FigureDef {
        number: "4-4",
        caption: "Tire vertical force into and out of the \"Spring Lift Detection\" block of \
                  Passive Suspension nonlinear model",
        reconstructed: false,
        y_label: SPRING,
        window: DOWN,
        series: &[
            (
                P_NL,
                "plant.spring_force_raw",
                "into the detection (raw spring law)",
            ),
            (P_NL, "plant.spring_force", "out of the detection (clipped)"),
        ],
    },
    FigureDef {
        number: "4-5",
        caption: "Sprung mass acceleration of Passive Suspension linear and nonlinear model at \
                  0.1m downward input",
        reconstructed: false,
        y_label: ACCEL,
        window: DOWN,
        series: &[
            (P_LIN, "plant.zs_ddot", "linear"),
            (P_NL, "plant.zs_ddot", "nonlinear"),
        ],
    },
    FigureDef {
        number: "4-6",
        caption: "Tire vertical force of Full Active Suspension linear and nonlinear model at \
                  0.1m downward input",
        reconstructed: false,
        y_label: TIRE,
        window: DOWN,
        series: &[
            (FA_LIN, "plant.tire_force", "linear"),
            (FA_NL, "plant.tire_force", "nonlinear"),
        ],
    },
    FigureDef {
        number: "4-7",
        caption: "Tire vertical force into and out of the \"Tire Lift Detection\" block of \
                  Passive Suspension nonlinear model",
        reconstructed: false,
        y_label: TIRE,
        window: DOWN,
        series: &[
            (
                FA_NL,
                "plant.tire_force_raw",
                "into the detection (raw tire law), full active",
            ),
            (
                FA_NL,
                "plant.tire_force",
                "out of the detection (clipped), full active",
            ),
        ],
    },
    FigureDef {
        number: "4-8",
        caption: "Spring force of Full Active Suspension linear and nonlinear model at 0.1m \
                  downward input",
        reconstructed: false,
        y_label: SPRING,
        window: DOWN,
        series: &[
            (FA_LIN, "plant.spring_force", "linear"),
            (FA_NL, "plant.spring_force", "nonlinear"),
        ],
    },
    FigureDef {
        number: "4-9",
        caption: "Spring force into and out of the \"Spring Lift Detection\" block of Full \
                  Active Suspension nonlinear model",
        reconstructed: true,
        y_label: SPRING,
        window: DOWN,
        series: &[
            (
                FA_NL,
                "plant.spring_force_raw",
                "into the detection (raw spring law)",
            ),
            (
                FA_NL,
                "plant.spring_force",
                "out of the detection (clipped)",
            ),
        ],
    },
    FigureDef {
        number: "4-10",
        caption: "Sprung mass acceleration of Full Active Suspension linear and nonlinear model \
                  at 0.1m downward input",
        reconstructed: false,
        y_label: ACCEL,
        window: DOWN,
        series: &[
            (FA_LIN, "plant.zs_ddot", "linear"),
            (FA_NL, "plant.zs_ddot", "nonlinear"),
        ],
    },
    FigureDef {
        number: "4-11",
        caption: "Sprung mass acceleration of Full Active Suspension model at 0.1m, 0.07m, \
                  0.04m, and 0.01m downward input",
        reconstructed: false,
        y_label: ACCEL,
        window: DOWN,
        series: &[
            (FA_NL, "plant.zs_ddot", "0.1 m"),
            (
                "thesis_4_3_full_active_nonlinear_0_07",
                "plant.zs_ddot",
                "0.07 m",
            ),
            (
                "thesis_4_3_full_active_nonlinear_0_04",
                "plant.zs_ddot",
                "0.04 m",
            ),
            (
                "thesis_4_3_full_active_nonlinear_0_01",
                "plant.zs_ddot",
                "0.01 m",
            ),
        ],
    },
    FigureDef {
        number: "4-12",
        caption: "Sprung mass acceleration of Passive Suspension and Skyhook Active Suspension \
                  model at 0.1m downward input",
        reconstructed: false,
        y_label: ACCEL,
        window: DOWN,
        series: &[
            (P_NL, "plant.zs_ddot", "passive nonlinear"),
            (SKY, "plant.zs_ddot", "skyhook, k_b = -15000 N s/m"),
        ],
    },
    FigureDef {
        number: "4-13",
        caption: "Sprung mass displacement of Passive Suspension and Skyhook Active Suspension \
                  model at 0.1m downward input",
        reconstructed: false,
        y_label: DISPLACEMENT,
        window: (24.5, 32.0),
        series: &[
            (P_NL, "plant.zs", "passive nonlinear"),
            (SKY, "plant.zs", "skyhook, k_b = -15000 N s/m"),
        ],
    },
    FigureDef {
        number: "4-14",
        caption: "Sprung mass acceleration of Skyhook Active Suspension model at k_b =-15000, \
                  k_b =-7000, k_b =-4000, and k_b =-1000",
        reconstructed: true,
        y_label: ACCEL,
        window: DOWN,
        series: SKYHOOK_GAINS_ACCEL,
    },
    FigureDef {
        number: "4-15",
        caption: "Tire Vertical Force of Skyhook Active Suspension model at k_b =-15000, k_b \
                  =-7000, k_b =-4000, and k_b =-1000",
        reconstructed: false,
        y_label: TIRE,
        window: DOWN,
        series: SKYHOOK_GAINS_TIRE,
    },
];

const SKYHOOK_GAINS_ACCEL: &[(&str, &str, &str)] = &[
    (SKY, "plant.zs_ddot", "k_b = -15000 N s/m"),
    (
        "thesis_4_5_skyhook_nonlinear_kb7000",
        "plant.zs_ddot",
        "k_b = -7000 N s/m",
    ),
    (
        "thesis_4_5_skyhook_nonlinear_kb4000",
        "plant.zs_ddot",
        "k_b = -4000 N s/m",
    ),
    (
        "thesis_4_5_skyhook_nonlinear_kb1000",
        "plant.zs_ddot",
        "k_b = -1000 N s/m",
    ),
];

const SKYHOOK_GAINS_TIRE: &[(&str, &str, &str)] = &[
    (SKY, "plant.tire_force", "k_b = -15000 N s/m"),
    (
        "thesis_4_5_skyhook_nonlinear_kb7000",
        "plant.tire_force",
        "k_b = -7000 N s/m",
    ),
    (
        "thesis_4_5_skyhook_nonlinear_kb4000",
        "plant.tire_force",
        "k_b = -4000 N s/m",
    ),
    (
        "thesis_4_5_skyhook_nonlinear_kb1000",
        "plant.tire_force",
        "k_b = -1000 N s/m",
    ),
];

/// The figure `def` from finished runs.
pub fn figure(def: &FigureDef, runs: &[RunResult]) -> anyhow::Result<Figure> {
    let series = def
        .series
        .iter()
        .map(|(id, column, label)| {
            let run = runs
                .iter()
                .find(|r| r.def.id == *id)
                .with_context(|| format!("figure {} needs run {id}", def.number))?;
            let values = run.trace.column(column)?;
            let points = run
                .trace
                .time
                .iter()
                .zip(values)
                .filter(|(t, _)| **t >= def.window.0 && **t <= def.window.1)
                .map(|(t, v)| (*t, *v))
                .collect();
            Ok(Series {
                label: Text::markup(label),
                points,
            })
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(Figure {
        title: Text::markup(&format!("Figure {} {}", def.number, def.caption)),
        x_label: Text::plain("time (s)"),
        panels: vec![Panel {
            y_label: Text::markup(def.y_label),
            series,
        }],
        x_range: Some(def.window),
    })
}

/// How long each lift detection acted (its output differed from its input), s.
pub fn detection(trace: &Trace) -> Option<Detection> {
    let clipped = |raw: &str, out: &str| -> Option<f64> {
        let (raw, out) = (trace.column(raw).ok()?, trace.column(out).ok()?);
        let differs: Vec<f64> = raw
            .iter()
            .zip(out)
            .map(|(r, o)| {
                if (r - o).abs() > 1e-9 * r.abs().max(1.0) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        Some(crate::metrics::signal::time_where(
            &trace.time,
            &differs,
            |d| d > 0.5,
        ))
    };
    Some(Detection {
        tire_clipped_time: clipped("plant.tire_force_raw", "plant.tire_force")?,
        spring_clipped_time: clipped("plant.spring_force_raw", "plant.spring_force")?,
    })
}

/// Runs `qcar thesis`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let fmus = locate_fmus(args.plant.as_deref(), args.controller.as_deref())?;
    let out = &args.output_dir;
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the folder {}", out.display()))?;
    crate::eprintln_or_drop!(
        "running {} runs of the thesis experiments 4.1 to 4.5 (50 s each at 1 ms) on {} \
         threads; plant {}, controller {}",
        RUNS.len(),
        args.jobs.max(1),
        fmus.plant.display(),
        fmus.controller.display()
    );
    let started = Instant::now();
    let defs: Vec<&'static RunDef> = RUNS.iter().collect();
    let runs = run_all(&defs, &fmus, args.jobs, Some(out))?;
    for def in FIGURES {
        let figure = figure(def, &runs)?;
        figure.write_png(&out.join(format!("{}.png", def.stem())))?;
        figure.write_svg(&out.join(format!("{}.svg", def.stem())))?;
    }
    crate::eprintln_or_drop!("wrote {} figures (PNG and SVG)", FIGURES.len());
    let detections: Vec<Option<Detection>> = runs.iter().map(|r| detection(&r.trace)).collect();
    let report_runs: Vec<ReportRun> = runs
        .iter()
        .zip(&detections)
        .map(|(r, d)| ReportRun {
            id: r.def.id,
            experiment: r.def.experiment,
            label: r.def.label,
            file: r.def.file,
            height: r.def.height,
            metrics: &r.metrics,
            detection: *d,
            airborne_time: r
                .trace
                .column("plant.airborne_time")
                .ok()
                .and_then(|c| c.last().copied()),
        })
        .collect();
    let figures: Vec<report::FigureEntry> = FIGURES
        .iter()
        .map(|f| report::FigureEntry {
            number: f.number,
            caption: f.caption,
            reconstructed: f.reconstructed,
            stem: f.stem(),
        })
        .collect();
    write(&out.join("summary.csv"), &report::summary_csv(&report_runs))?;
    write(
        &out.join("report.md"),
        &report::markdown(&report_runs, &figures, &fmus.plant, &fmus.controller),
    )?;
    crate::eprintln_or_drop!(
        "done in {:.1} s wall time: {} CSVs, summary.csv and report.md in {}",
        started.elapsed().as_secs_f64(),
        runs.len(),
        out.display()
    );
    Ok(())
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// The down-step window's metrics of a run (the thesis compares runs there).
pub fn down_step(metrics: &RunMetrics) -> Option<&WindowMetrics> {
    metrics.windows.get(1)
}
