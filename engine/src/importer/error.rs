//! Why an FMU could not be opened, loaded or instantiated; each error names the file or the
//! function at fault, so a user can act on it without a debugger.

use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

#[derive(Debug, Error)]
pub enum ImportError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    #[error("{} is not a zip archive (an FMU is a zip file)", path.display())]
    NotZip { path: PathBuf },
    #[error("{} is truncated or damaged: {reason}", path.display())]
    Corrupt { path: PathBuf, reason: String },
    #[error("{}: refused entry {entry:?}: {reason}", archive.display())]
    UnsafeEntry {
        archive: PathBuf,
        entry: String,
        reason: &'static str,
    },
    #[error("{}: unpacks to more than {limit} bytes", path.display())]
    TooLarge { path: PathBuf, limit: u64 },
    #[error("{}: has more than {limit} entries", path.display())]
    TooManyEntries { path: PathBuf, limit: usize },
    #[error("{}: no modelDescription.xml at the top level of the FMU", path.display())]
    NoModelDescription { path: PathBuf },
    #[error("{}: {message}", path.display())]
    ModelDescription { path: PathBuf, message: String },
    #[error("{}: the model description has {} error(s):\n  {}", path.display(), problems.len(), problems.join("\n  "))]
    Invalid {
        path: PathBuf,
        problems: Vec<String>,
    },
    #[error("{}: the FMU does not implement FMI 2.0 Co-Simulation (no <CoSimulation> element)", path.display())]
    NotCoSimulation { path: PathBuf },
    #[error("{}: no binary for this platform: expected {}; platforms found: {}", fmu.display(), expected.display(), list_or_none(found))]
    MissingBinary {
        fmu: PathBuf,
        expected: PathBuf,
        found: Vec<String>,
    },
    #[error("{}: cannot load the library: {source}", path.display())]
    Load {
        path: PathBuf,
        #[source]
        source: libloading::Error,
    },
    #[error("{}: the required function {function} is missing{}", library.display(), reason_suffix(reason))]
    MissingFunction {
        library: PathBuf,
        function: &'static str,
        reason: &'static str,
    },
    #[error("{}: canBeInstantiatedOnlyOncePerProcess, and an instance exists already in this process", fmu.display())]
    OncePerProcess { fmu: PathBuf },
    #[error("{name:?} contains a NUL character and cannot be passed to the FMU")]
    NulInString { name: String },
    #[error(
        "{fmu}: fmi2Instantiate returned NULL for instance {instance:?}{}",
        messages_suffix(messages)
    )]
    Instantiate {
        fmu: String,
        instance: String,
        messages: String,
    },
}

impl ImportError {
    pub(crate) fn io(path: &Path, source: io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

fn list_or_none(found: &[String]) -> String {
    if found.is_empty() {
        "none".to_owned()
    } else {
        found.join(", ")
    }
}

fn reason_suffix(reason: &str) -> String {
    if reason.is_empty() {
        String::new()
    } else {
        format!(" ({reason})")
    }
}

fn messages_suffix(messages: &str) -> String {
    if messages.is_empty() {
        "; the FMU logged nothing".to_owned()
    } else {
        format!("; the FMU logged: {messages}")
    }
}
