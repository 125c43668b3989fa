//! What can keep a description from being written.

/// Why a description could not be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WriteError {
    #[error("the content of vendor annotation \"{tool}\" is not well-formed XML: {reason}")]
    Annotation { tool: String, reason: String },
    #[error("{context} contains the character U+{code:04X}, which XML 1.0 cannot represent")]
    IllegalCharacter { context: String, code: u32 },
}
