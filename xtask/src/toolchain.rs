//! The cross builds of the FMU libraries: `cargo zigbuild` (zig of the project's venv,
//! `xtask/requirements.txt`) for linux64's glibc floor, `cargo build` with mingw-w64 for win64,
//! and the tools darwin.rs's rust-lld link for darwin64 uses.
//!
//! The tools are looked for before a build starts, so a machine without them gets one message
//! naming what to install instead of a linker error half-way through.

use anyhow::{Context, Result, bail};
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::Command;

use crate::platform::Platform;
use crate::workspace::workspace_root;

/// What to install when a cross tool is missing.
pub const INSTALL_HINT: &str = "run `bash .ci/run` once, or install by hand: \
    `python3 -m venv .venv && .venv/bin/pip install -r xtask/requirements.txt` (zig, \
    cargo-zigbuild), `apt-get install gcc-mingw-w64-x86-64` (win64), `rustup target add \
    x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin`; or build fewer platforms \
    with --platform";

/// The mingw-w64 gcc that rustc's `x86_64-pc-windows-gnu` target links with.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

/// Builds `packages` (cdylib crates) for `platform` with cargo alone; darwin64 is linked by
/// `darwin::build`, which uses the tools of this module.
pub fn build(platform: Platform, packages: &[&str], release: bool) -> Result<()> {
    let mut command = match platform {
        Platform::Darwin64 => bail!("darwin64 is built by darwin::build, not by cargo alone"),
        Platform::Linux64 => zigbuild_command()?,
        Platform::Win64 => mingw_command()?,
    };
    command
        .current_dir(workspace_root())
        .args(["--quiet", "--target", platform.target()]);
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
            "building the FMU libraries for {platform} ({}) failed ({status}); if the Rust \
             target is missing: rustup target add {}",
            platform.target(),
            platform.rust_targets().join(" ")
        );
    }
    Ok(())
}

/// `cargo build`, after checking that mingw-w64's linker is installed.
fn mingw_command() -> Result<Command> {
    if find_on_path(MINGW_GCC).is_none() {
        bail!("{MINGW_GCC} (the win64 linker) is not installed: {INSTALL_HINT}");
    }
    let mut command = Command::new(cargo());
    command.arg("build");
    Ok(command)
}

/// `cargo-zigbuild zigbuild`, told which Python runs the pinned `ziglang` package (it looks for
/// `python3 -m ziglang` before a `zig` on PATH).
fn zigbuild_command() -> Result<Command> {
    let zigbuild = venv_tool("cargo-zigbuild")?;
    let mut command = Command::new(&zigbuild);
    command.arg("zigbuild").env("CARGO", cargo());
    if let Ok(python) = venv_tool("python3") {
        command.env("CARGO_ZIGBUILD_PYTHON_PATH", python);
    }
    Ok(command)
}

/// A program of the project's venv (`.venv/bin/<name>`), else one on PATH.
pub fn venv_tool(name: &str) -> Result<PathBuf> {
    let venv = workspace_root().join(".venv").join("bin").join(name);
    if venv.is_file() {
        return Ok(venv);
    }
    find_on_path(name).with_context(|| {
        format!(
            "{name} is neither in {} nor on PATH: {INSTALL_HINT}",
            venv.display()
        )
    })
}

/// The cargo running this xtask.
pub fn cargo() -> OsString {
    std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into())
}

/// The first `name` in a folder of PATH.
pub fn find_on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
}
