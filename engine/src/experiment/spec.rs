//! What a kind of participant reads from its table, and what it builds from that.
//!
//! A participant table (`[participants.plant]`) has three keys every kind shares, handled by the
//! experiment reader: `kind`, `step` (its multi-rate step) and `start` (start values by variable
//! name). The rest belongs to the kind: its read function gets those keys as a [`SpecTable`],
//! deserializes them into its own spec type (serde, with the line of every mistake), and
//! returns a [`ParticipantSpec`] that builds the participant when the experiment is assembled.

use std::any::Any;
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::de::{DeserializeOwned, IntoDeserializer};

use super::error::ErrorKind;
use super::start::StartValue;
use crate::isolate::Isolation;
use crate::loader::FmuLoader;
use crate::participant::Participant;

/// A participant as the file describes it, ready to be built (any number of times: a sweep
/// builds one per run).
pub trait ParticipantSpec: fmt::Debug + Send + Sync + Any {
    /// Makes the participant named `name`.
    fn build(&self, name: &str, env: &Environment) -> Result<Box<dyn Participant>, String>;

    /// For the tools that need to know a kind's details (the SSP export reads FMU paths).
    fn as_any(&self) -> &dyn Any;
}

/// What building may use besides the spec: where FMUs come from, and the participant's
/// communication step (set by the experiment for each participant it builds).
#[derive(Clone, Copy)]
pub struct Environment<'a> {
    pub fmus: &'a dyn FmuLoader,
    /// The communication step of the participant being built, in s (None outside an
    /// experiment).
    pub step: Option<f64>,
    /// Which FMU participants run in a child process, and their call timeout.
    pub isolation: Isolation,
}

impl<'a> Environment<'a> {
    pub fn new(fmus: &'a dyn FmuLoader) -> Self {
        Self {
            fmus,
            step: None,
            isolation: Isolation::default(),
        }
    }

    /// The same environment isolating FMUs as `isolation` says.
    pub fn with_isolation(self, isolation: Isolation) -> Self {
        Self { isolation, ..self }
    }

    /// The same environment for a participant stepping every `step` s.
    pub fn with_step(self, step: f64) -> Self {
        Self {
            step: Some(step),
            ..self
        }
    }
}

/// A name in the file and the line it is on.
#[derive(Debug, Clone, PartialEq)]
pub struct Located<T> {
    pub value: T,
    pub line: usize,
}

/// One participant of an experiment.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The instance name used in connections (`plant` in `plant.zs`).
    pub name: String,
    /// The kind's name (`fmu`, `road`, ...).
    pub kind: &'static str,
    /// The line of the table's header.
    pub line: usize,
    /// Communication step in s, if not the base step (a whole multiple of it).
    pub step: Option<f64>,
    /// Start values by variable name, in the order written.
    pub start: Vec<(Located<String>, StartValue)>,
    pub spec: Arc<dyn ParticipantSpec>,
}

impl Entry {
    /// The spec as its concrete type, if it is one.
    pub fn spec_as<T: 'static>(&self) -> Option<&T> {
        self.spec.as_any().downcast_ref()
    }

    /// Sets (or replaces) the start value of `variable`.
    pub fn set_start(&mut self, variable: &str, value: StartValue) {
        self.start.retain(|(name, _)| name.value != variable);
        let name = Located {
            value: variable.to_owned(),
            line: self.line,
        };
        self.start.push((name, value));
    }
}

/// A kind's mistake in its table, with the byte span of the offending key or value when known.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpecError {
    pub kind: ErrorKind,
    pub message: String,
    pub span: Option<Range<usize>>,
}

impl SpecError {
    /// A value the kind cannot use (reported at the table's header).
    pub fn invalid(message: impl fmt::Display) -> Self {
        Self {
            kind: ErrorKind::InvalidValue,
            message: message.to_string(),
            span: None,
        }
    }

    /// Something the table names could not be loaded (a file).
    pub fn load(message: impl fmt::Display) -> Self {
        Self {
            kind: ErrorKind::Load,
            ..Self::invalid(message)
        }
    }

    pub fn at(mut self, span: Option<Range<usize>>) -> Self {
        self.span = span;
        self
    }

    /// A deserialization error, classified as the TOML reader's own errors are.
    pub(super) fn from_toml(error: &toml_edit::de::Error) -> Self {
        let message = error.message().trim().to_owned();
        let kind = if message.starts_with("unknown field") || message.starts_with("unknown variant")
        {
            ErrorKind::UnknownKey
        } else if message.starts_with("invalid type") || message.starts_with("missing field") {
            ErrorKind::WrongType
        } else {
            ErrorKind::InvalidValue
        };
        Self {
            kind,
            message,
            span: error.span(),
        }
    }
}

/// A participant's table, as its kind reads it.
#[derive(Debug, Clone)]
pub struct SpecTable {
    table: toml_edit::InlineTable,
    folder: PathBuf,
}

impl SpecTable {
    pub(super) fn new(table: toml_edit::InlineTable, folder: PathBuf) -> Self {
        Self { table, folder }
    }

    /// The kind's keys as `T` (use `#[serde(deny_unknown_fields)]`, so a misspelt key is an
    /// error that names its line).
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, SpecError> {
        let value = toml_edit::Value::InlineTable(self.table.clone());
        T::deserialize(value.into_deserializer()).map_err(|e| SpecError::from_toml(&e))
    }

    /// The folder of the experiment file, which relative paths are relative to.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// The string at `path` (`["profile", "kind"]`), if there is one.
    pub fn string(&self, path: &[&str]) -> Option<&str> {
        self.value(path)?.as_str()
    }

    /// The byte span of the value at `path`, for errors about it.
    pub fn span(&self, path: &[&str]) -> Option<Range<usize>> {
        self.value(path)?.span()
    }

    fn value(&self, path: &[&str]) -> Option<&toml_edit::Value> {
        let (last, parents) = path.split_last()?;
        let mut table = &self.table;
        for key in parents {
            table = table.get(key)?.as_inline_table()?;
        }
        table.get(last)
    }

    /// Makes the relative path at `path` absolute (relative to the experiment file), so the
    /// spec can be deserialized without knowing where the file is. (The value loses its span:
    /// check the file before, with [`SpecTable::span`].)
    pub fn resolve_path(&mut self, path: &[&str]) {
        let Some((last, parents)) = path.split_last() else {
            return;
        };
        let mut table = &mut self.table;
        for key in parents {
            match table.get_mut(key).and_then(|v| v.as_inline_table_mut()) {
                Some(inner) => table = inner,
                None => return,
            }
        }
        let Some(value) = table.get_mut(last) else {
            return;
        };
        let Some(text) = value.as_str() else {
            return;
        };
        let absolute = self.folder.join(text).display().to_string();
        *value = toml_edit::Value::from(absolute);
    }
}
