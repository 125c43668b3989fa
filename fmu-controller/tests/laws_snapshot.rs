//! Saving and restoring the controller mid-run (clone, and a serde round trip through postcard,
//! the binary format the FMU state uses) continues bit-identically, with the PID integrator, the
//! derivative filter, the rate limiter and the lag all carrying memory.

#![allow(clippy::expect_used)]

use fmu_controller::actuator::Actuator;
use fmu_controller::controller::{Controller, ControllerParams};
use fmu_controller::laws::pid::{Pid, PidMeasurement};
use fmu_controller::laws::{Law, Measurements};

fn inputs(k: usize) -> Measurements {
    let t = k as f64 * 1e-3;
    Measurements {
        susp_deflection: 0.02 * (7.0 * t).sin(),
        zs_dot: 0.3 * (3.0 * t).cos(),
        tire_deflection: -0.004 * (40.0 * t).sin(),
        zu_dot: 0.8 * (40.0 * t).cos(),
        zs: 0.05 * (3.0 * t).sin(),
        zs_ddot: 4.0 * (5.0 * t).sin(),
    }
}

fn step_size(k: usize) -> f64 {
    1e-3 * (1.0 + (k % 3) as f64 * 0.25)
}

/// Runs from sample `from` for `n` samples, returning the force bits seen at each.
fn run(c: &mut Controller, from: usize, n: usize) -> Vec<(u64, u64, bool)> {
    (from..from + n)
        .map(|k| {
            c.set_measurements(inputs(k)).expect("finite");
            let out = c.outputs();
            c.step(step_size(k)).expect("valid");
            (out.f.to_bits(), out.f_demand.to_bits(), out.saturated)
        })
        .collect()
}

#[test]
fn clone_and_serde_round_trip_continue_bit_identically() {
    let params = ControllerParams {
        semi_active: true,
        actuator: Actuator {
            f_max: 600.0,
            rate_max: 50_000.0,
            tau: 0.015,
        },
        ..ControllerParams::with_law(Pid {
            kp: 3000.0,
            ki: 2000.0,
            kd: 40.0,
            tf: 0.01,
            setpoint: 0.01,
            measurement: PidMeasurement::BodyVelocity,
        })
    };
    let mut original = Controller::new(params).expect("valid");
    run(&mut original, 0, 1234);
    assert!(original.pid_state().integral != 0.0 && original.pid_state().derivative != 0.0);

    let mut cloned = original.clone();
    let bytes = postcard::to_allocvec(&original).expect("serialize");
    let mut restored: Controller = postcard::from_bytes(&bytes).expect("deserialize");
    assert_eq!(restored, original);

    let reference = run(&mut original, 1234, 3000);
    assert!(reference.iter().any(|s| s.2), "the limits are exercised");
    assert!(reference.iter().any(|s| !s.2));
    assert_eq!(run(&mut cloned, 1234, 3000), reference);
    assert_eq!(run(&mut restored, 1234, 3000), reference);
}

#[test]
fn ideal_limits_survive_the_round_trip() {
    // Infinite f_max and rate_max (the defaults) must come back as infinities.
    let c = Controller::new(ControllerParams::default()).expect("valid");
    let bytes = postcard::to_allocvec(&c).expect("serialize");
    let back: Controller = postcard::from_bytes(&bytes).expect("deserialize");
    assert_eq!(back, c);
    assert!(back.params().actuator.f_max.is_infinite());
}

#[test]
fn reset_returns_to_rest() {
    let params = ControllerParams {
        law: Law::Pid,
        actuator: Actuator {
            tau: 0.01,
            ..Actuator::default()
        },
        ..Default::default()
    };
    let fresh = Controller::new(params).expect("valid");
    let mut c = fresh.clone();
    run(&mut c, 0, 500);
    assert_ne!(c, fresh);
    c.reset();
    assert_eq!(c, fresh);
}

#[test]
fn corrupt_states_are_refused() {
    let params = ControllerParams {
        law: Law::Pid,
        actuator: Actuator {
            f_max: 1000.0,
            tau: 0.01,
            ..Actuator::default()
        },
        ..Default::default()
    };
    let mut c = Controller::new(params).expect("valid");
    run(&mut c, 0, 10);
    let good = postcard::to_allocvec(&c).expect("serialize");
    // postcard writes an f64 as its 8 little-endian bytes: overwrite f_max = 1000 with NaN.
    let needle = 1000.0f64.to_le_bytes();
    let at = good
        .windows(8)
        .position(|w| w == needle)
        .expect("f_max in the blob");
    let mut forged = good.clone();
    forged[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(postcard::from_bytes::<Controller>(&forged).is_err());
    assert!(postcard::from_bytes::<Controller>(&good).is_ok());
    assert!(postcard::from_bytes::<Controller>(&good[..good.len() - 3]).is_err());
}
