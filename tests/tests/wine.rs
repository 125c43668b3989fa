//! The Windows binaries run: `qcar.exe` (x86_64-pc-windows-gnu) under wine runs
//! `experiments/skyhook_step.toml` with the win64 DLLs of both FMUs, and its CSV agrees with the
//! Linux run of the same experiment to 1e-12 relative. The two C libraries' `exp` and `sin`
//! (msvcrt's and glibc's) may differ in the last bit, so the runs need not be bit-identical.
//! With the FMI 3.0 DLLs it writes the bytes the FMI 2.0 DLLs give.

use cross_tool_tests::{fmus, qcar, qcar_windows, read_csv, run, system_tool};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The largest relative difference allowed between the Windows and the Linux results.
const TOLERANCE: f64 = 1e-12;

/// `experiments/skyhook_step.toml` with the FMUs and the result file in `dir`.
fn experiment(dir: &Path, result: &str) -> PathBuf {
    experiment_with(dir, result, "")
}

/// As [`experiment`], with the FMUs whose file names end in `suffix` (`-fmi3`: the FMI 3.0
/// ones).
fn experiment_with(dir: &Path, result: &str, suffix: &str) -> PathBuf {
    let original = xtask::workspace_root().join("experiments/skyhook_step.toml");
    let mut text = std::fs::read_to_string(original).unwrap();
    for (from, to) in [
        (
            "\"../target/fmu/QuarterCar.fmu\"",
            &format!("\"QuarterCar{suffix}.fmu\""),
        ),
        (
            "\"../target/fmu/SuspensionController.fmu\"",
            &format!("\"SuspensionController{suffix}.fmu\""),
        ),
        (
            "\"../target/results/skyhook_step.csv\"",
            &format!("\"{result}\""),
        ),
    ] {
        assert!(
            text.contains(from),
            "skyhook_step.toml no longer has {from}"
        );
        text = text.replace(from, to);
    }
    let path = dir.join(format!("{result}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// The test-only `bcryptprimitives.dll` (tests/wine/bcryptprimitives.c) beside `exe`: Debian 12's
/// wine 8.0 lacks the `ProcessPrng` that Rust's std imports from it.
fn prng_shim_beside(exe: &Path) {
    let gcc = system_tool(xtask::toolchain::MINGW_GCC, "gcc-mingw-w64-x86-64").unwrap();
    let source = xtask::workspace_root().join("tests/wine/bcryptprimitives.c");
    let dll = exe.with_file_name("bcryptprimitives.dll");
    run(Command::new(gcc)
        .args(["-shared", "-O2", "-o"])
        .arg(&dll)
        .arg(&source)
        .arg("-ladvapi32"))
    .unwrap();
}

/// Runs `exe` under wine in a prefix of the target folder (made on first use, then reused).
fn wine(dir: &Path, exe: &Path, args: &[&Path]) -> String {
    let wine = system_tool("wine", "wine wine64").unwrap();
    let prefix = xtask::target_dir().join("wine-prefix");
    run(Command::new(wine)
        .current_dir(dir)
        .env("WINEPREFIX", &prefix)
        .env("WINEDEBUG", "-all")
        // No Mono or Gecko install dialogs; no display needed.
        .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
        .env_remove("DISPLAY")
        .arg(exe)
        .arg("run")
        .args(args))
    .unwrap()
}

#[test]
fn qcar_exe_under_wine_reproduces_the_linux_run_of_skyhook_step() {
    let fmus = fmus();
    let dir = tempfile::tempdir().unwrap();
    for fmu in [fmus.plant.as_ref().unwrap(), &fmus.controller] {
        std::fs::copy(fmu, dir.path().join(fmu.file_name().unwrap())).unwrap();
    }
    let exe = dir.path().join("qcar.exe");
    std::fs::copy(qcar_windows(), &exe).unwrap();
    prng_shim_beside(&exe);

    let linux_toml = experiment(dir.path(), "linux.csv");
    run(Command::new(qcar()).arg("run").arg(&linux_toml)).unwrap();
    let windows_toml = experiment(dir.path(), "windows.csv");
    wine(dir.path(), &exe, &[Path::new("windows.csv.toml")]);
    assert!(windows_toml.exists());

    let (linux_header, linux) = read_csv(&dir.path().join("linux.csv")).unwrap();
    let (windows_header, windows) = read_csv(&dir.path().join("windows.csv")).unwrap();
    assert_eq!(windows_header, linux_header);
    assert_eq!(windows.len(), linux.len(), "rows");
    assert_eq!(linux.len(), 50_001, "50 s at 1 ms and the start");
    let mut worst = (0.0_f64, String::new());
    for (row, (w, l)) in windows.iter().zip(&linux).enumerate() {
        for (column, (a, b)) in w.iter().zip(l).enumerate() {
            let difference = relative_difference(*a, *b);
            if difference > worst.0 {
                worst = (
                    difference,
                    format!("{} at row {row}: {a:e} vs {b:e}", linux_header[column]),
                );
            }
        }
    }
    println!(
        "wine vs Linux: largest relative difference {:e} ({})",
        worst.0, worst.1
    );
    assert!(
        worst.0 <= TOLERANCE,
        "wine and Linux differ by {:e} relative: {}",
        worst.0,
        worst.1
    );
}

/// The FMI 3.0 DLLs (`binaries/x86_64-windows/`) run too: `qcar.exe` under wine, through its FMI 3
/// importer, writes for `skyhook_step.toml` with the -fmi3 FMUs the bytes it writes with the
/// FMI 2.0 ones (same machine, same C library: no last-bit excuse).
#[test]
fn qcar_exe_under_wine_runs_the_fmi3_dlls_as_the_fmi2_ones_byte_for_byte() {
    let fmus = fmus();
    let dir = tempfile::tempdir().unwrap();
    for fmu in [
        fmus.plant.as_ref().unwrap(),
        &fmus.controller,
        &fmus.plant3,
        &fmus.controller3,
    ] {
        std::fs::copy(fmu, dir.path().join(fmu.file_name().unwrap())).unwrap();
    }
    let exe = dir.path().join("qcar.exe");
    std::fs::copy(qcar_windows(), &exe).unwrap();
    prng_shim_beside(&exe);
    experiment_with(dir.path(), "fmi2.csv", "");
    experiment_with(dir.path(), "fmi3.csv", "-fmi3");
    wine(dir.path(), &exe, &[Path::new("fmi2.csv.toml")]);
    wine(dir.path(), &exe, &[Path::new("fmi3.csv.toml")]);
    let fmi2 = std::fs::read(dir.path().join("fmi2.csv")).unwrap();
    let fmi3 = std::fs::read(dir.path().join("fmi3.csv")).unwrap();
    assert!(fmi2.len() > 1_000_000, "{} bytes", fmi2.len());
    assert!(
        fmi2 == fmi3,
        "the FMI 3 DLLs' run differs from the FMI 2 DLLs' run"
    );
    println!("wine: {} bytes equal", fmi2.len());
}

/// |a - b| / max(|a|, |b|), 0 for two equal values (also two zeros).
fn relative_difference(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}
