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
//! [fmus.plant]              # instance name
//! path = "../target/fmu/QuarterCar.fmu"   # relative to this file
//! step = 1e-3               # optional, a whole multiple of `step` (multi-rate)
//! start = { nonlinear = true }            # start values by variable name
//!
//! [roads.road]
//! kind = "steps"            # steps | ramp | bump | pothole | csv | iso8608
//! steps = [{ time = 1.0, height = 0.1 }, { time = 25.0, height = -0.1 }]
//!
//! [output]
//! file = "out.csv"          # relative to this file
//! interval = 1e-2           # s, a whole multiple of `step` (default: `step`)
//! variables = ["plant.zs"]  # default: every output
//! ```
//!
//! Reading checks the file alone (syntax, keys, types, values); `assemble` then checks it against
//! the ports of the loaded participants. Every error names the file, the line of the offending
//! entry and the name involved, so a hand-written file is quick to fix.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use crate::algorithm::{Method, Settings};
use crate::participant::{Direction, Participant, PortType};
use crate::road::{Profile, RandomRoad, RandomRoadSpec, Road, RoadClass, Step, Table, TableAxis};
use crate::system::{System, SystemError};

/// What kind of mistake an error is, for callers (and tests) that care.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file cannot be read.
    Io,
    /// Not TOML.
    Syntax,
    /// A key the format does not know.
    UnknownKey,
    /// A value of the wrong TOML type, or a missing key.
    WrongType,
    /// A value out of its range (a negative step, an unknown road class ...).
    InvalidValue,
    UnknownInstance,
    UnknownVariable,
    /// An output as a destination, an input as a source, a start value on an output.
    WrongCausality,
    TypeMismatch,
    InputConnectedTwice,
    /// An FMU or a road could not be loaded.
    Load,
}

/// An error in an experiment file: `file:line: message`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{}:{line}: {message}", .file.display())]
pub struct ExperimentError {
    pub file: PathBuf,
    /// 1-based; 0 when the error concerns the whole file.
    pub line: usize,
    pub kind: ErrorKind,
    pub message: String,
}

/// A start value as written.
#[derive(Debug, Clone, PartialEq)]
pub enum StartValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// One named thing of the file and the line it is on.
#[derive(Debug, Clone, PartialEq)]
pub struct Located<T> {
    pub value: T,
    pub line: usize,
}

/// An FMU instance of the experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuSpec {
    pub name: String,
    /// Resolved against the experiment file's folder.
    pub path: PathBuf,
    /// Communication step in s, if not the base step.
    pub step: Option<f64>,
    /// Start values by variable name.
    pub start: Vec<(Located<String>, StartValue)>,
    pub line: usize,
}

/// A road source of the experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSpec {
    pub name: String,
    pub profile: Profile,
    pub line: usize,
}

/// `from -> to`, by `instance.variable` names.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionSpec {
    pub from: String,
    pub to: String,
    pub line: usize,
}

/// A read experiment, checked on its own but not yet against any participant.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    pub file: PathBuf,
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    pub method: Method,
    /// On a discarded step, retry it in halves at most this many times nested.
    pub rollback: Option<u32>,
    pub fmus: Vec<FmuSpec>,
    pub roads: Vec<RoadSpec>,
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

// ---- the file as written -------------------------------------------------------------------

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    start_time: Option<Spanned<f64>>,
    stop_time: Spanned<f64>,
    step: Spanned<f64>,
    algorithm: Option<Spanned<String>>,
    rollback_halvings: Option<u32>,
    #[serde(default)]
    connections: Vec<Spanned<String>>,
    #[serde(default)]
    fmus: BTreeMap<Spanned<String>, RawFmu>,
    #[serde(default)]
    roads: BTreeMap<Spanned<String>, Spanned<RawRoad>>,
    output: Option<RawOutput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFmu {
    path: Spanned<String>,
    step: Option<Spanned<f64>>,
    #[serde(default)]
    start: BTreeMap<Spanned<String>, toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    file: Option<String>,
    interval: Option<Spanned<f64>>,
    #[serde(default)]
    variables: Vec<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    time: f64,
    height: f64,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum RawRoad {
    Steps {
        steps: Vec<RawStep>,
    },
    Ramp {
        start: f64,
        duration: f64,
        height: f64,
    },
    Bump {
        start: f64,
        duration: f64,
        height: f64,
    },
    Pothole {
        start: f64,
        duration: f64,
        depth: f64,
    },
    Csv {
        file: String,
        by: String,
        speed: Option<f64>,
    },
    Iso8608 {
        class: String,
        speed: f64,
        seed: u64,
        waviness: Option<f64>,
        n_min: Option<f64>,
        n_max: Option<f64>,
        count: Option<usize>,
    },
}

// ---- reading ---------------------------------------------------------------------------------

/// Reads the text into an `Experiment`, turning byte spans into lines.
struct Reader<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Reader<'_> {
    fn line(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    fn error(&self, offset: usize, kind: ErrorKind, message: String) -> ExperimentError {
        ExperimentError {
            file: self.file.to_path_buf(),
            line: self.line(offset),
            kind,
            message,
        }
    }

    fn folder(&self) -> PathBuf {
        self.file
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    fn toml_error(&self, error: &toml::de::Error) -> ExperimentError {
        let mut message = error.message().trim().to_owned();
        if message.is_empty() {
            // toml has no words for some syntax errors (a control character in a comment):
            // say what is at the spot.
            let found = error
                .span()
                .and_then(|span| self.text.get(span.start..))
                .and_then(|rest| rest.chars().next());
            message = match found {
                Some(c) => format!("unexpected character {c:?}"),
                None => "unexpected end of the file".to_owned(),
            };
        }
        let kind = if message.starts_with("unknown field") || message.starts_with("unknown variant")
        {
            ErrorKind::UnknownKey
        } else if message.starts_with("invalid type") || message.starts_with("missing field") {
            ErrorKind::WrongType
        } else if error.span().is_some() && message.starts_with("invalid value") {
            ErrorKind::InvalidValue
        } else {
            ErrorKind::Syntax
        };
        let mut offset = error.span().map_or(0, |s| s.start);
        if kind == ErrorKind::UnknownKey
            && let Some(span) = error.span()
        {
            offset = self.key_in(&message, span).unwrap_or(offset);
        }
        if matches!(kind, ErrorKind::WrongType | ErrorKind::InvalidValue)
            && error.span().is_some()
            && let Some(key) = self.key_before(offset)
            && !message.contains(key)
        {
            message = format!("`{key}`: {message}");
        }
        self.error(offset, kind, message)
    }

    /// The key whose value starts at `offset` (`key = value`, also inside an inline table): a
    /// type error from toml names the value but not the key.
    fn key_before(&self, offset: usize) -> Option<&str> {
        let before = self.text.get(..offset)?;
        let line = before.rsplit('\n').next()?;
        let (key, _) = line.rsplit_once('=')?;
        let key = key.trim_end();
        let key = key.rsplit(['{', ',', ' ', '\t']).next()?;
        (!key.is_empty()).then_some(key)
    }

    /// Where the key named in "unknown field `key`" is set inside `span`: toml reports an
    /// unknown key of a tagged table (a road) at the table's header, and the key's own line is
    /// the one to fix.
    fn key_in(&self, message: &str, span: std::ops::Range<usize>) -> Option<usize> {
        let key = message.split('`').nth(1)?;
        let inside = self.text.get(span.clone())?;
        let mut at = 0;
        for line in inside.split_inclusive('\n') {
            let trimmed = line.trim_start();
            let rest = trimmed.strip_prefix(key).unwrap_or("");
            let rest = rest.trim_start();
            if trimmed.starts_with(key) && (rest.starts_with('=') || rest.starts_with('.')) {
                return Some(span.start + at + (line.len() - trimmed.len()));
            }
            at += line.len();
        }
        None
    }

    fn read(&self) -> Result<Experiment, ExperimentError> {
        let raw: RawFile = toml::from_str(self.text).map_err(|e| self.toml_error(&e))?;
        let positive = |value: &Spanned<f64>, what: &str| {
            let v = *value.get_ref();
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                let message = format!("{what} must be positive, not {v} s");
                Err(self.error(value.span().start, ErrorKind::InvalidValue, message))
            }
        };
        let step = positive(&raw.step, "step")?;
        let start_time = raw.start_time.as_ref().map_or(0.0, |s| *s.get_ref());
        let stop_time = *raw.stop_time.get_ref();
        if !(stop_time.is_finite() && stop_time >= start_time) {
            let message = format!("stop_time {stop_time} s is before start_time {start_time} s");
            return Err(self.error(raw.stop_time.span().start, ErrorKind::InvalidValue, message));
        }
        let method = match raw.algorithm.as_ref() {
            None => Method::GaussSeidel,
            Some(a) => self.method(a)?,
        };
        let fmus = raw
            .fmus
            .iter()
            .map(|(name, fmu)| self.fmu(name, fmu, step))
            .collect::<Result<Vec<_>, _>>()?;
        let roads = raw
            .roads
            .iter()
            .map(|(name, road)| self.road(name, road))
            .collect::<Result<Vec<_>, _>>()?;
        let connections = raw
            .connections
            .iter()
            .map(|c| self.connection(c))
            .collect::<Result<Vec<_>, _>>()?;
        let (output_file, output_interval, record) = match raw.output {
            None => (None, 1, Vec::new()),
            Some(output) => {
                let interval = match &output.interval {
                    None => 1,
                    Some(i) => self.multiple(i, positive(i, "output interval")?, step)?,
                };
                let record = output
                    .variables
                    .iter()
                    .map(|v| Located {
                        value: v.get_ref().trim().to_owned(),
                        line: self.line(v.span().start),
                    })
                    .collect();
                (output.file.map(|f| self.folder().join(f)), interval, record)
            }
        };
        Ok(Experiment {
            file: self.file.to_path_buf(),
            start_time,
            stop_time,
            step,
            method,
            rollback: raw.rollback_halvings,
            fmus,
            roads,
            connections,
            output_file,
            output_interval,
            record,
        })
    }

    fn method(&self, name: &Spanned<String>) -> Result<Method, ExperimentError> {
        match name.get_ref().as_str() {
            "gauss-seidel" => Ok(Method::GaussSeidel),
            "jacobi" => Ok(Method::Jacobi),
            other => Err(self.error(
                name.span().start,
                ErrorKind::InvalidValue,
                format!("unknown algorithm `{other}`, expected \"gauss-seidel\" or \"jacobi\""),
            )),
        }
    }

    /// `value` as a whole number of base steps.
    fn multiple(&self, at: &Spanned<f64>, value: f64, step: f64) -> Result<u64, ExperimentError> {
        let ratio = (value / step).round();
        if ratio >= 1.0 && (ratio * step - value).abs() <= 1e-9 * value {
            Ok(ratio as u64)
        } else {
            let message = format!("{value} s is not a whole multiple of the step {step} s");
            Err(self.error(at.span().start, ErrorKind::InvalidValue, message))
        }
    }

    fn fmu(
        &self,
        name: &Spanned<String>,
        raw: &RawFmu,
        step: f64,
    ) -> Result<FmuSpec, ExperimentError> {
        let fmu_step = match &raw.step {
            None => None,
            Some(s) => {
                self.multiple(s, *s.get_ref(), step)?;
                Some(*s.get_ref())
            }
        };
        let start = raw
            .start
            .iter()
            .map(|(variable, value)| {
                let located = Located {
                    value: variable.get_ref().clone(),
                    line: self.line(variable.span().start),
                };
                let value = match value {
                    toml::Value::Float(v) => StartValue::Real(*v),
                    toml::Value::Integer(v) => StartValue::Integer(*v),
                    toml::Value::Boolean(v) => StartValue::Boolean(*v),
                    other => {
                        let message = format!(
                            "start value of `{}` must be a number or a boolean, not {}",
                            variable.get_ref(),
                            other.type_str()
                        );
                        return Err(self.error(
                            variable.span().start,
                            ErrorKind::WrongType,
                            message,
                        ));
                    }
                };
                Ok((located, value))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(FmuSpec {
            name: name.get_ref().clone(),
            path: self.folder().join(raw.path.get_ref()),
            step: fmu_step,
            start,
            line: self.line(name.span().start),
        })
    }

    fn road(
        &self,
        name: &Spanned<String>,
        raw: &Spanned<RawRoad>,
    ) -> Result<RoadSpec, ExperimentError> {
        let at = name.span().start;
        let invalid = |message: String| self.error(at, ErrorKind::InvalidValue, message);
        let profile = match raw.get_ref() {
            RawRoad::Steps { steps } => Profile::Steps(
                steps
                    .iter()
                    .map(|s| Step {
                        time: s.time,
                        height: s.height,
                    })
                    .collect(),
            ),
            &RawRoad::Ramp {
                start,
                duration,
                height,
            } => Profile::Ramp {
                start,
                duration,
                height,
            },
            &RawRoad::Bump {
                start,
                duration,
                height,
            } => Profile::Bump {
                start,
                duration,
                height,
            },
            &RawRoad::Pothole {
                start,
                duration,
                depth,
            } => Profile::Pothole {
                start,
                duration,
                depth,
            },
            RawRoad::Csv { file, by, speed } => {
                let axis = match (by.as_str(), speed) {
                    ("time", None) => TableAxis::Time,
                    ("distance", Some(speed)) => TableAxis::Distance { speed: *speed },
                    ("distance", None) => {
                        return Err(invalid("a CSV road by distance needs a speed (m/s)".into()));
                    }
                    ("time", Some(_)) => {
                        return Err(invalid("a CSV road by time takes no speed".into()));
                    }
                    (other, _) => {
                        return Err(invalid(format!(
                            "by = \"{other}\": expected \"time\" or \"distance\""
                        )));
                    }
                };
                let table = Table::read(&self.folder().join(file), axis)
                    .map_err(|e| self.error(at, ErrorKind::Load, e.to_string()))?;
                Profile::Table(table)
            }
            RawRoad::Iso8608 {
                class,
                speed,
                seed,
                waviness,
                n_min,
                n_max,
                count,
            } => {
                let class = RoadClass::from_letter(class)
                    .ok_or_else(|| invalid(format!("road class `{class}` is not one of A to H")))?;
                let mut spec = RandomRoadSpec::class(class, *speed, *seed);
                spec.waviness = waviness.unwrap_or(spec.waviness);
                spec.band = (n_min.unwrap_or(spec.band.0), n_max.unwrap_or(spec.band.1));
                spec.count = count.unwrap_or(spec.count);
                let road = RandomRoad::new(spec).map_err(|e| invalid(e.to_string()))?;
                Profile::Random(road)
            }
        };
        profile
            .validate()
            .map_err(|e| invalid(format!("road `{}`: {e}", name.get_ref())))?;
        Ok(RoadSpec {
            name: name.get_ref().clone(),
            profile,
            line: self.line(at),
        })
    }

    fn connection(&self, text: &Spanned<String>) -> Result<ConnectionSpec, ExperimentError> {
        let line = self.line(text.span().start);
        let parts: Vec<&str> = text.get_ref().split("->").map(str::trim).collect();
        match parts.as_slice() {
            [from, to] if !from.is_empty() && !to.is_empty() => Ok(ConnectionSpec {
                from: (*from).to_owned(),
                to: (*to).to_owned(),
                line,
            }),
            _ => Err(self.error(
                text.span().start,
                ErrorKind::InvalidValue,
                format!(
                    "connection `{}` is not of the form \"instance.output -> instance.input\"",
                    text.get_ref()
                ),
            )),
        }
    }
}

impl Experiment {
    /// Reads and checks an experiment file on its own.
    pub fn read(path: &Path) -> Result<Self, ExperimentError> {
        let text = std::fs::read_to_string(path).map_err(|e| ExperimentError {
            file: path.to_path_buf(),
            line: 0,
            kind: ErrorKind::Io,
            message: format!("cannot read the experiment file: {e}"),
        })?;
        Self::parse(&text, path)
    }

    /// Checks `text` as if read from `path` (which locates relative files and names errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, ExperimentError> {
        Reader { file: path, text }.read()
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

    /// Builds the system: `load` turns each FMU entry into a participant named after it (the
    /// importer in `qcar run`, mocks in tests); roads are built here. Then start values are set
    /// and connections, steps and recorded variables checked against the participants' ports.
    pub fn assemble(
        &self,
        mut load: impl FnMut(&FmuSpec) -> Result<Box<dyn Participant>, String>,
    ) -> Result<Assembled, ExperimentError> {
        let mut system = System::new();
        let mut multiples = Vec::new();
        for fmu in &self.fmus {
            let mut participant = load(fmu).map_err(|message| {
                let message = format!(
                    "cannot load FMU `{}` from {}: {message}",
                    fmu.name,
                    fmu.path.display()
                );
                self.error(fmu.line, ErrorKind::Load, message)
            })?;
            self.apply_start_values(fmu, participant.as_mut())?;
            system
                .add(participant)
                .map_err(|e| self.error(fmu.line, ErrorKind::InvalidValue, e.to_string()))?;
            multiples.push(fmu.step.map_or(1, |s| (s / self.step).round() as u64));
        }
        for road in &self.roads {
            let participant = Road::new(&road.name, road.profile.clone())
                .map_err(|e| self.error(road.line, ErrorKind::InvalidValue, e.to_string()))?;
            system
                .add(Box::new(participant))
                .map_err(|e| self.error(road.line, ErrorKind::InvalidValue, e.to_string()))?;
            multiples.push(1);
        }
        for c in &self.connections {
            system
                .connect_names(&c.from, &c.to)
                .map_err(|e| self.error(c.line, system_error_kind(&e), e.to_string()))?;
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
                .map_err(|e| self.error(variable.line, system_error_kind(&e), e.to_string()))?;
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
        fmu: &FmuSpec,
        participant: &mut dyn Participant,
    ) -> Result<(), ExperimentError> {
        for (variable, value) in &fmu.start {
            let name = format!("{}.{}", fmu.name, variable.value);
            let port = participant
                .ports()
                .iter()
                .find(|p| p.name == variable.value)
                .cloned()
                .ok_or_else(|| {
                    let message = format!(
                        "instance `{}` has no variable `{}`",
                        fmu.name, variable.value
                    );
                    self.error(variable.line, ErrorKind::UnknownVariable, message)
                })?;
            if port.direction == Direction::Output {
                let message = format!("`{name}` is an output: it takes no start value");
                return Err(self.error(variable.line, ErrorKind::WrongCausality, message));
            }
            let mismatch = |written: &str| {
                let message = format!(
                    "`{name}` is {:?}, but its start value is {written}",
                    port.kind
                );
                self.error(variable.line, ErrorKind::TypeMismatch, message)
            };
            let refs = [port.reference];
            let result = match (port.kind, value) {
                (PortType::Real, StartValue::Real(v)) => participant.set_real(&refs, &[*v]),
                (PortType::Real, StartValue::Integer(v)) => {
                    participant.set_real(&refs, &[*v as f64])
                }
                (PortType::Integer, StartValue::Integer(v)) => {
                    let v = i32::try_from(*v).map_err(|_| mismatch("out of the 32-bit range"))?;
                    participant.set_integer(&refs, &[v])
                }
                (PortType::Boolean, StartValue::Boolean(v)) => {
                    participant.set_boolean(&refs, &[*v])
                }
                (_, StartValue::Real(_)) => return Err(mismatch("a float")),
                (_, StartValue::Integer(_)) => return Err(mismatch("an integer")),
                (_, StartValue::Boolean(_)) => return Err(mismatch("a boolean")),
            };
            result.map_err(|e| self.error(variable.line, ErrorKind::Load, e.to_string()))?;
        }
        Ok(())
    }
}

fn system_error_kind(error: &SystemError) -> ErrorKind {
    match error {
        SystemError::DuplicateName(_) | SystemError::BadName(_) => ErrorKind::InvalidValue,
        SystemError::UnknownInstance(_) => ErrorKind::UnknownInstance,
        SystemError::UnknownVariable { .. } => ErrorKind::UnknownVariable,
        SystemError::NotAnOutput(_) | SystemError::NotAnInput(_) => ErrorKind::WrongCausality,
        SystemError::TypeMismatch { .. } => ErrorKind::TypeMismatch,
        SystemError::InputConnectedTwice(_) => ErrorKind::InputConnectedTwice,
    }
}
