//! The actuator chain (force limit, rate limit, lag) against closed forms, driven through the
//! controller with a skyhook demand F = kb*zs' (kb = -1000 N s/m, so the demand is -1000*zs').

#![allow(clippy::expect_used)]

use fmu_controller::actuator::{Actuator, SUPPLY_PRESSURE_PA, force_limit};
use fmu_controller::controller::{Controller, ControllerParams};
use fmu_controller::laws::{Measurements, Skyhook};
use proptest::prelude::*;

const KB: f64 = -1000.0;

fn skyhook_with(actuator: Actuator) -> Controller {
    Controller::new(ControllerParams {
        actuator,
        ..ControllerParams::with_law(Skyhook { kb: KB })
    })
    .expect("valid")
}

fn demand(c: &mut Controller, f_demand: f64) {
    let m = Measurements {
        zs_dot: f_demand / KB,
        ..Default::default()
    };
    c.set_measurements(m).expect("finite");
}

/// A step pattern with varying sizes, to exercise "the previous step size".
fn steps() -> Vec<f64> {
    (0..300)
        .map(|k| 1e-3 * (1.0 + (k % 5) as f64 * 0.5))
        .collect()
}

proptest! {
    #[test]
    fn force_limit_clips_symmetrically(f_demand in -5000.0..5000.0f64, f_max in 1.0..3000.0f64) {
        let mut c = skyhook_with(Actuator { f_max, ..Actuator::default() });
        demand(&mut c, f_demand);
        let out = c.outputs();
        let expected = if f_demand.abs() > f_max { f_max.copysign(f_demand) } else { f_demand };
        prop_assert!((out.f - expected).abs() <= 1e-9 * f_max);
        prop_assert!((out.f_demand - f_demand).abs() <= 1e-9 * f_demand.abs().max(1.0));
        prop_assert_eq!(out.saturated, f_demand.abs() > f_max * (1.0 + 1e-12));
    }
}

#[test]
fn rate_limit_ramps_at_rate_max_over_elapsed_time() {
    // Held demand D from t = 0: the force may change by rate_max*h_prev per sample, so at t_k it
    // is min(D, rate_max*t_k); at t_0 no time has elapsed and the force stays at rest (0).
    let (rate_max, d) = (20_000.0, 3000.0);
    let mut c = skyhook_with(Actuator {
        rate_max,
        ..Actuator::default()
    });
    let mut t = 0.0;
    for h in steps() {
        demand(&mut c, d);
        let out = c.outputs();
        let expected = d.min(rate_max * t);
        assert!(
            (out.f - expected).abs() <= 1e-9 * d,
            "t = {t}: {} vs {expected}",
            out.f
        );
        assert_eq!(out.saturated, expected < d);
        c.step(h).expect("valid");
        t += h;
    }
}

#[test]
fn rate_limit_applies_downwards_too() {
    let rate_max = 10_000.0;
    let mut c = skyhook_with(Actuator {
        rate_max,
        ..Actuator::default()
    });
    for _ in 0..100 {
        demand(&mut c, 500.0);
        c.step(1e-3).expect("valid");
    }
    demand(&mut c, -500.0);
    let f = c.outputs().f;
    assert!((f - (500.0 - rate_max * 1e-3)).abs() < 1e-9, "{f}");
}

#[test]
fn lag_is_exact_for_a_held_demand() {
    // tau*F' = D - F, F(0) = 0 has F(t) = D*(1 - exp(-t/tau)); the step-wise update is exact
    // for any step pattern.
    let (tau, d) = (0.02, 1500.0);
    let mut c = skyhook_with(Actuator {
        tau,
        ..Actuator::default()
    });
    let mut t: f64 = 0.0;
    for h in steps() {
        demand(&mut c, d);
        let out = c.outputs();
        let expected = d * (1.0 - (-t / tau).exp());
        assert!(
            (out.f - expected).abs() <= 1e-9 * d,
            "t = {t}: {} vs {expected}",
            out.f
        );
        assert_eq!(out.f_demand, d);
        c.step(h).expect("valid");
        t += h;
    }
}

#[test]
fn lag_output_does_not_feed_through_but_ideal_output_does() {
    let mut lagged = skyhook_with(Actuator {
        tau: 0.05,
        ..Actuator::default()
    });
    demand(&mut lagged, 800.0);
    lagged.step(0.01).expect("valid");
    demand(&mut lagged, 800.0);
    let f = lagged.outputs().f;
    demand(&mut lagged, -300.0);
    assert_eq!(lagged.outputs().f, f, "a lagged force is the lag's state");
    assert_eq!(lagged.outputs().f_demand, -300.0);

    let mut ideal = skyhook_with(Actuator::default());
    demand(&mut ideal, 800.0);
    assert_eq!(ideal.outputs().f, 800.0);
    demand(&mut ideal, -300.0);
    assert_eq!(
        ideal.outputs().f,
        -300.0,
        "an ideal force follows the inputs at once"
    );
}

#[test]
fn saturation_before_lag_bounds_the_lagged_force() {
    let (tau, f_max) = (0.01, 400.0);
    let mut c = skyhook_with(Actuator {
        tau,
        f_max,
        ..Actuator::default()
    });
    let mut t: f64 = 0.0;
    for _ in 0..200 {
        demand(&mut c, 5000.0);
        let expected = f_max * (1.0 - (-t / tau).exp());
        assert!((c.outputs().f - expected).abs() <= 1e-9 * f_max);
        assert!(c.outputs().saturated);
        c.step(1e-3).expect("valid");
        t += 1e-3;
    }
}

#[test]
fn force_limit_from_the_rig_supply() {
    assert!((SUPPLY_PRESSURE_PA - 13.79e6).abs() < 0.01e6);
    // 2000 psi on one square inch is 2000 lbf = 8896.4 N.
    let square_inch = 0.0254 * 0.0254;
    assert!((force_limit(SUPPLY_PRESSURE_PA, square_inch) - 2000.0 * 4.448_221_615).abs() < 1e-3);
}
