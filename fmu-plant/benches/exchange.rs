//! fmi2SetReal of the plant's two inputs and fmi2GetReal of its Real outputs through the export
//! layer: the plant's share of a master's communication point, without the step.

// A benchmark is no FMI entry point: a failure here may unwrap.
#![allow(clippy::unwrap_used)]

#[path = "../../fmi-export/benches/support/exchange.rs"]
mod exchange;

use criterion::{Criterion, criterion_group, criterion_main};
use fmu_plant::QuarterCar;

fn plant(c: &mut Criterion) {
    let inputs = exchange::references::<QuarterCar>(&["zr", "F"]);
    let outputs = exchange::real_outputs::<QuarterCar>();
    exchange::exchange::<QuarterCar>(c, "plant", &inputs, &outputs);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50);
    targets = plant
}
criterion_main!(benches);
