//! Experiment files: what to couple, how, for how long, and what to record, in TOML.
//!
//! ```toml
//! start_time = 0.0          # s (default 0)
//! stop_time = 50.0          # s
//! step = 1e-3               # base communication step, s
//! algorithm = "gauss-seidel" # or "jacobi"
//! rollback_halvings = 4     # optional: retry a discarded step in halves, up to 4 times nested
//! connections = ["road.zr -> plant.zr", "plant.zs_dot -> controller.zs_dot"]
//!
//! [participants.plant]      # instance name
//! kind = "fmu"              # fmu | road | table (see `kinds`)
//! path = "../target/fmu/QuarterCar.fmu"   # relative to this file
//! step = 1e-3               # optional, a whole multiple of `step` (multi-rate)
//! start = { tire_liftoff = true }         # start values by variable name
//!
//! [participants.road]
//! kind = "road"
//! profile = { kind = "steps", steps = [{ time = 1.0, height = 0.1 }] }
//!
//! [output]
//! file = "out.csv"          # relative to this file
//! interval = 1e-2           # s, a whole multiple of `step` (default: `step`)
//! variables = ["plant.zs"]  # default: every output
//! ```
//!
//! `[fmus.NAME]` (an FMU, no `kind`) and `[roads.NAME]` (a road, the table being its profile)
//! are two more spellings of participant tables. Participants come in the order fmus, roads,
//! participants, each by name. Start values are numbers, booleans or strings; a string sets a
//! String variable or names an enumeration item (`law = "skyhook"`).
//!
//! Reading checks the file alone (syntax, keys, types, values; each kind reads its own keys);
//! [`Experiment::assemble`] then builds the participants and checks the file against their
//! ports. Every error names the file, the line of the offending entry and the name involved.

mod error;
pub mod kinds;
mod reader;
mod registry;
mod spec;
mod start;

use std::path::{Path, PathBuf};

use crate::algorithm::{Method, Settings};
use crate::participant::Direction;
use crate::system::System;
use crate::transform::Transform;

pub use error::{ErrorKind, ExperimentError};
pub use registry::{ReadSpec, Registry};
pub use spec::{Entry, Environment, Located, ParticipantSpec, SpecError, SpecTable};
pub use start::{StartError, StartValue, set_start_value};

/// `from -> to`, by `instance.variable` names, with the transformation an SSP connection
/// declares (the identity in TOML).
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionSpec {
    pub from: String,
    pub to: String,
    pub line: usize,
    pub transform: Transform,
}

/// A read experiment, checked on its own but not yet against any participant.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub file: PathBuf,
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    pub method: Method,
    /// On a discarded step, retry it in halves at most this many times nested.
    pub rollback: Option<u32>,
    pub participants: Vec<Entry>,
    pub connections: Vec<ConnectionSpec>,
    /// Results file, resolved against the experiment file's folder; `None`: `<stem>.csv` there.
    pub output_file: Option<PathBuf>,
    /// Output interval in base steps.
    pub output_interval: u64,
    /// Outputs to record; empty means every output.
    pub record: Vec<Located<String>>,
}

/// The system an experiment describes, ready to run.
pub struct Assembled {
    pub system: System,
    pub settings: Settings,
}

impl Experiment {
    /// Reads and checks an experiment file on its own, with the engine's kinds.
    pub fn read(path: &Path) -> Result<Self, ExperimentError> {
        Self::read_with(path, &Registry::standard())
    }

    /// Reads with the kinds of `registry`.
    pub fn read_with(path: &Path, registry: &Registry) -> Result<Self, ExperimentError> {
        let text = std::fs::read_to_string(path).map_err(|e| ExperimentError {
            file: path.to_path_buf(),
            line: 0,
            kind: ErrorKind::Io,
            message: format!("cannot read the experiment file: {e}"),
        })?;
        Self::parse_with(&text, path, registry)
    }

    /// Checks `text` as if read from `path` (which locates relative files and names errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, ExperimentError> {
        Self::parse_with(text, path, &Registry::standard())
    }

    pub fn parse_with(
        text: &str,
        path: &Path,
        registry: &Registry,
    ) -> Result<Self, ExperimentError> {
        reader::Reader {
            file: path,
            text,
            registry,
        }
        .read()
    }

    fn error(&self, line: usize, kind: ErrorKind, message: String) -> ExperimentError {
        ExperimentError {
            file: self.file.clone(),
            line,
            kind,
            message,
        }
    }

    /// The results file: `output.file`, or `<stem>.csv` beside the experiment file.
    pub fn default_output_file(&self) -> PathBuf {
        self.output_file
            .clone()
            .unwrap_or_else(|| self.file.with_extension("csv"))
    }

    /// The participant named `name`.
    pub fn participant(&self, name: &str) -> Option<&Entry> {
        self.participants.iter().find(|p| p.name == name)
    }

    pub fn participant_mut(&mut self, name: &str) -> Option<&mut Entry> {
        self.participants.iter_mut().find(|p| p.name == name)
    }

    /// Builds the system: each participant from its spec (FMUs from `env`), then start values
    /// are set and connections, steps and recorded variables checked against the ports. The
    /// system's isolated FMUs share a host process of their own ([`crate::isolate`]).
    pub fn assemble(&self, env: &Environment) -> Result<Assembled, ExperimentError> {
        crate::isolate::new_run();
        let mut system = System::new();
        let mut multiples = Vec::new();
        for entry in &self.participants {
            let mut participant = entry
                .spec
                .build(&entry.name, &env.with_step(entry.step.unwrap_or(self.step)))
                .map_err(|message| self.error(entry.line, ErrorKind::Load, message))?;
            self.apply_start_values(entry, participant.as_mut())?;
            system
                .add(participant)
                .map_err(|e| self.error(entry.line, ErrorKind::InvalidValue, e.to_string()))?;
            multiples.push(entry.step.map_or(1, |s| (s / self.step).round() as u64));
        }
        for c in &self.connections {
            system
                .connect_names_with(&c.from, &c.to, c.transform.clone())
                .map_err(|e| self.error(c.line, ErrorKind::of(&e), e.to_string()))?;
        }
        self.check_record(&system)?;
        let settings = Settings {
            method: self.method,
            start: self.start_time,
            stop: self.stop_time,
            step: self.step,
            multiples,
            rollback: self.rollback,
        };
        Ok(Assembled { system, settings })
    }

    /// The names of the outputs to record (empty: all), for the results writer.
    pub fn recorded(&self) -> Vec<String> {
        self.record.iter().map(|r| r.value.clone()).collect()
    }

    fn check_record(&self, system: &System) -> Result<(), ExperimentError> {
        for variable in &self.record {
            let id = system
                .find(&variable.value)
                .map_err(|e| self.error(variable.line, ErrorKind::of(&e), e.to_string()))?;
            let is_output = system
                .port(id)
                .is_some_and(|p| p.direction == Direction::Output);
            if !is_output {
                let message = format!(
                    "`{}` is not an output, so it cannot be recorded",
                    variable.value
                );
                return Err(self.error(variable.line, ErrorKind::WrongCausality, message));
            }
        }
        Ok(())
    }

    fn apply_start_values(
        &self,
        entry: &Entry,
        participant: &mut dyn crate::participant::Participant,
    ) -> Result<(), ExperimentError> {
        for (variable, value) in &entry.start {
            let port = participant
                .ports()
                .iter()
                .position(|p| p.name == variable.value)
                .ok_or_else(|| {
                    let message = format!(
                        "instance `{}` has no variable `{}`",
                        entry.name, variable.value
                    );
                    self.error(variable.line, ErrorKind::UnknownVariable, message)
                })?;
            let name = format!("{}.{}", entry.name, variable.value);
            set_start_value(participant, port, &name, value).map_err(|e| {
                let kind = match e {
                    StartError::Output(_) | StartError::Calculated(_) => ErrorKind::WrongCausality,
                    StartError::Mismatch { .. } | StartError::UnknownItem { .. } => {
                        ErrorKind::TypeMismatch
                    }
                    StartError::Participant(_) => ErrorKind::Load,
                };
                self.error(variable.line, kind, e.to_string())
            })?;
        }
        Ok(())
    }
}
