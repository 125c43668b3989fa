//! The system as SSP sees it: components with connectors and parameters, system inputs for the
//! roads, connections between connectors.

use std::path::PathBuf;

use crate::algorithm::Method;
use std::path::Path;

use crate::experiment::kinds::fmu::FmuSpec;
use crate::experiment::kinds::road::RoadSpec;
use crate::experiment::{Entry, Environment, Experiment, StartValue};
use crate::importer::Fmu;
use crate::participant::{Direction, Participant, PortType};
use crate::road::Road;
use crate::system::{PortId, System};

use super::SspError;
use super::described::Described;

/// What a connector is to its component (SSP's `kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConnectorKind {
    Input,
    Output,
    Parameter,
}

impl ConnectorKind {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Input => "input",
            Self::Output => "output",
            Self::Parameter => "parameter",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    pub ty: PortType,
}

/// A start value in the type of its variable.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The variable's name in its FMU (the SSV is bound to the component).
    pub name: String,
    pub value: ParameterValue,
}

/// An FMU instance of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    /// The `.fmu` to copy into the archive.
    pub fmu: PathBuf,
    /// Its place in the archive, `resources/QuarterCar.fmu`.
    pub source: String,
    /// Every output, every connected input, every parameter with a start value. Unconnected
    /// inputs are left out, so no tool drives them from a connector (their start values, if any,
    /// are in the parameter set).
    pub connectors: Vec<Connector>,
    pub parameters: Vec<Parameter>,
}

/// A road output that feeds the FMUs, exported as an input of the system.
#[derive(Debug, Clone)]
pub struct SystemInput {
    /// The system connector, `road.zr`.
    pub name: String,
    /// The road that computes it, as qcar runs it.
    pub road: Road,
    /// The output's reference in `road`.
    pub reference: u32,
}

/// A connection between connectors; `None` as element means the system itself.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SspConnection {
    pub start_element: Option<String>,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

/// Everything the archive describes.
#[derive(Debug, Clone)]
pub struct SspSystem {
    /// The experiment file's stem: the system's, the SSD's and the parameter sets' name.
    pub name: String,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub method: Method,
    pub components: Vec<Component>,
    pub inputs: Vec<SystemInput>,
    pub connections: Vec<SspConnection>,
}

impl SspSystem {
    /// Checks the experiment against the FMUs' model descriptions (no binary is loaded) and
    /// describes it for SSP.
    pub fn from_experiment(experiment: &Experiment) -> Result<Self, SspError> {
        refuse_multi_rate(experiment)?;
        let fmus = experiment
            .participants
            .iter()
            .map(
                |entry| match (entry.spec_as::<FmuSpec>(), entry.spec_as::<RoadSpec>()) {
                    (Some(fmu), _) => Ok(Some((entry, fmu))),
                    (None, Some(_)) => Ok(None),
                    (None, None) => Err(SspError::Unsupported {
                        what: format!("participant `{}` of kind `{}`", entry.name, entry.kind),
                        why: "only FMUs and roads can be exported to SSP".to_owned(),
                    }),
                },
            )
            .collect::<Result<Vec<_>, _>>()?;
        let assembled = experiment.assemble(&Environment::new(&describe))?;
        let system = &assembled.system;
        let components = fmus
            .into_iter()
            .flatten()
            .map(|(entry, fmu)| component(system, entry, fmu))
            .collect::<Result<Vec<_>, _>>()?;
        let roads: Vec<(&str, &RoadSpec)> = experiment
            .participants
            .iter()
            .filter_map(|e| Some((e.name.as_str(), e.spec_as::<RoadSpec>()?)))
            .collect();
        let (inputs, connections) = wiring(system, &roads)?;
        let name = experiment
            .file
            .file_stem()
            .map_or_else(|| "system".to_owned(), |s| s.to_string_lossy().into_owned());
        Ok(Self {
            name,
            start: experiment.start_time,
            stop: experiment.stop_time,
            step: experiment.step,
            method: experiment.method,
            components,
            inputs,
            connections,
        })
    }
}

fn refuse_multi_rate(experiment: &Experiment) -> Result<(), SspError> {
    let tolerance = 1e-9 * experiment.step;
    match experiment.participants.iter().find(|f| {
        f.step
            .is_some_and(|s| (s - experiment.step).abs() > tolerance)
    }) {
        None => Ok(()),
        Some(fmu) => Err(SspError::Unsupported {
            what: format!("the multi-rate experiment {}", experiment.file.display()),
            why: format!(
                "`{}` steps at {} s and the system at {} s; SSP 1.0 has no per-component step",
                fmu.name,
                fmu.step.unwrap_or_default(),
                experiment.step
            ),
        }),
    }
}

/// The loader of `Experiment::assemble`: the FMU's ports from its model description.
fn describe(name: &str, path: &Path) -> Result<Box<dyn Participant>, String> {
    if !path.is_file() {
        return Err(
            "an SSP archive holds .fmu files: export needs the packed FMU, not a folder \
                    or a missing file"
                .to_owned(),
        );
    }
    let fmu = Fmu::open(path).map_err(|e| e.to_string())?;
    fmu.check().map_err(|e| e.to_string())?;
    fmu.co_simulation().map_err(|e| e.to_string())?;
    Ok(Box::new(Described::new(name, &fmu)))
}

fn component(system: &System, entry: &Entry, spec: &FmuSpec) -> Result<Component, SspError> {
    let missing = || SspError::Unsupported {
        what: format!("`{}`", entry.name),
        why: "the instance is missing from the assembled system".to_owned(),
    };
    let index = system.index_of(&entry.name).ok_or_else(missing)?;
    let participant = &system.participants()[index];
    let connected = |port: usize| {
        let id = PortId {
            participant: index,
            port,
        };
        system.connections().iter().any(|c| c.to == id)
    };
    let started = |name: &str| entry.start.iter().any(|(v, _)| v.value == name);
    let connectors = participant
        .ports()
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let kind = match p.direction {
                Direction::Output => ConnectorKind::Output,
                Direction::Input if connected(i) => ConnectorKind::Input,
                Direction::Parameter if started(&p.name) => ConnectorKind::Parameter,
                _ => return None,
            };
            Some(Connector {
                name: p.name.clone(),
                kind,
                ty: p.kind,
            })
        })
        .collect();
    let parameters = entry
        .start
        .iter()
        .filter_map(|(variable, value)| {
            let port = participant
                .ports()
                .iter()
                .position(|p| p.name == variable.value)?;
            Some(Parameter {
                name: variable.value.clone(),
                value: typed(participant.as_ref(), port, value)?,
            })
        })
        .collect();
    let file_name = spec.path.file_name().map_or_else(
        || format!("{}.fmu", entry.name),
        |f| f.to_string_lossy().into_owned(),
    );
    Ok(Component {
        name: entry.name.clone(),
        fmu: spec.path.clone(),
        source: format!("resources/{file_name}"),
        connectors,
        parameters,
    })
}

/// A start value in its variable's type (assembly has already checked that it fits); an
/// enumeration item's name becomes its number.
fn typed(participant: &dyn Participant, port: usize, value: &StartValue) -> Option<ParameterValue> {
    let kind = participant.ports().get(port)?.kind;
    match (kind, value) {
        (PortType::Real, StartValue::Real(v)) => Some(ParameterValue::Real(*v)),
        (PortType::Real, StartValue::Integer(v)) => Some(ParameterValue::Real(*v as f64)),
        (PortType::Real, StartValue::Word(w)) => w.trim().parse().ok().map(ParameterValue::Real),
        (PortType::Integer, StartValue::Integer(v)) => {
            i32::try_from(*v).ok().map(ParameterValue::Integer)
        }
        (PortType::Integer, StartValue::Text(name) | StartValue::Word(name)) => {
            let items = participant.enumeration(port);
            let item = items.and_then(|items| items.iter().find(|i| i.name == name.trim()));
            item.map(|i| i.value)
                .or_else(|| name.trim().parse().ok())
                .map(ParameterValue::Integer)
        }
        (PortType::Boolean, StartValue::Boolean(v)) => Some(ParameterValue::Boolean(*v)),
        (PortType::String, StartValue::Text(v) | StartValue::Word(v)) => {
            Some(ParameterValue::String(v.clone()))
        }
        _ => None,
    }
}

/// The connections, with every road output that feeds an FMU turned into a system input.
fn wiring(
    system: &System,
    roads: &[(&str, &RoadSpec)],
) -> Result<(Vec<SystemInput>, Vec<SspConnection>), SspError> {
    let mut inputs: Vec<SystemInput> = Vec::new();
    let mut connections = Vec::new();
    for c in system.connections() {
        let from = &system.participants()[c.from.participant];
        let to = &system.participants()[c.to.participant];
        let (Some(from_port), Some(to_port)) = (system.port(c.from), system.port(c.to)) else {
            continue;
        };
        let road = roads.iter().find(|(name, _)| *name == from.name());
        let start_element = match road {
            None => Some(from.name().to_owned()),
            Some((road_name, spec)) => {
                let name = system.qualified_name(c.from);
                if !inputs.iter().any(|i| i.name == name) {
                    let road = Road::new(road_name, spec.profile.clone()).map_err(|e| {
                        SspError::Unsupported {
                            what: format!("road `{road_name}`"),
                            why: e.to_string(),
                        }
                    })?;
                    inputs.push(SystemInput {
                        name: name.clone(),
                        road,
                        reference: from_port.reference,
                    });
                }
                None
            }
        };
        let start_connector = match start_element {
            None => system.qualified_name(c.from),
            Some(_) => from_port.name.clone(),
        };
        connections.push(SspConnection {
            start_element,
            start_connector,
            end_element: to.name().to_owned(),
            end_connector: to_port.name.clone(),
        });
    }
    Ok((inputs, connections))
}
