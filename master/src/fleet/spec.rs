//! The fleet study's file (`experiments/fleet_iso_c.toml`): how many vehicles, the road, the
//! GNSS errors, the FMUs. Paths are relative to the file.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde::Deserialize;

use engine::road::{Profile, RoadClass};

/// The study as its file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FleetSpec {
    /// K: vehicles driving the road one after another.
    pub vehicles: usize,
    /// Seeds the vehicles' masses, sensors and GNSS errors.
    pub seed: u64,
    /// The body masses are uniform in Vehicle::DEFAULT.ms x (1 +- mass_variation).
    pub mass_variation: f64,
    /// ISO 8608 class of the road (A .. H), and of the estimator's road model.
    pub road_class: String,
    pub road_seed: u64,
    /// Another road instead of the ISO 8608 one: an engine road table, in time at `speed`
    /// (`{ kind = "steps", steps = [{ time = 1.0, height = 0.1 }] }`, the thesis's step road);
    /// `road_class` is then the estimator's road model only.
    #[serde(default)]
    pub road: Option<toml::Table>,
    /// m.
    pub length: f64,
    /// m/s.
    pub speed: f64,
    /// The GNSS error levels compared, m: each vehicle's bias is +- the level (sign seeded).
    pub gnss_errors: Vec<f64>,
    /// The random walk of the GNSS error per metre of level, m/sqrt(s) per m.
    #[serde(default)]
    pub gnss_walk: f64,
    /// s.
    pub step: f64,
    /// s between recorded samples.
    pub output_interval: f64,
    pub plant: PathBuf,
    pub controller: PathBuf,
    pub estimator: PathBuf,
}

impl FleetSpec {
    /// Reads and checks `path`; the FMU paths become absolute.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the fleet file {}", path.display()))?;
        let mut spec: FleetSpec =
            toml::from_str(&text).with_context(|| format!("in {}", path.display()))?;
        let folder = path.parent().unwrap_or(Path::new("."));
        for p in [&mut spec.plant, &mut spec.controller, &mut spec.estimator] {
            if p.is_relative() {
                *p = std::path::absolute(folder.join(&*p)).unwrap_or_else(|_| folder.join(&*p));
            }
        }
        spec.validate()
            .with_context(|| format!("in {}", path.display()))?;
        Ok(spec)
    }

    /// Checks every value.
    pub fn validate(&self) -> anyhow::Result<()> {
        if !(1..=1000).contains(&self.vehicles) {
            bail!("vehicles = {}: give 1 to 1000", self.vehicles);
        }
        if !(self.mass_variation.is_finite() && (0.0..0.9).contains(&self.mass_variation)) {
            bail!(
                "mass_variation = {}: give 0 to 0.9 (a fraction)",
                self.mass_variation
            );
        }
        self.class()?;
        self.profile()?;
        let positive = [
            ("length", self.length, "m"),
            ("speed", self.speed, "m/s"),
            ("step", self.step, "s"),
            ("output_interval", self.output_interval, "s"),
        ];
        for (key, value, unit) in positive {
            if !(value.is_finite() && value > 0.0) {
                bail!("{key} = {value} {unit}: must be > 0");
            }
        }
        if self.length / self.speed < 5.0 {
            bail!(
                "length = {} m at speed = {} m/s is {} s: a run needs at least 5 s (the \
                 estimator settles and the map reader aligns over the first 2 s)",
                self.length,
                self.speed,
                self.length / self.speed
            );
        }
        if self.gnss_errors.is_empty()
            || self
                .gnss_errors
                .iter()
                .any(|g| !(g.is_finite() && *g >= 0.0 && *g <= 10.0))
        {
            bail!(
                "gnss_errors = {:?} m: give at least one level, each 0 to 10 m (the map reader searches +-12 m)",
                self.gnss_errors
            );
        }
        if !(self.gnss_walk.is_finite() && self.gnss_walk >= 0.0) {
            bail!(
                "gnss_walk = {}: must be >= 0 (m/sqrt(s) per m of error)",
                self.gnss_walk
            );
        }
        Ok(())
    }

    pub fn class(&self) -> anyhow::Result<RoadClass> {
        RoadClass::try_from(self.road_class.clone())
            .map_err(|e| anyhow::anyhow!("road_class = {:?}: {e}", self.road_class))
    }

    /// The road other than ISO 8608's, checked.
    pub fn profile(&self) -> anyhow::Result<Option<Profile>> {
        let Some(table) = &self.road else {
            return Ok(None);
        };
        let profile = Profile::deserialize(toml::Value::Table(table.clone()))
            .map_err(|e| anyhow::anyhow!("road = {table}: {e}"))?;
        profile
            .validate()
            .map_err(|e| anyhow::anyhow!("road = {table}: {e}"))?;
        Ok(Some(profile))
    }

    /// What the summary and the report call the road: the ISO 8608 class, or the other
    /// road's kind.
    pub fn road_label(&self) -> String {
        match self.road.as_ref().and_then(|t| t.get("kind")) {
            Some(toml::Value::String(kind)) => kind.clone(),
            _ => self.road_class.to_uppercase(),
        }
    }

    /// The road in words, for the report and the progress lines.
    pub fn road_description(&self) -> String {
        match &self.road {
            Some(table) => format!(
                "`{}` road ({}; the estimator's road model ISO 8608 class {})",
                self.road_label(),
                table
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                self.road_class.to_uppercase()
            ),
            None => format!(
                "ISO 8608 class {} road (seed {})",
                self.road_class.to_uppercase(),
                self.road_seed
            ),
        }
    }

    /// The road's id in the maps.
    pub fn road_id(&self) -> String {
        match &self.road {
            Some(_) => format!("{}-{}", self.road_label(), self.road_seed),
            None => format!("iso-{}-{}", self.road_class.to_lowercase(), self.road_seed),
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    const BASE: &str = "vehicles = 2\nseed = 1\nmass_variation = 0.2\nroad_class = \"C\"\n\
        road_seed = 7\nlength = 200.0\nspeed = 20.0\ngnss_errors = [0.0]\nstep = 1e-3\n\
        output_interval = 2e-3\nplant = \"p.fmu\"\ncontroller = \"c.fmu\"\nestimator = \"e.fmu\"\n";

    fn spec(extra: &str) -> FleetSpec {
        toml::from_str(&format!("{BASE}{extra}")).unwrap()
    }

    #[test]
    fn a_road_table_replaces_the_iso_road_and_names_the_rows_and_the_map() {
        let iso = spec("");
        assert_eq!(iso.road_label(), "C");
        assert_eq!(iso.road_id(), "iso-c-7");
        let steps = spec("road = { kind = \"steps\", steps = [{ time = 1.0, height = 0.1 }] }\n");
        steps.validate().unwrap();
        assert_eq!(steps.road_label(), "steps");
        assert_eq!(steps.road_id(), "steps-7");
        let profile = steps.profile().unwrap().unwrap();
        assert_eq!(profile.height(0.5), 0.0);
        assert_eq!(profile.height(1.5), 0.1);
    }

    #[test]
    fn a_bad_road_table_is_refused_with_what_is_wrong() {
        let unknown = spec("road = { kind = \"stairs\" }\n");
        let message = format!("{:#}", unknown.validate().unwrap_err());
        assert!(message.contains("stairs"), "{message}");
        let nan = spec("road = { kind = \"steps\", steps = [{ time = nan, height = 0.1 }] }\n");
        let message = format!("{:#}", nan.validate().unwrap_err());
        assert!(message.contains("time"), "{message}");
    }
}
