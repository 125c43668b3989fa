//! `qcar export-ssp EXPERIMENT.toml OUT.ssp`: the experiment as an SSP 1.0 archive, for tools
//! that run SSPs (fmpy's `fmpy.ssp`, ecos) or build containers from them (fmucontainer).

use std::path::PathBuf;

use anyhow::Context;

use engine::experiment::Experiment;
use engine::ssp;

/// Arguments of `qcar export-ssp`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment file (TOML).
    pub experiment: PathBuf,
    /// The SSP archive to write.
    pub output: PathBuf,
    /// Stop time in s, instead of the experiment's stop_time.
    #[arg(long)]
    pub stop_time: Option<f64>,
}

/// Runs `qcar export-ssp`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut experiment = Experiment::read(&args.experiment)?;
    if let Some(stop) = args.stop_time {
        experiment.stop_time = stop;
    }
    let system = ssp::export(&experiment, &args.output)
        .with_context(|| format!("exporting {}", args.experiment.display()))?;
    let inputs: Vec<&str> = system.inputs.iter().map(|i| i.name.as_str()).collect();
    crate::eprintln_or_drop!(
        "wrote {}: {} component(s), {} connection(s){}",
        args.output.display(),
        system.components.len(),
        system.connections.len(),
        if inputs.is_empty() {
            String::new()
        } else {
            format!(
                "; system inputs {} sampled at every step in {}",
                inputs.join(", "),
                ssp::INPUTS_FILE
            )
        }
    );
    Ok(())
}
