//! What the numbers in the channel mean: the operations (one per [`Participant`] method), the
//! statuses of a response, and how the rare, variable-sized things travel in the byte area
//! (the ports at start-up, an error's fields, strings, saved states).
//!
//! [`Participant`]: crate::participant::Participant

use serde::{Deserialize, Serialize};

use crate::participant::{EnumerationItem, ParticipantError, Port, PortType};

/// One request: the [`Participant`](crate::participant::Participant) method to call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Op {
    /// Build a participant ([`Build`] in the byte area) and describe it.
    Hello = 1,
    Initialize,
    SetReal,
    GetReal,
    SetInteger,
    GetInteger,
    SetBoolean,
    GetBoolean,
    SetString,
    GetString,
    CommunicationPoint,
    DoStep,
    Terminate,
    SaveState,
    RestoreState,
    /// Drop the participant (freeing the FMU instance); the host serves the others.
    Free,
    /// Drop every participant and exit.
    Exit,
}

impl Op {
    const ALL: [Op; 17] = [
        Op::Hello,
        Op::Initialize,
        Op::SetReal,
        Op::GetReal,
        Op::SetInteger,
        Op::GetInteger,
        Op::SetBoolean,
        Op::GetBoolean,
        Op::SetString,
        Op::GetString,
        Op::CommunicationPoint,
        Op::DoStep,
        Op::Terminate,
        Op::SaveState,
        Op::RestoreState,
        Op::Free,
        Op::Exit,
    ];

    pub fn from_code(code: u32) -> Option<Op> {
        Op::ALL.into_iter().find(|op| *op as u32 == code)
    }

    /// The FMI function this operation calls (with `prefix`, `fmi2` or `fmi3`), for the crash
    /// report.
    pub fn call(self, prefix: &str) -> String {
        let name = match self {
            Op::Hello => "Instantiate",
            Op::Initialize => "EnterInitializationMode",
            Op::SetReal => "SetReal",
            Op::GetReal => "GetReal",
            Op::SetInteger => "SetInteger",
            Op::GetInteger => "GetInteger",
            Op::SetBoolean => "SetBoolean",
            Op::GetBoolean => "GetBoolean",
            Op::SetString => "SetString",
            Op::GetString => "GetString",
            Op::CommunicationPoint => "SetReal",
            Op::DoStep => "DoStep",
            Op::Terminate => "Terminate",
            Op::SaveState => "GetFMUstate",
            Op::RestoreState => "SetFMUstate",
            Op::Free | Op::Exit => "FreeInstance",
        };
        format!("{prefix}{name}")
    }
}

/// How a request ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Status {
    Ok = 0,
    /// The participant returned an error, encoded as [`WireError`] in the byte area.
    Failed = 1,
    /// The request made no sense (unknown op, too many values): a bug of ours, message in bytes.
    Refused = 2,
}

/// What a step did, in the response's count field (Terminated's time in the result word).
pub const COMPLETED: u32 = 0;
pub const DISCARDED: u32 = 1;
pub const TERMINATED: u32 = 2;

/// What [`Op::Hello`] asks the host to build: an FMI 2 instance of an unpacked FMU, with the
/// options of the run (the parent validated the FMU and showed its warnings already).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Build {
    /// The unpacked FMU's folder, as the bytes of its path (paths need not be UTF-8).
    pub root: Vec<u8>,
    pub instance: String,
    pub logging_on: bool,
    pub tolerance: Option<f64>,
    /// Refuse every rule the model description breaks (`--strict`).
    pub strict: bool,
}

/// The answer to [`Op::Hello`]: everything `Participant` tells without a call.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Hello {
    pub name: String,
    pub ports: Vec<Port>,
    /// (port index, its enumeration's items), for the ports that have one.
    pub enumerations: Vec<(usize, Vec<EnumerationItem>)>,
    pub can_save_state: bool,
}

/// A [`ParticipantError`] on the wire: the same variants, the call name as text.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum WireError {
    Call {
        participant: String,
        call: String,
        time: f64,
        status: String,
        detail: String,
    },
    UnknownReference {
        participant: String,
        kind: PortType,
        reference: u32,
    },
    Other {
        participant: String,
        message: String,
    },
}

impl From<&ParticipantError> for WireError {
    fn from(error: &ParticipantError) -> Self {
        match error {
            ParticipantError::Call {
                participant,
                call,
                time,
                status,
                detail,
            } => WireError::Call {
                participant: participant.clone(),
                call: (*call).to_owned(),
                time: *time,
                status: status.clone(),
                detail: detail.clone(),
            },
            ParticipantError::UnknownReference {
                participant,
                kind,
                reference,
            } => WireError::UnknownReference {
                participant: participant.clone(),
                kind: *kind,
                reference: *reference,
            },
            other => WireError::Other {
                participant: String::new(),
                message: other.to_string(),
            },
        }
    }
}

impl WireError {
    /// The error as the participant in the child returned it.
    pub fn into_error(self, participant: &str) -> ParticipantError {
        match self {
            WireError::Call {
                participant,
                call,
                time,
                status,
                detail,
            } => ParticipantError::Call {
                participant,
                call: intern(call),
                time,
                status,
                detail,
            },
            WireError::UnknownReference {
                participant,
                kind,
                reference,
            } => ParticipantError::UnknownReference {
                participant,
                kind,
                reference,
            },
            WireError::Other { message, .. } => ParticipantError::Other {
                participant: participant.to_owned(),
                message,
            },
        }
    }
}

/// A call name as the `&'static str` [`ParticipantError::Call`] holds: each distinct name is
/// kept once for the life of the process (there are a few dozen FMI functions).
fn intern(name: String) -> &'static str {
    use std::sync::{Mutex, PoisonError};
    static NAMES: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(known) = names.iter().find(|n| **n == name) {
        return known;
    }
    let kept: &'static str = Box::leak(name.into_boxed_str());
    names.push(kept);
    kept
}
