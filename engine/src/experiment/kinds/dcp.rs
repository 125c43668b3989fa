//! `kind = "dcp"`: a DCP slave (a test rig, or `qcar dcp-slave`) over UDP; the run is its
//! master.
//!
//! ```toml
//! [participants.rig]
//! kind = "dcp"
//! description = "rig.dcpx"       # the slave's description: control endpoint, variables
//! bind = "127.0.0.1:8081"        # our endpoint
//! mode = "NRT"                   # NRT | SRT
//! max_missed = 10                # SRT: consecutive late or missing outputs before the run stops
//! timeout = 2.0                  # s to wait for each answer of the slave
//! ```

use std::any::Any;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use serde::Deserialize;

use super::super::spec::{Environment, ParticipantSpec, SpecError, SpecTable};
use crate::dcp::{DcpParticipant, Mode};
use crate::participant::Participant;

fn nrt() -> Mode {
    Mode::Nrt
}

fn ten() -> u32 {
    10
}

fn two() -> f64 {
    2.0
}

/// A DCP participant: where the slave is described, our endpoint, the operating mode.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcpSpec {
    /// The slave description (.dcpx), absolute or relative to the experiment file.
    pub description: PathBuf,
    /// Our UDP endpoint (IPv4 HOST:PORT).
    pub bind: SocketAddr,
    #[serde(default = "nrt")]
    pub mode: Mode,
    #[serde(default = "ten")]
    pub max_missed: u32,
    /// Seconds to wait for each answer of the slave.
    #[serde(default = "two")]
    pub timeout: f64,
}

pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
    table.resolve_path(&["description"]);
    let spec = table.parse::<DcpSpec>()?;
    if !(spec.timeout.is_finite() && spec.timeout > 0.0) {
        return Err(SpecError::invalid(format!(
            "timeout must be a positive number of seconds, not {}",
            spec.timeout
        )));
    }
    if spec.max_missed == 0 {
        return Err(SpecError::invalid("max_missed must be at least 1"));
    }
    Ok(Arc::new(spec))
}

impl ParticipantSpec for DcpSpec {
    fn build(&self, name: &str, env: &Environment) -> Result<Box<dyn Participant>, String> {
        let shown = self.description.display();
        let text = std::fs::read_to_string(&self.description)
            .map_err(|e| format!("cannot read the slave description {shown}: {e}"))?;
        let desc = dcp::SlaveDescription::read(&text).map_err(|e| format!("{shown}: {e}"))?;
        let step = env
            .step
            .ok_or("a DCP participant needs the experiment's step to choose its time resolution")?;
        let participant = DcpParticipant::new(
            name,
            &desc,
            self.bind,
            self.mode,
            step,
            self.max_missed,
            Duration::from_secs_f64(self.timeout),
        )
        .map_err(|e| format!("DCP participant `{name}` ({shown}): {e}"))?;
        Ok(Box::new(participant))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
