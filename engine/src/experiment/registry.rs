//! The kinds of participant an experiment file may name, each a read function: a new kind is
//! one module (its spec and builder, see [`super::spec`]) and one line in [`Registry::standard`].

use std::sync::Arc;

use super::kinds;
use super::spec::{ParticipantSpec, SpecError, SpecTable};

/// Reads a kind's own keys of a participant table into its spec.
pub type ReadSpec = fn(&mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError>;

/// From `kind = "..."` to the kind's read function.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    kinds: Vec<(&'static str, ReadSpec)>,
}

impl Registry {
    /// The kinds the engine knows.
    pub fn standard() -> Self {
        Self::default()
            .with("fmu", kinds::fmu::read)
            .with("road", kinds::road::read)
            .with("table", kinds::table::read)
            .with("dcp", kinds::dcp::read)
            .with("sensors", kinds::sensors::read)
            .with("pass", kinds::pass::read)
            .with("map", kinds::map::read)
    }

    /// Adds (or replaces) a kind, for applications with participants of their own.
    pub fn with(mut self, kind: &'static str, read: ReadSpec) -> Self {
        self.kinds.retain(|(name, _)| *name != kind);
        self.kinds.push((kind, read));
        self
    }

    /// The read function of `kind`, and its name as a `'static` string.
    pub fn get(&self, kind: &str) -> Option<(&'static str, ReadSpec)> {
        self.kinds.iter().find(|(name, _)| *name == kind).copied()
    }

    /// Every kind's name, for messages.
    pub fn names(&self) -> Vec<&'static str> {
        self.kinds.iter().map(|(name, _)| *name).collect()
    }
}
