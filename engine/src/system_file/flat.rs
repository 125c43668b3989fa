//! A system file as qcar runs it: FMU components with their start values, and connections
//! between their variables (through nested systems already resolved), plus what the file says
//! of the experiment. [`Flat::into_experiment`] makes it the same [`Experiment`] a TOML file
//! gives, so both run through one loader and one engine.

use std::path::PathBuf;
use std::sync::Arc;

use super::error::SystemFileError;
use super::ssv::ParameterValue;
use crate::algorithm::Method;
use crate::experiment::kinds::fmu::FmuSpec;
use crate::experiment::kinds::table::TableSpec;
use crate::experiment::{ConnectionSpec, Entry, Experiment, Located};
use crate::input::InputTable;
use crate::participant::PortType;
use crate::transform::Transform;

/// One FMU of the system, by its flattened name (`sub.plant`).
#[derive(Debug, Clone)]
pub(super) struct Component {
    pub name: String,
    pub source: PathBuf,
    pub line: usize,
    pub starts: Vec<ParameterValue>,
    /// Its own communication step, s (an OSP step size or step-size hint).
    pub step: Option<f64>,
}

/// `from -> to` by flattened `component.variable` names.
#[derive(Debug, Clone)]
pub(super) struct Link {
    pub from: String,
    pub to: String,
    pub transform: Transform,
    pub line: usize,
    /// An enumeration mapping by item names, still to be resolved against the two ends (an
    /// SSP detail; `None` once resolved).
    pub items: Option<ItemMapping>,
}

/// An enumeration mapping by item names between two ends, before it is resolved.
pub(super) type ItemMapping = (
    super::wiring::Key,
    super::wiring::Key,
    Vec<(String, String)>,
);

/// The system inputs qcar's own export samples into a CSV (`road.zr`, ...): read back as
/// table participants named by the part before the dot, so the results name them as the TOML
/// run does.
#[derive(Debug, Clone)]
pub(super) struct SampledInputs {
    pub file: PathBuf,
    pub line: usize,
}

/// What the file says.
#[derive(Debug, Clone, Default)]
pub(super) struct Flat {
    pub file: PathBuf,
    pub components: Vec<Component>,
    pub links: Vec<Link>,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub method: Option<Method>,
    pub inputs: Option<SampledInputs>,
}

/// What the command line gives where the file says nothing (OSP files have no stop time).
#[derive(Debug, Clone, Copy, Default)]
pub struct Defaults {
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
}

impl Flat {
    fn error(&self, line: usize, message: impl Into<String>) -> SystemFileError {
        SystemFileError {
            file: self.file.clone(),
            line,
            message: message.into(),
        }
    }

    pub fn into_experiment(self, defaults: &Defaults) -> Result<Experiment, SystemFileError> {
        let stop_time = defaults.stop_time.or(self.stop).ok_or_else(|| {
            self.error(0, "the file gives no stop time: pass --stop-time SECONDS")
        })?;
        let step = defaults.step.or(self.step).ok_or_else(|| {
            self.error(
                0,
                "the file gives no communication step (no qcar or OSP annotation): pass --step SECONDS",
            )
        })?;
        let start_time = self.start.unwrap_or(0.0);
        for c in &self.components {
            if let Some(own) = c.step {
                let ratio = own / step;
                if !(ratio >= 1.0 && (ratio - ratio.round()).abs() < 1e-9 * ratio) {
                    return Err(self.error(
                        c.line,
                        format!("`{}` steps every {own} s, not a whole multiple of the base step {step} s", c.name),
                    ));
                }
            }
        }
        let mut participants: Vec<Entry> = self.components.iter().map(fmu_entry).collect();
        if let Some(inputs) = &self.inputs {
            participants.extend(self.input_tables(inputs)?);
        }
        let connections = self
            .links
            .iter()
            .map(|l| ConnectionSpec {
                from: l.from.clone(),
                to: l.to.clone(),
                line: l.line,
                transform: l.transform.clone(),
            })
            .collect();
        Ok(Experiment {
            output_file: None,
            file: self.file,
            start_time,
            stop_time,
            step,
            method: self.method.unwrap_or(Method::GaussSeidel),
            rollback: None,
            participants,
            connections,
            output_interval: 1,
            record: Vec::new(),
        })
    }

    /// One table participant per prefix of the sampled inputs' columns (`road` for `road.zr`).
    fn input_tables(&self, inputs: &SampledInputs) -> Result<Vec<Entry>, SystemFileError> {
        let table = InputTable::read(&inputs.file, |_| Some(PortType::Real))
            .map_err(|e| self.error(inputs.line, e.to_string()))?;
        let mut prefixes: Vec<String> = Vec::new();
        for signal in table.signals() {
            let Some((prefix, _)) = signal.name.split_once('.') else {
                return Err(self.error(
                    inputs.line,
                    format!(
                        "column `{}` of {} is not of the form instance.variable",
                        signal.name,
                        inputs.file.display()
                    ),
                ));
            };
            if !prefixes.iter().any(|p| p == prefix) {
                prefixes.push(prefix.to_owned());
            }
        }
        Ok(prefixes
            .into_iter()
            .map(|prefix| {
                let own = format!("{prefix}.");
                let part = table.renamed(|name| name.strip_prefix(&own).map(str::to_owned));
                Entry {
                    name: prefix,
                    kind: "table",
                    line: inputs.line,
                    step: None,
                    start: Vec::new(),
                    spec: Arc::new(TableSpec {
                        file: inputs.file.clone(),
                        table: part,
                    }),
                }
            })
            .collect())
    }
}

fn fmu_entry(c: &Component) -> Entry {
    Entry {
        name: c.name.clone(),
        kind: "fmu",
        line: c.line,
        step: c.step,
        start: c
            .starts
            .iter()
            .map(|p| {
                let name = Located {
                    value: p.name.clone(),
                    line: p.line,
                };
                (name, p.value.clone())
            })
            .collect(),
        spec: Arc::new(FmuSpec {
            path: c.source.clone(),
            isolate: false,
            call_timeout: None,
        }),
    }
}
