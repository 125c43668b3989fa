//! `kind = "road"` (also spelt `[roads.NAME]`, the table being the profile): a built-in road
//! source with outputs `zr` (m) and `zr_dot` (m/s).
//!
//! ```toml
//! [participants.road]
//! kind = "road"
//! profile = { kind = "steps", steps = [{ time = 1.0, height = 0.1 }] }
//! ```

use std::any::Any;
use std::sync::Arc;

use serde::Deserialize;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::participant::Participant;
use crate::road::{Profile, Road};

/// A road participant: its profile (see [`Profile`] for the kinds of road).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    pub profile: Profile,
}

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    if table.string(&["profile", "kind"]) == Some("csv")
        && let Some(file) = table.string(&["profile", "file"])
    {
        let path = table.folder().join(file);
        if let Err(error) = std::fs::metadata(&path) {
            let message = format!("cannot read the road file {}: {error}", path.display());
            return Err(SpecError::load(message).at(table.span(&["profile", "file"])));
        }
        table.resolve_path(&["profile", "file"]);
    }
    let spec: RoadSpec = table.parse()?;
    spec.profile.validate().map_err(SpecError::invalid)?;
    Ok(Arc::new(spec))
}

impl ParticipantSpec for RoadSpec {
    fn build(&self, name: &str, _env: &Environment) -> Result<Box<dyn Participant>, String> {
        let road = Road::new(name, self.profile.clone()).map_err(|e| e.to_string())?;
        Ok(Box::new(road))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
