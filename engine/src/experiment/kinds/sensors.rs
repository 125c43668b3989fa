//! `kind = "sensors"`: measurements of other participants' signals, with white noise, bias,
//! quantization, a range and a sample rate, seeded (see [`crate::sensors`]).
//!
//! ```toml
//! [participants.sensors]
//! kind = "sensors"
//! seed = 7
//! rate = 1000.0                # Hz, for every signal without its own
//! signals = [
//!     { name = "zs_ddot", sigma = 0.05, bias = 0.02, resolution = 0.0096, range = [-19.6, 19.6] },
//! ]
//! # connections: "plant.zs_ddot -> sensors.zs_ddot", "sensors.zs_ddot_measured -> ..."
//! ```

use std::any::Any;
use std::sync::Arc;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::participant::Participant;
use crate::sensors::{Sensors, SensorsSpec};

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    let spec: SensorsSpec = table.parse()?;
    spec.validate().map_err(SpecError::invalid)?;
    Ok(Arc::new(spec))
}

impl ParticipantSpec for SensorsSpec {
    fn build(&self, name: &str, _env: &Environment) -> Result<Box<dyn Participant>, String> {
        Ok(Box::new(
            Sensors::new(name, self.clone()).map_err(|e| e.to_string())?,
        ))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
