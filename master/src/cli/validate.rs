//! `qcar validate`: check an FMU's model description against the FMI 2.0 rules, like
//! `fmpy validate`. Every problem is printed; any error makes the command fail.

use std::path::PathBuf;

use anyhow::bail;
use modeldesc::Severity;

use engine::importer::Fmu;

/// Arguments of `qcar validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The FMU: a .fmu archive or an unpacked FMU folder.
    pub fmu: PathBuf,
}

/// Runs `qcar validate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let fmu = Fmu::open(&args.fmu)?;
    let problems = fmu.problems();
    if problems.is_empty() {
        println!("No problems found");
        return Ok(());
    }
    for problem in problems {
        println!("{problem}");
    }
    let errors = problems
        .iter()
        .filter(|p| p.severity == Severity::Error)
        .count();
    let warnings = problems.len() - errors;
    if errors > 0 {
        bail!(
            "{}: {errors} error(s) and {warnings} warning(s) found",
            args.fmu.display()
        );
    }
    println!("{warnings} warning(s), no errors");
    Ok(())
}
