//! One run of the fleet study as an engine experiment file: the quarter car on the study's
//! road with one controller, and for `preview_map` the car's sensors, its road estimator, the
//! map reader and the upload of its pass. The text is written beside the run's CSV, so every
//! run can be repeated by hand with `qcar run`.

use std::fmt::Write as _;
use std::path::Path;

use fmu_controller::laws::preview::{PREVIEW_SAMPLES, Preview};

use super::spec::FleetSpec;
use super::vehicle::Vehicle;

/// The estimator's smoother lag, s: RoadEstimator.fmu's default, with which the smoothed road
/// is as good as a smoothing of the whole run (README, "Learning the road").
pub const SMOOTHER_LAG: f64 = 8.0;

/// The controllers compared on every vehicle, in the order of the summary.
pub const CONTROLLERS: [Controller; 5] = [
    Controller::Passive,
    Controller::Skyhook,
    Controller::Lqr,
    Controller::PreviewMap,
    Controller::PreviewTrue,
];

/// A controller of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Controller {
    Passive,
    Skyhook,
    Lqr,
    /// The preview law with the map learnt from the vehicles before.
    PreviewMap,
    /// The preview law with the true road (the limit).
    PreviewTrue,
}

impl Controller {
    /// The name in the summary's `controller` column.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Passive => "passive",
            Controller::Skyhook => "skyhook",
            Controller::Lqr => "lqr",
            Controller::PreviewMap => "preview_map",
            Controller::PreviewTrue => "preview_true",
        }
    }

    /// The `law` of SuspensionController.fmu.
    fn law(self) -> u32 {
        match self {
            Controller::Passive => 1,
            Controller::Skyhook => 3,
            Controller::Lqr => 7,
            Controller::PreviewMap | Controller::PreviewTrue => 8,
        }
    }

    /// Whether its result depends on the map the vehicles before it left.
    pub fn learns(self) -> bool {
        self == Controller::PreviewMap
    }
}

/// Where a preview run reads the road ahead, and where it uploads.
#[derive(Debug, Clone, PartialEq)]
pub struct MapUse<'a> {
    /// The map file read (and, for the learned map, uploaded to).
    pub map: &'a Path,
    /// The vehicle's GNSS bias, m (0 for the true road).
    pub gnss_bias: f64,
    /// m/sqrt(s).
    pub gnss_walk: f64,
}

/// The spacing of the heights ahead, s: the preview law's default, so the map kind and the
/// controller agree without the number being written twice.
pub fn preview_dt() -> f64 {
    Preview::DEFAULT.preview_dt
}

/// The experiment text of `vehicle` with `controller`; its CSV is `csv`.
pub fn experiment_text(
    spec: &FleetSpec,
    vehicle: &Vehicle,
    controller: Controller,
    map: Option<&MapUse<'_>>,
    csv: &Path,
) -> String {
    let mut connections = vec![
        "road.zr -> plant.zr".to_owned(),
        "controller.F -> plant.F".to_owned(),
    ];
    // The state the laws read (not zs_ddot: it depends on F at the same instant, a loop).
    for signal in [
        "susp_deflection",
        "zs_dot",
        "tire_deflection",
        "zu_dot",
        "zs",
    ] {
        connections.push(format!("plant.{signal} -> controller.{signal}"));
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "# The fleet study's vehicle {} ({} kg body) with the {} controller (written by qcar \
         fleet).",
        vehicle.number,
        vehicle.ms,
        controller.name()
    );
    // A learning vehicle drives on past the road for its smoother's lag, so that its pass
    // covers the whole road; it is measured over the road only (`Figures::from_csv`).
    let drive_on = if controller.learns() {
        SMOOTHER_LAG
    } else {
        0.0
    };
    let _ = writeln!(
        text,
        "stop_time = {:?}",
        spec.length / spec.speed + drive_on
    );
    let _ = writeln!(text, "step = {:?}", spec.step);
    let mut variables = vec![
        "plant.zs_ddot",
        "plant.zs",
        "plant.tire_force",
        "plant.susp_deflection",
        "controller.F",
    ];
    if map.is_some() {
        for j in 0..PREVIEW_SAMPLES {
            connections.push(format!("map.zr_ahead_{j} -> controller.zr_ahead_{j}"));
        }
        connections.push("map.preview_confidence -> controller.preview_confidence".to_owned());
        variables.push("map.preview_confidence");
        if controller.learns() {
            for signal in ["zs_ddot", "zu_ddot", "susp_deflection"] {
                connections.push(format!("plant.{signal} -> sensors.{signal}"));
                connections.push(format!("sensors.{signal}_measured -> estimator.{signal}"));
            }
            connections.extend(
                [
                    "controller.F -> estimator.F",
                    "estimator.zr_hat -> map.height",
                    "estimator.zr_smoothed -> pass.height",
                    "estimator.zr_smoothed_sigma -> pass.sigma",
                    "estimator.zr_smoothed_time -> pass.time",
                ]
                .map(String::from),
            );
            variables.extend([
                "map.alignment_offset",
                "map.alignment_confidence",
                "estimator.zr_hat",
            ]);
        }
    }
    let _ = writeln!(text, "connections = [");
    for c in &connections {
        let _ = writeln!(text, "    {c:?},");
    }
    let _ = writeln!(text, "]\n");
    let _ = writeln!(text, "[fmus.plant]\npath = {:?}", path(&spec.plant));
    let _ = writeln!(
        text,
        "[fmus.plant.start]\ntire_liftoff = true\nspring_lift = true\nms = {:?}\n",
        vehicle.ms
    );
    let _ = writeln!(
        text,
        "[fmus.controller]\npath = {:?}",
        path(&spec.controller)
    );
    let _ = writeln!(
        text,
        "[fmus.controller.start]\nlaw = {}\npreview_dt = {:?}\n",
        controller.law(),
        preview_dt()
    );
    match &spec.road {
        Some(table) => {
            // Key by key, each value inline (a table's own Display would write its arrays of
            // tables as `[[...]]` sections).
            let _ = writeln!(text, "[roads.road]");
            for (key, value) in table {
                let _ = writeln!(text, "{key} = {value}");
            }
            let _ = writeln!(text);
        }
        None => {
            let _ = writeln!(
                text,
                "[roads.road]\nkind = \"iso8608\"\nclass = \"{}\"\nspeed = {:?}\nseed = {}\n",
                spec.road_class, spec.speed, spec.road_seed
            );
        }
    }
    if let Some(map) = map {
        write_map(&mut text, spec, map, controller.learns());
        if controller.learns() {
            write_estimation(&mut text, spec, vehicle, map);
        }
    }
    let _ = writeln!(text, "[output]\nfile = {:?}", path(csv));
    let _ = writeln!(text, "interval = {:?}", spec.output_interval);
    let _ = writeln!(text, "variables = {variables:?}");
    text
}

fn write_map(text: &mut String, spec: &FleetSpec, map: &MapUse<'_>, align: bool) {
    let _ = writeln!(
        text,
        "[participants.map]\nkind = \"map\"\nmap = {:?}\nroad_id = {:?}\nspeed = {:?}\n\
         ahead = {PREVIEW_SAMPLES}\nspacing = {:?}\nprefix = \"zr_ahead_\"\n\
         confidence = \"preview_confidence\"\ngnss_bias = {:?}\ngnss_walk = {:?}\ngnss_seed = {}",
        path(map.map),
        spec.road_id(),
        spec.speed,
        preview_dt(),
        map.gnss_bias,
        map.gnss_walk,
        spec.seed,
    );
    if align {
        let _ = writeln!(text, "align = {{ length = 40.0, interval = 0.5 }}");
    }
    let _ = writeln!(text);
}

/// The car's sensors (the values of experiments/estimate_iso_c.toml, seeded per vehicle), its
/// estimator and its upload.
fn write_estimation(text: &mut String, spec: &FleetSpec, vehicle: &Vehicle, map: &MapUse<'_>) {
    let _ = writeln!(
        text,
        "[participants.sensors]\nkind = \"sensors\"\nseed = {}\nrate = {:?}\nsignals = [\n    \
         {{ name = \"zs_ddot\", sigma = 0.048, bias = 0.02, resolution = 0.0096, range = [-19.6, 19.6] }},\n    \
         {{ name = \"zu_ddot\", sigma = 0.048, bias = 0.05, resolution = 0.0383, range = [-78.5, 78.5] }},\n    \
         {{ name = \"susp_deflection\", sigma = 2e-4, bias = 5e-4, resolution = 2e-4, range = [-0.1, 0.1] }},\n]\n",
        vehicle.sensor_seed,
        1.0 / spec.step,
    );
    let _ = writeln!(
        text,
        "[fmus.estimator]\npath = {:?}\n[fmus.estimator.start]\nroad_class = \"{}\"\nspeed = {:?}\n\
         sigma_zs_ddot = 0.05\nsigma_zu_ddot = 0.05\nsigma_susp_deflection = 2e-4\nsmoother_lag = {:?}\n",
        path(&spec.estimator),
        spec.road_class,
        spec.speed,
        SMOOTHER_LAG,
    );
    let _ = writeln!(
        text,
        "[participants.pass]\nkind = \"pass\"\nmap = {:?}\nroad_id = {:?}\nvehicle_id = \"car-{}\"\n\
         speed = {:?}\nsample_time = \"input\"\ngnss_offset = {:?}\nhigh_pass = 20.0\nskip = 1.0\n\
         started = {:?}\n",
        path(map.map),
        spec.road_id(),
        vehicle.number,
        spec.speed,
        map.gnss_bias,
        1.0e9 + 3600.0 * vehicle.number as f64,
    );
}

/// A path as the experiment file spells it (absolute paths, so the file's folder does not
/// matter).
fn path(p: &Path) -> String {
    p.display().to_string()
}
