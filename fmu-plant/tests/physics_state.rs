//! State handling (clone, serde), input and parameter validation, analytic partials, and the
//! polynomial inputs of FMI input derivatives.

// Test helpers outside #[test] functions may unwrap too: a failure is a test failure.
#![allow(clippy::unwrap_used)]

use fmu_plant::model::{
    Input, InputError, ParamError, Params, Plant, PlantState, RealOutput, StepError, Wrt,
};

/// The thesis road (0.1 m up at 1 s, down at 25 s) with 1 ms steps, up to step `n`.
fn thesis_plant_at(n: usize) -> Plant {
    let mut plant = Plant::new(Params::default(), 0.0).unwrap();
    for k in 0..n {
        drive(&mut plant, k);
    }
    plant
}

/// One communication step `k` of the thesis road with a small force signal.
fn drive(plant: &mut Plant, k: usize) {
    let zr = if (1000..25000).contains(&k) { 0.1 } else { 0.0 };
    plant.set_road(zr).unwrap();
    plant.set_force(50.0 * (k as f64 * 1e-3).sin()).unwrap();
    plant.step(1e-3).unwrap();
}

#[test]
fn a_clone_continues_bit_identically() {
    // 25.03 s: the wheel is in the air after the down-step.
    let mut a = thesis_plant_at(25_030);
    assert!(!a.outputs().in_contact);
    let mut b = a.clone();
    assert_eq!(a, b);
    for k in 25_030..27_000 {
        drive(&mut a, k);
        drive(&mut b, k);
        assert_eq!(a.outputs(), b.outputs());
    }
    assert_eq!(a, b);
    assert!(a.event_count() >= 4);
}

#[test]
fn a_serde_round_trip_continues_bit_identically() {
    for n in [500, 1_036, 25_030, 25_064] {
        let mut a = thesis_plant_at(n);
        a.set_input_derivative(Input::Road, 1, 0.3).unwrap();
        a.set_input_derivative(Input::Force, 2, -40.0).unwrap();
        let bytes = postcard::to_allocvec(&a).unwrap();
        let mut b: Plant = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(a, b);
        a.step(1e-3).unwrap();
        b.step(1e-3).unwrap();
        for k in n + 1..n + 1_000 {
            drive(&mut a, k);
            drive(&mut b, k);
            let (oa, ob) = (a.outputs(), b.outputs());
            for o in RealOutput::ALL {
                assert_eq!(
                    oa.get(o).to_bits(),
                    ob.get(o).to_bits(),
                    "{o:?} at step {k}"
                );
            }
        }
        assert_eq!(a, b);
    }
}

#[test]
fn deserialising_bad_parameters_fails() {
    let plant = Plant::new(Params::default(), 0.0).unwrap();
    let mut state: PlantState = plant.state().clone();
    state.params.vehicle.mu = -1.0;
    let bytes = postcard::to_allocvec(&state).unwrap();
    assert!(postcard::from_bytes::<Plant>(&bytes).is_err());
    assert!(matches!(
        Plant::try_from(state),
        Err(ParamError::NotPositive { name: "mu", .. })
    ));
    let mut state: PlantState = plant.state().clone();
    state.x[3] = f64::NAN;
    let err = Plant::try_from(state).unwrap_err();
    assert!(err.to_string().contains("`zu_dot`"), "{err}");
}

/// Writes one parameter.
type Setter = fn(&mut Params, f64);

#[test]
fn bad_parameters_are_named() {
    let cases: [(&str, Setter); 7] = [
        ("ms", |p, v| p.vehicle.ms = v),
        ("mu", |p, v| p.vehicle.mu = v),
        ("kt", |p, v| p.vehicle.kt = v),
        ("ks", |p, v| p.vehicle.ks = v),
        ("bs", |p, v| p.vehicle.bs = v),
        ("bt", |p, v| p.vehicle.bt = v),
        ("g", |p, v| p.g = v),
    ];
    for (name, set) in cases {
        let strictly_positive = matches!(name, "ms" | "mu" | "kt");
        for bad in [-1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut p = Params::default();
            set(&mut p, bad);
            let err = p.validate().unwrap_err();
            assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
            assert!(Plant::new(p, 0.0).is_err());
        }
        let mut p = Params::default();
        set(&mut p, 0.0);
        assert_eq!(p.validate().is_err(), strictly_positive, "{name} = 0");
    }
    assert!(Params::default().validate().is_ok());
    assert!(matches!(
        Plant::new(Params::default(), f64::NAN),
        Err(ParamError::RoadNotFinite { .. })
    ));
    assert!(matches!(
        Plant::new_at(Params::default(), 0.0, f64::INFINITY),
        Err(ParamError::StartTimeNotFinite { .. })
    ));
}

#[test]
fn non_finite_inputs_and_steps_are_refused_and_change_nothing() {
    let mut plant = thesis_plant_at(1_040);
    let before = plant.clone();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = plant.set_road(bad).unwrap_err();
        assert!(matches!(
            err,
            InputError::NotFinite {
                input: Input::Road,
                ..
            }
        ));
        assert!(err.to_string().contains("`zr`"), "{err}");
        let err = plant.set_force(bad).unwrap_err();
        assert!(err.to_string().contains("`F`"), "{err}");
        let err = plant.set_input_derivative(Input::Road, 1, bad).unwrap_err();
        assert!(err.to_string().contains("`zr`"), "{err}");
        assert!(plant.step(bad).is_err());
    }
    for h in [0.0, -1e-3] {
        assert_eq!(plant.step(h), Err(StepError::InvalidStep { h }));
    }
    assert!(matches!(
        plant.set_input_derivative(Input::Force, 3, 1.0),
        Err(InputError::UnsupportedOrder { order: 3, .. })
    ));
    assert!(matches!(
        plant.set_input_derivative(Input::Force, 0, 1.0),
        Err(InputError::UnsupportedOrder { order: 0, .. })
    ));
    assert_eq!(plant, before);
}

/// Central difference of an output under a perturbation of the serialised state.
fn numeric_partial(plant: &Plant, output: RealOutput, wrt: Wrt) -> f64 {
    let eval = |delta: f64| {
        let mut s = plant.state().clone();
        match wrt {
            Wrt::Road => s.road.value += delta,
            Wrt::Force => s.force.value += delta,
            Wrt::Zs => s.x[0] += delta,
            Wrt::Zu => s.x[1] += delta,
            Wrt::ZsDot => s.x[2] += delta,
            Wrt::ZuDot => s.x[3] += delta,
        }
        Plant::try_from(s).unwrap().outputs().get(output)
    };
    let d = if wrt == Wrt::Force { 1.0 } else { 1e-6 };
    (eval(d) - eval(-d)) / (2.0 * d)
}

#[test]
fn partials_match_the_physics_and_finite_differences() {
    let p = Params::default();
    // In contact (2 s) and in the air (25.03 s).
    for (n, contact) in [(2_000, true), (25_030, false)] {
        let plant = thesis_plant_at(n);
        assert_eq!(plant.outputs().in_contact, contact);
        for o in RealOutput::ALL {
            for w in [
                Wrt::Road,
                Wrt::Force,
                Wrt::Zs,
                Wrt::Zu,
                Wrt::ZsDot,
                Wrt::ZuDot,
            ] {
                let analytic = plant.partial(o, w);
                let numeric = numeric_partial(&plant, o, w);
                let tol = 1e-6 * (1.0 + analytic.abs());
                assert!(
                    (analytic - numeric).abs() <= tol,
                    "{o:?}/{w:?}: {analytic} vs {numeric}"
                );
            }
        }
        let c = if contact { 1.0 } else { 0.0 };
        let expect = [
            (RealOutput::ZsDdot, Wrt::Force, 1.0 / p.vehicle.ms),
            (RealOutput::ZuDdot, Wrt::Force, -1.0 / p.vehicle.mu),
            (RealOutput::ZsDdot, Wrt::Road, 0.0),
            (
                RealOutput::ZuDdot,
                Wrt::Road,
                c * p.vehicle.kt / p.vehicle.mu,
            ),
            (RealOutput::TireForce, Wrt::Road, c * p.vehicle.kt),
            (RealOutput::TireForceRaw, Wrt::Road, p.vehicle.kt),
            (RealOutput::TireForceRaw, Wrt::ZuDot, -p.vehicle.bt),
            (RealOutput::TireDeflection, Wrt::Road, -1.0),
            (RealOutput::SpringForce, Wrt::Zs, -p.vehicle.ks),
            (RealOutput::DamperForce, Wrt::ZsDot, -p.vehicle.bs),
            (RealOutput::Zs, Wrt::Road, 0.0),
            (RealOutput::SuspDeflection, Wrt::Zu, -1.0),
        ];
        for (o, w, v) in expect {
            assert_eq!(plant.partial(o, w), v, "{o:?}/{w:?} (contact {contact})");
        }
    }
}

// ---------- polynomial inputs against RK4 with the exact input functions ----------

/// Road: a ramp 0 -> 0.1 m over [1, 1.2] s then a parabola back down over [1.5, 1.9] s;
/// returns (zr, zr', zr'').
fn road(t: f64) -> (f64, f64, f64) {
    if (1.0..1.2).contains(&t) {
        (0.5 * (t - 1.0), 0.5, 0.0)
    } else if (1.2..1.5).contains(&t) {
        (0.1, 0.0, 0.0)
    } else if (1.5..1.9).contains(&t) {
        let u = t - 1.5;
        (0.1 - 0.625 * u * u, -1.25 * u, -1.25)
    } else {
        (0.0, 0.0, 0.0)
    }
}

/// Force: a ramp 0 -> 200 N over [1, 1.3] s, held, then 0 at 2 s; returns (F, F').
fn force(t: f64) -> (f64, f64) {
    if (1.0..1.3).contains(&t) {
        (2000.0 / 3.0 * (t - 1.0), 2000.0 / 3.0)
    } else if (1.3..2.0).contains(&t) {
        (200.0, 0.0)
    } else {
        (0.0, 0.0)
    }
}

fn rhs(p: &Params, x: [f64; 4], t: f64) -> [f64; 4] {
    let (zr, zr_dot, _) = road(t);
    let (f, _) = force(t);
    let fs = p.vehicle.ks * (x[1] - x[0]);
    let fd = p.vehicle.bs * (x[3] - x[2]);
    let ft = p.vehicle.kt * (zr - x[1]) + p.vehicle.bt * (zr_dot - x[3]);
    [
        x[2],
        x[3],
        (fs + fd + f) / p.vehicle.ms,
        (-fs - fd - f + ft) / p.vehicle.mu,
    ]
}

/// RK4 in deviation coordinates with g = 0 (the linear response does not depend on g); the
/// grid is aligned with the input breakpoints, so the inputs are smooth on every RK4 step.
fn reference(p: &Params, t_end: f64, sample: f64) -> Vec<[f64; 4]> {
    let dt = 1e-5;
    let per = (sample / dt).round() as usize;
    let n = (t_end / sample).round() as usize;
    let mut x = [0.0; 4];
    let mut out = vec![x];
    let add = |a: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
    for k in 0..n * per {
        let t = k as f64 * dt;
        // Evaluate the inputs inside the step (left-closed pieces): nudge the end inward.
        let end = t + dt * (1.0 - 1e-9);
        let k1 = rhs(p, x, t);
        let k2 = rhs(p, add(x, k1, 0.5 * dt), t + 0.5 * dt);
        let k3 = rhs(p, add(x, k2, 0.5 * dt), t + 0.5 * dt);
        let k4 = rhs(p, add(x, k3, dt), end);
        x = std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if (k + 1) % per == 0 {
            out.push(x);
        }
    }
    out
}

#[test]
fn input_derivatives_give_the_exact_piecewise_polynomial_response() {
    let p = Params::linear();
    let t_end = 3.0;
    let r = reference(&p, t_end, 1e-2);
    for (h, with_derivatives) in [(1e-3, true), (1e-2, true), (1e-2, false)] {
        let mut plant = Plant::new(p.clone(), 0.0).unwrap();
        let n = (t_end / h).round() as usize;
        let ratio = (1e-2 / h).round() as usize;
        let mut max_err: f64 = 0.0;
        for k in 0..=n {
            let t = k as f64 * h;
            let (zr, zr1, zr2) = road(t);
            let (f, f1) = force(t);
            plant.set_road(zr).unwrap();
            plant.set_force(f).unwrap();
            if with_derivatives {
                plant.set_input_derivative(Input::Road, 1, zr1).unwrap();
                plant.set_input_derivative(Input::Road, 2, zr2).unwrap();
                plant.set_input_derivative(Input::Force, 1, f1).unwrap();
            }
            if k % ratio == 0 {
                let o = plant.outputs();
                let x = r[k / ratio];
                for (a, b) in [o.zs, o.zu, o.zs_dot, o.zu_dot].into_iter().zip(x) {
                    max_err = max_err.max((a - b).abs());
                }
            }
            if k < n {
                plant.step(h).unwrap();
            }
        }
        eprintln!("h = {h}, derivatives {with_derivatives}: max error {max_err:e}");
        if with_derivatives {
            assert!(max_err <= 1e-9, "h = {h}: max error {max_err:e}");
        } else {
            // A held (staircase) input is a different road: the check above has teeth.
            assert!(max_err > 1e-5, "h = {h}: max error {max_err:e}");
        }
    }
}
