//! Errors of an experiment file: each names the file, the line of the offending entry and what
//! is wrong with it, so a hand-written file is quick to fix.

use std::path::PathBuf;

use thiserror::Error;

use crate::system::SystemError;

/// What kind of mistake an error is, for callers (and tests) that care.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file cannot be read.
    Io,
    /// Not TOML.
    Syntax,
    /// A key the format does not know.
    UnknownKey,
    /// A value of the wrong TOML type, or a missing key.
    WrongType,
    /// A value out of its range (a negative step, an unknown road class ...).
    InvalidValue,
    UnknownInstance,
    UnknownVariable,
    /// An output as a destination, an input as a source, a start value on an output.
    WrongCausality,
    TypeMismatch,
    InputConnectedTwice,
    /// An FMU or a road could not be loaded.
    Load,
}

/// An error in an experiment file: `file:line: message`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{}{}: {message}", .file.display(), line_suffix(*.line))]
pub struct ExperimentError {
    pub file: PathBuf,
    /// 1-based; 0 when the error concerns the whole file (and then no line is printed).
    pub line: usize,
    pub kind: ErrorKind,
    pub message: String,
}

fn line_suffix(line: usize) -> String {
    match line {
        0 => String::new(),
        line => format!(":{line}"),
    }
}

impl ErrorKind {
    /// The kind of a system's refusal of a connection or participant.
    pub fn of(error: &SystemError) -> Self {
        match error {
            SystemError::DuplicateName(_) | SystemError::BadName(_) => Self::InvalidValue,
            SystemError::UnknownInstance(_) => Self::UnknownInstance,
            SystemError::UnknownVariable { .. } => Self::UnknownVariable,
            SystemError::NotAnOutput(_) | SystemError::NotAnInput(_) => Self::WrongCausality,
            SystemError::TypeMismatch { .. } | SystemError::TransformMismatch { .. } => {
                Self::TypeMismatch
            }
            SystemError::InputConnectedTwice(_) => Self::InputConnectedTwice,
        }
    }
}
