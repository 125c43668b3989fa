//! `qcar map serve --db map.sqlite --bind 127.0.0.1:PORT`: the V2I service until Ctrl-C.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result};
use roadmap::server::RunningServer;

use super::MapOptions;
use crate::cli::interrupt;

/// Arguments of `qcar map serve`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map file (SQLite; made if missing).
    #[arg(long, value_name = "FILE")]
    pub db: PathBuf,
    /// Address and port to listen on (port 0: any free one, printed).
    #[arg(long, value_name = "ADDRESS:PORT", default_value = "127.0.0.1:8608")]
    pub bind: SocketAddr,
    #[command(flatten)]
    pub options: MapOptions,
}

/// Runs `qcar map serve`.
pub fn run(args: &Args) -> Result<()> {
    interrupt::install();
    let server = RunningServer::start(&args.db, args.bind, &args.options.options())
        .with_context(|| format!("serving {}", args.db.display()))?;
    // The address on standard output, flushed, so a script that started us can read the port.
    println!("serving {} on {}", args.db.display(), server.url());
    use std::io::Write as _;
    let _ = std::io::stdout().flush();
    crate::eprintln_or_drop!("Ctrl-C stops the server");
    while !interrupt::interrupted() {
        std::thread::sleep(Duration::from_millis(100));
    }
    server.stop().context("stopping the server")?;
    crate::eprintln_or_drop!("stopped");
    Ok(())
}
