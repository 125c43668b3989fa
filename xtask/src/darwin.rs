//! The macOS libraries, built without a Mac or Xcode: rustc for `x86_64-apple-darwin` and
//! `aarch64-apple-darwin`, linked by LLVM's Mach-O linker (the `rust-lld` of the Rust toolchain)
//! against the `libSystem.tbd` link stub of the pinned `ziglang` package, then merged into one
//! universal (fat) Mach-O.
//!
//! Not zig's own linker (cargo-zigbuild's darwin targets): it ignores the
//! `-exported_symbols_list` through which rustc keeps a cdylib's exports to its `#[no_mangle]`
//! functions, so its dylibs export every Rust symbol of every crate (over 2,000 besides the 34
//! fmi2 functions; even with fat LTO the unwinder's personality, a std static and two linker
//! symbols remain). ld64.lld honours the list and signs the arm64 slice ad hoc, as macOS on
//! Apple silicon requires.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::package::target_dir;
use crate::toolchain::{cargo, venv_tool};

/// The two slices of the universal binary: Intel and Apple silicon.
pub const SLICES: [&str; 2] = ["x86_64-apple-darwin", "aarch64-apple-darwin"];

/// Where the universal libraries are written: `<target>/darwin64/<profile>/`.
pub const OUTPUT_FOLDER: &str = "darwin64";

/// Builds `packages` for both slices and writes `lib<name>.dylib` for each of `libraries` as a
/// universal binary.
pub fn build(packages: &[&str], libraries: &[&str], release: bool) -> Result<()> {
    let sdk = write_sdk(&target_dir().join("darwin-sdk"))?;
    let lld = rust_lld()?;
    let mut command = Command::new(cargo());
    command
        .current_dir(crate::workspace_root())
        .args(["build", "--quiet"])
        .env("SDKROOT", &sdk)
        .env("CARGO_ENCODED_RUSTFLAGS", encoded_rustflags());
    for slice in SLICES {
        command.args(["--target", slice]).env(
            format!(
                "CARGO_TARGET_{}_LINKER",
                slice.to_uppercase().replace('-', "_")
            ),
            &lld,
        );
    }
    if release {
        command.arg("--release");
    }
    for package in packages {
        command.args(["--package", package]);
    }
    let status = command
        .status()
        .with_context(|| format!("running {command:?}"))?;
    if !status.success() {
        bail!(
            "building the FMU libraries for darwin64 failed ({status}); if a Rust target is \
             missing: rustup target add {}",
            SLICES.join(" ")
        );
    }
    let profile = if release { "release" } else { "debug" };
    for library in libraries {
        merge(library, profile)?;
    }
    Ok(())
}

/// The user's RUSTFLAGS, if any, and the linker flavour: rustc cannot tell from the name
/// `rust-lld` that it is to speak ld64's command line. (CARGO_ENCODED_RUSTFLAGS wins over
/// RUSTFLAGS, so the user's flags are carried over.)
fn encoded_rustflags() -> String {
    let mut flags: Vec<String> = std::env::var("RUSTFLAGS")
        .unwrap_or_default()
        .split_whitespace()
        .map(str::to_owned)
        .collect();
    flags.push("-Clinker-flavor=ld64.lld".to_owned());
    flags.join("\u{1f}")
}

/// The universal `lib<library>.dylib` from the two slices Cargo wrote.
fn merge(library: &str, profile: &str) -> Result<()> {
    let file = format!("lib{library}.dylib");
    let mut fat = fat_macho::FatWriter::new();
    for slice in SLICES {
        let thin = target_dir().join(slice).join(profile).join(&file);
        fat.add_file(&thin).map_err(|e| {
            anyhow::anyhow!("adding {} to the universal binary: {e}", thin.display())
        })?;
    }
    let out_dir = target_dir().join(OUTPUT_FOLDER).join(profile);
    std::fs::create_dir_all(&out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let out = out_dir.join(&file);
    fat.write_to_file(&out)
        .map_err(|e| anyhow::anyhow!("writing {}: {e}", out.display()))
}

/// The `rust-lld` of the toolchain that builds (`rustc --print sysroot`), which every rustup
/// toolchain ships.
fn rust_lld() -> Result<PathBuf> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let print = |what: &str| -> Result<String> {
        let output = Command::new(&rustc)
            .args(["--print", what])
            .output()
            .with_context(|| format!("running rustc --print {what}"))?;
        Ok(String::from_utf8_lossy(&output.stdout).trim().to_owned())
    };
    let lld = PathBuf::from(print("sysroot")?)
        .join("lib")
        .join("rustlib")
        .join(print("host-tuple")?)
        .join("bin")
        .join("rust-lld");
    if !lld.is_file() {
        bail!(
            "{} is missing (it comes with every rustup toolchain)",
            lld.display()
        );
    }
    Ok(lld)
}

/// A minimal macOS SDK in `dir`: `SDKSettings.json` and the link stubs of libSystem (also as
/// libc and libm, which rustc names too), made from the ones the `ziglang` package ships.
fn write_sdk(dir: &Path) -> Result<PathBuf> {
    let zig_darwin = zig_lib_dir()?.join("libc").join("darwin");
    let stub_path = zig_darwin.join("libSystem.tbd");
    let stub = std::fs::read_to_string(&stub_path)
        .with_context(|| format!("reading {}", stub_path.display()))?;
    let stub = for_llvm(&stub);
    let lib = dir.join("usr").join("lib");
    std::fs::create_dir_all(&lib).with_context(|| format!("creating {}", lib.display()))?;
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        write_if_changed(&lib.join(name), stub.as_bytes())?;
    }
    let settings = std::fs::read(zig_darwin.join("SDKSettings.json"))
        .context("reading the ziglang package's SDKSettings.json")?;
    write_if_changed(&dir.join("SDKSettings.json"), &settings)?;
    Ok(dir.to_path_buf())
}

/// Rewriting a file cargo does not track is harmless, but an unchanged one keeps its time.
fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<()> {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// The `lib` folder of the `ziglang` package in the project's venv.
fn zig_lib_dir() -> Result<PathBuf> {
    let python = venv_tool("python3")?;
    let output = Command::new(&python)
        .args([
            "-c",
            "import os, ziglang; print(os.path.join(os.path.dirname(ziglang.__file__), 'lib'))",
        ])
        .output()
        .with_context(|| format!("running {}", python.display()))?;
    if !output.status.success() {
        bail!(
            "{} has no ziglang package (pip install -r xtask/requirements.txt): {}",
            python.display(),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(PathBuf::from(
        String::from_utf8_lossy(&output.stdout).trim(),
    ))
}

/// The stub's `targets:` lists as LLVM's text-API reader takes them: without the `arm64e.x1`
/// variants it does not know, and with plain `arm64` beside `arm64e` (zig's linker treats the
/// two alike; ld64.lld matches the slice's architecture exactly).
pub fn for_llvm(stub: &str) -> String {
    let mut out = String::with_capacity(stub.len() + stub.len() / 8);
    let mut rest = stub;
    while let Some(start) = rest.find("targets:") {
        let Some(open) = rest[start..].find('[').map(|i| start + i) else {
            break;
        };
        let Some(close) = rest[open..].find(']').map(|i| open + i) else {
            break;
        };
        out.push_str(&rest[..start]);
        out.push_str("targets: [ ");
        out.push_str(&rewrite_targets(&rest[open + 1..close]).join(", "));
        out.push_str(" ]");
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

fn rewrite_targets(list: &str) -> Vec<&str> {
    let mut targets = Vec::new();
    for target in list
        .split([',', ' ', '\n', '\r', '\t'])
        .filter(|t| !t.is_empty())
    {
        if target.contains(".x1-") {
            continue;
        }
        if target == "arm64e-macos" {
            targets.push("arm64-macos");
        }
        targets.push(target);
    }
    targets
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stub_targets_gain_arm64_and_lose_the_unknown_variants() {
        let stub = "targets:         [ x86_64-macos, arm64e-macos, \n   arm64e.x1-macos ]\n\
                    exports:\n  - targets: [ x86_64-maccatalyst, arm64e.x1-maccatalyst ]\n";
        assert_eq!(
            for_llvm(stub),
            "targets: [ x86_64-macos, arm64-macos, arm64e-macos ]\n\
             exports:\n  - targets: [ x86_64-maccatalyst ]\n"
        );
    }
}
