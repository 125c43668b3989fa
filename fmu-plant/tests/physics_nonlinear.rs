//! The nonlinear plant (tire lift-off, spring lift) against an independent event-locating RK4
//! integration written here (absolute heights, 1 us steps, bisection of the step on the mode
//! function), and the physical checks of the specification.

// Test helpers outside #[test] functions may unwrap too: a failure is a test failure.
#![allow(clippy::unwrap_used)]

use fmu_plant::model::{EventKind, Outputs, Params, Plant, Vehicle};

// ---------- independent reference: RK4 + bisection on the mode ----------

#[derive(Debug, Clone, Copy, PartialEq)]
struct RefMode {
    contact: bool,
    seated: bool,
}

fn rhs(p: &Params, x: [f64; 4], zr: f64, m: RefMode) -> [f64; 4] {
    let fs = if m.seated {
        p.vehicle.ks * (x[1] - x[0])
    } else {
        0.0
    };
    let fd = p.vehicle.bs * (x[3] - x[2]);
    let ft = if m.contact {
        p.vehicle.kt * (zr - x[1]) - p.vehicle.bt * x[3]
    } else {
        0.0
    };
    [
        x[2],
        x[3],
        (fs + fd) / p.vehicle.ms - p.g,
        (-fs - fd + ft) / p.vehicle.mu - p.g,
    ]
}

fn rk4(p: &Params, x: [f64; 4], zr: f64, m: RefMode, dt: f64) -> [f64; 4] {
    let add = |a: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
    let k1 = rhs(p, x, zr, m);
    let k2 = rhs(p, add(x, k1, 0.5 * dt), zr, m);
    let k3 = rhs(p, add(x, k2, 0.5 * dt), zr, m);
    let k4 = rhs(p, add(x, k3, dt), zr, m);
    std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The mode as the specification defines it (flat road, zr' = 0).
fn mode_of(p: &Params, x: [f64; 4], zr: f64) -> RefMode {
    let gap = zr - x[1];
    let tire = p.vehicle.kt * gap - p.vehicle.bt * x[3];
    RefMode {
        contact: gap > 0.0 && tire > 0.0,
        seated: p.vehicle.ks * (x[1] - x[0]) >= 0.0,
    }
}

#[derive(Debug, Clone, Copy)]
struct RefEvent {
    time: f64,
    contact: bool,
    seated: bool,
    x: [f64; 4],
}

struct RefRun {
    /// Absolute states every `sample` s from the window start.
    samples: Vec<[f64; 4]>,
    events: Vec<RefEvent>,
    airborne: f64,
}

/// From rest in equilibrium on a road at `zr_before`, the road jumps by `dz` at the window start
/// (with the pushing tire-damper impulse if `dz > 0`); integrates `duration` s by RK4 at 2 us
/// (0.00012 rad of the fastest mode: truncation ~1e-16).
fn reference(p: &Params, zr_before: f64, dz: f64, duration: f64, sample: f64) -> RefRun {
    let dt = 2e-6;
    let zu = zr_before - (p.vehicle.ms + p.vehicle.mu) * p.g / p.vehicle.kt;
    let mut x = [zu - p.vehicle.ms * p.g / p.vehicle.ks, zu, 0.0, 0.0];
    let zr = zr_before + dz;
    if dz > 0.0 {
        x[3] += p.vehicle.bt * dz / p.vehicle.mu;
    }
    let mut m = mode_of(p, x, zr);
    let mut events = Vec::new();
    if !m.contact {
        events.push(RefEvent {
            time: 0.0,
            contact: false,
            seated: m.seated,
            x,
        });
    }
    let per_sample = (sample / dt).round() as usize;
    let n = (duration / sample).round() as usize;
    let mut samples = vec![x];
    let mut airborne = 0.0;
    let mut t = 0.0;
    for k in 0..n * per_sample {
        let mut left = dt;
        while left > 0.0 {
            let x1 = rk4(p, x, zr, m, left);
            if mode_of(p, x1, zr) == m {
                if !m.contact {
                    airborne += left;
                }
                x = x1;
                break;
            }
            let (mut lo, mut hi) = (0.0, left);
            while hi - lo > 1e-14 {
                let mid = 0.5 * (lo + hi);
                if mode_of(p, rk4(p, x, zr, m, mid), zr) == m {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            if !m.contact {
                airborne += hi;
            }
            x = rk4(p, x, zr, m, hi);
            m = mode_of(p, x, zr);
            events.push(RefEvent {
                time: t + (dt - left) + hi,
                contact: m.contact,
                seated: m.seated,
                x,
            });
            left -= hi;
        }
        t = (k + 1) as f64 * dt;
        if (k + 1) % per_sample == 0 {
            samples.push(x);
        }
    }
    RefRun {
        samples,
        events,
        airborne,
    }
}

// ---------- plant runs ----------

struct PlantRun {
    outputs: Vec<Outputs>,
    events: Vec<fmu_plant::model::Event>,
}

/// The thesis road: up by `h_road` at `t_up`, down at `t_down`, sampled every `h` to `t_end`.
fn thesis_run(p: &Params, h: f64, h_road: f64, t_up: f64, t_down: f64, t_end: f64) -> PlantRun {
    let mut plant = Plant::new(p.clone(), 0.0).unwrap();
    let n = (t_end / h).round() as usize;
    let (k_up, k_down) = ((t_up / h).round() as usize, (t_down / h).round() as usize);
    let mut outputs = Vec::with_capacity(n + 1);
    let mut events = Vec::new();
    for k in 0..=n {
        if k == k_up || k == k_down {
            let before = plant.event_count();
            plant
                .set_road(if k == k_up { h_road } else { 0.0 })
                .unwrap();
            if plant.event_count() > before {
                events.push(plant.last_event().unwrap());
            }
        }
        outputs.push(plant.outputs());
        if k < n {
            plant.step_with(h, |e| events.push(*e)).unwrap();
        }
    }
    PlantRun { outputs, events }
}

fn state(o: &Outputs) -> [f64; 4] {
    [o.zs, o.zu, o.zs_dot, o.zu_dot]
}

/// Compares a plant window (starting at sample index `k0`) with the reference of that window.
fn compare_window(p: &Params, run: &PlantRun, h: f64, t0: f64, zr_before: f64, dz: f64) {
    compare_window_for(p, run, h, (t0, 2.0), zr_before, dz);
}

/// As [`compare_window`] over `(t0, duration)`.
fn compare_window_for(
    p: &Params,
    run: &PlantRun,
    h: f64,
    (t0, duration): (f64, f64),
    zr_before: f64,
    dz: f64,
) {
    let r = reference(p, zr_before, dz, duration, h);
    let zu0 = -(p.vehicle.ms + p.vehicle.mu) * p.g / p.vehicle.kt;
    let eq = [zu0 - p.vehicle.ms * p.g / p.vehicle.ks, zu0, 0.0, 0.0];
    let k0 = (t0 / h).round() as usize;
    for c in 0..4 {
        let scale = r
            .samples
            .iter()
            .map(|s| (s[c] - eq[c]).abs())
            .fold(0.0, f64::max);
        let err = r
            .samples
            .iter()
            .enumerate()
            .map(|(k, s)| (state(&run.outputs[k0 + k])[c] - (s[c] - eq[c])).abs())
            .fold(0.0, f64::max);
        eprintln!("window {t0}: component {c} max error {err:e}, scale {scale:e}");
        assert!(
            err <= 1e-9 * scale,
            "window {t0}: component {c} error {err:e} scale {scale:e}"
        );
    }
    let mine: Vec<_> = run
        .events
        .iter()
        .filter(|e| e.time >= t0 - 1e-9 && e.time < t0 + duration)
        .collect();
    assert_eq!(mine.len(), r.events.len(), "{mine:#?} vs {:#?}", r.events);
    let mut airborne_mine = 0.0;
    let mut lift_time = None;
    for (e, re) in mine.iter().zip(&r.events) {
        eprintln!(
            "{:?} at {}: time error {:e}",
            e.kind,
            e.time,
            e.time - (t0 + re.time)
        );
        assert!((e.time - (t0 + re.time)).abs() <= 1e-9, "{e:?} vs {re:?}");
        match e.kind {
            EventKind::LiftOff => {
                assert!(!re.contact);
                lift_time = Some(e.time);
            }
            EventKind::Touchdown => {
                assert!(re.contact);
                airborne_mine += e.time - lift_time.unwrap();
            }
            EventKind::Unseat => assert!(!re.seated),
            EventKind::Reseat => assert!(re.seated),
        }
        let ours = [e.zs, e.zu, e.zs_dot, e.zu_dot];
        for c in 0..4 {
            let err = (ours[c] - (re.x[c] - eq[c])).abs();
            assert!(err <= 1e-9 * (1.0 + re.x[c].abs()), "{e:?} vs {re:?}");
        }
    }
    assert!(
        (airborne_mine - r.airborne).abs() <= 1e-9,
        "{airborne_mine} vs {}",
        r.airborne
    );
}

#[test]
fn thesis_steps_match_an_event_locating_rk4() {
    let p = Params::default();
    let h = 1e-3;
    let run = thesis_run(&p, h, 0.1, 1.0, 25.0, 27.0);
    // The wheel must leave the road at the 0.1 m down-step with the default parameters.
    assert!(
        run.events
            .iter()
            .any(|e| e.kind == EventKind::LiftOff && (e.time - 25.0).abs() < 1e-9),
        "{:#?}",
        run.events
    );
    compare_window_for(&p, &run, h, (1.0, 1.0), 0.0, 0.1);
    compare_window_for(&p, &run, h, (25.0, 1.0), 0.1, -0.1);
}

#[test]
fn half_metre_steps_unseat_the_spring_like_the_rk4() {
    let p = Params::default();
    let h = 1e-3;
    let run = thesis_run(&p, h, 0.5, 1.0, 25.0, 27.0);
    for kind in [EventKind::Unseat, EventKind::Reseat] {
        assert!(
            run.events.iter().any(|e| e.kind == kind),
            "{:#?}",
            run.events
        );
    }
    compare_window(&p, &run, h, 1.0, 0.0, 0.5);
    compare_window(&p, &run, h, 25.0, 0.5, -0.5);
}

#[test]
fn nonlinear_tire_force_never_pulls() {
    for p in [
        Params::default(),
        Params {
            vehicle: Vehicle {
                bt: 500.0,
                ..Vehicle::DEFAULT
            },
            ..Params::default()
        },
    ] {
        let run = thesis_run(&p, 1e-3, 0.1, 1.0, 25.0, 30.0);
        for o in &run.outputs {
            assert!(o.tire_force >= 0.0, "{o:?}");
            assert!(o.spring_force >= 0.0, "{o:?}");
            let gap = (p.vehicle.ms + p.vehicle.mu) * p.g / p.vehicle.kt - o.tire_deflection;
            if o.in_contact {
                assert!(gap > 0.0 && o.tire_force_raw > 0.0, "{o:?}");
                assert_eq!(o.tire_force, o.tire_force_raw);
            } else {
                assert!(gap <= 0.0 || o.tire_force_raw <= 0.0, "{o:?}");
                assert_eq!(o.tire_force, 0.0);
            }
        }
    }
}

#[test]
fn without_tire_damping_small_steps_are_linear_exactly() {
    let nonlinear = Params {
        vehicle: Vehicle {
            bt: 0.0,
            ..Vehicle::DEFAULT
        },
        ..Params::default()
    };
    let linear = Params {
        tire_liftoff: false,
        spring_lift: false,
        ..nonlinear.clone()
    };
    let a = thesis_run(&linear, 1e-3, 0.01, 1.0, 25.0, 30.0);
    let b = thesis_run(&nonlinear, 1e-3, 0.01, 1.0, 25.0, 30.0);
    assert!(b.events.is_empty(), "{:?}", b.events);
    for (x, y) in a.outputs.iter().zip(&b.outputs) {
        assert_eq!(x, y);
    }
}

#[test]
fn with_tire_damping_the_only_difference_is_the_refused_pull() {
    let nonlinear = Params::default();
    let linear = Params::linear();
    let h = 1e-3;
    let a = thesis_run(&linear, h, 0.01, 1.0, 25.0, 28.0);
    let b = thesis_run(&nonlinear, h, 0.01, 1.0, 25.0, 28.0);
    assert!(b.events.is_empty(), "{:?}", b.events);
    let k_down = (25.0 / h).round() as usize;
    for (x, y) in a.outputs[..k_down].iter().zip(&b.outputs) {
        assert_eq!(x, y);
    }
    // Linearity: the difference is the free response to the refused impulse -bt*0.01/mu,
    // integrated here by RK4 in deviation coordinates (zero road, no gravity needed).
    let p = Params { g: 0.0, ..linear };
    let mut d = [0.0, 0.0, 0.0, -p.vehicle.bt * 0.01 / p.vehicle.mu];
    let sub = 100;
    let mut max_ref: f64 = 0.0;
    let mut max_err: f64 = 0.0;
    for k in k_down..a.outputs.len() {
        let diff = [
            a.outputs[k].zs - b.outputs[k].zs,
            a.outputs[k].zu - b.outputs[k].zu,
            a.outputs[k].zs_dot - b.outputs[k].zs_dot,
            a.outputs[k].zu_dot - b.outputs[k].zu_dot,
        ];
        for c in 0..4 {
            max_ref = max_ref.max(d[c].abs());
            max_err = max_err.max((diff[c] - d[c]).abs());
        }
        for _ in 0..sub {
            d = rk4(
                &p,
                d,
                0.0,
                RefMode {
                    contact: true,
                    seated: true,
                },
                h / sub as f64,
            );
        }
    }
    assert!(
        max_err <= 1e-9 * max_ref,
        "error {max_err:e} vs scale {max_ref:e}"
    );
}

/// Mechanical energy with the clipped laws' potentials, absolute heights.
fn energy(p: &Params, o: &Outputs, zr: f64) -> f64 {
    let zu0 = -(p.vehicle.ms + p.vehicle.mu) * p.g / p.vehicle.kt;
    let zs0 = zu0 - p.vehicle.ms * p.g / p.vehicle.ks;
    let (zs, zu) = (o.zs + zs0, o.zu + zu0);
    let spring = (zu - zs).max(0.0);
    let tire = (zr - zu).max(0.0);
    0.5 * p.vehicle.ms * o.zs_dot * o.zs_dot
        + 0.5 * p.vehicle.mu * o.zu_dot * o.zu_dot
        + 0.5 * p.vehicle.ks * spring * spring
        + 0.5 * p.vehicle.kt * tire * tire
        + p.g * (p.vehicle.ms * zs + p.vehicle.mu * zu)
}

/// Energy of the static equilibrium on a road at `zr`: at rest, both masses displaced by `zr`
/// from the equilibrium at t0 (road 0).
fn rest_energy(p: &Params, zr: f64) -> f64 {
    let at_rest = Plant::new(p.clone(), zr).unwrap().outputs();
    let o = Outputs {
        zs: zr,
        zu: zr,
        ..at_rest
    };
    energy(p, &o, zr)
}

#[test]
fn without_damping_energy_is_conserved_across_lift_offs() {
    let p = Params {
        vehicle: Vehicle {
            bs: 0.0,
            bt: 0.0,
            ..Vehicle::DEFAULT
        },
        ..Params::default()
    };
    let h = 1e-3;
    let run = thesis_run(&p, h, 0.1, 1.0, 25.0, 50.0);
    let lift_offs = run
        .events
        .iter()
        .filter(|e| e.kind == EventKind::LiftOff)
        .count();
    eprintln!("{} events, {lift_offs} lift-offs", run.events.len());
    assert!(lift_offs >= 2, "{:?}", run.events);
    let stretches = [(0.0, 1.0, 0.0), (1.0, 25.0, 0.1), (25.0, 50.0, 0.0)];
    for (a, b, zr) in stretches {
        let (ka, kb) = ((a / h).round() as usize, (b / h).round() as usize);
        let e0 = energy(&p, &run.outputs[ka], zr);
        let excess = (e0 - rest_energy(&p, zr)).max(1.0);
        for o in &run.outputs[ka..kb] {
            let e = energy(&p, o, zr);
            assert!((e - e0).abs() <= 1e-9 * excess, "stretch {a}: {e} vs {e0}");
        }
    }
}

#[test]
fn result_does_not_depend_on_the_step_size() {
    // The thesis's 0.1 m steps, the down-step while the car still rings from the up-step
    // (a harder case than the thesis's settled one, and a shorter run).
    let p = Params::default();
    let t_end = 5.0;
    let fine = thesis_run(&p, 1e-4, 0.1, 1.0, 3.0, t_end);
    let common = 0.05;
    for h in [1e-3, 1e-2, 0.05] {
        let coarse = thesis_run(&p, h, 0.1, 1.0, 3.0, t_end);
        assert!(fine.events.len() >= 4, "{:?}", fine.events);
        assert_eq!(coarse.events.len(), fine.events.len());
        for (e, f) in coarse.events.iter().zip(&fine.events) {
            assert_eq!(e.kind, f.kind);
            assert!((e.time - f.time).abs() <= 1e-10, "{e:?} vs {f:?}");
        }
        let n = (t_end / common).round() as usize;
        for k in 0..=n {
            let x = &coarse.outputs[k * (common / h).round() as usize];
            let y = &fine.outputs[k * (common / 1e-4_f64).round() as usize];
            let pairs = [
                (x.zs, y.zs, 0.1),
                (x.zu, y.zu, 0.1),
                (x.zs_dot, y.zs_dot, 1.0),
                (x.zu_dot, y.zu_dot, 1.0),
                (x.zs_ddot, y.zs_ddot, 10.0),
                (x.zu_ddot, y.zu_ddot, 100.0),
                (x.tire_force, y.tire_force, 1e4),
                (x.airborne_time, y.airborne_time, 1.0),
            ];
            for (i, (u, v, scale)) in pairs.into_iter().enumerate() {
                assert!(
                    (u - v).abs() <= 1e-9 * scale,
                    "h = {h}, t = {}, {i}: {u} vs {v}",
                    k as f64 * common
                );
            }
        }
    }
}

#[test]
fn one_long_step_equals_many_short_ones() {
    // Communication points only where the road changes: 1 s, then 2 s with several hops inside.
    let p = Params::default();
    let mut long = Plant::new(p.clone(), 0.0).unwrap();
    let mut long_events = 0;
    for (h, zr) in [(1.0, 0.1), (2.0, 0.0), (2.0, 0.0)] {
        long.step_with(h, |_| long_events += 1).unwrap();
        long.set_road(zr).unwrap();
    }
    let fine = thesis_run(&p, 1e-3, 0.1, 1.0, 3.0, 5.0);
    let (a, b) = (long.outputs(), fine.outputs.last().unwrap());
    assert!(long.event_count() as usize == fine.events.len() && fine.events.len() >= 4);
    for (u, v, scale) in [
        (a.zs, b.zs, 0.1),
        (a.zu, b.zu, 0.1),
        (a.zs_dot, b.zs_dot, 1.0),
        (a.zu_dot, b.zu_dot, 1.0),
        (a.airborne_time, b.airborne_time, 1.0),
    ] {
        assert!((u - v).abs() <= 1e-9 * scale, "{u} vs {v}");
    }
}

#[test]
fn thesis_scenario_figures() {
    let h = 1e-3;
    let nl = thesis_run(&Params::default(), h, 0.1, 1.0, 25.0, 50.0);
    let lin = thesis_run(&Params::linear(), h, 0.1, 1.0, 25.0, 50.0);
    let k_down = (25.0 / h).round() as usize;
    let peak = |r: &PlantRun| {
        r.outputs[k_down..]
            .iter()
            .map(|o| o.zs_ddot.abs())
            .fold(0.0, f64::max)
    };
    let min_tire = |r: &PlantRun| {
        r.outputs
            .iter()
            .map(|o| o.tire_force)
            .fold(f64::INFINITY, f64::min)
    };
    let last = nl.outputs.last().unwrap();
    eprintln!(
        "thesis passive 0.1 m, h = 1 ms: nonlinear peak |zs''| after the down-step {:.4} m/s2 \
         (linear {:.4}), min tire force {:.3} N (linear {:.3}), airborne {:.6} s, {} events",
        peak(&nl),
        peak(&lin),
        min_tire(&nl),
        min_tire(&lin),
        last.airborne_time,
        nl.events.len()
    );
    for e in &nl.events {
        eprintln!("  {:?} at {:.9} s", e.kind, e.time);
    }
    // The same, sampled ten times finer (the peak between 1 ms samples). At 25 s the car has
    // settled on the raised road (to ~1e-17), so start there at rest: same accelerations.
    let mut plant = Plant::new_at(Params::default(), 0.1, 25.0).unwrap();
    plant.set_road(0.0).unwrap();
    let mut peak_fine = plant.outputs().zs_ddot.abs();
    for _ in 0..20_000 {
        plant.step(1e-4).unwrap();
        peak_fine = peak_fine.max(plant.outputs().zs_ddot.abs());
    }
    eprintln!("  peak |zs''| sampled at 0.1 ms: {peak_fine:.4} m/s2");
    assert!((peak_fine - peak(&nl)).abs() < 0.01 * peak_fine);
    assert!(last.airborne_time > 0.0);
    assert!(
        min_tire(&lin) < 0.0,
        "the linear tire pulls at the down-step"
    );
}

#[test]
fn a_brief_hop_inside_one_long_step_is_found() {
    // Choose the up-step so the linear tire force dips 0.05 N below zero: the nonlinear wheel
    // then leaves the road for a fraction of a millisecond, far inside one 50 ms step, without
    // any sign change at the ends of the step's sub-intervals.
    let p = Params::default();
    let h_fine = 1e-5;
    let probe = thesis_run(&Params::linear(), h_fine, 0.01, 0.0, 1e9, 0.2);
    let static_load = (p.vehicle.ms + p.vehicle.mu) * p.g;
    let min_raw = probe
        .outputs
        .iter()
        .map(|o| o.tire_force_raw)
        .fold(f64::INFINITY, f64::min);
    let dz = 0.01 * (static_load + 0.05) / (static_load - min_raw);
    for h in [1e-3, 0.05] {
        let run = thesis_run(&p, h, dz, 1.0, 1e9, 3.0);
        assert_eq!(run.events.len(), 2, "h = {h}: {:?}", run.events);
        let airborne = run.outputs.last().unwrap().airborne_time;
        assert!(
            airborne > 0.0 && airborne < 0.5e-3,
            "h = {h}: airborne {airborne}"
        );
        compare_window_for(&p, &run, h, (1.0, 0.5), 0.0, dz);
    }
}
