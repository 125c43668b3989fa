//! The master's copy of every output, read once per communication point and shared by the
//! transfers and the observers, so recording costs no extra call into a participant.

use thiserror::Error;

use crate::participant::PortType;
use crate::system::PortId;

/// The latest value of every output, one array per type.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Values {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    pub strings: Vec<String>,
}

/// A name that is no column of the layout.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("cannot record `{0}`: no such output")]
pub struct NoSuchColumn(pub String);

/// Where one output lives in `Values`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// `instance.variable`.
    pub name: String,
    pub id: PortId,
    pub kind: PortType,
    /// Index into the array of `kind` in `Values`.
    pub slot: usize,
}

/// Every output of the system and its slot, in participant then port order.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Layout {
    pub columns: Vec<Column>,
}

impl Layout {
    pub fn find(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    pub fn find_id(&self, id: PortId) -> Option<&Column> {
        self.columns.iter().find(|c| c.id == id)
    }

    /// The columns of `names` in that order, or every column if `names` is empty.
    pub fn select(&self, names: &[String]) -> Result<Vec<Column>, NoSuchColumn> {
        if names.is_empty() {
            return Ok(self.columns.clone());
        }
        names
            .iter()
            .map(|name| {
                let column = self.find(name).cloned();
                column.ok_or_else(|| NoSuchColumn(name.clone()))
            })
            .collect()
    }

    /// A zeroed `Values` of the right sizes.
    pub fn values(&self) -> Values {
        let count = |kind| self.columns.iter().filter(|c| c.kind == kind).count();
        Values {
            reals: vec![0.0; count(PortType::Real)],
            integers: vec![0; count(PortType::Integer)],
            booleans: vec![false; count(PortType::Boolean)],
            strings: vec![String::new(); count(PortType::String)],
        }
    }
}
