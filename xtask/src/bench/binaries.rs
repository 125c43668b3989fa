//! The programs a bench run measures, built optimised in this invocation: the FMUs, `qcar`,
//! and the bench binaries of the model crates and the master.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::package::{Options, build_fmus, workspace_root};
use crate::platform::Platform;

/// Paths of everything measured.
#[derive(Debug, Clone)]
pub struct Binaries {
    pub plant_fmu: PathBuf,
    pub controller_fmu: PathBuf,
    pub qcar: PathBuf,
    /// The model crates in a plain loop (master/benches/direct.rs).
    pub direct: PathBuf,
    /// Sweeps through `master::sweep` (master/benches/throughput.rs).
    pub throughput: PathBuf,
    /// Plant cost and accuracy (fmu-plant/benches/cost.rs).
    pub plant_cost: PathBuf,
    /// Heap per instance (fmu-plant/benches/heap.rs, fmu-controller/benches/heap.rs).
    pub plant_heap: PathBuf,
    pub controller_heap: PathBuf,
}

/// Builds everything into the target folder (`$CARGO_TARGET_DIR` or `target`).
pub fn build(fmu_dir: &Path) -> Result<Binaries> {
    // The bench loads the FMUs on this machine: the other platforms' binaries would only cost
    // build time.
    let fmus = build_fmus(&Options {
        out_dir: Some(fmu_dir.to_path_buf()),
        platforms: vec![Platform::Linux64],
        fmi: vec![crate::version::FmiVersion::Fmi2],
        ..Options::default()
    })?;
    let fmu = |stem: &str| {
        fmus.iter()
            .find(|p| p.file_stem().is_some_and(|s| s == stem))
            .cloned()
            .with_context(|| format!("{stem}.fmu was not packaged"))
    };
    let built = cargo(&[
        "build",
        "--release",
        "-p",
        "master",
        "--bin",
        "qcar",
        "--bench",
        "throughput",
        "-p",
        "fmu-plant",
        "--bench",
        "cost",
        "--bench",
        "heap",
        "-p",
        "fmu-controller",
    ])?;
    // The model crates are plain libraries (the fmi2* symbols live in their `binary` crates),
    // so the direct loop links both without conflict.
    let direct = cargo(&[
        "build",
        "--release",
        "-p",
        "master",
        "--bench",
        "direct",
        "--features",
        "direct-bench",
    ])?;
    Ok(Binaries {
        plant_fmu: fmu("QuarterCar")?,
        controller_fmu: fmu("SuspensionController")?,
        qcar: executable(&built, "master", "qcar")?,
        direct: executable(&direct, "master", "direct")?,
        throughput: executable(&built, "master", "throughput")?,
        plant_cost: executable(&built, "fmu-plant", "cost")?,
        plant_heap: executable(&built, "fmu-plant", "heap")?,
        controller_heap: executable(&built, "fmu-controller", "heap")?,
    })
}

/// Runs cargo with JSON messages and returns them.
fn cargo(args: &[&str]) -> Result<String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let (before, after) = match args.iter().position(|a| *a == "--") {
        Some(i) => (&args[..i], &args[i..]),
        None => (args, &[][..]),
    };
    let output = Command::new(cargo)
        .current_dir(workspace_root())
        .args(before)
        .arg("--message-format=json-render-diagnostics")
        .args(after)
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("cannot run cargo")?;
    if !output.status.success() {
        bail!("cargo {} failed ({})", args.join(" "), output.status);
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// The executable of target `name` of `package` in cargo's JSON messages. The messages are
/// searched as text: the lines are cargo's own, one artifact per line.
fn executable(messages: &str, package: &str, name: &str) -> Result<PathBuf> {
    let package_marker = format!("/{package}#");
    let name_marker = format!("\"name\":\"{name}\"");
    messages
        .lines()
        .filter(|l| l.contains("\"reason\":\"compiler-artifact\""))
        .filter(|l| l.contains(&package_marker) && l.contains(&name_marker))
        .find_map(|l| {
            let rest = l.split_once("\"executable\":\"")?.1;
            let path = rest.split_once('"')?.0;
            Some(PathBuf::from(path))
        })
        .with_context(|| format!("cargo built no executable `{name}` of {package}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_executable_is_found_by_package_and_target_name() {
        let messages = concat!(
            r#"{"reason":"compiler-artifact","package_id":"path+file:///w/fmu-plant#0.1.0","#,
            r#""target":{"name":"heap"},"executable":"/t/release/deps/heap-1"}"#,
            "\n",
            r#"{"reason":"compiler-artifact","package_id":"path+file:///w/fmu-controller#0.1.0","#,
            r#""target":{"name":"heap"},"executable":"/t/release/deps/heap-2"}"#,
            "\n"
        );
        assert_eq!(
            executable(messages, "fmu-controller", "heap").unwrap(),
            PathBuf::from("/t/release/deps/heap-2")
        );
        assert!(executable(messages, "master", "heap").is_err());
    }
}
