//! Unpacking an untrusted `.fmu` (a zip archive) into a private temporary folder.
//!
//! An FMU comes from anywhere, so every entry name is checked before anything is written: absolute
//! paths, `..` components, backslashes (a Windows separator that would mean something else on
//! another system), drive prefixes and symbolic links are refused, naming the entry. Files are
//! created only below the extraction folder, with `create_new`, and the total uncompressed size is
//! capped while reading (the sizes an archive declares may lie).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Component, Path, PathBuf};

use tempfile::TempDir;

use super::error::ImportError;

/// The most an FMU may unpack to. Ours are a few MiB; big vendor FMUs with resources stay far
/// below this, while a zip bomb is stopped early.
pub const MAX_UNPACKED_BYTES: u64 = 2 << 30;

/// The most entries an FMU may have.
pub const MAX_ENTRIES: usize = 100_000;

/// The folder an FMU was unpacked into (removed on drop), or a folder given already unpacked.
#[derive(Debug)]
pub struct Unpacked {
    root: PathBuf,
    _temp: Option<TempDir>,
}

impl Unpacked {
    /// Unpacks `path` if it is an archive, or uses it as it is if it is a folder.
    pub fn open(path: &Path) -> Result<Self, ImportError> {
        let metadata = fs::metadata(path).map_err(|source| ImportError::io(path, source))?;
        if metadata.is_dir() {
            return Ok(Self {
                root: path.to_path_buf(),
                _temp: None,
            });
        }
        let temp = tempfile::Builder::new()
            .prefix("qcar-fmu-")
            .tempdir()
            .map_err(|source| ImportError::io(std::env::temp_dir().as_path(), source))?;
        extract(path, temp.path())?;
        Ok(Self {
            root: temp.path().to_path_buf(),
            _temp: Some(temp),
        })
    }

    /// The folder holding modelDescription.xml, binaries/ and resources/.
    pub fn root(&self) -> &Path {
        &self.root
    }
}

/// Extracts every entry of the archive at `archive` into `target`, which must exist.
pub fn extract(archive: &Path, target: &Path) -> Result<(), ImportError> {
    extract_limited(archive, target, MAX_UNPACKED_BYTES)
}

/// [`extract`] with a cap of `limit` bytes in total.
pub fn extract_limited(archive: &Path, target: &Path, limit: u64) -> Result<(), ImportError> {
    let mut file = File::open(archive).map_err(|source| ImportError::io(archive, source))?;
    let mut magic = [0u8; 4];
    let read =
        read_up_to(&mut file, &mut magic).map_err(|source| ImportError::io(archive, source))?;
    // A local file header, or the end record of an empty archive.
    if read < 4 || !(&magic == b"PK\x03\x04" || &magic == b"PK\x05\x06") {
        return Err(ImportError::NotZip {
            path: archive.to_path_buf(),
        });
    }
    let mut zip = zip::ZipArchive::new(file).map_err(|source| ImportError::Corrupt {
        path: archive.to_path_buf(),
        reason: source.to_string(),
    })?;
    if zip.len() > MAX_ENTRIES {
        return Err(ImportError::TooManyEntries {
            path: archive.to_path_buf(),
            limit: MAX_ENTRIES,
        });
    }
    // Every entry is checked before anything is written, so a refused archive leaves nothing.
    let mut plan = Vec::with_capacity(zip.len());
    for index in 0..zip.len() {
        let entry = zip
            .by_index_raw(index)
            .map_err(|source| corrupt(archive, source))?;
        plan.push(checked_path(archive, &entry)?);
    }
    let mut budget = limit;
    for (index, relative) in plan.into_iter().enumerate() {
        let mut entry = zip
            .by_index(index)
            .map_err(|source| corrupt(archive, source))?;
        let destination = target.join(&relative);
        if entry.is_dir() {
            fs::create_dir_all(&destination)
                .map_err(|source| ImportError::io(&destination, source))?;
            continue;
        }
        if let Some(parent) = destination.parent() {
            fs::create_dir_all(parent).map_err(|source| ImportError::io(parent, source))?;
        }
        let written = write_entry(&mut entry, &destination, budget)
            .map_err(|error| entry_error(archive, entry.name(), &destination, limit, error))?;
        budget -= written;
    }
    Ok(())
}

/// The path below the extraction folder that `entry` goes to, or why it is refused.
fn checked_path(
    archive: &Path,
    entry: &zip::read::ZipFile<'_, File>,
) -> Result<PathBuf, ImportError> {
    let refuse = |reason| ImportError::UnsafeEntry {
        archive: archive.to_path_buf(),
        entry: entry.name().to_owned(),
        reason,
    };
    let relative = safe_relative_path(entry.name()).map_err(refuse)?;
    if entry.is_symlink() {
        return Err(refuse("symbolic links are not allowed"));
    }
    Ok(relative)
}

/// Why an entry could not be written: the budget ran out, the archive's bytes are damaged (a
/// read error, e.g. a bad deflate stream or CRC), or the disk refused (a write error).
enum WriteError {
    TooLarge,
    Duplicate,
    Damaged(io::Error),
    Disk(io::Error),
}

fn write_entry(entry: &mut impl Read, destination: &Path, budget: u64) -> Result<u64, WriteError> {
    // create_new: never follow or overwrite something already there (a duplicate entry).
    let mut out = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(destination)
        .map_err(|error| match error.kind() {
            io::ErrorKind::AlreadyExists => WriteError::Duplicate,
            _ => WriteError::Disk(error),
        })?;
    let mut buffer = vec![0u8; 64 * 1024];
    let mut written = 0u64;
    loop {
        let n = match entry.read(&mut buffer) {
            Ok(0) => return Ok(written),
            Ok(n) => n,
            Err(error) if error.kind() == io::ErrorKind::Interrupted => continue,
            Err(error) => return Err(WriteError::Damaged(error)),
        };
        written += n as u64;
        if written > budget {
            return Err(WriteError::TooLarge);
        }
        out.write_all(&buffer[..n]).map_err(WriteError::Disk)?;
    }
}

fn entry_error(
    archive: &Path,
    name: &str,
    destination: &Path,
    limit: u64,
    error: WriteError,
) -> ImportError {
    match error {
        WriteError::TooLarge => ImportError::TooLarge {
            path: archive.to_path_buf(),
            limit,
        },
        WriteError::Duplicate => ImportError::UnsafeEntry {
            archive: archive.to_path_buf(),
            entry: name.to_owned(),
            reason: "the archive holds this entry more than once",
        },
        WriteError::Damaged(source) => ImportError::Corrupt {
            path: archive.to_path_buf(),
            reason: format!("entry {name:?}: {source}"),
        },
        WriteError::Disk(source) => ImportError::io(destination, source),
    }
}

fn corrupt(archive: &Path, source: zip::result::ZipError) -> ImportError {
    ImportError::Corrupt {
        path: archive.to_path_buf(),
        reason: source.to_string(),
    }
}

/// The entry's path relative to the extraction folder, or why it is refused.
pub fn safe_relative_path(name: &str) -> Result<PathBuf, &'static str> {
    if name.contains('\\') {
        return Err("backslashes are not allowed in entry names");
    }
    if name.contains('\0') {
        return Err("NUL characters are not allowed in entry names");
    }
    if name.starts_with('/') {
        return Err("absolute paths are not allowed");
    }
    if name.as_bytes().get(1) == Some(&b':') {
        return Err("drive prefixes are not allowed");
    }
    let mut relative = PathBuf::new();
    for component in Path::new(name).components() {
        match component {
            Component::Normal(part) => relative.push(part),
            Component::CurDir => {}
            Component::ParentDir => return Err("`..` components are not allowed"),
            Component::RootDir | Component::Prefix(_) => {
                return Err("absolute paths are not allowed");
            }
        }
    }
    if relative.as_os_str().is_empty() {
        return Err("the entry has an empty name");
    }
    Ok(relative)
}

fn read_up_to(file: &mut File, buffer: &mut [u8]) -> io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match file.read(&mut buffer[filled..])? {
            0 => break,
            n => filled += n,
        }
    }
    Ok(filled)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names_that_leave_the_folder_are_refused() {
        assert!(safe_relative_path("../evil").is_err());
        assert!(safe_relative_path("a/../../evil").is_err());
        assert!(safe_relative_path("a/../b").is_err());
        assert!(safe_relative_path("/abs").is_err());
        assert!(safe_relative_path("a\\b").is_err());
        assert!(safe_relative_path("C:/x").is_err());
        assert!(safe_relative_path("./").is_err());
        assert_eq!(
            safe_relative_path("./binaries/linux64/m.so").unwrap(),
            Path::new("binaries/linux64/m.so")
        );
        assert_eq!(
            safe_relative_path("resources/").unwrap(),
            Path::new("resources")
        );
    }
}
