//! The `.ssp` file: a zip with the SSD at its root and everything else under `resources/`.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::Path;

use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

use super::SspError;
use super::inputs::{INPUTS_FILE, sample_inputs};
use super::model::SspSystem;
use super::ssd::{parameter_file, system_structure};
use super::ssv::parameter_set;

/// Writes the archive for `system` to `out`. It is written beside `out` first and renamed at the
/// end, so a failed export leaves no half-written archive behind.
pub fn write_archive(system: &SspSystem, out: &Path) -> Result<(), SspError> {
    check_sources(system)?;
    let folder = match out.parent() {
        Some(f) if !f.as_os_str().is_empty() => f.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    std::fs::create_dir_all(&folder).map_err(|e| SspError::io(&folder, e))?;
    let temporary =
        tempfile::NamedTempFile::new_in(&folder).map_err(|e| SspError::io(&folder, e))?;
    let zip_error = |source| SspError::Zip {
        path: out.to_path_buf(),
        source,
    };
    let mut zip = zip::ZipWriter::new(temporary.as_file());
    let text = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    // FMUs are zip archives already: stored, not compressed twice.
    let stored = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .large_file(true);
    let mut put = |name: &str, bytes: &[u8], options| -> Result<(), SspError> {
        zip.start_file(name, options).map_err(zip_error)?;
        zip.write_all(bytes).map_err(|e| SspError::io(out, e))
    };
    put(
        "SystemStructure.ssd",
        system_structure(system).as_bytes(),
        text,
    )?;
    let mut copied = BTreeSet::new();
    for c in &system.components {
        if copied.insert(c.source.clone()) {
            let bytes = std::fs::read(&c.fmu).map_err(|e| SspError::io(&c.fmu, e))?;
            put(&c.source, &bytes, stored)?;
        }
        if !c.parameters.is_empty() {
            put(
                &parameter_file(c),
                parameter_set(system, c).as_bytes(),
                text,
            )?;
        }
    }
    if let Some(inputs) = sample_inputs(system)? {
        put(INPUTS_FILE, inputs.as_bytes(), text)?;
    }
    zip.finish().map_err(zip_error)?;
    temporary
        .persist(out)
        .map_err(|e| SspError::io(out, e.error))?;
    Ok(())
}

/// Two different FMU files may not land on the same name in `resources/`.
fn check_sources(system: &SspSystem) -> Result<(), SspError> {
    for (i, a) in system.components.iter().enumerate() {
        for b in &system.components[..i] {
            if a.source == b.source && a.fmu != b.fmu {
                return Err(SspError::Unsupported {
                    what: format!("`{}` and `{}`", b.name, a.name),
                    why: format!(
                        "two different FMUs named {} ({} and {})",
                        a.source,
                        b.fmu.display(),
                        a.fmu.display()
                    ),
                });
            }
        }
    }
    Ok(())
}
