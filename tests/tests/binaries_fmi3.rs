//! The binaries of the FMI 3.0 FMUs, read from their own tables (ELF, PE, Mach-O): one per FMI 3
//! platform tuple folder (x86_64-linux, x86_64-windows, x86_64-darwin, aarch64-darwin), each
//! exporting exactly the functions of fmi3Functions.h, which FMI 3.0.1 asks every binary for,
//! and nothing else. The expected list is read from an independent binary: the Modelica
//! Association's Feedthrough Reference FMU, which implements every interface type. The glibc
//! and macOS floors are checked as for the FMI 2.0 binaries (`binaries.rs`).

mod binary_tables;

use binary_tables::Tables;
use cross_tool_tests::fmus;
use object::{Architecture, BinaryFormat};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::Path;

/// The bytes of `entry` in the archive `fmu`.
fn entry(fmu: &Path, entry: &str) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut bytes = Vec::new();
    archive
        .by_name(entry)
        .unwrap_or_else(|e| panic!("{}: {entry}: {e}", fmu.display()))
        .read_to_end(&mut bytes)
        .unwrap();
    bytes
}

/// Every fmi3 function, as the Reference FMUs' Linux binary exports them.
fn fmi3_functions() -> BTreeSet<String> {
    let reference = xtask::workspace_root().join("tests/data/reference-fmus/fmi3/Feedthrough.fmu");
    let tables = binary_tables::read(&entry(&reference, "binaries/x86_64-linux/Feedthrough.so"));
    let functions: BTreeSet<String> = tables[0]
        .exports
        .iter()
        .filter(|name| name.starts_with("fmi3"))
        .cloned()
        .collect();
    assert_eq!(
        functions.len(),
        75,
        "fmi3Functions.h of FMI 3.0 declares 75"
    );
    functions
}

fn packaged() -> Vec<(&'static Path, &'static str)> {
    let fmus = fmus();
    vec![
        (fmus.plant3.as_path(), "QuarterCar"),
        (fmus.controller3.as_path(), "SuspensionController"),
        (fmus.estimator3.as_path(), "RoadEstimator"),
    ]
}

fn assert_exports_fmi3_only(what: &str, tables: &Tables, expected: &BTreeSet<String>) {
    let extra: Vec<&String> = tables.exports.difference(expected).collect();
    let missing: Vec<&String> = expected.difference(&tables.exports).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{what}: exports {} symbols; not FMI 3.0: {extra:?}; missing: {missing:?}",
        tables.exports.len()
    );
}

/// The floors of `binaries.rs` (the README's): glibc 2.17, macOS 10.12 (Intel) and 11.0 (Apple
/// silicon).
fn assert_within_floor(what: &str, tables: &Tables) {
    match tables.format {
        BinaryFormat::Elf => {
            let newest = tables
                .newest_glibc
                .expect("binds to no GLIBC_ version at all");
            assert!(
                newest <= (2, 17),
                "{what} needs GLIBC_{}.{}",
                newest.0,
                newest.1
            );
        }
        BinaryFormat::MachO => {
            let floor = match tables.architecture {
                Architecture::Aarch64 => (11, 0),
                _ => (10, 12),
            };
            let minimum = tables.macos_minimum.expect("no deployment target");
            assert!(
                minimum <= floor,
                "{what} needs macOS {minimum:?}, later than {floor:?}"
            );
        }
        _ => {}
    }
}

/// (folder, extension, format, architecture) of every binary an FMI 3 archive of ours holds.
const FOLDERS: [(&str, &str, BinaryFormat, Architecture); 4] = [
    (
        "x86_64-linux",
        "so",
        BinaryFormat::Elf,
        Architecture::X86_64,
    ),
    (
        "x86_64-windows",
        "dll",
        BinaryFormat::Pe,
        Architecture::X86_64,
    ),
    (
        "x86_64-darwin",
        "dylib",
        BinaryFormat::MachO,
        Architecture::X86_64,
    ),
    (
        "aarch64-darwin",
        "dylib",
        BinaryFormat::MachO,
        Architecture::Aarch64,
    ),
];

#[test]
fn every_platform_tuple_folder_holds_one_thin_binary_exporting_exactly_fmi3() {
    let expected = fmi3_functions();
    for (fmu, id) in packaged() {
        let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
        let binaries: BTreeSet<String> = (0..archive.len())
            .map(|i| archive.by_index(i).unwrap().name().to_owned())
            .filter(|name| name.starts_with("binaries/"))
            .collect();
        let wanted: BTreeSet<String> = FOLDERS
            .iter()
            .map(|(folder, ext, ..)| format!("binaries/{folder}/{id}.{ext}"))
            .collect();
        assert_eq!(binaries, wanted, "{id}-fmi3.fmu");
        for (folder, ext, format, architecture) in FOLDERS {
            let tables = binary_tables::read(&entry(fmu, &format!("binaries/{folder}/{id}.{ext}")));
            assert_eq!(tables.len(), 1, "{id} in {folder}: one architecture");
            let tables = &tables[0];
            let what = format!("{folder}/{id}.{ext}");
            assert_eq!(
                (tables.format, tables.architecture),
                (format, architecture),
                "{what}"
            );
            assert_exports_fmi3_only(&what, tables, &expected);
            assert_within_floor(&what, tables);
            println!(
                "{what}: {} exports, needs {:?}",
                tables.exports.len(),
                tables.libraries
            );
        }
    }
}
