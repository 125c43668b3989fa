//! Plant cost per communication step and accuracy per cost, for `cargo xtask bench` (issue 3's
//! benchmark paragraph, issue 7 item 6). Prints `key value` lines.
//!
//! Cost: ns per step at 1 ms as an FMU step does it (set road, set force, step, read outputs),
//! in CPU time of this thread (so other work on the machine does not count), the median of
//! repetitions, for the linear plant, the nonlinear plant between events, and a
//! step that holds a tire lift-off (timed on a clone of the plant taken just before it, the
//! clone's own cost measured apart and subtracted).
//!
//! Accuracy: the linear plant after a 0.1 m road step against an independent reference, a
//! classical RK4 of the same equations (physics.md) at 1 us, at several communication steps;
//! and the nonlinear plant against itself at 10 us (the result must not depend on the step).

// A benchmark is no FMI entry point: a failure here may unwrap.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;

use fmu_plant::model::{Params, Plant};

const REPEATS: usize = 7;

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let steps = if quick { 2_000 } else { 200_000 };
    println!("ns_per_step_linear {}", per_step(Params::linear(), steps));
    println!(
        "ns_per_step_nonlinear {}",
        per_step(Params::default(), steps)
    );
    println!(
        "ns_per_step_event {}",
        per_event_step(if quick { 200 } else { 20_000 })
    );
    for h in [1e-4, 1e-3, 1e-2, 2e-2, 5e-2] {
        let (error, ns) = linear_error(h);
        println!("linear_error h {h} max_abs_zs {error:e} ns_per_step {ns}");
    }
    for h in [1e-4, 1e-3, 1e-2, 5e-2] {
        let error = nonlinear_difference(h);
        println!("nonlinear_difference h {h} max_abs_zs {error:e}");
    }
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// A plant ringing after a 1 cm road step: no events, but real work in every step.
fn ringing(params: Params) -> Plant {
    let mut plant = Plant::new(params, 0.0).unwrap();
    plant.set_road(0.01).unwrap();
    plant.step(0.01).unwrap();
    plant
}

fn per_step(params: Params, steps: usize) -> f64 {
    let samples = (0..REPEATS)
        .map(|_| {
            let mut plant = ringing(params.clone());
            let started = cpu_ns();
            for _ in 0..steps {
                plant.set_road(black_box(0.01)).unwrap();
                plant.set_force(black_box(0.0)).unwrap();
                plant.step(black_box(1e-3)).unwrap();
                black_box(plant.outputs());
            }
            (cpu_ns() - started) as f64 / steps as f64
        })
        .collect();
    median(samples)
}

/// CPU time of this thread in ns (CLOCK_THREAD_CPUTIME_ID, nanoseconds).
fn cpu_ns() -> u64 {
    use nix::time::{ClockId, clock_gettime};
    clock_gettime(ClockId::CLOCK_THREAD_CPUTIME_ID)
        .map(|t| t.tv_sec() as u64 * 1_000_000_000 + t.tv_nsec() as u64)
        .unwrap_or(0)
}

/// The nonlinear plant one step before the wheel leaves the road after the 0.1 m down-step.
fn before_liftoff() -> Plant {
    let mut plant = Plant::new(Params::default(), 0.1).unwrap();
    plant.set_road(0.0).unwrap();
    loop {
        let mut probe = plant.clone();
        if probe.step(1e-3).unwrap().events > 0 {
            return plant;
        }
        plant.step(1e-3).unwrap();
    }
}

fn per_event_step(steps: usize) -> f64 {
    let start = before_liftoff();
    let timed = |with_step: bool| {
        let samples = (0..REPEATS)
            .map(|_| {
                let started = cpu_ns();
                for _ in 0..steps {
                    let mut plant = black_box(&start).clone();
                    if with_step {
                        plant.set_road(black_box(0.0)).unwrap();
                        plant.set_force(black_box(0.0)).unwrap();
                        assert!(plant.step(black_box(1e-3)).unwrap().events > 0);
                        black_box(plant.outputs());
                    }
                    black_box(plant);
                }
                (cpu_ns() - started) as f64 / steps as f64
            })
            .collect();
        median(samples)
    };
    let clone_only = timed(false);
    timed(true) - clone_only
}

/// The linear quarter car of physics.md in deviations from the static equilibrium (gravity
/// cancels), road held at `zr`: d/dt [zs, zu, vs, vu].
fn linear_rhs(p: &Params, x: [f64; 4], zr: f64) -> [f64; 4] {
    let [zs, zu, vs, vu] = x;
    let fs = p.vehicle.ks * (zu - zs);
    let fd = p.vehicle.bs * (vu - vs);
    let ft = p.vehicle.kt * (zr - zu) + p.vehicle.bt * (0.0 - vu);
    [
        vs,
        vu,
        (fs + fd) / p.vehicle.ms,
        (-fs - fd + ft) / p.vehicle.mu,
    ]
}

fn rk4(p: &Params, x: [f64; 4], zr: f64, h: f64) -> [f64; 4] {
    let add = |x: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| x[i] + s * k[i]);
    let k1 = linear_rhs(p, x, zr);
    let k2 = linear_rhs(p, add(x, k1, h / 2.0), zr);
    let k3 = linear_rhs(p, add(x, k2, h / 2.0), zr);
    let k4 = linear_rhs(p, add(x, k3, h), zr);
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Max |zs - zs_ref| over 2 s after a 0.1 m road step at t = 0, and the plant's ns per step.
fn linear_error(h: f64) -> (f64, f64) {
    const SPAN: f64 = 2.0;
    const FINE: f64 = 1e-6;
    let p = Params::linear();
    let points = (SPAN / h).round() as usize;
    let substeps = (h / FINE).round() as usize;
    // The step's tire-damper impulse: zu' jumps by bt*dz/mu.
    let mut x = [0.0, 0.0, 0.0, p.vehicle.bt * 0.1 / p.vehicle.mu];
    let mut reference = vec![x[0]];
    for _ in 0..points {
        for _ in 0..substeps {
            x = rk4(&p, x, 0.1, FINE);
        }
        reference.push(x[0]);
    }
    let started = cpu_ns();
    let mut plant = Plant::new(p, 0.0).unwrap();
    plant.set_road(0.1).unwrap();
    let mut error: f64 = (plant.outputs().zs - reference[0]).abs();
    for zs_ref in &reference[1..] {
        plant.step(h).unwrap();
        error = error.max((plant.outputs().zs - zs_ref).abs());
    }
    let ns = (cpu_ns() - started) as f64 / points as f64;
    (error, ns)
}

/// The nonlinear plant over 3 s after a 0.1 m down-step (lift-off and touchdown inside): max
/// |zs| difference at the points of step `h` from the same run at 10 us.
fn nonlinear_difference(h: f64) -> f64 {
    const SPAN: f64 = 3.0;
    const FINE: f64 = 1e-5;
    let run = |step: f64, every: usize| {
        let mut plant = Plant::new(Params::default(), 0.1).unwrap();
        plant.set_road(0.0).unwrap();
        let points = (SPAN / step).round() as usize;
        let mut zs = vec![plant.outputs().zs];
        for n in 1..=points {
            plant.step(step).unwrap();
            if n % every == 0 {
                zs.push(plant.outputs().zs);
            }
        }
        zs
    };
    let fine = run(FINE, (h / FINE).round() as usize);
    let coarse = run(h, 1);
    fine.iter()
        .zip(&coarse)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}
