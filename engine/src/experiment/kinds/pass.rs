//! `kind = "pass"`: a vehicle's pass over a road, recorded from an estimate and uploaded to the
//! road map, a file or the V2I server, at the end of the run (see [`crate::pass`]).
//!
//! ```toml
//! [participants.pass]
//! kind = "pass"
//! map = "../target/results/map.sqlite"   # relative to the experiment file; or "http://127.0.0.1:8608"
//! road_id = "iso-c-2026"
//! vehicle_id = "car-1"
//! speed = 20.0                 # m/s: position = speed * (t - t0)
//! sample_time = "input"        # the input `time` says when the height is for
//! gnss_offset = 3.0            # m; or gnss_sigma = 3.0 with gnss_seed = 1
//! high_pass = 20.0             # m, the cutoff wavelength before upload (default)
//! skip = 1.0                   # s not recorded at the start
//! # connections: "estimator.zr_smoothed -> pass.height", "estimator.zr_smoothed_sigma -> pass.sigma",
//! #              "estimator.zr_smoothed_time -> pass.time"
//! ```

use std::any::Any;
use std::sync::Arc;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::participant::Participant;
use crate::pass::{PassRecorder, PassSpec};

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    let server = table
        .string(&["map"])
        .is_some_and(|m| m.starts_with("http://") || m.starts_with("https://"));
    if !server {
        table.resolve_path(&["map"]);
    }
    let spec: PassSpec = table.parse()?;
    spec.validate().map_err(SpecError::invalid)?;
    Ok(Arc::new(spec))
}

impl ParticipantSpec for PassSpec {
    fn build(&self, name: &str, _env: &Environment) -> Result<Box<dyn Participant>, String> {
        Ok(Box::new(PassRecorder::new(name, self.clone())))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
