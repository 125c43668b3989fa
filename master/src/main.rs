//! `qcar`: import FMI 2.0 Co-Simulation FMUs, couple them and run experiments.

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use master::cli;
use master::cli::exit;

#[derive(Debug, Parser)]
#[command(
    name = "qcar",
    version,
    about = "FMI 2.0 co-simulation master for quarter-car experiments",
    after_help = exit::HELP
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
    /// Plot a result CSV of `run` or `simulate` over time (PNG or SVG).
    Plot(cli::plot::Args),
    /// Reproduce the thesis's Chapter 4: every run, figure, metric and a report.
    Thesis(cli::thesis::Args),
    /// Design controller gains (LQR) as the controller FMU does.
    Design(cli::design::Args),
    /// Write an experiment as an SSP 1.0 archive (SSD, FMUs, SSV start values, road inputs).
    ExportSsp(cli::export_ssp::Args),
    /// Serve an FMU as a DCP 1.0 slave over UDP (NRT and SRT), failing safe.
    DcpSlave(cli::dcp_slave::Args),
    /// The road map and the V2I service: import, export, show, serve, demo.
    Map(cli::map::Args),
    /// A design study: many runs with parameters varied, one row of metrics each.
    Sweep(cli::sweep::Args),
    /// Merge the shards of a `sweep --shard I/N` into the table of the whole study.
    SweepMerge(cli::sweep::merge::Args),
    /// Plot a study's trade-off: a scatter with the Pareto front, or a carpet (PNG or SVG).
    SweepPlot(cli::sweep::plot::Args),
    /// The fleet study: K vehicles learn the road, previewing with the map of those before.
    Fleet(cli::fleet::Args),
}

/// The command line, every subcommand taking negative numbers as values (`--start-values kb
/// -15000`, `--r -1`, `-1.5e-3`), as fmpy does.
fn parse() -> Result<Cli, clap::Error> {
    let mut command = Cli::command().allow_negative_numbers(true);
    let names: Vec<String> = command
        .get_subcommands()
        .map(|s| s.get_name().to_owned())
        .collect();
    for name in names {
        command = command.mut_subcommand(name, |s| {
            let s = s.allow_negative_numbers(true).after_help(exit::HELP);
            let nested: Vec<String> = s
                .get_subcommands()
                .map(|n| n.get_name().to_owned())
                .collect();
            nested.into_iter().fold(s, |s, n| {
                s.mut_subcommand(n, |n| n.allow_negative_numbers(true))
            })
        });
    }
    let args = cli::numbers::plain_negative_numbers(std::env::args_os());
    Cli::from_arg_matches(&command.try_get_matches_from(args)?)
}

fn main() -> std::process::ExitCode {
    // The hidden child of an isolated FMU (engine::isolate): not a command for people.
    let mut raw = std::env::args_os().skip(1);
    if raw
        .next()
        .is_some_and(|a| a == engine::isolate::host::SUBCOMMAND)
    {
        return engine::isolate::host::main(raw);
    }
    let cli = match parse() {
        Ok(cli) => cli,
        Err(error) => return exit::usage(&error),
    };
    let result = match &cli.command {
        Command::Info(args) => cli::info::run(args),
        Command::Validate(args) => cli::validate::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Run(args) => cli::run::run(args),
        Command::Plot(args) => cli::plot::run(args),
        Command::Thesis(args) => cli::thesis::run(args),
        Command::Design(args) => cli::design::run(args),
        Command::ExportSsp(args) => cli::export_ssp::run(args),
        Command::DcpSlave(args) => cli::dcp_slave::run(args),
        Command::Map(args) => cli::map::run(args),
        Command::Sweep(args) => cli::sweep::run(args),
        Command::SweepMerge(args) => cli::sweep::merge::run(args),
        Command::SweepPlot(args) => cli::sweep::plot::run(args),
        Command::Fleet(args) => cli::fleet::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::from(exit::OK),
        Err(error) if error.downcast_ref::<cli::Interrupted>().is_some() => {
            master::eprintln_or_drop!("qcar: {error}");
            std::process::ExitCode::from(exit::INTERRUPTED)
        }
        Err(error) if error.downcast_ref::<cli::EndedEarly>().is_some() => {
            master::eprintln_or_drop!("qcar: {error}");
            std::process::ExitCode::from(exit::ENDED_EARLY)
        }
        Err(error) => {
            master::eprintln_or_drop!("error: {}", chain(&error));
            match crashed(&error) {
                true => std::process::ExitCode::from(exit::CRASHED),
                false => std::process::ExitCode::from(exit::ERROR),
            }
        }
    }
}

/// Whether the run ended because an isolated FMU's process died or hung.
fn crashed(error: &anyhow::Error) -> bool {
    use engine::algorithm::RunError;
    use engine::participant::ParticipantError;
    let is_crash = |e: &ParticipantError| matches!(e, ParticipantError::Crashed { .. });
    error.chain().any(|cause| {
        // The run's error holds the participant's boxed, so look through it as well.
        let run = match cause.downcast_ref::<RunError>() {
            Some(RunError::Participant { source, .. }) => is_crash(source),
            _ => false,
        };
        run || cause
            .downcast_ref::<ParticipantError>()
            .is_some_and(is_crash)
    })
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
