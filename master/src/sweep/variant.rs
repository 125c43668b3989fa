//! The experiment of one run: the study's experiment with the run's values applied.
//!
//! A variable of an FMU is a start value, set on the parsed experiment and read as the port's
//! type asks (a Real, an Integer, an enumeration item, a Boolean). Any other participant (a road)
//! is configured by the keys of its table, which only its kind knows how to read; so for such
//! a variable the file's text is edited (`roads.road.class = "D"`) and read again, and the kind
//! checks the value as it checks any file.

use std::path::{Path, PathBuf};

use thiserror::Error;
use toml_edit::{DocumentMut, Item, TableLike, value};

use engine::experiment::{Experiment, ExperimentError, StartValue};

use super::spec::{Axis, Value};

/// Why the values of a run cannot be applied.
#[derive(Debug, Error)]
pub enum VariantError {
    #[error("the experiment has no instance `{0}` (see its [fmus.NAME] and [roads.NAME] tables)")]
    UnknownInstance(String),
    #[error("cannot edit {file}: {message}")]
    Edit { file: String, message: String },
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
}

/// How an axis reaches the experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Target {
    /// A start value of an FMU.
    Start,
    /// A key of the participant's table in the file.
    Key,
}

/// The study's experiment, ready to take a run's values.
#[derive(Debug, Clone)]
pub struct Base {
    pub experiment: Experiment,
    text: String,
    path: PathBuf,
    targets: Vec<Target>,
}

/// One run's experiment and the seed of its random road, if it has one.
#[derive(Debug)]
pub struct Variant {
    pub experiment: Experiment,
    pub seed: Option<i64>,
}

impl Base {
    /// Reads the experiment's `text` (from `path`) and checks that every axis names one of its
    /// instances.
    pub fn new(text: &str, path: &Path, axes: &[Axis]) -> Result<Self, VariantError> {
        let experiment = Experiment::parse(text, path)?;
        let targets = axes
            .iter()
            .map(|axis| match experiment.participant(&axis.instance) {
                None => Err(VariantError::UnknownInstance(axis.instance.clone())),
                Some(entry) if entry.kind == "fmu" => Ok(Target::Start),
                Some(_) => Ok(Target::Key),
            })
            .collect::<Result<_, _>>()?;
        let base = Self {
            experiment,
            text: text.to_owned(),
            path: path.to_path_buf(),
            targets,
        };
        Ok(base)
    }

    /// The experiment with `values` (in the order of `axes`) applied.
    pub fn variant(&self, axes: &[Axis], values: &[Value]) -> Result<Variant, VariantError> {
        let keyed = self.targets.contains(&Target::Key);
        let (mut experiment, document) = if keyed {
            let document = self.edited(axes, values)?;
            let experiment = Experiment::parse(&document.to_string(), &self.path)?;
            (experiment, Some(document))
        } else {
            (self.experiment.clone(), None)
        };
        for ((axis, v), target) in axes.iter().zip(values).zip(&self.targets) {
            if *target == Target::Start
                && let Some(entry) = experiment.participant_mut(&axis.instance)
            {
                entry.set_start(&axis.variable, StartValue::Word(v.to_string()));
            }
        }
        let document = match document {
            Some(d) => d,
            None => self.document()?,
        };
        Ok(Variant {
            experiment,
            seed: road_seed(&document),
        })
    }

    fn document(&self) -> Result<DocumentMut, VariantError> {
        self.text
            .parse::<DocumentMut>()
            .map_err(|e| VariantError::Edit {
                file: self.path.display().to_string(),
                message: e.to_string(),
            })
    }

    /// The file's text with the keyed axes' values written into their tables.
    fn edited(&self, axes: &[Axis], values: &[Value]) -> Result<DocumentMut, VariantError> {
        let mut document = self.document()?;
        for ((axis, v), target) in axes.iter().zip(values).zip(&self.targets) {
            if *target != Target::Key {
                continue;
            }
            let table = participant_table(&mut document, &axis.instance).ok_or_else(|| {
                VariantError::Edit {
                    file: self.path.display().to_string(),
                    message: format!("no table [roads.{0}] or [participants.{0}]", axis.instance),
                }
            })?;
            let written = typed(table.get(&axis.variable), v);
            table.insert(&axis.variable, written);
        }
        Ok(document)
    }
}

/// The table of participant `name`: `[roads.NAME]` or `[participants.NAME]`.
fn participant_table<'a>(
    document: &'a mut DocumentMut,
    name: &str,
) -> Option<&'a mut dyn TableLike> {
    let spelling = ["roads", "participants"]
        .into_iter()
        .find(|s| document.get(s).and_then(|t| t.get(name)).is_some())?;
    document
        .get_mut(spelling)?
        .get_mut(name)?
        .as_table_like_mut()
}

/// `v` as a TOML value of the type the file gives the key (an integer stays an integer), else
/// a float for a number, a boolean for `true`/`false`, a string for any other word.
fn typed(existing: Option<&Item>, v: &Value) -> Item {
    match v {
        Value::Number(n) => {
            let integral = n.fract() == 0.0 && n.abs() < 9.0e15;
            if integral && existing.is_some_and(|e| e.as_integer().is_some()) {
                value(*n as i64)
            } else {
                value(*n)
            }
        }
        Value::Text(t) if t == "true" || t == "false" => value(t == "true"),
        Value::Text(t) => value(t.as_str()),
    }
}

/// The `seed` of the first participant table that has one (an ISO 8608 road's).
fn road_seed(document: &DocumentMut) -> Option<i64> {
    ["roads", "participants"].iter().find_map(|spelling| {
        document
            .get(spelling)?
            .as_table_like()?
            .iter()
            .find_map(|(_, table)| table.get("seed")?.as_integer())
    })
}
