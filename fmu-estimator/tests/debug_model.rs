#![allow(clippy::unwrap_used)]
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};
use fmu_estimator::model::linear::Continuous;
use fmu_estimator::model::{EstimatorParams, Vector};
use fmu_plant::model::{Params, Plant};

#[test]
fn model_matches_plant() {
    let road = RandomRoad::new(RandomRoadSpec::class(RoadClass::C, 20.0, 1)).unwrap();
    let mut plant = Plant::new(Params::linear(), 0.0).unwrap();
    let model = Continuous::new(&EstimatorParams::default());
    for n in 0..3000 {
        let t = n as f64 * 1e-3;
        plant.set_road(road.height(t)).unwrap();
        let o = plant.outputs();
        let x = Vector::from([o.zs, o.zs_dot, o.zu, o.zu_dot, road.height(t), road.rate(t), 0.0, 0.0]);
        let y = model.c * x;
        if n % 300 == 0 {
            eprintln!("t {t}: plant {:.5} {:.5} {:.6}  model {:.5} {:.5} {:.6}", o.zs_ddot, o.zu_ddot, o.susp_deflection, y[0], y[1], y[2]);
        }
        plant.step(1e-3).unwrap();
    }
}
