//! What a shared library declares to the loader, read from its own tables with `object`: the
//! symbols it exports, the libraries it needs, the newest glibc symbol version it binds to and
//! the oldest macOS it says it runs on. A universal Mach-O gives one set of tables per slice.

use object::macho::{LC_VERSION_MIN_MACOSX, Version, VersionMinCommand};
use object::read::macho::{FatArch, MachOFatFile32, MachOFile64};
use object::{Architecture, Endianness, FileKind, ImportFlags, NameOrOrdinal, Object};
use std::collections::BTreeSet;

/// One architecture's tables.
#[derive(Debug, Clone)]
pub struct Tables {
    pub architecture: Architecture,
    pub format: object::BinaryFormat,
    /// Exported symbol names, Mach-O's leading underscore removed.
    pub exports: BTreeSet<String>,
    /// Libraries the loader must find (ELF DT_NEEDED, PE imports, Mach-O LC_LOAD_DYLIB).
    pub libraries: BTreeSet<String>,
    /// The newest `GLIBC_x.y` an imported symbol is bound to (ELF only).
    pub newest_glibc: Option<(u32, u32)>,
    /// The deployment target, `(major, minor)` (Mach-O only).
    pub macos_minimum: Option<(u32, u32)>,
}

/// The tables of every architecture in `data` (one, or each slice of a fat Mach-O).
pub fn read(data: &[u8]) -> Vec<Tables> {
    match FileKind::parse(data).unwrap() {
        FileKind::MachOFat32 => MachOFatFile32::parse(data)
            .unwrap()
            .arches()
            .iter()
            .map(|arch| read_one(arch.data(data).unwrap()))
            .collect(),
        _ => vec![read_one(data)],
    }
}

fn read_one(data: &[u8]) -> Tables {
    let file = object::File::parse(data).unwrap();
    let format = file.format();
    let exports = file
        .exports()
        .unwrap()
        .map(|export| match export.unwrap().name() {
            NameOrOrdinal::Name(name) => {
                let name = String::from_utf8_lossy(name).into_owned();
                match format {
                    object::BinaryFormat::MachO => {
                        name.strip_prefix('_').map(str::to_owned).unwrap_or(name)
                    }
                    _ => name,
                }
            }
            NameOrOrdinal::Ordinal(ordinal) => format!("#{ordinal}"),
        })
        .collect();
    let libraries = file
        .import_libraries()
        .unwrap()
        .map(|library| String::from_utf8_lossy(library.unwrap().name()).into_owned())
        .collect();
    Tables {
        architecture: file.architecture(),
        format,
        exports,
        libraries,
        newest_glibc: newest_glibc(&file),
        macos_minimum: macos_minimum(data, format),
    }
}

/// The largest `GLIBC_x.y` among the versions the imported symbols require.
fn newest_glibc(file: &object::File) -> Option<(u32, u32)> {
    file.imports()
        .unwrap()
        .filter_map(|import| match import.unwrap().flags() {
            ImportFlags::Elf {
                version: Some(version),
                ..
            } => glibc_version(&String::from_utf8_lossy(version)),
            _ => None,
        })
        .max()
}

/// `GLIBC_2.14` -> (2, 14); other version names (`GCC_3.0`, ...) -> None.
pub fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let mut parts = name.strip_prefix("GLIBC_")?.split('.');
    let major = parts.next()?.parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.parse().ok())?;
    Some((major, minor))
}

/// The `minos` of LC_BUILD_VERSION, or the version of the older LC_VERSION_MIN_MACOSX.
fn macos_minimum(data: &[u8], format: object::BinaryFormat) -> Option<(u32, u32)> {
    if format != object::BinaryFormat::MachO {
        return None;
    }
    let file = MachOFile64::<Endianness>::parse(data).unwrap();
    let endian = file.endian();
    if let Some((build, _)) = file.build_version().unwrap() {
        return Some(major_minor(build.minos.get(endian)));
    }
    let mut commands = file.macho_load_commands().unwrap();
    while let Some(command) = commands.next().unwrap() {
        if command.cmd() == LC_VERSION_MIN_MACOSX {
            let min: &VersionMinCommand<Endianness> = command.data().unwrap();
            return Some(major_minor(min.version.get(endian)));
        }
    }
    None
}

fn major_minor(version: Version) -> (u32, u32) {
    (u32::from(version.major()), u32::from(version.minor()))
}
