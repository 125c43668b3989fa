//! Runs the plant's hot path N times, for counting its instructions with callgrind (a figure
//! that does not depend on the machine's load), e.g.
//! `valgrind --tool=callgrind target/release/examples/stepcount linear 21000`, minus the
//! count at 1000 steps, over 20000. Cases: `linear`, `nonlinear` (a ringing plant stepped at
//! 1 ms with its inputs set and outputs read, as `benches/step.rs`), `thesis` (the thesis
//! road for N steps of 1 ms, events included).

// A measuring tool, no FMI entry point: a failure may unwrap.
#![allow(clippy::unwrap_used)]

use fmu_plant::model::{Params, Plant};
use std::hint::black_box;

fn main() {
    let which = std::env::args().nth(1).unwrap();
    let n: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let params = match which.as_str() {
        "linear" => Params::linear(),
        _ => Params::default(),
    };
    let mut plant = Plant::new(params, 0.0).unwrap();
    let mut peak: f64 = 0.0;
    if which == "thesis" {
        for k in 0..n {
            let zr = if (1_000..25_000).contains(&(k % 50_000)) {
                0.1
            } else {
                0.0
            };
            plant.set_road(zr).unwrap();
            plant.step(1e-3).unwrap();
            peak = peak.max(plant.outputs().zs_ddot.abs());
        }
    } else {
        plant.set_road(0.01).unwrap();
        plant.step(0.01).unwrap();
        for _ in 0..n {
            plant.set_road(black_box(0.01)).unwrap();
            plant.set_force(black_box(0.0)).unwrap();
            black_box(plant.step(black_box(1e-3)).unwrap());
            peak += black_box(plant.outputs().zs_ddot);
        }
    }
    println!("{peak}");
}
