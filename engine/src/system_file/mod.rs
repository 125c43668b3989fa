//! Other tools' system files, the second and third spellings of an experiment: SSP 1.0
//! (`.ssp` archives, unpacked folders holding `SystemStructure.ssd`, or the `.ssd` itself) as
//! OMSimulator, fmpy, ecos and System Composer write them, and `OspSystemStructure.xml` as the
//! Open Simulation Platform (libcosim) writes it. Each is read into the same [`Experiment`] a
//! TOML file gives, and runs through the same loader and engine; what a file asks for that
//! qcar cannot do is an error naming the element and its line, never a silent change.

mod error;
mod flat;
mod fmu_units;
mod osp;
mod ssd;
mod ssv;
mod units;
mod wiring;
mod xml;

use std::path::{Path, PathBuf};

use crate::experiment::Experiment;
use crate::importer::archive::Unpacked;
use crate::loader::Loader;

pub use error::SystemFileError;
pub use flat::Defaults;

/// The two formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Ssp,
    Osp,
}

/// What a path is, by its name (and, for a folder, what it holds); `None` for a TOML
/// experiment or anything else.
pub fn format_of(path: &Path) -> Option<Format> {
    if path.is_dir() {
        if path.join("SystemStructure.ssd").is_file() {
            return Some(Format::Ssp);
        }
        return path
            .join("OspSystemStructure.xml")
            .is_file()
            .then_some(Format::Osp);
    }
    let extension = path.extension()?.to_str()?.to_ascii_lowercase();
    match extension.as_str() {
        "ssp" | "ssd" => Some(Format::Ssp),
        "xml" => Some(Format::Osp),
        _ => None,
    }
}

/// A system file read into an experiment; keeps an unpacked archive alive while it runs.
#[derive(Debug)]
pub struct SystemFile {
    pub experiment: Experiment,
    /// What the file does that qcar goes along with but the user should know.
    pub warnings: Vec<String>,
    _unpacked: Option<Unpacked>,
}

/// Reads the system file at `path`; `defaults` fill what it does not say. The FMUs whose model
/// descriptions the file needs (an OSP file's orientation, units, enumeration items) are opened
/// through `loader`, which the run then instantiates from.
pub fn read(
    path: &Path,
    defaults: &Defaults,
    loader: &Loader,
) -> Result<SystemFile, SystemFileError> {
    let whole = |message: String| SystemFileError {
        file: path.to_path_buf(),
        line: 0,
        message,
    };
    let format =
        format_of(path).ok_or_else(|| whole("neither an SSP nor an OSP system file".to_owned()))?;
    let mut warnings = Vec::new();
    let (flat, unpacked) = match format {
        Format::Ssp => {
            let (ssd, unpacked) = locate_ssd(path).map_err(whole)?;
            let flat = ssd::read(&ssd, loader, &mut warnings)
                .map_err(|e| as_user_sees(e, unpacked.as_ref(), path))?;
            (flat, unpacked)
        }
        Format::Osp => {
            let file = if path.is_dir() {
                path.join("OspSystemStructure.xml")
            } else {
                path.to_path_buf()
            };
            (osp::read(&file, loader, &mut warnings)?, None)
        }
    };
    let mut experiment = flat.into_experiment(defaults)?;
    // Errors name the file the user gave (`model.ssp/SystemStructure.ssd:12`), and results go
    // beside it, not into an archive's temporary folder.
    experiment.file = match (format, path.is_dir() || unpacked.is_some()) {
        (Format::Ssp, true) => path.join("SystemStructure.ssd"),
        (Format::Osp, true) => path.join("OspSystemStructure.xml"),
        _ => path.to_path_buf(),
    };
    experiment.output_file = Some(path.with_extension("csv"));
    Ok(SystemFile {
        experiment,
        warnings,
        _unpacked: unpacked,
    })
}

/// An error about a file in an unpacked archive, named as inside the archive.
fn as_user_sees(
    mut e: SystemFileError,
    unpacked: Option<&Unpacked>,
    archive: &Path,
) -> SystemFileError {
    if let Some(u) = unpacked
        && let Ok(inside) = e.file.strip_prefix(u.root())
    {
        e.file = archive.join(inside);
    }
    e
}

/// The SSD of an archive (unpacked into a temporary folder), a folder, or the file itself.
fn locate_ssd(path: &Path) -> Result<(PathBuf, Option<Unpacked>), String> {
    let is_archive = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ssp"))
        && path.is_file();
    if is_archive {
        let unpacked =
            Unpacked::open(path).map_err(|e| format!("cannot unpack the SSP archive: {e}"))?;
        let ssd = unpacked.root().join("SystemStructure.ssd");
        if !ssd.is_file() {
            return Err("the SSP archive holds no SystemStructure.ssd".to_owned());
        }
        return Ok((ssd, Some(unpacked)));
    }
    if path.is_dir() {
        return Ok((path.join("SystemStructure.ssd"), None));
    }
    Ok((path.to_path_buf(), None))
}
