//! What can stop an export.

use std::path::PathBuf;

use thiserror::Error;

use crate::experiment::ExperimentError;
use crate::participant::ParticipantError;

#[derive(Debug, Error)]
pub enum SspError {
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
    #[error("cannot export {what}: {why}")]
    Unsupported { what: String, why: String },
    #[error("sampling the input `{input}`: {source}")]
    Input {
        input: String,
        #[source]
        source: Box<ParticipantError>,
    },
    #[error("{}: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("writing the archive {}: {source}", .path.display())]
    Zip {
        path: PathBuf,
        #[source]
        source: zip::result::ZipError,
    },
}

impl SspError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
