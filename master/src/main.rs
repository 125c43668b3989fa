//! `qcar`: import FMI 2.0 Co-Simulation FMUs, couple them and run experiments.

use clap::{Parser, Subcommand};
use master::cli;

#[derive(Debug, Parser)]
#[command(
    name = "qcar",
    version,
    about = "FMI 2.0 co-simulation master for quarter-car experiments"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Show the model description of an FMU (like `fmpy info`).
    Info(cli::info::Args),
    /// Check an FMU's model description against the FMI 2.0 rules.
    Validate(cli::validate::Args),
    /// Simulate one FMU (like `fmpy simulate`).
    Simulate(cli::simulate::Args),
    /// Run a co-simulation experiment file (TOML).
    Run(cli::run::Args),
    /// Reproduce the thesis's Chapter 4: every run, figure, metric and a report.
    Thesis(cli::thesis::Args),
    /// Design controller gains (LQR) as the controller FMU does.
    Design(cli::design::Args),
    /// Write an experiment as an SSP 1.0 archive (SSD, FMUs, SSV start values, road inputs).
    ExportSsp(cli::export_ssp::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Info(args) => cli::info::run(args),
        Command::Validate(args) => cli::validate::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Run(args) => cli::run::run(args),
        Command::Thesis(args) => cli::thesis::run(args),
        Command::Design(args) => cli::design::run(args),
        Command::ExportSsp(args) => cli::export_ssp::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) if error.downcast_ref::<cli::EndedEarly>().is_some() => {
            master::eprintln_or_drop!("qcar: {error}");
            std::process::ExitCode::from(2)
        }
        Err(error) => {
            master::eprintln_or_drop!("error: {}", chain(&error));
            std::process::ExitCode::FAILURE
        }
    }
}

/// The error and its causes, each cause only once: many error types repeat their cause in their
/// own message, and printing both says everything twice.
fn chain(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain() {
        let message = cause.to_string();
        if !text.contains(&message) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&message);
        }
    }
    text
}
