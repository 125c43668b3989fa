//! Each static law against its formula at random measurement points, through the `Controller`
//! (ideal actuator), with the signs of physics.md: +F on the body, -F on the wheel.

#![allow(clippy::expect_used)]

use fmu_controller::controller::{ConfigError, Controller, ControllerParams};
use fmu_controller::laws::pid::PidMeasurement;
use fmu_controller::laws::{FullState, Groundhook, Hybrid, Law, Measurements, Skyhook};
use proptest::prelude::*;

fn measurements() -> impl Strategy<Value = Measurements> {
    (
        -0.2..0.2f64,
        -2.0..2.0f64,
        -0.05..0.05f64,
        -3.0..3.0f64,
        -0.2..0.2f64,
        -30.0..30.0f64,
    )
        .prop_map(|(d, vs, t, vu, zs, acc)| Measurements {
            susp_deflection: d,
            zs_dot: vs,
            tire_deflection: t,
            zu_dot: vu,
            zs,
            zs_ddot: acc,
        })
}

fn force(params: ControllerParams, m: Measurements) -> f64 {
    let mut c = Controller::new(params).expect("valid");
    c.set_measurements(m).expect("finite");
    c.outputs().f
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #[test]
    fn full_state_is_eq_2_17(
        m in measurements(),
        k in prop::array::uniform4(-20000.0..20000.0f64),
    ) {
        let gains = FullState { k1: k[0], k2: k[1], k3: k[2], k4: k[3] };
        let p = ControllerParams::with_law(gains);
        let expected = k[0] * (m.susp_deflection) + k[1] * m.zs_dot
            + k[2] * m.tire_deflection + k[3] * m.zu_dot;
        prop_assert!(close(force(p, m), expected));
    }

    #[test]
    fn skyhook_is_eq_2_18_and_damps_the_body(m in measurements(), kb in -15000.0..-1.0f64) {
        let f = force(ControllerParams::with_law(Skyhook { kb }), m);
        prop_assert!(close(f, kb * m.zs_dot));
        // Power into the body F*zs' is never positive.
        prop_assert!(f * m.zs_dot <= 0.0);
    }

    #[test]
    fn groundhook_with_negative_gain_damps_the_wheel(m in measurements(), kg in -15000.0..-1.0f64) {
        let f = force(ControllerParams::with_law(Groundhook { kg }), m);
        let wheel_force = -f;
        prop_assert!(close(wheel_force, kg * m.zu_dot));
        prop_assert!(wheel_force * m.zu_dot <= 0.0);
    }

    #[test]
    fn hybrid_blends_skyhook_and_groundhook(
        m in measurements(),
        kb in -15000.0..0.0f64,
        kg in -15000.0..0.0f64,
        alpha in 0.0..=1.0f64,
    ) {
        let mut p = ControllerParams::with_law(Hybrid { alpha });
        p.laws.skyhook.kb = kb;
        p.laws.groundhook.kg = kg;
        let expected = alpha * kb * m.zs_dot - (1.0 - alpha) * kg * m.zu_dot;
        prop_assert!(close(force(p, m), expected));
    }

    #[test]
    fn semi_active_only_dissipates(
        m in measurements(),
        law_index in 0usize..7,
        k in prop::array::uniform4(-20000.0..20000.0f64),
        kb in -15000.0..15000.0f64,
        kg in -15000.0..15000.0f64,
    ) {
        let law = Law::ALL[law_index];
        let mut base = ControllerParams { law, ..Default::default() };
        base.laws.full_state = FullState { k1: k[0], k2: k[1], k3: k[2], k4: k[3] };
        base.laws.skyhook.kb = kb;
        base.laws.groundhook.kg = kg;
        let active = force(base, m);
        let semi = force(ControllerParams { semi_active: true, ..base }, m);
        let v_rel = m.zs_dot - m.zu_dot;
        prop_assert!(semi * v_rel <= 0.0);
        // A dissipative demand passes unchanged, a pushing one becomes 0.
        if active * v_rel <= 0.0 {
            prop_assert_eq!(semi, active);
        } else {
            prop_assert_eq!(semi, 0.0);
        }
    }

    #[test]
    fn passive_damper_force_is_admissible_semi_active(m in measurements(), bs in 0.0..5000.0f64) {
        // The plant's damper force on the body, bs*(zu' - zs'), as the full-state law k4 = bs,
        // k2 = -bs: semi-active clipping must leave it alone.
        let gains = FullState { k1: 0.0, k2: -bs, k3: 0.0, k4: bs };
        let p = ControllerParams { semi_active: true, ..ControllerParams::with_law(gains) };
        prop_assert!(close(force(p, m), bs * (m.zu_dot - m.zs_dot)));
    }
}

#[test]
fn every_law_is_zero_at_rest() {
    for law in Law::ALL {
        let f = force(
            ControllerParams {
                law,
                ..Default::default()
            },
            Measurements::default(),
        );
        assert_eq!(f, 0.0, "{law:?}");
    }
}

/// The values are the FMU's interface, which experiment files and the thesis's runs use
/// (`law = 3` is the skyhook): they must never change, and a new law takes a value of its own.
#[test]
fn fmi_enumeration_values_are_the_published_ones() {
    let published = [
        (1, Law::Passive, "passive"),
        (2, Law::FullState, "full_state"),
        (3, Law::Skyhook, "skyhook"),
        (4, Law::Pid, "pid"),
        (5, Law::Groundhook, "groundhook"),
        (6, Law::Hybrid, "hybrid"),
        (7, Law::Lqr, "lqr"),
        (8, Law::Preview, "preview"),
    ];
    let mut values: Vec<i32> = Law::ALL.iter().map(|l| l.fmi_value()).collect();
    values.sort_unstable();
    values.dedup();
    assert_eq!(
        values.len(),
        Law::ALL.len(),
        "every law has a value of its own"
    );
    for (value, law, name) in published {
        assert_eq!(law.fmi_value(), value);
        assert_eq!(Law::from_fmi(value), Some(law));
        assert_eq!(law.name(), name);
        let item = Law::ITEMS
            .iter()
            .find(|i| i.value == value)
            .expect("an item");
        assert_eq!(item.name, name);
    }
    for unused in [0, -1, i32::MAX] {
        assert_eq!(Law::from_fmi(unused), None);
    }
    assert_eq!(Law::default(), Law::Skyhook);
    for (i, m) in PidMeasurement::ALL.iter().enumerate() {
        assert_eq!(m.fmi_value(), i as i32 + 1);
        assert_eq!(PidMeasurement::from_fmi(i as i32 + 1), Some(*m));
    }
    assert_eq!(PidMeasurement::from_fmi(5), None);
}

#[test]
fn non_finite_input_is_refused_by_name_and_state_kept() {
    let mut c = Controller::new(ControllerParams::default()).expect("valid");
    let good = Measurements {
        zs_dot: 0.3,
        ..Default::default()
    };
    c.set_measurements(good).expect("finite");
    let before = c.clone();
    let bad = Measurements {
        zu_dot: f64::NAN,
        ..good
    };
    let err = c.set_measurements(bad).expect_err("NaN refused");
    assert_eq!(err.name, "zu_dot");
    assert_eq!(c, before);
    let err = c
        .set_measurements(Measurements {
            zs_ddot: f64::INFINITY,
            ..good
        })
        .expect_err("inf refused");
    assert_eq!(err.name, "zs_ddot");
}

#[test]
fn invalid_parameters_are_refused_by_name() {
    let d = ControllerParams::default();
    let with = |change: fn(&mut ControllerParams)| {
        let mut params = d;
        change(&mut params);
        params
    };
    let cases: Vec<(ControllerParams, &str)> = vec![
        (with(|p| p.laws.skyhook.kb = f64::NAN), "kb"),
        (with(|p| p.laws.hybrid.alpha = 1.5), "alpha"),
        (
            with(|p| p.laws.full_state.k3 = f64::INFINITY),
            "full_state.k3",
        ),
        (with(|p| p.laws.pid.tf = -1.0), "pid.tf"),
        (
            ControllerParams {
                actuator: fmu_controller::actuator::Actuator {
                    tau: -0.1,
                    ..d.actuator
                },
                ..d
            },
            "actuator.tau",
        ),
        (
            ControllerParams {
                actuator: fmu_controller::actuator::Actuator {
                    f_max: 0.0,
                    ..d.actuator
                },
                ..d
            },
            "actuator.f_max",
        ),
        (
            ControllerParams {
                actuator: fmu_controller::actuator::Actuator {
                    f_max: f64::NAN,
                    ..d.actuator
                },
                ..d
            },
            "actuator.f_max",
        ),
        (
            ControllerParams {
                actuator: fmu_controller::actuator::Actuator {
                    rate_max: -5.0,
                    ..d.actuator
                },
                ..d
            },
            "actuator.rate_max",
        ),
    ];
    for (params, expected) in cases {
        let name = match Controller::new(params) {
            Err(ConfigError::NonFinite { name, .. })
            | Err(ConfigError::OutOfRange { name, .. }) => name,
            other => panic!("{expected}: unexpected {other:?}"),
        };
        assert_eq!(name, expected);
    }
    // A refused change leaves the running controller as it was.
    let mut c = Controller::new(d).expect("valid");
    let before = c.clone();
    assert!(c.set_params(with(|p| p.laws.hybrid.alpha = -0.1)).is_err());
    assert_eq!(c, before);
}

#[test]
fn invalid_step_size_is_refused() {
    let mut c = Controller::new(ControllerParams::default()).expect("valid");
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(c.step(h).is_err(), "h = {h}");
    }
}
