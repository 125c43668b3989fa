//! `cargo xtask fmu [--fmi LIST] [--platform LIST] [--debug] [--out-dir DIR] [--extra-binary [FMU:]PLATFORM=PATH ...]`

use anyhow::{Context, Result, bail};
use std::path::PathBuf;
use xtask::{Options, build_fmus, platform, workspace_root};

const USAGE: &str = "\
usage: cargo xtask fmu [--fmi LIST] [--platform LIST] [--debug] [--out-dir DIR]
                       [--extra-binary [FMU:]PLATFORM=PATH ...]

       cargo xtask cross-check --out DIR [--platform LIST]

       cargo xtask bench [--quick] [--repeats N] [--no-python] [--markdown FILE] [--only PART,...]

Builds the FMU libraries and writes target/fmu/QuarterCar.fmu, target/fmu/SuspensionController.fmu
and target/fmu/RoadEstimator.fmu, each with binaries/linux64 (glibc 2.17 floor), binaries/win64 and binaries/darwin64 (x86_64 + arm64),
and their FMI 3.0 versions QuarterCar-fmi3.fmu, SuspensionController-fmi3.fmu and RoadEstimator-fmi3.fmu
with binaries/x86_64-linux, x86_64-windows, x86_64-darwin and aarch64-darwin.
  --fmi LIST                  write only these FMI versions: 2, 3 or 2,3 (default: both)
  --platform LIST             build only these platforms, e.g. linux64 or linux64,win64 (default: all)
  --debug                     package debug builds instead of release builds
  --out-dir DIR               write the .fmu files to DIR (default: target/fmu)
  --extra-binary [FMU:]PLATFORM=PATH
                              add a binary built elsewhere, e.g. win64=build/QuarterCar.dll or
                              SuspensionController:darwin64=out/SuspensionController.dylib
                              (FMU defaults to the file's stem); it replaces a built binary of
                              the same platform; an FMI 3.0 platform tuple (QuarterCar:aarch64-linux=...)
                              puts it into the -fmi3.fmu

cross-check writes DIR/fmus/2.0/cs/<platform>/qcar/<version>/<Model>/ for the FMI cross-check:
the packaged FMU, its inputs, the reference computed by qcar simulate, the options, a ReadMe and
the scripts that reproduce the reference.

bench measures the master, the FMUs and fmpy side by side (see BENCHMARKS.md).";

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("fmu") => {}
        Some("bench") => return xtask::bench::main(args),
        Some("cross-check") => return cross_check(args),
        Some("-h" | "--help") | None => {
            println!("{USAGE}");
            return Ok(());
        }
        Some(other) => bail!("unknown task `{other}`\n\n{USAGE}"),
    }
    let mut options = Options::default();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--debug" => options.release = false,
            "--fmi" => {
                options.fmi =
                    xtask::version::parse_list(&args.next().context("--fmi needs 2, 3 or 2,3")?)?
            }
            "--platform" => {
                options.platforms =
                    platform::parse_list(&args.next().context("--platform needs a list")?)?
            }
            "--out-dir" => {
                options.out_dir = Some(PathBuf::from(
                    args.next().context("--out-dir needs a folder")?,
                ))
            }
            "--extra-binary" => options.extra_binaries.push(
                args.next()
                    .context("--extra-binary needs [FMU:]PLATFORM=PATH")?
                    .parse()?,
            ),
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => bail!("unknown option `{other}`\n\n{USAGE}"),
        }
    }
    for fmu in build_fmus(&options)? {
        println!(
            "wrote {} ({} bytes)",
            fmu.display(),
            std::fs::metadata(&fmu)?.len()
        );
    }
    Ok(())
}

/// `cargo xtask cross-check --out DIR [--platform LIST]`: packages the FMUs, builds qcar and
/// writes the cross-check folders.
fn cross_check(mut args: impl Iterator<Item = String>) -> Result<()> {
    let mut out = None;
    let mut platforms = xtask::Platform::ALL.to_vec();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = Some(PathBuf::from(args.next().context("--out needs a folder")?)),
            "--platform" => {
                platforms = platform::parse_list(&args.next().context("--platform needs a list")?)?
            }
            other => bail!("unknown option `{other}`\n\n{USAGE}"),
        }
    }
    let out = out.context("cross-check needs --out DIR")?;
    let fmus = build_fmus(&Options {
        out_dir: Some(xtask::target_dir().join("cross-check-fmus")),
        platforms: platforms.clone(),
        fmi: vec![xtask::FmiVersion::Fmi2],
        ..Options::default()
    })?;
    let find = |stem: &str| {
        fmus.iter()
            .find(|p| p.file_stem().is_some_and(|s| s == stem))
            .cloned()
            .with_context(|| format!("{stem}.fmu was not packaged"))
    };
    let request = xtask::cross_check::Request {
        out,
        plant: find("QuarterCar")?,
        controller: find("SuspensionController")?,
        qcar: build_qcar()?,
        platforms,
    };
    for dir in xtask::cross_check::write(&request)? {
        println!("wrote {}", dir.display());
    }
    Ok(())
}

/// The release `qcar` of this checkout, which computes the references.
fn build_qcar() -> Result<PathBuf> {
    let status = std::process::Command::new(xtask::toolchain::cargo())
        .current_dir(workspace_root())
        .args([
            "build",
            "--quiet",
            "--release",
            "--package",
            "master",
            "--bin",
            "qcar",
        ])
        .status()
        .context("running cargo build for qcar")?;
    if !status.success() {
        bail!("building qcar failed ({status})");
    }
    Ok(xtask::target_dir().join("release").join("qcar"))
}
