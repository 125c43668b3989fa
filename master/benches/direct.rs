//! `direct STOP`: the skyhook experiment's physics (0.1 m up at 1 s, down at 25 s, 1 ms,
//! nonlinear plant, kb = -15000) with the model crates called as libraries in a plain loop, in
//! the master's Gauss-Seidel order, without FFI or master: the limit a master can approach, and
//! the denominator of `cargo xtask bench`'s master-overhead ratio. Prints `key value` lines.
//!
//! The target needs the `direct-bench` feature, so a plain `cargo bench` skips it.

// A benchmark is no FMI entry point: a failure here may unwrap.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;
use std::time::Instant;

use fmu_controller::controller::{Controller, ControllerParams};
use fmu_controller::laws::{Measurements, Skyhook};
use fmu_plant::model::{Params, Plant};

const STEP: f64 = 1e-3;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    match words.as_slice() {
        ["direct", stop] => direct(stop.parse().expect("STOP in s")),
        // `cargo bench` passes `--bench`: a short run.
        _ => direct(5.0),
    }
}

/// The thesis road: up 0.1 m at 1 s, down again at 25 s (the value after the jump at the edge).
fn road(t: f64) -> f64 {
    let mut z = 0.0;
    if t >= 1.0 {
        z += 0.1;
    }
    if t >= 25.0 {
        z -= 0.1;
    }
    z
}

fn direct(stop: f64) {
    let steps = (stop / STEP).round() as u64;
    let mut plant = Plant::new(Params::default(), 0.0).unwrap();
    let params = ControllerParams::with_law(Skyhook { kb: -15000.0 });
    let mut controller = Controller::new(params).unwrap();
    let cpu_started = cpu_ns();
    let started = Instant::now();
    let mut peak: f64 = 0.0;
    for n in 0..=steps {
        let t = n as f64 * STEP;
        plant.set_road(road(t)).unwrap();
        let y = plant.outputs();
        controller
            .set_measurements(Measurements {
                susp_deflection: y.susp_deflection,
                zs_dot: y.zs_dot,
                tire_deflection: y.tire_deflection,
                zu_dot: y.zu_dot,
                zs: y.zs,
                zs_ddot: 0.0,
            })
            .unwrap();
        plant.set_force(controller.outputs().f).unwrap();
        // What a recorder would read at the point.
        peak = peak.max(black_box(plant.outputs()).zs_ddot.abs());
        if n == steps {
            break;
        }
        plant.step(STEP).unwrap();
        controller.step(STEP).unwrap();
    }
    let wall = started.elapsed().as_secs_f64();
    let cpu = (cpu_ns() - cpu_started) as f64 * 1e-9;
    println!("steps {steps}");
    println!("wall_s {wall}");
    println!("cpu_s {cpu}");
    println!("steps_per_s {}", steps as f64 / wall);
    println!("peak_zs_ddot {peak}");
}

/// CPU time of this (single) thread in ns (CLOCK_THREAD_CPUTIME_ID): with other work on the
/// cores, wall time measures the neighbours as much as this loop.
fn cpu_ns() -> u64 {
    use nix::time::{ClockId, clock_gettime};
    clock_gettime(ClockId::CLOCK_THREAD_CPUTIME_ID)
        .map(|t| t.tv_sec() as u64 * 1_000_000_000 + t.tv_nsec() as u64)
        .unwrap_or(0)
}
