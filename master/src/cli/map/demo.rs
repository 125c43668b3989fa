//! `qcar map demo`: issue 16's 10-pass run. Synthetic passes over an ISO 8608 road (the
//! engine's generator), each with one GNSS error of `--gnss-error` m forward or back and an
//! estimator-like height error (`roadmap::synthetic`), uploaded through the map client (a file,
//! `--url` a server, or `--serve` a server started here on 127.0.0.1), and the map measured
//! against the true road after every pass (`roadmap::evaluate`).

use std::net::SocketAddr;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};
use roadmap::evaluate::{Errors, Truth};
use roadmap::server::RunningServer;
use roadmap::synthetic::{SyntheticPass, gnss_offsets};

use super::{MapAddress, MapOptions, show};

/// Arguments of `qcar map demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub map: MapAddress,
    #[command(flatten)]
    pub options: MapOptions,
    /// Start a map server on 127.0.0.1 over the map file and upload through HTTP.
    #[arg(long, conflicts_with = "url")]
    pub serve: bool,
    /// Where the figures, CSVs and (without --db/--url) the map file go.
    #[arg(long, default_value = "results/map_demo")]
    pub output_dir: PathBuf,
    #[arg(long, default_value = "iso-c")]
    pub road: String,
    /// ISO 8608 class, A to H.
    #[arg(long, default_value = "C")]
    pub class: String,
    /// Length of the road and of every pass, m.
    #[arg(long, default_value_t = 1000.0)]
    pub length: f64,
    #[arg(long, default_value_t = 10)]
    pub passes: usize,
    /// GNSS error of every pass, m (forward or back at random).
    #[arg(long, default_value_t = 3.0)]
    pub gnss_error: f64,
    /// Standard deviation of the estimated heights, m.
    #[arg(long, default_value_t = 0.005)]
    pub sigma: f64,
    /// Correlation length of the height error, m (0: white).
    #[arg(long, default_value_t = 0.5)]
    pub correlation_length: f64,
    /// Distance between samples of a pass, m.
    #[arg(long, default_value_t = 0.02)]
    pub spacing: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Stretch of the figure, m (default: 30 m from the middle of the road).
    #[arg(long, num_args = 2, value_names = ["FROM", "TO"])]
    pub plot: Option<Vec<f64>>,
}

/// Runs `qcar map demo`.
pub fn run(args: &Args) -> Result<()> {
    let class = RoadClass::from_letter(&args.class)
        .with_context(|| format!("road class `{}` is not one of A to H", args.class))?;
    if !(args.length.is_finite() && args.length >= 100.0) || args.passes == 0 {
        bail!("the demo needs a road of at least 100 m and at least one pass");
    }
    std::fs::create_dir_all(&args.output_dir)
        .with_context(|| format!("making {}", args.output_dir.display()))?;
    let road = RandomRoad::new(RandomRoadSpec::class(class, 20.0, args.seed))?;
    let truth = |x: f64| road.height_at(x);
    let (mut client, server) = connect(args)?;
    crate::eprintln_or_drop!("map: {}", client.describe());
    let window = (2.0 * args.gnss_error).max(1.0);
    let sampled = Truth::sample(&truth, -window - 1.0, args.length + window + 1.0, 0.01);
    let range = (20.0, args.length - 20.0);
    let gnss = gnss_offsets(args.passes, args.gnss_error, args.seed);
    println!(
        "pass  GNSS error (m)  status      offset (m)  confidence  map shape RMS (mm)  map absolute RMS (mm)  map shift (m)"
    );
    let mut errors: Vec<Errors> = Vec::new();
    for (i, &error) in gnss.iter().enumerate() {
        let spec = SyntheticPass {
            vehicle_id: format!("demo-{i}"),
            time: 1.7e9 + 60.0 * i as f64,
            speed: 20.0,
            start: 0.0,
            length: args.length,
            spacing: args.spacing,
            sigma: args.sigma,
            correlation_length: args.correlation_length,
            gnss_offset: error,
            seed: args.seed.wrapping_mul(1000).wrapping_add(i as u64),
        };
        let receipt = client.upload(&args.road, &spec.synthesize(&truth))?;
        let profile = client.profile(&args.road, None)?;
        let e = sampled
            .errors(&profile, range, window)
            .context("the map has no cells to compare")?;
        println!(
            "{:>4}  {:>14.1}  {:<10}  {:>10}  {:>10}  {:>18.3}  {:>21.3}  {:>13.2}",
            i + 1,
            error,
            receipt.status.as_str(),
            receipt.offset.map_or("-".to_owned(), |o| format!("{o:.3}")),
            receipt
                .confidence
                .map_or("-".to_owned(), |c| format!("{c:.3}")),
            e.shape * 1e3,
            e.absolute * 1e3,
            e.shift
        );
        errors.push(e);
    }
    report(args, &gnss, &errors);
    let shift = errors.last().map_or(0.0, |e| e.shift);
    write_outputs(args, client.as_mut(), &truth, shift)?;
    if let Some(server) = server {
        server.stop().context("stopping the demo's server")?;
    }
    Ok(())
}

type Client = Box<dyn roadmap::MapClient>;

/// The map to fill: --url, --db, or a fresh file in the output folder; with --serve, behind a
/// server on 127.0.0.1.
fn connect(args: &Args) -> Result<(Client, Option<RunningServer>)> {
    if args.map.url.is_some() {
        return Ok((args.map.connect(&args.options)?, None));
    }
    let db = match &args.map.db {
        Some(db) => db.clone(),
        None => {
            let db = args.output_dir.join("map.sqlite");
            for suffix in ["", "-wal", "-shm"] {
                let file = PathBuf::from(format!("{}{suffix}", db.display()));
                if file.exists() {
                    std::fs::remove_file(&file)
                        .with_context(|| format!("removing {}", file.display()))?;
                }
            }
            db
        }
    };
    if args.serve {
        let server = RunningServer::start(
            &db,
            SocketAddr::from(([127, 0, 0, 1], 0)),
            &args.options.options(),
        )?;
        let client = roadmap::connect(&server.url(), &args.options.options())?;
        return Ok((client, Some(server)));
    }
    let address = MapAddress {
        db: Some(db),
        url: None,
    };
    Ok((address.connect(&args.options)?, None))
}

fn report(args: &Args, gnss: &[f64], errors: &[Errors]) {
    let (Some(one), Some(all)) = (errors.first(), errors.last()) else {
        return;
    };
    let n = errors.len();
    let mean = gnss.iter().sum::<f64>() / n as f64;
    println!(
        "\none pass: shape RMS {:.3} mm, absolute RMS {:.3} mm (its GNSS error {:.1} m)",
        one.shape * 1e3,
        one.absolute * 1e3,
        gnss[0]
    );
    println!(
        "{n} passes: shape RMS {:.3} mm ({:.3} of one pass; sigma/sqrt({n}) = {:.3} mm), absolute RMS {:.3} mm ({:.3} of one pass)",
        all.shape * 1e3,
        all.shape / one.shape,
        args.sigma / (n as f64).sqrt() * 1e3,
        all.absolute * 1e3,
        all.absolute / one.absolute
    );
    println!(
        "map position: off by {:.2} m; the mean GNSS error of its passes is {:.2} m",
        -all.shift, mean
    );
    println!(
        "at most half the error of one pass (shape RMS): {}",
        if all.shape <= 0.5 * one.shape {
            "yes"
        } else {
            "no"
        }
    );
}

/// The CSVs and two figures: the map where it is, and shifted by `shift` m onto the true road
/// (its shape).
fn write_outputs(
    args: &Args,
    client: &mut dyn roadmap::MapClient,
    truth: &dyn Fn(f64) -> f64,
    shift: f64,
) -> Result<()> {
    let dir = &args.output_dir;
    let profile = client.profile(&args.road, None)?;
    let map_csv = dir.join("map.csv");
    std::fs::write(&map_csv, super::csv::profile_csv(&profile))
        .with_context(|| format!("writing {}", map_csv.display()))?;
    let mut truth_csv = String::from("position_m,height_m\n");
    let points: Vec<(f64, f64)> = (0..=(args.length / 0.01).round() as usize)
        .map(|i| {
            let x = i as f64 * 0.01;
            (x, truth(x))
        })
        .collect();
    for (x, h) in &points {
        truth_csv.push_str(&format!("{x},{h}\n"));
    }
    let truth_path = dir.join("truth.csv");
    std::fs::write(&truth_path, truth_csv)
        .with_context(|| format!("writing {}", truth_path.display()))?;
    let middle = (args.length / 2.0).round();
    let plot = match args.plot.as_deref() {
        None => (middle, (middle + 30.0).min(args.length)),
        Some([from, to]) if from < to => (*from, *to),
        Some(_) => bail!("--plot takes FROM < TO, in m"),
    };
    let stretch = client.profile(&args.road, Some(plot))?;
    let title = format!(
        "ISO 8608 class {} road, the map after {} passes with {} m GNSS error",
        args.class.to_ascii_uppercase(),
        stretch.fused_passes,
        args.gnss_error
    );
    let figure = show::figure(&stretch, Some(&points), &title, Some(plot));
    for name in ["map_demo.png", "map_demo.svg"] {
        show::write_figure(&figure, &dir.join(name))?;
    }
    let mut shifted = stretch.clone();
    shifted.positions.iter_mut().for_each(|x| *x += shift);
    let title = format!("The same map moved by {shift:+.2} m onto the true road: its shape");
    let figure = show::figure(&shifted, Some(&points), &title, Some(plot));
    for name in ["map_demo_shape.png", "map_demo_shape.svg"] {
        show::write_figure(&figure, &dir.join(name))?;
    }
    println!(
        "wrote {}, {} and {}",
        map_csv.display(),
        truth_path.display(),
        dir.join("map_demo{,_shape}.png/.svg").display()
    );
    Ok(())
}
