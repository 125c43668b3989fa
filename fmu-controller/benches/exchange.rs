//! fmi2SetReal of the controller's six measurements and fmi2GetReal of its force through the
//! export layer: the controller's share of a master's communication point, without the step.

// A benchmark is no FMI entry point: a failure here may unwrap.
#![allow(clippy::unwrap_used)]

#[path = "../../fmi-export/benches/support/exchange.rs"]
mod exchange;

use criterion::{Criterion, criterion_group, criterion_main};
use fmu_controller::SuspensionController;

fn controller(c: &mut Criterion) {
    let measurements = exchange::references::<SuspensionController>(&[
        "susp_deflection",
        "zs_dot",
        "tire_deflection",
        "zu_dot",
        "zs",
        "zs_ddot",
    ]);
    let force = exchange::references::<SuspensionController>(&["F"]);
    exchange::exchange::<SuspensionController>(c, "controller", &measurements, &force);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50);
    targets = controller
}
criterion_main!(benches);
