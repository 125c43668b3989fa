//! The virtual rig (`actuator`, `road_actuator` = hydraulic) against independent expectations:
//! the lag's analytic step response, the force limit supply pressure x piston area, the rate
//! limit's ramp, the pan's stroke and velocity limits, the static equilibrium it settles in, an
//! energy balance, an RK4 integration of the same equations and independence of the step size.

// Test helpers outside #[test] functions may unwrap too: a failure is a test failure.
#![allow(clippy::unwrap_used)]

use fmu_plant::model::{ActuatorModel, Params, Plant, Rig, Vehicle};

/// 2000 psi in Pa, written here from 1 psi = 6894.757293168 Pa.
const PSI_2000: f64 = 2000.0 * 6_894.757_293_168;

/// The linear car with the given cylinder models and rig figures.
fn params(actuator: ActuatorModel, road: ActuatorModel, rig: Rig) -> Params {
    Params {
        actuator,
        road_actuator: road,
        rig,
        ..Params::linear()
    }
}

/// The actuator alone hydraulic.
fn actuator_only(rig: Rig) -> Params {
    params(ActuatorModel::Hydraulic, ActuatorModel::Ideal, rig)
}

/// The pan alone hydraulic.
fn pan_only(rig: Rig) -> Params {
    params(ActuatorModel::Ideal, ActuatorModel::Hydraulic, rig)
}

/// Steps a plant at rest `n` times by `h` with the force command `f` and the road `zr` held,
/// returning `(t, actuator_force, pan_position, pan_velocity)` after each step.
fn run(p: &Params, f: f64, zr: f64, h: f64, n: usize) -> Vec<(f64, f64, f64, f64)> {
    let mut plant = Plant::new(p.clone(), 0.0).unwrap();
    plant.set_force(f).unwrap();
    plant.set_road(zr).unwrap();
    (1..=n)
        .map(|k| {
            plant.step(h).unwrap();
            let o = plant.outputs();
            (
                k as f64 * h,
                o.actuator_force,
                o.pan_position,
                o.pan_velocity,
            )
        })
        .collect()
}

#[test]
fn the_defaults_are_the_thesis_rig() {
    let rig = Rig::DEFAULT;
    assert_eq!(rig.supply_pressure, PSI_2000);
    assert!((rig.supply_pressure - 13.79e6).abs() < 0.01e6, "13.79 MPa");
    assert!(
        (rig.force_limit() - 4619.5).abs() < 0.1,
        "{} N",
        rig.force_limit()
    );
    assert_eq!(rig.actuator_tau, 1.0 / 30.0);
    let p = Params::default();
    assert_eq!(p.actuator, ActuatorModel::Ideal);
    assert_eq!(p.road_actuator, ActuatorModel::Ideal);
}

#[test]
fn the_lag_follows_a_step_as_one_minus_exp() {
    let rig = Rig {
        actuator_rate_max: f64::INFINITY,
        ..Rig::DEFAULT
    };
    let tau = rig.actuator_tau;
    let f = 3000.0;
    for (t, fa, ..) in run(&actuator_only(rig), f, 0.0, 1e-3, 300) {
        let expected = f * (1.0 - (-t / tau).exp());
        assert!(
            (fa - expected).abs() <= 1e-9 * f,
            "t = {t} s: {fa} N vs {expected} N"
        );
    }
    // The ideal actuator delivers the command at once.
    let ideal = params(ActuatorModel::Ideal, ActuatorModel::Ideal, rig);
    assert!(run(&ideal, f, 0.0, 1e-3, 5).iter().all(|s| s.1 == f));
}

/// Piecewise analytic response to a command step `u` from rest: a ramp at `rate` while the lag
/// asks for more (until `target - x = rate*tau`), then the lag towards `target = min(u, limit)`.
fn limited_step(u: f64, limit: f64, rate: f64, tau: f64, t: f64) -> f64 {
    let target = u.min(limit);
    let x1 = (target - rate * tau).max(0.0);
    let t1 = x1 / rate;
    if t <= t1 {
        rate * t
    } else {
        target - (target - x1) * (-(t - t1) / tau).exp()
    }
}

#[test]
fn a_large_command_ramps_at_the_rate_limit_then_saturates_at_supply_times_area() {
    let rig = Rig::DEFAULT;
    let limit = PSI_2000 * rig.piston_area;
    let (rate, tau) = (rig.actuator_rate_max, rig.actuator_tau);
    let samples = run(&actuator_only(rig), 20_000.0, 0.0, 1e-3, 1000);
    let mut previous = 0.0;
    for &(t, fa, ..) in &samples {
        let expected = limited_step(20_000.0, limit, rate, tau, t);
        assert!(
            (fa - expected).abs() <= 1e-8 * limit,
            "t = {t} s: {fa} vs {expected} N"
        );
        assert!(fa <= limit, "{fa} N above the limit {limit} N");
        assert!(
            fa - previous <= rate * 1e-3 * (1.0 + 1e-12),
            "rate above the limit at {t} s"
        );
        previous = fa;
    }
    // The ramp lasts (limit - rate*tau)/rate = 12.86 ms: 12 steps at exactly rate*t.
    assert!((samples[11].1 - rate * 0.012).abs() < 1e-9);
    let (_, last, ..) = samples[samples.len() - 1];
    assert!(
        (last - limit).abs() <= 1e-9 * limit,
        "{last} N vs {limit} N"
    );
    // And downwards, symmetric.
    let down = run(&actuator_only(rig), -20_000.0, 0.0, 1e-3, 1000);
    for (a, b) in samples.iter().zip(&down) {
        assert!((a.1 + b.1).abs() <= 1e-9 * limit);
    }
}

#[test]
fn the_load_pressure_reaches_the_supply_pressure_at_saturation() {
    let mut plant = Plant::new(actuator_only(Rig::DEFAULT), 0.0).unwrap();
    plant.set_force(1e6).unwrap();
    for _ in 0..1000 {
        plant.step(1e-3).unwrap();
    }
    let o = plant.outputs();
    assert!(
        (o.load_pressure - PSI_2000).abs() <= 1e-9 * PSI_2000,
        "{} Pa",
        o.load_pressure
    );
    assert_eq!(plant.actuator_force(), o.actuator_force);
}

#[test]
fn the_pan_ramps_at_its_velocity_limit_and_stops_at_its_stroke() {
    let rig = Rig::DEFAULT;
    let (v, tau, stroke) = (rig.road_velocity_max, rig.road_tau, rig.road_stroke);
    // 0.1 m: inside the stroke; the lag would start at 3 m/s, so it ramps at 1 m/s first.
    for (t, _, zp, vp) in run(&pan_only(rig), 0.0, 0.1, 1e-3, 800) {
        let expected = limited_step(0.1, stroke, v, tau, t);
        assert!(
            (zp - expected).abs() <= 1e-11,
            "t = {t} s: {zp} m vs {expected} m"
        );
        assert!(vp <= v * (1.0 + 1e-12) && vp >= 0.0, "{vp} m/s");
    }
    // 0.4 m: beyond the 0.15 m half stroke; the pan never passes it and settles on it.
    let far = run(&pan_only(rig), 0.0, 0.4, 1e-3, 1500);
    for &(t, _, zp, _) in &far {
        let expected = limited_step(0.4, stroke, v, tau, t);
        assert!(
            (zp - expected).abs() <= 1e-11,
            "t = {t} s: {zp} m vs {expected} m"
        );
        assert!(zp <= stroke, "{zp} m beyond the stroke");
    }
    assert!((far[far.len() - 1].2 - stroke).abs() < 1e-12);
}

#[test]
fn a_road_jump_gives_no_tire_damper_impulse_on_the_pan() {
    let mut ideal = Plant::new(Params::linear(), 0.0).unwrap();
    ideal.set_road(0.1).unwrap();
    assert!(
        ideal.outputs().zu_dot > 0.0,
        "the ideal road pushes the impulse bt*dz"
    );
    let mut rig = Plant::new(pan_only(Rig::DEFAULT), 0.0).unwrap();
    rig.set_road(0.1).unwrap();
    let o = rig.outputs();
    assert_eq!(o.zu_dot, 0.0);
    assert_eq!(o.pan_position, 0.0);
    assert_eq!(o.pan_velocity, Rig::DEFAULT.road_velocity_max);
    assert_eq!(rig.pan_height(), 0.0);
}

#[test]
fn the_car_settles_in_the_static_equilibrium_of_the_delivered_force_and_the_pan() {
    // Both cylinders; a force inside the limit and a road inside the stroke, then both beyond.
    let rig = Rig::DEFAULT;
    let p = params(ActuatorModel::Hydraulic, ActuatorModel::Hydraulic, rig);
    let ks = p.vehicle.ks;
    for (f, zr, fa_end, zp_end) in [
        (2000.0, 0.05, 2000.0, 0.05),
        (9000.0, -0.3, rig.force_limit(), -rig.road_stroke),
    ] {
        let mut plant = Plant::new(p.clone(), 0.0).unwrap();
        plant.set_force(f).unwrap();
        plant.set_road(zr).unwrap();
        for _ in 0..40_000 {
            plant.step(1e-3).unwrap();
        }
        let o = plant.outputs();
        // The tire carries the same weight (the actuator's force is internal), so the wheel
        // follows the pan; the spring takes the actuator's force: zs - zu = FA/ks.
        assert!(
            (o.actuator_force - fa_end).abs() < 1e-6,
            "{}",
            o.actuator_force
        );
        assert!((o.pan_position - zp_end).abs() < 1e-9);
        assert!((o.zu - zp_end).abs() < 1e-9, "zu {} m", o.zu);
        assert!(
            (o.susp_deflection - fa_end / ks).abs() < 1e-9,
            "{}",
            o.susp_deflection
        );
        assert!(o.zs_ddot.abs() < 1e-9 && o.zu_ddot.abs() < 1e-9);
    }
}

/// Mechanical energy about the equilibrium (linear car: gravity cancels with the preloads).
fn energy(p: &Params, o: &fmu_plant::model::Outputs) -> f64 {
    let v = &p.vehicle;
    let tire = o.zu - o.pan_position;
    0.5 * v.ms * o.zs_dot * o.zs_dot
        + 0.5 * v.mu * o.zu_dot * o.zu_dot
        + 0.5 * v.ks * o.susp_deflection * o.susp_deflection
        + 0.5 * v.kt * tire * tire
}

#[test]
fn the_energy_the_cylinders_put_in_is_the_energy_the_car_gains() {
    // Undamped, so only the cylinders do work: the actuator FA*(zs' - zu'), the pan the tire
    // force on it times its velocity, kt*(zu - zp)*(-zp') with the sign of the force on the pan.
    let p = Params {
        vehicle: Vehicle {
            bs: 0.0,
            bt: 0.0,
            ..Vehicle::DEFAULT
        },
        ..params(
            ActuatorModel::Hydraulic,
            ActuatorModel::Hydraulic,
            Rig::DEFAULT,
        )
    };
    let mut plant = Plant::new(p.clone(), 0.0).unwrap();
    let h = 1e-5;
    let power = |o: &fmu_plant::model::Outputs| {
        o.actuator_force * (o.zs_dot - o.zu_dot)
            + p.vehicle.kt * (o.pan_position - o.zu) * o.pan_velocity
    };
    let mut work = 0.0;
    let mut o = plant.outputs();
    let e0 = energy(&p, &o);
    for k in 0..100_000 {
        // A command that reverses every 0.2 s (rate and force limited) and a road that steps.
        let t = k as f64 * h;
        let f = if (t / 0.2) as i64 % 2 == 0 {
            6000.0
        } else {
            -6000.0
        };
        let zr = if t >= 0.3 { 0.08 } else { 0.0 };
        plant.set_force(f).unwrap();
        plant.set_road(zr).unwrap();
        let before = plant.outputs();
        plant.step(h).unwrap();
        o = plant.outputs();
        // Trapezoid from just after the inputs to the end of the step: the power is smooth
        // inside the step except at the servos' switches.
        work += 0.5 * h * (power(&before) + power(&o));
    }
    let gained = energy(&p, &o) - e0;
    eprintln!("work in {work} J, energy gained {gained} J");
    assert!(gained.abs() > 1.0, "the test must move the car");
    assert!((gained - work).abs() <= 1e-7 * work.abs().max(gained.abs()));
}

/// Right-hand side of the car with both servos, written here from the rig's definition:
/// `x = [zs, zu, zs', zu', FA, zp]` relative to the equilibrium, linear force laws.
fn rhs(p: &Params, x: [f64; 6], f: f64, zr: f64) -> [f64; 6] {
    let r = &p.rig;
    let servo = |u: f64, x: f64, limit: f64, rate: f64, tau: f64| {
        ((u.clamp(-limit, limit) - x) / tau).clamp(-rate, rate)
    };
    let fa_dot = servo(
        f,
        x[4],
        r.force_limit(),
        r.actuator_rate_max,
        r.actuator_tau,
    );
    let zp_dot = servo(zr, x[5], r.road_stroke, r.road_velocity_max, r.road_tau);
    let v = &p.vehicle;
    let fs = v.ks * (x[1] - x[0]);
    let fd = v.bs * (x[3] - x[2]);
    let ft = v.kt * (x[5] - x[1]) + v.bt * (zp_dot - x[3]);
    [
        x[2],
        x[3],
        (fs + fd + x[4]) / v.ms,
        (-fs - fd - x[4] + ft) / v.mu,
        fa_dot,
        zp_dot,
    ]
}

fn rk4(p: &Params, x: [f64; 6], f: f64, zr: f64, dt: f64) -> [f64; 6] {
    let add = |a: [f64; 6], k: [f64; 6], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
    let k1 = rhs(p, x, f, zr);
    let k2 = rhs(p, add(x, k1, 0.5 * dt), f, zr);
    let k3 = rhs(p, add(x, k2, 0.5 * dt), f, zr);
    let k4 = rhs(p, add(x, k3, dt), f, zr);
    std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The inputs of the comparison runs at time `t`: a force step and reversal, a road step.
fn drive(t: f64) -> (f64, f64) {
    let f = if t < 0.2 {
        0.0
    } else if t < 0.7 {
        5000.0
    } else {
        -2500.0
    };
    let zr = if t < 0.4 { 0.0 } else { 0.1 };
    (f, zr)
}

#[test]
fn both_cylinders_match_an_rk4_integration_of_the_same_equations() {
    let p = params(
        ActuatorModel::Hydraulic,
        ActuatorModel::Hydraulic,
        Rig::DEFAULT,
    );
    let mut plant = Plant::new(p.clone(), 0.0).unwrap();
    let (h, dt) = (1e-3, 1e-6);
    let mut x = [0.0; 6];
    let mut worst = [0.0_f64; 6];
    for k in 0..1500 {
        let (f, zr) = drive(k as f64 * h);
        plant.set_force(f).unwrap();
        plant.set_road(zr).unwrap();
        plant.step(h).unwrap();
        for _ in 0..1000 {
            x = rk4(&p, x, f, zr, dt);
        }
        let o = plant.outputs();
        let ours = [
            o.zs,
            o.zu,
            o.zs_dot,
            o.zu_dot,
            o.actuator_force,
            o.pan_position,
        ];
        for i in 0..6 {
            worst[i] = worst[i].max((ours[i] - x[i]).abs());
        }
    }
    eprintln!("largest differences from RK4 (m, m, m/s, m/s, N, m): {worst:?}");
    let scale = [0.1, 0.1, 1.0, 1.0, 5000.0, 0.1];
    for i in 0..6 {
        assert!(worst[i] <= 1e-9 * scale[i], "state {i}: {}", worst[i]);
    }
}

#[test]
fn the_servos_switches_are_located_inside_the_step() {
    // The same drive with 1 ms and 0.25 ms steps (and a step that is no divisor of the
    // switching instants): equal at the common instants to round-off.
    let p = Params {
        tire_liftoff: true,
        spring_lift: true,
        ..params(
            ActuatorModel::Hydraulic,
            ActuatorModel::Hydraulic,
            Rig::DEFAULT,
        )
    };
    let sample = |h: f64| {
        let mut plant = Plant::new(p.clone(), 0.0).unwrap();
        let per = (1e-2 / h).round() as usize;
        let mut out = Vec::new();
        for k in 0..(1.5 / h).round() as usize {
            let (f, zr) = drive(k as f64 * h);
            plant.set_force(f).unwrap();
            plant.set_road(zr).unwrap();
            plant.step(h).unwrap();
            if (k + 1) % per == 0 {
                let o = plant.outputs();
                out.push([o.zs, o.zu, o.actuator_force / 5000.0, o.pan_position]);
            }
        }
        out
    };
    let (a, b) = (sample(1e-3), sample(2.5e-4));
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        for i in 0..4 {
            assert!(
                (x[i] - y[i]).abs() <= 1e-10,
                "sample {k}, {i}: {} vs {}",
                x[i],
                y[i]
            );
        }
    }
}

#[test]
fn with_ideal_cylinders_the_new_outputs_are_the_commands() {
    let mut plant = Plant::new(Params::default(), 0.2).unwrap();
    for k in 0..3000 {
        let (f, zr) = drive(k as f64 * 1e-3);
        plant.set_force(f).unwrap();
        plant.set_road(0.2 + zr).unwrap();
        let o = plant.outputs();
        assert_eq!(o.actuator_force, f);
        assert_eq!(o.pan_position, plant.road() - 0.2);
        assert_eq!(o.load_pressure, f / Rig::DEFAULT.piston_area);
        plant.step(1e-3).unwrap();
    }
}

#[test]
fn bad_rig_figures_are_named() {
    type Setter = fn(&mut Rig, f64);
    let cases: [(&str, Setter, bool); 7] = [
        ("supply_pressure", |r, v| r.supply_pressure = v, false),
        ("piston_area", |r, v| r.piston_area = v, false),
        ("actuator_tau", |r, v| r.actuator_tau = v, false),
        ("road_tau", |r, v| r.road_tau = v, false),
        ("actuator_rate_max", |r, v| r.actuator_rate_max = v, true),
        ("road_stroke", |r, v| r.road_stroke = v, true),
        ("road_velocity_max", |r, v| r.road_velocity_max = v, true),
    ];
    for (name, set, infinite_ok) in cases {
        for bad in [0.0, -1.0, f64::NAN] {
            let mut p = Params::default();
            set(&mut p.rig, bad);
            let err = Plant::new(p, 0.0).unwrap_err();
            assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
        }
        let mut p = params(
            ActuatorModel::Hydraulic,
            ActuatorModel::Hydraulic,
            Rig::DEFAULT,
        );
        set(&mut p.rig, f64::INFINITY);
        assert_eq!(Plant::new(p, 0.0).is_ok(), infinite_ok, "{name} = inf");
    }
}

#[test]
fn a_restored_state_must_fit_the_cylinder_models() {
    let plant = Plant::new(Params::default(), 0.0).unwrap();
    let mut state = plant.state().clone();
    state.actuator_force = 10.0;
    let err = Plant::try_from(state).unwrap_err();
    assert!(err.to_string().contains("`actuator`"), "{err}");
    let hydraulic = Plant::new(pan_only(Rig::DEFAULT), 0.0).unwrap();
    let mut state = hydraulic.state().clone();
    state.pan = 1.0;
    let err = Plant::try_from(state).unwrap_err();
    assert!(err.to_string().contains("`road_actuator`"), "{err}");
}
