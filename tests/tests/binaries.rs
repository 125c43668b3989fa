//! The packaged binaries of every platform, read from their own tables (ELF, PE, Mach-O): each
//! exports exactly the FMI 2.0 functions, needs nothing but the system's C library (and, on
//! Windows, the system DLLs Rust's std imports), binds to no glibc newer than 2.17 and, on
//! macOS, runs on the oldest versions the README promises.

mod binary_tables;

use binary_tables::{Tables, glibc_version};
use cross_tool_tests::fmus;
use object::{Architecture, BinaryFormat};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::Path;

/// The functions of FMI 2.0 (fmi2Functions.h): the common ones and those of Co-Simulation.
/// Model Exchange's are not there: the FMUs are Co-Simulation only.
const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// glibc's own libraries: the C library, its math, threads, dynamic loading, real-time parts and
/// the dynamic loader. (No libgcc_s: zig links the unwinder in.)
const GLIBC_LIBRARIES: [&str; 6] = [
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "librt.so.1",
    "ld-linux-x86-64.so.2",
];

/// The glibc whose symbol set the linux64 binaries are linked against (the README's floor).
const GLIBC_FLOOR: (u32, u32) = (2, 17);

/// Windows 10's own DLLs (names compared without case, as Windows does) that a mingw-built Rust
/// cdylib imports: the C runtime (msvcrt), KERNEL32
/// and ntdll, and what Rust's std asks for beyond them: the random numbers of bcryptprimitives
/// (ProcessPrng), the wait-on-address API set (WaitOnAddress, WakeByAddress*), USERENV
/// (GetUserProfileDirectoryW, for env::home_dir) and WS2_32 (std::net's start-up and clean-up).
/// No libgcc_s_seh-1.dll or libwinpthread-1.dll, which a stock Windows does not have.
const WINDOWS_DLLS: [&str; 7] = [
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "userenv.dll",
    "ws2_32.dll",
];

/// libSystem is macOS's C library (libc, libm, libpthread, the loader's API in one); Rust's std
/// links libiconv only on request, which the FMUs do not make.
const MACOS_LIBRARIES: [&str; 1] = ["/usr/lib/libSystem.B.dylib"];

/// The README's macOS floors: rustc's default deployment targets.
const MACOS_FLOOR_X86_64: (u32, u32) = (10, 12);
const MACOS_FLOOR_ARM64: (u32, u32) = (11, 0);

/// The binary of `platform` in the FMU `id`, with its file extension.
fn binary(fmu: &Path, id: &str, platform: &str, extension: &str) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut bytes = Vec::new();
    archive
        .by_name(&format!("binaries/{platform}/{id}.{extension}"))
        .unwrap_or_else(|e| panic!("{id}: binaries/{platform}/{id}.{extension}: {e}"))
        .read_to_end(&mut bytes)
        .unwrap();
    bytes
}

fn packaged() -> Vec<(&'static Path, &'static str)> {
    let fmus = fmus();
    vec![
        (fmus.plant.as_deref().unwrap(), "QuarterCar"),
        (fmus.controller.as_path(), "SuspensionController"),
        (fmus.estimator.as_path(), "RoadEstimator"),
    ]
}

fn assert_exports_fmi2_only(what: &str, tables: &Tables) {
    let expected: BTreeSet<String> = FMI2_FUNCTIONS.iter().map(|f| f.to_string()).collect();
    let extra: Vec<&String> = tables.exports.difference(&expected).collect();
    let missing: Vec<&String> = expected.difference(&tables.exports).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{what}: exports {} symbols; not FMI 2.0: {extra:?}; missing: {missing:?}",
        tables.exports.len()
    );
}

fn assert_libraries_within(what: &str, tables: &Tables, allowed: &[&str]) {
    let outside: Vec<&String> = tables
        .libraries
        .iter()
        .filter(|l| !allowed.iter().any(|a| a.eq_ignore_ascii_case(l)))
        .collect();
    assert!(
        outside.is_empty(),
        "{what} needs {outside:?} (all: {:?})",
        tables.libraries
    );
}

#[test]
fn linux64_binaries_need_glibc_2_17_at_most_and_export_only_fmi2() {
    for (fmu, id) in packaged() {
        let tables = binary_tables::read(&binary(fmu, id, "linux64", "so"));
        assert_eq!(tables.len(), 1);
        let tables = &tables[0];
        let what = format!("{id}.so");
        assert_eq!(
            (tables.format, tables.architecture),
            (BinaryFormat::Elf, Architecture::X86_64)
        );
        assert_exports_fmi2_only(&what, tables);
        assert_libraries_within(&what, tables, &GLIBC_LIBRARIES);
        let newest = tables
            .newest_glibc
            .expect("binds to no GLIBC_ version at all");
        assert!(
            newest <= GLIBC_FLOOR,
            "{what} needs GLIBC_{}.{} (> 2.17)",
            newest.0,
            newest.1
        );
        println!(
            "{what}: newest GLIBC_{}.{}, {} exports, needs {:?}",
            newest.0,
            newest.1,
            tables.exports.len(),
            tables.libraries
        );
    }
}

#[test]
fn win64_binaries_need_only_windows_system_dlls_and_export_only_fmi2() {
    for (fmu, id) in packaged() {
        let tables = binary_tables::read(&binary(fmu, id, "win64", "dll"));
        assert_eq!(tables.len(), 1);
        let tables = &tables[0];
        let what = format!("{id}.dll");
        assert_eq!(
            (tables.format, tables.architecture),
            (BinaryFormat::Pe, Architecture::X86_64)
        );
        assert_exports_fmi2_only(&what, tables);
        assert_libraries_within(&what, tables, &WINDOWS_DLLS);
        println!(
            "{what}: {} exports, needs {:?}",
            tables.exports.len(),
            tables.libraries
        );
    }
}

#[test]
fn darwin64_binaries_are_universal_x86_64_and_arm64_exporting_only_fmi2() {
    for (fmu, id) in packaged() {
        let slices = binary_tables::read(&binary(fmu, id, "darwin64", "dylib"));
        let architectures: BTreeSet<String> = slices
            .iter()
            .map(|s| format!("{:?}", s.architecture))
            .collect();
        assert_eq!(
            architectures,
            BTreeSet::from(["Aarch64".to_owned(), "X86_64".to_owned()]),
            "{id}.dylib is not a universal x86_64 + arm64 binary"
        );
        for tables in &slices {
            let what = format!("{id}.dylib ({:?})", tables.architecture);
            assert_eq!(tables.format, BinaryFormat::MachO, "{what}");
            assert_exports_fmi2_only(&what, tables);
            assert_libraries_within(&what, tables, &MACOS_LIBRARIES);
            let floor = match tables.architecture {
                Architecture::Aarch64 => MACOS_FLOOR_ARM64,
                _ => MACOS_FLOOR_X86_64,
            };
            let minimum = tables.macos_minimum.expect("no deployment target");
            assert!(
                minimum <= floor,
                "{what} needs macOS {minimum:?}, later than {floor:?}"
            );
            println!(
                "{what}: macOS >= {}.{}, {} exports, needs {:?}",
                minimum.0,
                minimum.1,
                tables.exports.len(),
                tables.libraries
            );
        }
    }
}

#[test]
fn glibc_version_names_are_read_as_numbers() {
    assert_eq!(glibc_version("GLIBC_2.2.5"), Some((2, 2)));
    assert_eq!(glibc_version("GLIBC_2.17"), Some((2, 17)));
    assert_eq!(glibc_version("GCC_3.0"), None);
    assert!(glibc_version("GLIBC_2.34") > Some(GLIBC_FLOOR));
}
