//! `kind = "fmu"` (also spelt `[fmus.NAME]`): an FMI 2.0 Co-Simulation FMU.
//!
//! ```toml
//! [participants.plant]
//! kind = "fmu"
//! path = "../target/fmu/QuarterCar.fmu"   # relative to the experiment file
//! isolate = true        # optional: run it in a child process (a crash ends the run, not qcar)
//! call_timeout = 10     # optional, s: an isolated call taking longer kills the child
//! ```

use std::any::Any;
use std::path::PathBuf;
use std::sync::Arc;

use serde::Deserialize;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::isolate;
use crate::participant::Participant;

/// An FMU participant: the archive (or unpacked folder) to instantiate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuSpec {
    /// Absolute, or relative to the experiment file's folder when read.
    pub path: PathBuf,
    /// Run the FMU in a child process ([`crate::isolate`]); `--isolate` isolates every FMU.
    #[serde(default)]
    pub isolate: bool,
    /// Longest wait in s for one call of the isolated FMU (default 10 s, none in real time).
    #[serde(default)]
    pub call_timeout: Option<f64>,
}

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    table.resolve_path(&["path"]);
    Ok(Arc::new(table.parse::<FmuSpec>()?))
}

impl ParticipantSpec for FmuSpec {
    fn build(&self, name: &str, env: &Environment) -> Result<Box<dyn Participant>, String> {
        let loaded = match self.isolate || env.isolation.all {
            true => {
                let own = self
                    .call_timeout
                    .map(isolate::timeout_from_seconds)
                    .transpose();
                let own = own.map_err(|e| format!("`{name}`: call_timeout: {e}"))?;
                let timeout = env.isolation.timeout_for(own);
                env.fmus.load_isolated(name, &self.path, timeout)
            }
            false => env.fmus.load(name, &self.path),
        };
        loaded.map_err(|message| {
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
