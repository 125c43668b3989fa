//! Why a system file was refused: the file, the line of the element, and what is wrong.

use std::fmt;
use std::path::PathBuf;

/// A system file's mistake, or what it asks for that qcar cannot do.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemFileError {
    pub file: PathBuf,
    /// 1-based; 0 when the problem is the file as a whole.
    pub line: usize,
    pub message: String,
}

impl fmt::Display for SystemFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            0 => write!(f, "{}: {}", self.file.display(), self.message),
            line => write!(f, "{}:{line}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for SystemFileError {}
