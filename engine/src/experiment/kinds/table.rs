//! `kind = "table"`: signals from a CSV file (time first, one column per signal, as `qcar
//! simulate --input-file` reads it), each column an output of the participant. Real columns are
//! interpolated linearly; Integer and Boolean columns, declared by `integers` and `booleans`,
//! and Real columns listed in `discrete` hold their last value.
//!
//! ```toml
//! [participants.inputs]
//! kind = "table"
//! file = "inputs.csv"          # relative to the experiment file
//! booleans = ["brake"]         # optional
//! ```

use std::any::Any;
use std::path::PathBuf;
use std::sync::Arc;

use serde::Deserialize;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::input::{InputTable, TableSource};
use crate::participant::{Participant, PortType};

/// The keys of a table participant.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct TableKeys {
    file: PathBuf,
    #[serde(default)]
    integers: Vec<String>,
    #[serde(default)]
    booleans: Vec<String>,
    #[serde(default)]
    discrete: Vec<String>,
}

/// A table participant: the signals, read when the experiment is read.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSpec {
    pub file: PathBuf,
    pub table: InputTable,
}

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    let span = table.span(&["file"]);
    table.resolve_path(&["file"]);
    let keys: TableKeys = table.parse()?;
    let kind_of = |name: &str| {
        Some(if keys.integers.iter().any(|n| n == name) {
            PortType::Integer
        } else if keys.booleans.iter().any(|n| n == name) {
            PortType::Boolean
        } else {
            PortType::Real
        })
    };
    let mut signals =
        InputTable::read(&keys.file, kind_of).map_err(|e| SpecError::load(e).at(span))?;
    signals.hold(|name| keys.discrete.iter().any(|n| n == name));
    Ok(Arc::new(TableSpec {
        file: keys.file,
        table: signals,
    }))
}

impl ParticipantSpec for TableSpec {
    fn build(&self, name: &str, _env: &Environment) -> Result<Box<dyn Participant>, String> {
        Ok(Box::new(TableSource::new(name, self.table.clone())))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
