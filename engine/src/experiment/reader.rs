//! Reading an experiment file: the top-level keys with `toml`, the participant tables with
//! `toml_edit` (which keeps the span of every key and value), each handed to its kind's read
//! function. Byte spans become lines here, so every error names the line to fix.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;
use toml::Spanned;

use super::error::{ErrorKind, ExperimentError};
use super::registry::Registry;
use super::spec::{Entry, Located, SpecError, SpecTable};
use super::start::StartValue;
use super::{ConnectionSpec, Experiment};
use crate::algorithm::Method;

/// The top level as written; the participant tables are read by [`Reader::entries`].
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
    // Read by `Reader::entries`, with their spans; named here so they are known keys.
    #[serde(rename = "participants")]
    _participants: Option<serde::de::IgnoredAny>,
    #[serde(rename = "fmus")]
    _fmus: Option<serde::de::IgnoredAny>,
    #[serde(rename = "roads")]
    _roads: Option<serde::de::IgnoredAny>,
    output: Option<RawOutput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    file: Option<String>,
    interval: Option<Spanned<f64>>,
    #[serde(default)]
    variables: Vec<Spanned<String>>,
}

/// The three spellings of participant tables: `[participants.NAME]` names its kind,
/// `[fmus.NAME]` is an FMU, `[roads.NAME]` a road whose table is its profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Spelling {
    Participants,
    Fmus,
    Roads,
}

impl Spelling {
    const ALL: [Spelling; 3] = [Spelling::Fmus, Spelling::Roads, Spelling::Participants];

    fn key(self) -> &'static str {
        match self {
            Self::Participants => "participants",
            Self::Fmus => "fmus",
            Self::Roads => "roads",
        }
    }
}

/// Reads the text into an [`Experiment`], turning byte spans into lines.
pub(super) struct Reader<'a> {
    pub file: &'a Path,
    pub text: &'a str,
    pub registry: &'a Registry,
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
        let offset = error.span().map_or(0, |s| s.start);
        self.located(offset, kind, message, error.span())
    }

    /// An error at `offset`, refined as the message allows: an unknown key is moved to its own
    /// line within `within`, a wrong type names its key.
    fn located(
        &self,
        mut offset: usize,
        kind: ErrorKind,
        mut message: String,
        within: Option<Range<usize>>,
    ) -> ExperimentError {
        if kind == ErrorKind::UnknownKey
            && let Some(span) = within
        {
            offset = self.key_in(&message, span).unwrap_or(offset);
        }
        if matches!(kind, ErrorKind::WrongType | ErrorKind::InvalidValue)
            && let Some(key) = self.key_before(offset)
            && !message.contains(key)
        {
            message = format!("`{key}`: {message}");
        }
        self.error(offset, kind, message)
    }

    /// The key whose value starts at `offset` (`key = value`, also inside an inline table): a
    /// type error names the value but not the key.
    fn key_before(&self, offset: usize) -> Option<&str> {
        let before = self.text.get(..offset)?;
        let line = before.rsplit('\n').next()?;
        let (key, _) = line.rsplit_once('=')?;
        let key = key.trim_end();
        let key = key.rsplit(['{', ',', ' ', '\t']).next()?;
        (!key.is_empty()).then_some(key)
    }

    /// Where the key named in "unknown field `key`" is set inside `span`: an unknown key of a
    /// tagged table (a road profile) is reported at the table, and the key's own line is the
    /// one to fix.
    fn key_in(&self, message: &str, span: Range<usize>) -> Option<usize> {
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

    pub fn read(&self) -> Result<Experiment, ExperimentError> {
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
        let participants = self.entries(step)?;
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
                    Some(i) => {
                        self.multiple(i.span().start, positive(i, "output interval")?, step)?
                    }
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
            participants,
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
    fn multiple(&self, at: usize, value: f64, step: f64) -> Result<u64, ExperimentError> {
        let ratio = (value / step).round();
        if ratio >= 1.0 && (ratio * step - value).abs() <= 1e-9 * value {
            Ok(ratio as u64)
        } else {
            let message = format!("{value} s is not a whole multiple of the step {step} s");
            Err(self.error(at, ErrorKind::InvalidValue, message))
        }
    }

    fn connection(&self, text: &Spanned<String>) -> Result<ConnectionSpec, ExperimentError> {
        let line = self.line(text.span().start);
        let parts: Vec<&str> = text.get_ref().split("->").map(str::trim).collect();
        match parts.as_slice() {
            [from, to] if !from.is_empty() && !to.is_empty() => Ok(ConnectionSpec {
                from: (*from).to_owned(),
                to: (*to).to_owned(),
                line,
                transform: crate::transform::Transform::Identity,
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

    /// Every participant of the three spellings: `fmus`, then `roads`, then `participants`,
    /// each by name.
    fn entries(&self, step: f64) -> Result<Vec<Entry>, ExperimentError> {
        let document = toml_edit::ImDocument::parse(self.text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            self.error(offset, ErrorKind::Syntax, e.message().trim().to_owned())
        })?;
        let mut entries = Vec::new();
        for spelling in Spelling::ALL {
            let Some(item) = document.get(spelling.key()) else {
                continue;
            };
            let Some(tables) = item.as_table_like() else {
                let offset = item.span().map_or(0, |s| s.start);
                let message = format!("`{}` must be a table of instances", spelling.key());
                return Err(self.error(offset, ErrorKind::WrongType, message));
            };
            let mut named: Vec<(&str, &toml_edit::Key, &toml_edit::Item)> = tables
                .iter()
                .filter_map(|(name, item)| {
                    let (key, _) = tables.get_key_value(name)?;
                    Some((name, key, item))
                })
                .collect();
            named.sort_by_key(|(name, _, _)| *name);
            for (name, key, item) in named {
                entries.push(self.entry(spelling, name, key, item, step)?);
            }
        }
        Ok(entries)
    }

    fn entry(
        &self,
        spelling: Spelling,
        name: &str,
        key: &toml_edit::Key,
        item: &toml_edit::Item,
        step: f64,
    ) -> Result<Entry, ExperimentError> {
        let header = key.span().map_or(0, |s| s.start);
        let line = self.line(header);
        let span = item.span().or_else(|| key.span());
        let mut table = match item {
            toml_edit::Item::Table(table) => table.clone().into_inline_table(),
            toml_edit::Item::Value(toml_edit::Value::InlineTable(table)) => table.clone(),
            _ => {
                let message = format!("`{}.{name}` must be a table", spelling.key());
                return Err(self.error(header, ErrorKind::WrongType, message));
            }
        };
        let kind = match spelling {
            Spelling::Fmus => "fmu",
            Spelling::Roads => {
                let mut wrapper = toml_edit::InlineTable::new();
                wrapper.insert("profile", toml_edit::Value::InlineTable(table));
                table = wrapper;
                "road"
            }
            Spelling::Participants => self.kind(&mut table, header)?,
        };
        let (_, read) = self.registry.get(kind).ok_or_else(|| {
            let message = format!(
                "unknown kind `{kind}` of participant `{name}`, expected one of {}",
                self.registry.names().join(", ")
            );
            self.error(header, ErrorKind::InvalidValue, message)
        })?;
        let (entry_step, start) = match spelling {
            Spelling::Roads => (None, Vec::new()),
            _ => (self.step(&mut table, step)?, self.start(&mut table)?),
        };
        let mut spec_table = SpecTable::new(table, self.folder());
        let spec = read(&mut spec_table).map_err(|e| self.spec_error(e, header, span.clone()))?;
        let kind = self.registry.get(kind).map_or("", |(name, _)| name);
        Ok(Entry {
            name: name.to_owned(),
            kind,
            line,
            step: entry_step,
            start,
            spec: Arc::clone(&spec),
        })
    }

    /// Takes `kind` out of a `[participants.NAME]` table.
    fn kind(
        &self,
        table: &mut toml_edit::InlineTable,
        header: usize,
    ) -> Result<&'static str, ExperimentError> {
        let value = table.remove("kind").ok_or_else(|| {
            let message = "missing field `kind` (the participant's kind: fmu, road, ...)";
            self.error(header, ErrorKind::WrongType, message.to_owned())
        })?;
        let at = value.span().map_or(header, |s| s.start);
        let kind = value.as_str().ok_or_else(|| {
            self.error(
                at,
                ErrorKind::WrongType,
                "`kind` must be a string".to_owned(),
            )
        })?;
        self.registry
            .get(kind)
            .map(|(name, _)| name)
            .ok_or_else(|| {
                let message = format!(
                    "unknown kind `{kind}`, expected one of {}",
                    self.registry.names().join(", ")
                );
                self.error(at, ErrorKind::InvalidValue, message)
            })
    }

    /// Takes the multi-rate `step` out of a participant table.
    fn step(
        &self,
        table: &mut toml_edit::InlineTable,
        base: f64,
    ) -> Result<Option<f64>, ExperimentError> {
        let Some(value) = table.remove("step") else {
            return Ok(None);
        };
        let at = value.span().map_or(0, |s| s.start);
        let seconds = match &value {
            toml_edit::Value::Float(f) => *f.value(),
            toml_edit::Value::Integer(i) => *i.value() as f64,
            other => {
                let message = format!(
                    "`step`: invalid type: {}, expected a number of seconds",
                    other.type_name()
                );
                return Err(self.error(at, ErrorKind::WrongType, message));
            }
        };
        self.multiple(at, seconds, base)?;
        Ok(Some(seconds))
    }

    /// Takes the `start` values out of a participant table.
    fn start(
        &self,
        table: &mut toml_edit::InlineTable,
    ) -> Result<Vec<(Located<String>, StartValue)>, ExperimentError> {
        let Some(value) = table.remove("start") else {
            return Ok(Vec::new());
        };
        let at = value.span().map_or(0, |s| s.start);
        let Some(start) = value.as_inline_table() else {
            let message = "`start` must be a table of variable = value".to_owned();
            return Err(self.error(at, ErrorKind::WrongType, message));
        };
        let mut values = Vec::new();
        for (variable, value) in start.iter() {
            let key_at = start
                .get_key_value(variable)
                .and_then(|(key, _)| key.span())
                .map_or(at, |s| s.start);
            let value = match value {
                toml_edit::Value::Float(v) => StartValue::Real(*v.value()),
                toml_edit::Value::Integer(v) => StartValue::Integer(*v.value()),
                toml_edit::Value::Boolean(v) => StartValue::Boolean(*v.value()),
                toml_edit::Value::String(v) => StartValue::Text(v.value().clone()),
                other => {
                    let message = format!(
                        "start value of `{variable}` must be a number, a boolean or a string, \
                         not {}",
                        other.type_name()
                    );
                    return Err(self.error(key_at, ErrorKind::WrongType, message));
                }
            };
            let name = Located {
                value: variable.to_owned(),
                line: self.line(key_at),
            };
            values.push((name, value));
        }
        Ok(values)
    }

    /// A kind's error at its span, else at the table's header.
    fn spec_error(
        &self,
        error: SpecError,
        header: usize,
        table: Option<Range<usize>>,
    ) -> ExperimentError {
        let offset = error.span.as_ref().map_or(header, |s| s.start);
        let within = error.span.clone().or(table);
        self.located(offset, error.kind, error.message, within)
    }
}
