//! The default gains on the thesis's 0.1 m step scenario (road up 0.1 m at 1 s, down at 25 s,
//! 50 s long), on an independent linear quarter car written here: RK4 at 0.1 ms, the controller
//! sampled every 1 ms with zero-order hold, the tire damper's impulse at each road step applied
//! as the jump zu' += bt*dz/mu (physics.md).

// Test helpers outside #[test] functions may fail loudly too.
#![allow(clippy::expect_used)]

use fmu_controller::controller::{Controller, ControllerParams};
use fmu_controller::laws::{Law, Measurements, Skyhook};
use fmu_controller::lqr::{LqrWeights, Vehicle, design_lqr};

/// The default vehicle, which the default gains were designed for.
const V: Vehicle = Vehicle::DEFAULT;
const H_CTRL: f64 = 1e-3;
const SUBSTEPS: usize = 10;
const T_END_MS: usize = 50_000;

/// [zs, zs', zu, zu'] deviations from the static equilibrium.
type State = [f64; 4];

fn accelerations(x: &State, zr: f64, f: f64) -> (f64, f64) {
    let fs = V.ks * (x[2] - x[0]) + V.bs * (x[3] - x[1]);
    let ft = V.kt * (zr - x[2]) - V.bt * x[3];
    ((fs + f) / V.ms, (-fs - f + ft) / V.mu)
}

fn derivative(x: &State, zr: f64, f: f64) -> State {
    let (a_s, a_u) = accelerations(x, zr, f);
    [x[1], a_s, x[3], a_u]
}

fn rk4(x: &State, zr: f64, f: f64, dt: f64) -> State {
    let add = |a: &State, k: &State, s: f64| [0, 1, 2, 3].map(|i| a[i] + s * k[i]);
    let k1 = derivative(x, zr, f);
    let k2 = derivative(&add(x, &k1, dt / 2.0), zr, f);
    let k3 = derivative(&add(x, &k2, dt / 2.0), zr, f);
    let k4 = derivative(&add(x, &k3, dt), zr, f);
    [0, 1, 2, 3].map(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

fn road(step_ms: usize) -> f64 {
    if (1000..25_000).contains(&step_ms) {
        0.1
    } else {
        0.0
    }
}

/// Outcome of one run: peak |zs''|, RMS dynamic tire force over the 50 s, and the largest
/// |state| over the last second.
struct Run {
    peak_acc: f64,
    rms_tire: f64,
    final_state: f64,
}

fn simulate(params: ControllerParams) -> Run {
    let mut ctrl = Controller::new(params).expect("valid parameters");
    let mut x: State = [0.0; 4];
    let mut zr = 0.0;
    let mut f = 0.0;
    let mut peak_acc: f64 = 0.0;
    let mut final_state: f64 = 0.0;
    let mut tire_sq = 0.0;
    for k in 0..T_END_MS {
        let zr_new = road(k);
        x[3] += V.bt * (zr_new - zr) / V.mu;
        zr = zr_new;
        let acc_before = accelerations(&x, zr, f).0;
        let m = Measurements {
            susp_deflection: x[0] - x[2],
            zs_dot: x[1],
            tire_deflection: x[2] - zr,
            zu_dot: x[3],
            zs: x[0],
            zs_ddot: acc_before,
        };
        ctrl.set_measurements(m).expect("finite");
        f = ctrl.outputs().f;
        for _ in 0..SUBSTEPS {
            peak_acc = peak_acc.max(accelerations(&x, zr, f).0.abs());
            tire_sq += (V.kt * (zr - x[2]) - V.bt * x[3]).powi(2);
            x = rk4(&x, zr, f, H_CTRL / SUBSTEPS as f64);
        }
        ctrl.step(H_CTRL).expect("valid step");
        if k >= T_END_MS - 1000 {
            final_state = x.iter().fold(final_state, |a, v| a.max(v.abs()));
        }
    }
    let rms_tire = (tire_sq / (T_END_MS * SUBSTEPS) as f64).sqrt();
    Run {
        peak_acc,
        rms_tire,
        final_state,
    }
}

fn with_law(law: Law) -> ControllerParams {
    ControllerParams {
        law,
        ..ControllerParams::default()
    }
}

#[test]
fn default_laws_are_stable_and_beat_passive_on_the_thesis_step() {
    let passive = simulate(with_law(Law::Passive));
    println!(
        "passive: peak |zs''| = {:.4} m/s^2, RMS tire {:.1} N, final {:.2e}",
        passive.peak_acc, passive.rms_tire, passive.final_state
    );
    assert!(passive.final_state < 1e-4);
    for law in [Law::Skyhook, Law::FullState, Law::Lqr, Law::Pid] {
        let run = simulate(with_law(law));
        println!(
            "{}: peak |zs''| = {:.4} m/s^2 ({:.1} % of passive), RMS tire {:.1} N, final {:.2e}",
            law.name(),
            run.peak_acc,
            100.0 * run.peak_acc / passive.peak_acc,
            run.rms_tire,
            run.final_state
        );
        assert!(run.final_state < 1e-4, "{law:?} does not settle");
        assert!(
            run.peak_acc < passive.peak_acc,
            "{law:?} does not beat passive"
        );
    }
}

#[test]
fn full_state_defaults_are_the_rounded_default_lqr_design() {
    let design = design_lqr(&Vehicle::default(), &LqrWeights::default()).expect("design");
    let gains = ControllerParams::default().laws.full_state.to_array();
    println!("LQR default design: {design:?}");
    for (g, k) in gains.iter().zip(design.k) {
        assert!(
            (g - k).abs() <= 5e-3 * k.abs(),
            "{g} is not {k} rounded to 3 digits"
        );
    }
}

#[test]
fn skyhook_gain_trades_comfort_for_road_holding() {
    // Thesis 4.5: kb = -1000 ... -15000 lowers zs'' and loosens the tire's grip.
    let gains = [-1000.0, -4000.0, -7000.0, -15000.0];
    let runs: Vec<Run> = gains
        .into_iter()
        .map(|kb| simulate(ControllerParams::with_law(Skyhook { kb })))
        .collect();
    for (kb, run) in gains.iter().zip(&runs) {
        println!(
            "skyhook kb = {kb}: peak |zs''| = {:.3} m/s^2, RMS dynamic tire force = {:.1} N",
            run.peak_acc, run.rms_tire
        );
    }
    for pair in runs.windows(2) {
        assert!(pair[1].peak_acc < pair[0].peak_acc);
        assert!(pair[1].rms_tire > pair[0].rms_tire);
    }
}
