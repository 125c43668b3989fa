//! `qcar dcp-slave FMU --bind HOST:PORT`: serves any FMI 2.0 Co-Simulation FMU as a DCP 1.0
//! slave over UDP (NRT and SRT), its slave description generated from the model description,
//! with the fail-safe of a test rig: when the inputs stop arriving it holds the last value for
//! `--hold-ms`, ramps each `--safe-value` input to its safe value over `--ramp-ms`, and after
//! `--stop-ms` stops stepping (ERROR_HANDLING).

use std::net::{SocketAddr, UdpSocket};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, bail};

use dcp::dcpx::Causality;
use dcp::slave::server::{Ended, Server};
use dcp::slave::{FailSafe, Model, ModelFactory, Slave};
use engine::dcp::fmu_slave::{FmuModel, describe};
use engine::importer::InstanceOptions;
use engine::loader::Loader;

/// Arguments of `qcar dcp-slave`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The FMU: a .fmu archive or an unpacked FMU folder.
    pub fmu: PathBuf,
    /// The control endpoint (IPv4 HOST:PORT; port 0 picks a free one).
    #[arg(long, value_name = "HOST:PORT")]
    pub bind: SocketAddr,
    /// Write the slave description (.dcpx) a master needs, then serve.
    #[arg(long, value_name = "FILE.dcpx")]
    pub write_description: Option<PathBuf>,
    /// Start values (parameters too) as NAME VALUE pairs, set on every instance.
    #[arg(long, num_args = 2.., value_names = ["NAME", "VALUE"])]
    pub start_values: Vec<String>,
    /// Serve one session, then exit (after STC_deregister, or 1 s after an error).
    #[arg(long)]
    pub once: bool,
    /// An input's safe value (NAME VALUE pairs): where the fail-safe ramps it.
    #[arg(long, num_args = 2.., value_names = ["NAME", "VALUE"])]
    pub safe_value: Vec<String>,
    /// Fail-safe: hold the last input this long after the last packet, ms.
    #[arg(long, default_value_t = 3.0)]
    pub hold_ms: f64,
    /// Fail-safe: then ramp to the safe values over this long, ms.
    #[arg(long, default_value_t = 10.0)]
    pub ramp_ms: f64,
    /// Fail-safe: stop stepping (ERROR_HANDLING) this long after the last packet, ms.
    #[arg(long, default_value_t = 100.0)]
    pub stop_ms: f64,
}

fn millis(name: &str, value: f64) -> anyhow::Result<Duration> {
    if !(value.is_finite() && value >= 0.0) {
        bail!("--{name} must be a number of milliseconds >= 0, not {value}");
    }
    Ok(Duration::from_secs_f64(value / 1e3))
}

/// Runs `qcar dcp-slave`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if !args.safe_value.len().is_multiple_of(2) {
        bail!(
            "--safe-value takes NAME VALUE pairs, got {} words",
            args.safe_value.len()
        );
    }
    let loader = Loader::default();
    let fmu = loader.open(&args.fmu)?;
    let name = fmu.co_simulation()?.model_identifier.clone();
    let socket = UdpSocket::bind(args.bind)
        .with_context(|| format!("cannot bind the control endpoint {}", args.bind))?;
    let control = socket.local_addr()?;
    let (desc, bindings) = describe(fmu.description(), control);
    let mut failsafe = FailSafe {
        hold: millis("hold-ms", args.hold_ms)?,
        ramp: millis("ramp-ms", args.ramp_ms)?,
        stop: millis("stop-ms", args.stop_ms)?,
        safe_values: Vec::new(),
    };
    for pair in args.safe_value.chunks_exact(2) {
        let var = desc
            .variables
            .iter()
            .find(|v| v.name == pair[0] && v.causality == Causality::Input)
            .with_context(|| format!("--safe-value: {:?} is not an input of {name}", pair[0]))?;
        let value: f64 = pair[1]
            .parse()
            .with_context(|| format!("--safe-value {}: {:?} is not a number", pair[0], pair[1]))?;
        failsafe.safe_values.push((var.value_reference, value));
    }
    if let Some(path) = &args.write_description {
        std::fs::write(path, desc.write())
            .with_context(|| format!("cannot write the slave description {}", path.display()))?;
    }
    let options = InstanceOptions::default();
    let pairs = args.start_values.clone();
    let fmu_for_runs = Arc::clone(&fmu);
    let instance_name = name.clone();
    let mut factory: ModelFactory = Box::new(move || {
        let mut instance = fmu_for_runs
            .instantiate_participant(&instance_name, &options)
            .map_err(|e| e.to_string())?;
        super::simulate::apply_start_values(&mut *instance, &instance_name, &pairs)
            .map_err(|e| format!("{e:#}"))?;
        Ok(Box::new(FmuModel::new(instance, bindings.clone())) as Box<dyn Model>)
    });
    // Fail now, not at the first STC_initialize, if the FMU or its start values are wrong.
    factory().map_err(anyhow::Error::msg)?.stop();
    let inputs = desc
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .count();
    crate::eprintln_or_drop!(
        "qcar dcp-slave: {name} (uuid {}) on {control}: {inputs} inputs, {} outputs; NRT and \
         SRT; fail-safe hold {} ms, ramp {} ms, stop {} ms{}",
        desc.uuid,
        desc.variables.len() - inputs,
        args.hold_ms,
        args.ramp_ms,
        args.stop_ms,
        args.write_description
            .as_ref()
            .map_or(String::new(), |p| format!(
                "; description in {}",
                p.display()
            ))
    );
    let mut slave = Slave::new(desc, failsafe, factory);
    let mut server = Server::new(socket)?;
    let ended = server.serve(&mut slave, args.once, &mut |message| {
        crate::eprintln_or_drop!("qcar dcp-slave: {message}");
    });
    let stats = slave.stats();
    crate::eprintln_or_drop!(
        "qcar dcp-slave: {} DAT received ({} gaps, {} stale, {} dropped), {} NACKs sent, {} SRT \
         ticks ({} late, {} without the input of the point before)",
        stats.dat_received,
        stats.dat_gaps,
        stats.dat_stale,
        stats.dat_dropped,
        stats.nacks,
        stats.ticks,
        stats.late_ticks,
        stats.late_inputs
    );
    match ended {
        Ended::Error(message) => bail!("the session ended in ERROR_HANDLING: {message}"),
        Ended::Deregistered | Ended::Stopped => Ok(()),
    }
}
