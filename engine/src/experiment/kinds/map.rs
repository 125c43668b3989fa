//! `kind = "map"`: a vehicle reads the road ahead from the road map, a file or the V2I server,
//! at its GNSS position (see [`crate::map`]).
//!
//! ```toml
//! [participants.map]
//! kind = "map"
//! map = "map.sqlite"           # relative to the experiment file; or "http://127.0.0.1:8608"
//! road_id = "iso-c-2026"
//! speed = 20.0                 # m/s: position = speed * (t - t0) + GNSS error
//! ahead = 50                   # heights ahead: <prefix>0 .. <prefix>49
//! spacing = 0.01               # s of driving between them
//! prefix = "zr_ahead_"         # default "height_ahead_"
//! confidence = "preview_confidence"   # default "confidence"
//! gnss_bias = 3.0              # m
//! gnss_walk = 0.05             # m/sqrt(s)
//! gnss_seed = 1
//! align = { length = 40.0, interval = 0.5 }   # correct the position from the input `height`
//! ```

use std::any::Any;
use std::sync::Arc;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::map::{MapReader, MapSpec};
use crate::participant::Participant;

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    let server = table
        .string(&["map"])
        .is_some_and(|m| m.starts_with("http://") || m.starts_with("https://"));
    if !server {
        table.resolve_path(&["map"]);
    }
    let spec: MapSpec = table.parse()?;
    spec.validate().map_err(SpecError::invalid)?;
    Ok(Arc::new(spec))
}

impl ParticipantSpec for MapSpec {
    fn build(&self, name: &str, _env: &Environment) -> Result<Box<dyn Participant>, String> {
        Ok(Box::new(MapReader::new(name, self.clone())))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
