//! Where the unit of a result column comes from, first match wins:
//!
//! 1. the header itself (`"zs [m]"`);
//! 2. the experiment of a `qcar run` result: a column `plant.zs` is variable `zs` of
//!    participant `plant`, whose FMU's model description declares its unit (a Real's `unit`,
//!    else its declared type's); the engine's road outputs have theirs (`zr` m, `zr_dot` m/s);
//! 3. FMUs given with `--fmu` (a `qcar simulate` result names plain variables, `zs`): the
//!    variable of that name, else the name after the instance prefix (`plant.zs` -> `zs`).
//!
//! A variable found without a unit (a Boolean, an Integer, a Real without one) has none; a
//! column found nowhere has an unknown unit.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::Context;
use engine::experiment::Experiment;
use engine::experiment::kinds::fmu::FmuSpec;
use engine::importer::Fmu;
use modeldesc::{ModelDescription, SimpleTypeKind};

/// What is known of a column's unit.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Unit {
    /// As the header or the model description writes it ("m/s2", "N").
    Declared(String),
    /// The variable is known and declares no unit (Booleans, counters, ratios).
    None,
    /// Nothing says.
    Unknown,
}

/// What a participant of an experiment offers for units.
enum Source {
    Fmu(Box<ModelDescription>),
    Road,
    Nothing,
}

/// The unit sources of one plot.
#[derive(Default)]
pub struct Units {
    /// By participant name.
    participants: HashMap<String, Source>,
    fmus: Vec<ModelDescription>,
    /// What was read, for the report ("units from ...").
    pub used: Vec<String>,
}

impl Units {
    /// Adds the FMUs and roads of an experiment file. FMUs that cannot be opened are warnings
    /// returned, the rest still used.
    pub fn with_experiment(&mut self, path: &Path) -> anyhow::Result<Vec<String>> {
        let experiment = Experiment::read(path)?;
        let mut warnings = Vec::new();
        for entry in &experiment.participants {
            let source = if let Some(spec) = entry.spec_as::<FmuSpec>() {
                match description(&spec.path) {
                    Ok(md) => Source::Fmu(Box::new(md)),
                    Err(error) => {
                        warnings.push(format!("no units for `{}`: {error:#}", entry.name));
                        Source::Nothing
                    }
                }
            } else if entry.kind == "road" {
                Source::Road
            } else {
                Source::Nothing
            };
            self.participants.insert(entry.name.clone(), source);
        }
        self.used.push(path.display().to_string());
        Ok(warnings)
    }

    /// Adds an FMU whose variables the columns may name.
    pub fn with_fmu(&mut self, path: &Path) -> anyhow::Result<()> {
        self.fmus.push(description(path)?);
        self.used.push(path.display().to_string());
        Ok(())
    }

    /// The unit of column `name` whose header gave `header_unit`.
    pub fn of(&self, name: &str, header_unit: Option<&str>) -> Unit {
        if let Some(unit) = header_unit {
            return Unit::Declared(unit.to_owned());
        }
        let split = name.split_once('.');
        if let Some((instance, variable)) = split
            && let Some(source) = self.participants.get(instance)
        {
            let found = match source {
                Source::Fmu(md) => unit_in(md, variable),
                Source::Road => engine::road::UNITS
                    .iter()
                    .find(|(n, _)| *n == variable)
                    .map(|(_, u)| Unit::Declared((*u).to_owned())),
                Source::Nothing => None,
            };
            if let Some(unit) = found {
                return unit;
            }
        }
        self.fmus
            .iter()
            .find_map(|md| {
                unit_in(md, name).or_else(|| split.and_then(|(_, variable)| unit_in(md, variable)))
            })
            .unwrap_or(Unit::Unknown)
    }
}

/// The model description of the FMU at `path`.
fn description(path: &Path) -> anyhow::Result<ModelDescription> {
    let fmu = Fmu::open(path).with_context(|| format!("cannot open the FMU {}", path.display()))?;
    Ok(fmu.description().clone())
}

/// The unit of variable `name` of `md`, if it has that variable.
fn unit_in(md: &ModelDescription, name: &str) -> Option<Unit> {
    let variable = md.variable_by_name(name)?;
    let declared = || {
        let simple = md.simple_type(variable.kind.declared_type()?)?;
        match &simple.kind {
            SimpleTypeKind::Real(real) => real.unit.clone(),
            _ => None,
        }
    };
    let unit = variable.unit().map(str::to_owned).or_else(declared);
    Some(
        unit.filter(|u| !u.is_empty())
            .map_or(Unit::None, Unit::Declared),
    )
}

/// The experiment file `qcar run` would have written `csv` from by default: the same name
/// with `.toml`, beside it.
pub fn experiment_beside(csv: &Path) -> Option<PathBuf> {
    Some(csv.with_extension("toml")).filter(|p| p.is_file())
}

/// An FMU of the same name beside `csv`.
pub fn fmu_beside(csv: &Path) -> Option<PathBuf> {
    Some(csv.with_extension("fmu")).filter(|p| p.exists())
}

#[cfg(test)]
mod tests {
    use super::{Unit, Units};

    #[test]
    fn the_header_s_unit_wins_and_nothing_known_is_unknown() {
        let units = Units::default();
        assert_eq!(units.of("zs", Some("m")), Unit::Declared("m".into()));
        assert_eq!(units.of("zs", None), Unit::Unknown);
    }
}
