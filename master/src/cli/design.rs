//! `qcar design lqr` and `qcar design preview`: the controller FMU's LQR and preview designs,
//! from the command line.
//!
//! The same library functions the controller runs at initialisation (`fmu_controller::lqr`,
//! `fmu_controller::laws::preview`), so the gains printed here are the gains the FMU will use
//! for the same parameters.

use anyhow::{Context, Result};
use fmu_controller::laws::preview::{PREVIEW_SAMPLES, Preview, design_preview};
use fmu_controller::lqr::{LqrDesign, LqrWeights, Vehicle, design_lqr};

/// Arguments of `qcar design`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub what: Design,
}

/// What to design.
#[derive(Debug, clap::Subcommand)]
pub enum Design {
    /// Full-state gains k1..k4 by LQR (cost on zs'', suspension and tire deflection, force).
    Lqr(LqrArgs),
    /// The preview law: the LQR gains k1..k4 and the feedforward gains on the road ahead.
    Preview(PreviewArgs),
}

/// The LQR design's arguments plus the road samples ahead; defaults are the controller FMU's.
#[derive(Debug, clap::Args)]
pub struct PreviewArgs {
    #[command(flatten)]
    pub lqr: LqrArgs,
    /// Number of road samples ahead (the FMU's law has 50: zr_ahead_0 .. zr_ahead_49).
    #[arg(long, default_value_t = PREVIEW_SAMPLES)]
    pub horizon: usize,
    /// Spacing of the road samples, s.
    #[arg(long, default_value_t = Preview::DEFAULT.preview_dt)]
    pub preview_dt: f64,
}

/// The design vehicle and weights; defaults are the controller FMU's.
#[derive(Debug, clap::Args)]
pub struct LqrArgs {
    /// Sprung mass, kg.
    #[arg(long)]
    pub ms: Option<f64>,
    /// Unsprung mass, kg.
    #[arg(long)]
    pub mu: Option<f64>,
    /// Suspension stiffness, N/m.
    #[arg(long)]
    pub ks: Option<f64>,
    /// Suspension damping, N.s/m.
    #[arg(long)]
    pub bs: Option<f64>,
    /// Tire stiffness, N/m.
    #[arg(long)]
    pub kt: Option<f64>,
    /// Tire damping, N.s/m.
    #[arg(long)]
    pub bt: Option<f64>,
    /// Weight on zs'' squared, s4/m2.
    #[arg(long)]
    pub q_acc: Option<f64>,
    /// Weight on (zs - zu) squared, 1/m2.
    #[arg(long)]
    pub q_susp: Option<f64>,
    /// Weight on (zu - zr) squared, 1/m2.
    #[arg(long)]
    pub q_tire: Option<f64>,
    /// Weight on F squared, 1/N2.
    #[arg(long)]
    pub r: Option<f64>,
}

/// Runs `qcar design`.
pub fn run(args: &Args) -> Result<()> {
    match &args.what {
        Design::Lqr(lqr) => print!("{}", lqr_report(lqr)?),
        Design::Preview(preview) => print!("{}", preview_report(preview)?),
    }
    Ok(())
}

/// The printed design: vehicle, weights, gains with units, and the closed-loop poles.
pub fn lqr_report(args: &LqrArgs) -> Result<String> {
    let (vehicle, weights) = inputs(args);
    let design = design_lqr(&vehicle, &weights).context("LQR design failed")?;
    Ok(design_text(&vehicle, &weights, &design))
}

/// The printed preview design: the LQR design's text, then the gain on each road sample ahead.
pub fn preview_report(args: &PreviewArgs) -> Result<String> {
    let (vehicle, weights) = inputs(&args.lqr);
    let design = design_preview(&vehicle, &weights, args.horizon, args.preview_dt)
        .context("preview design failed")?;
    let mut out = design_text(&vehicle, &weights, &design.lqr);
    let ahead = (args.horizon - 1) as f64 * args.preview_dt;
    out.push_str(&format!(
        "preview: {} road samples spaced {} s ({ahead:.4} s ahead); \
         F += preview_confidence * sum_j kp_j*zr_ahead_j:\n",
        args.horizon, args.preview_dt
    ));
    for (j, kp) in design.gains.iter().enumerate() {
        out.push_str(&format!(
            "  kp_{j} = {kp:+.6e} N/m   ({:.4} s ahead)\n",
            j as f64 * args.preview_dt
        ));
    }
    Ok(out)
}

/// Vehicle, weights, gains with units, closed-loop poles and the Riccati residual.
fn design_text(vehicle: &Vehicle, weights: &LqrWeights, design: &LqrDesign) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "vehicle: ms = {} kg, mu = {} kg, ks = {} N/m, bs = {} N.s/m, kt = {} N/m, bt = {} N.s/m\n",
        vehicle.ms, vehicle.mu, vehicle.ks, vehicle.bs, vehicle.kt, vehicle.bt
    ));
    out.push_str(&format!(
        "weights: q_acc = {} s4/m2, q_susp = {} 1/m2, q_tire = {} 1/m2, r = {} 1/N2\n",
        weights.q_acc, weights.q_susp, weights.q_tire, weights.r
    ));
    out.push_str("gains (F = k1*(zs-zu) + k2*zs' + k3*(zu-zr) + k4*zu'):\n");
    let units = ["N/m", "N.s/m", "N/m", "N.s/m"];
    for (i, (k, unit)) in design.k.iter().zip(units).enumerate() {
        out.push_str(&format!("  k{} = {k:.6e} {unit}\n", i + 1));
    }
    out.push_str("closed-loop poles:\n");
    for pole in &design.closed_loop_poles {
        let magnitude = pole.norm();
        out.push_str(&format!(
            "  {:+.6} {:+.6}i 1/s   (natural frequency {:.4} Hz, damping ratio {:.4})\n",
            pole.re,
            pole.im,
            magnitude / std::f64::consts::TAU,
            -pole.re / magnitude
        ));
    }
    out.push_str(&format!(
        "Riccati residual (relative): {:.3e}\n",
        design.riccati_residual
    ));
    out
}

fn inputs(args: &LqrArgs) -> (Vehicle, LqrWeights) {
    let v = Vehicle::default();
    let w = LqrWeights::default();
    let vehicle = Vehicle {
        ms: args.ms.unwrap_or(v.ms),
        mu: args.mu.unwrap_or(v.mu),
        ks: args.ks.unwrap_or(v.ks),
        bs: args.bs.unwrap_or(v.bs),
        kt: args.kt.unwrap_or(v.kt),
        bt: args.bt.unwrap_or(v.bt),
    };
    let weights = LqrWeights {
        q_acc: args.q_acc.unwrap_or(w.q_acc),
        q_susp: args.q_susp.unwrap_or(w.q_susp),
        q_tire: args.q_tire.unwrap_or(w.q_tire),
        r: args.r.unwrap_or(w.r),
    };
    (vehicle, weights)
}
