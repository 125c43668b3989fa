//! `cargo xtask fmu [--platform LIST] [--debug] [--out-dir DIR] [--extra-binary [FMU:]PLATFORM=PATH ...]`

use anyhow::{Context, Result, bail};
use std::path::PathBuf;
use xtask::{Options, build_fmus, platform};

const USAGE: &str = "\
usage: cargo xtask fmu [--platform LIST] [--debug] [--out-dir DIR]
                       [--extra-binary [FMU:]PLATFORM=PATH ...]

       cargo xtask bench [--quick] [--repeats N] [--no-python] [--markdown FILE]

Builds the FMU libraries and writes target/fmu/QuarterCar.fmu and target/fmu/SuspensionController.fmu,
each with binaries/linux64 (glibc 2.17 floor), binaries/win64 and binaries/darwin64 (x86_64 + arm64).
  --platform LIST             build only these platforms, e.g. linux64 or linux64,win64 (default: all)
  --debug                     package debug builds instead of release builds
  --out-dir DIR               write the .fmu files to DIR (default: target/fmu)
  --extra-binary [FMU:]PLATFORM=PATH
                              add a binary built elsewhere, e.g. win64=build/QuarterCar.dll or
                              SuspensionController:darwin64=out/SuspensionController.dylib
                              (FMU defaults to the file's stem); it replaces a built binary of
                              the same platform

bench measures the master, the FMUs and fmpy side by side (see BENCHMARKS.md).";

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("fmu") => {}
        Some("bench") => return xtask::bench::main(args),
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
