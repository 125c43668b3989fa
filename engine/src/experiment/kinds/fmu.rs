//! `kind = "fmu"` (also spelt `[fmus.NAME]`): an FMI 2.0 Co-Simulation FMU.
//!
//! ```toml
//! [participants.plant]
//! kind = "fmu"
//! path = "../target/fmu/QuarterCar.fmu"   # relative to the experiment file
//! ```

use std::any::Any;
use std::path::PathBuf;
use std::sync::Arc;

use serde::Deserialize;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::participant::Participant;

/// An FMU participant: the archive (or unpacked folder) to instantiate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuSpec {
    /// Absolute, or relative to the experiment file's folder when read.
    pub path: PathBuf,
}

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    table.resolve_path(&["path"]);
    Ok(Arc::new(table.parse::<FmuSpec>()?))
}

impl ParticipantSpec for FmuSpec {
    fn build(&self, name: &str, env: &Environment) -> Result<Box<dyn Participant>, String> {
        env.fmus.load(name, &self.path).map_err(|message| {
            format!(
                "cannot load FMU `{name}` from {}: {message}",
                self.path.display()
            )
        })
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
