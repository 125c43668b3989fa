//! The fleet study (`qcar fleet`): K vehicles drive the same road one after another; each
//! estimates the road and uploads its pass to the map, and vehicle k previews the road with the
//! map the vehicles 1..k-1 left. Every vehicle is also driven with the controllers that read no
//! map (passive, skyhook, lqr) and with the preview of the true road (the limit), at every GNSS
//! error level of the study.
//!
//! The runs that do not depend on the order (the four baselines of each vehicle, and the GNSS
//! levels, each with its own map) run in parallel on a pool of threads; the learned map's runs
//! of one level run in order, one vehicle after the other. Every run is an experiment file
//! written into the output folder (`runs/`), run by the engine into its CSV, and its figures are
//! computed from that CSV, so the summary can be recomputed from the files alone.

pub mod experiment;
pub mod figures;
pub mod report;
pub mod spec;
pub mod summary;
pub mod vehicle;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use rayon::prelude::*;

use engine::experiment::Experiment;
use engine::loader::Loader;
use engine::road::{RandomRoad, RandomRoadSpec};

use experiment::{CONTROLLERS, Controller, MapUse, experiment_text};
use spec::FleetSpec;
use summary::{Figures, Row};
use vehicle::Vehicle;

/// What the study produced.
#[derive(Debug, Clone)]
pub struct FleetResult {
    /// Every row, by GNSS level, vehicle, then controller.
    pub rows: Vec<Row>,
    /// s of wall time.
    pub wall: f64,
    pub runs: usize,
}

/// One unit of work for the pool.
enum Job {
    /// A controller that reads no learned map, on one vehicle.
    Baseline(Vehicle, Controller),
    /// The learned map's runs of one GNSS level, vehicle 1 to K in order.
    Chain(f64),
}

/// Runs the study of `spec` into `dir` on `threads` threads.
pub fn run(spec: &FleetSpec, dir: &Path, threads: usize) -> anyhow::Result<FleetResult> {
    let started = Instant::now();
    for fmu in [&spec.plant, &spec.controller, &spec.estimator] {
        if !fmu.is_file() {
            bail!(
                "{} not found: build the FMUs with `cargo xtask fmu` (from the workspace)",
                fmu.display()
            );
        }
    }
    let runs_dir = dir.join("runs");
    let maps_dir = dir.join("maps");
    for d in [&runs_dir, &maps_dir] {
        std::fs::create_dir_all(d).with_context(|| format!("cannot make {}", d.display()))?;
    }
    clear_maps(&maps_dir)?;
    let truth = maps_dir.join("truth.sqlite");
    write_truth(spec, &truth)?;
    let vehicles = vehicle::fleet(spec.vehicles, spec.mass_variation, spec.seed);
    let mut jobs: Vec<Job> = spec.gnss_errors.iter().map(|&g| Job::Chain(g)).collect();
    for v in &vehicles {
        for c in CONTROLLERS.into_iter().filter(|c| !c.learns()) {
            jobs.push(Job::Baseline(*v, c));
        }
    }
    let total = vehicles.len() * (4 + spec.gnss_errors.len());
    let context = Study {
        spec,
        runs_dir: &runs_dir,
        maps_dir: &maps_dir,
        truth: &truth,
        loader: Loader::default(),
        done: std::sync::atomic::AtomicUsize::new(0),
        total,
        started,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .context("cannot build the pool of threads")?;
    let done: Vec<Vec<Done>> = pool.install(|| {
        jobs.par_iter()
            .map(|job| context.job(job, &vehicles))
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    let done: Vec<Done> = done.into_iter().flatten().collect();
    let class = spec.road_label();
    let mut rows = Vec::new();
    for &gnss in &spec.gnss_errors {
        for v in &vehicles {
            for c in CONTROLLERS {
                let found = done.iter().find(|d| {
                    d.vehicle == v.number && d.controller == c && (!c.learns() || d.gnss == gnss)
                });
                if let Some(d) = found {
                    rows.push(Row {
                        vehicle: v.number,
                        controller: c.name(),
                        road_class: class.clone(),
                        gnss_error: gnss,
                        figures: d.figures,
                        ms: v.ms,
                        csv: d.csv.strip_prefix(dir).unwrap_or(&d.csv).to_path_buf(),
                    });
                }
            }
        }
    }
    Ok(FleetResult {
        rows,
        wall: started.elapsed().as_secs_f64(),
        runs: total,
    })
}

/// A finished run.
struct Done {
    vehicle: usize,
    controller: Controller,
    gnss: f64,
    csv: PathBuf,
    figures: Figures,
}

/// What every job of the study needs.
struct Study<'a> {
    spec: &'a FleetSpec,
    runs_dir: &'a Path,
    maps_dir: &'a Path,
    truth: &'a Path,
    loader: Loader,
    done: std::sync::atomic::AtomicUsize,
    total: usize,
    started: Instant,
}

impl Study<'_> {
    fn job(&self, job: &Job, vehicles: &[Vehicle]) -> anyhow::Result<Vec<Done>> {
        match job {
            Job::Baseline(v, c) => {
                let map = (*c == Controller::PreviewTrue).then_some(MapUse {
                    map: self.truth,
                    gnss_bias: 0.0,
                    gnss_walk: 0.0,
                });
                Ok(vec![self.run_one(v, *c, 0.0, map.as_ref())?])
            }
            Job::Chain(gnss) => {
                let map = self
                    .maps_dir
                    .join(format!("learned_gnss{}m.sqlite", level(*gnss)));
                vehicles
                    .iter()
                    .map(|v| {
                        let use_ = MapUse {
                            map: &map,
                            gnss_bias: v.gnss_sign * gnss,
                            gnss_walk: self.spec.gnss_walk * gnss,
                        };
                        self.run_one(v, Controller::PreviewMap, *gnss, Some(&use_))
                    })
                    .collect()
            }
        }
    }

    fn run_one(
        &self,
        v: &Vehicle,
        c: Controller,
        gnss: f64,
        map: Option<&MapUse<'_>>,
    ) -> anyhow::Result<Done> {
        let stem = if c.learns() {
            format!("v{:02}_{}_gnss{}m", v.number, c.name(), level(gnss))
        } else {
            format!("v{:02}_{}", v.number, c.name())
        };
        let file = self.runs_dir.join(format!("{stem}.toml"));
        let csv = self.runs_dir.join(format!("{stem}.csv"));
        let text = experiment_text(self.spec, v, c, map, &csv);
        std::fs::write(&file, &text).with_context(|| format!("cannot write {}", file.display()))?;
        let started = Instant::now();
        let experiment =
            Experiment::parse(&text, &file).with_context(|| format!("{}", file.display()))?;
        crate::cli::thesis::run_experiment(&experiment, &self.loader, Some(&csv))
            .with_context(|| format!("run {}", file.display()))?;
        let figures = Figures::from_csv(&csv, self.spec.length / self.spec.speed)?;
        let n = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        let confidence = figures.mean_confidence.map_or(String::new(), |m| {
            format!(", mean preview confidence {m:.3}")
        });
        crate::eprintln_or_drop!(
            "[{n}/{}] vehicle {} ({:.1} kg) {}{}: Wk RMS {:.4} m/s^2, dynamic tire load {:.1} N RMS{} ({:.1} s wall, {:.0} s since the start)",
            self.total,
            v.number,
            v.ms,
            c.name(),
            if c.learns() {
                format!(" at {gnss} m GNSS")
            } else {
                String::new()
            },
            figures.wk_rms,
            figures.rms_dynamic_tire_load,
            confidence,
            started.elapsed().as_secs_f64(),
            self.started.elapsed().as_secs_f64(),
        );
        Ok(Done {
            vehicle: v.number,
            controller: c,
            gnss,
            csv,
            figures,
        })
    }
}

/// A GNSS level in a file name: `3`, `0.5`.
fn level(gnss: f64) -> String {
    ryu::Buffer::new()
        .format(gnss)
        .trim_end_matches(".0")
        .to_owned()
}

/// Removes the maps of an earlier study in the same folder (a learned map must start empty).
fn clear_maps(maps: &Path) -> anyhow::Result<()> {
    for entry in
        std::fs::read_dir(maps).with_context(|| format!("cannot read {}", maps.display()))?
    {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.contains(".sqlite") {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    Ok(())
}

/// The true road in a map of its own: the road participant's profile at every 5 cm cell centre
/// over the run and the horizon beyond, 1 um standard deviation (so the map reader's confidence
/// in it is 1 to 1e-6), not high-passed.
fn write_truth(spec: &FleetSpec, path: &Path) -> anyhow::Result<()> {
    let height: Box<dyn Fn(f64) -> f64> = match spec.profile()? {
        Some(profile) => {
            let speed = spec.speed;
            Box::new(move |x| profile.height(x / speed))
        }
        None => {
            let road = RandomRoad::new(RandomRoadSpec::class(
                spec.class()?,
                spec.speed,
                spec.road_seed,
            ))
            .map_err(|e| anyhow::anyhow!("the road: {e}"))?;
            Box::new(move |x| road.height_at(x))
        }
    };
    let cell = roadmap::DEFAULT_CELL_SIZE;
    let cells = ((spec.length + 20.0) / cell).ceil() as usize;
    let positions: Vec<f64> = (0..=cells).map(|i| i as f64 * cell).collect();
    let pass = roadmap::Pass {
        vehicle_id: "truth".into(),
        time: 0.0,
        speed: spec.speed,
        heights: positions.iter().map(|&x| height(x)).collect(),
        sigmas: vec![1e-6; positions.len()],
        positions,
    };
    let address = path.display().to_string();
    let mut map = roadmap::connect(&address, &roadmap::store::Options::default())
        .map_err(|e| anyhow::anyhow!("cannot open {address}: {e}"))?;
    map.upload(&spec.road_id(), &pass)
        .map_err(|e| anyhow::anyhow!("writing the true road into {address}: {e}"))?;
    Ok(())
}
