//! `qcar map`: the road map and the V2I service (the `roadmap` crate) from the command line.
//!
//! Every subcommand but `serve` reaches the map through `roadmap::MapClient`, so `--db FILE`
//! and `--url http://HOST:PORT` run the same code.

mod csv;
pub mod demo;
pub mod export;
pub mod import;
pub mod serve;
pub mod show;

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use roadmap::store::Options;
use roadmap::{AlignConfig, MapClient};

/// Arguments of `qcar map`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

/// What to do with the map.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Upload passes from JSON (the service's schema) or CSV files.
    Import(import::Args),
    /// Write a road's fused profile as CSV.
    Export(export::Args),
    /// Summarise a road and plot its profile (true road if given, map, +-2 sigma band).
    Show(show::Args),
    /// Serve the map over HTTP (the V2I service).
    Serve(serve::Args),
    /// Fill a map from synthetic passes over an ISO 8608 road and measure it against the truth.
    Demo(demo::Args),
}

/// Runs `qcar map`.
pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        Command::Import(a) => import::run(a),
        Command::Export(a) => export::run(a),
        Command::Show(a) => show::run(a),
        Command::Serve(a) => serve::run(a),
        Command::Demo(a) => demo::run(a),
    }
}

/// Where the map is: a file or a server.
#[derive(Debug, Clone, clap::Args)]
pub struct MapAddress {
    /// The map file (SQLite; made if missing).
    #[arg(long, value_name = "FILE", conflicts_with = "url")]
    pub db: Option<PathBuf>,
    /// The map server, http://HOST:PORT.
    #[arg(long, value_name = "URL")]
    pub url: Option<String>,
}

/// How a map file aligns and lays out passes (ignored with --url: the server has its own).
#[derive(Debug, Clone, clap::Args)]
pub struct MapOptions {
    /// Search window of the alignment, +- m around the map's datum.
    #[arg(long, value_name = "M", default_value_t = AlignConfig::default().window)]
    pub window: f64,
    /// Smallest peak correlation (Pearson r) for a pass to be fused.
    #[arg(long, value_name = "R", default_value_t = AlignConfig::default().min_correlation)]
    pub min_correlation: f64,
    /// Smallest overlap of pass and map for an alignment, m.
    #[arg(long, value_name = "M", default_value_t = AlignConfig::default().min_overlap)]
    pub min_overlap: f64,
    /// Cell size of a new map file, m (an existing file keeps its own).
    #[arg(long, value_name = "M")]
    pub cell_size: Option<f64>,
}

impl MapOptions {
    pub fn options(&self) -> Options {
        Options {
            cell_size: self.cell_size,
            align: AlignConfig {
                window: self.window,
                min_correlation: self.min_correlation,
                min_overlap: self.min_overlap,
            },
            ..Options::default()
        }
    }
}

impl MapAddress {
    /// The file or the server as a client.
    pub fn connect(&self, options: &MapOptions) -> Result<Box<dyn MapClient>> {
        let address = match (&self.db, &self.url) {
            (Some(db), None) => db.display().to_string(),
            (None, Some(url)) => url.clone(),
            _ => bail!("give the map as --db FILE or --url http://HOST:PORT"),
        };
        roadmap::connect(&address, &options.options())
            .with_context(|| format!("opening the map {address}"))
    }
}

/// `--from`/`--to` as a range: both or neither.
pub fn range(from: Option<f64>, to: Option<f64>) -> Result<Option<(f64, f64)>> {
    match (from, to) {
        (Some(f), Some(t)) => Ok(Some((f, t))),
        (None, None) => Ok(None),
        _ => bail!("give both --from and --to (m), or neither for the whole road"),
    }
}
