//! The one abstraction the co-simulation algorithms see.
//!
//! A participant is anything with inputs, outputs and a step: an imported FMU, a built-in road
//! source, later the hydraulic test rig behind a network endpoint. The algorithms only move values
//! between participants and advance them in time, so a new kind of participant needs no change in
//! any algorithm.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The base type of a port, as in FMI 2.0 (enumerations travel as integers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PortType {
    Real,
    Integer,
    Boolean,
    /// Text; exchanged and recorded like the others, but rarely, so its values are owned
    /// strings.
    String,
}

/// One item of an enumeration type: its name and the integer that stands for it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EnumerationItem {
    pub name: String,
    pub value: i32,
}

/// Whether a port is read from or written to the participant during a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Direction {
    Input,
    Output,
    /// Set before initialisation only (FMI parameters); never connected.
    Parameter,
    /// Read only, never set or connected: calculated parameters and local variables, which a
    /// run may record.
    Local,
}

/// One named, typed value of a participant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Port {
    pub name: String,
    pub direction: Direction,
    pub kind: PortType,
    /// The participant's own reference for the value (the FMI value reference for an FMU).
    pub reference: u32,
    /// For outputs: indices into `ports()` of the inputs this output depends on at the same
    /// instant (direct feedthrough). `None` means "may depend on every input" (FMI's missing
    /// `dependencies` attribute); `Some(vec![])` means "depends on no input".
    pub feedthrough: Option<Vec<usize>>,
}

/// What a participant did with a requested step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StepOutcome {
    /// The step was taken completely.
    Completed,
    /// The participant refused the step (FMI fmi2Discard): the run ends cleanly at the last good time.
    Discarded,
    /// The participant ended the simulation itself, having reached `at` s (FMI fmi2Discard with
    /// fmi2Terminated): the run ends normally there, its last point recorded.
    Terminated { at: f64 },
}

/// An error from a participant, naming what failed so the master can report it.
#[derive(Debug, Error)]
pub enum ParticipantError {
    #[error("{participant}: {call} failed at t = {time} s with status {status}{}", detail_suffix(.detail))]
    Call {
        participant: String,
        call: &'static str,
        time: f64,
        status: String,
        detail: String,
    },
    #[error("{participant}: unknown {kind:?} reference {reference}")]
    UnknownReference {
        participant: String,
        kind: PortType,
        reference: u32,
    },
    /// The participant's process died or stopped answering (an isolated FMU, see
    /// [`crate::isolate`]): `Crash: fmi2DoStep at t = 0.5 s: killed by SIGSEGV`.
    #[error("{participant}: Crash: {call} at t = {time} s: {cause} ({fmu})")]
    Crashed {
        participant: String,
        /// The FMU (its file), as the user named it.
        fmu: String,
        /// The FMI function the child was in, as `fmi2DoStep`.
        call: String,
        time: f64,
        /// `killed by SIGSEGV`, `exited with status 3`, `no answer within 10 s ...`.
        cause: String,
    },
    #[error("{participant}: {message}")]
    Other {
        participant: String,
        message: String,
    },
}

fn detail_suffix(detail: &str) -> String {
    if detail.is_empty() {
        String::new()
    } else {
        format!(": {detail}")
    }
}

/// Anything the algorithms can couple. Values move in batches of references so a master step
/// costs one call per participant and type, not one per variable.
pub trait Participant {
    /// The instance name used in connections (`plant.zs_dot`) and in messages.
    fn name(&self) -> &str;

    /// Every port the participant offers.
    fn ports(&self) -> &[Port];

    /// Set start values / parameters before initialisation, then initialise at `start_time`
    /// (FMI: fmi2SetupExperiment, fmi2EnterInitializationMode, fmi2ExitInitializationMode).
    /// Inputs set before this call are the initial inputs.
    fn initialize(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ParticipantError>;

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError>;
    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError>;
    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError>;
    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError>;
    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError>;
    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError>;

    /// Sets String parameters or inputs (FMI fmi2SetString); most participants have none.
    fn set_string(&mut self, refs: &[u32], _values: &[&str]) -> Result<(), ParticipantError> {
        match refs.first() {
            None => Ok(()),
            Some(&reference) => Err(ParticipantError::UnknownReference {
                participant: self.name().to_owned(),
                kind: PortType::String,
                reference,
            }),
        }
    }

    /// Reads String outputs (FMI fmi2GetString); most participants have none.
    fn get_string(&mut self, refs: &[u32], _values: &mut [String]) -> Result<(), ParticipantError> {
        match refs.first() {
            None => Ok(()),
            Some(&reference) => Err(ParticipantError::UnknownReference {
                participant: self.name().to_owned(),
                kind: PortType::String,
                reference,
            }),
        }
    }

    /// The items of port `port`'s enumeration type, when it has one, so start values may name
    /// an item (`law = "skyhook"`) instead of its number.
    fn enumeration(&self, _port: usize) -> Option<&[EnumerationItem]> {
        None
    }

    /// The time of the communication point whose exchanges come next, from the grid (t0 + n*h,
    /// never accumulated), told before them at every point after the first. Sources that are
    /// functions of time (an input table) sample there, as fmpy samples its inputs; an FMU
    /// keeps its own clock, `time + step` of its last step, as FMI has it.
    fn communication_point(&mut self, _time: f64) {}

    /// Advance from `time` to `time + step`.
    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError>;

    /// End the run (FMI fmi2Terminate). Called once, also after an error where the state allows it.
    fn terminate(&mut self) -> Result<(), ParticipantError>;

    /// Whether `save_state`/`restore_state` work (FMI canGetAndSetFMUstate), for rollback.
    fn can_save_state(&self) -> bool {
        false
    }

    /// Save the complete internal state into an opaque snapshot.
    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        Err(ParticipantError::Other {
            participant: self.name().to_owned(),
            message: "saving the state is not supported".to_owned(),
        })
    }

    /// Restore a snapshot taken by `save_state` of the same participant.
    fn restore_state(&mut self, _snapshot: &Snapshot) -> Result<(), ParticipantError> {
        Err(ParticipantError::Other {
            participant: self.name().to_owned(),
            message: "restoring the state is not supported".to_owned(),
        })
    }
}

/// A participant's saved state: serialized bytes, so it may be written to disk and a run resumed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Snapshot(pub Vec<u8>);
