//! The linear plant against an independent RK4 integration of the equations of `physics.md`
//! (absolute heights, written here from the specification), plus symmetry and rest checks.

// Test helpers outside #[test] functions may unwrap too: a failure is a test failure.
#![allow(clippy::unwrap_used)]

use fmu_plant::model::{Outputs, Params, Plant};

/// Equations of motion in absolute coordinates `[zs, zu, zs', zu']`, linear force laws.
fn rhs(p: &Params, x: [f64; 4], zr: f64, zr_dot: f64, f: f64) -> [f64; 4] {
    let fs = p.vehicle.ks * (x[1] - x[0]);
    let fd = p.vehicle.bs * (x[3] - x[2]);
    let ft = p.vehicle.kt * (zr - x[1]) + p.vehicle.bt * (zr_dot - x[3]);
    [
        x[2],
        x[3],
        (fs + fd + f) / p.vehicle.ms - p.g,
        (-fs - fd - f + ft) / p.vehicle.mu - p.g,
    ]
}

fn rk4(p: &Params, x: [f64; 4], zr: f64, dt: f64) -> [f64; 4] {
    let add = |a: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
    let k1 = rhs(p, x, zr, 0.0, 0.0);
    let k2 = rhs(p, add(x, k1, 0.5 * dt), zr, 0.0, 0.0);
    let k3 = rhs(p, add(x, k2, 0.5 * dt), zr, 0.0, 0.0);
    let k4 = rhs(p, add(x, k3, dt), zr, 0.0, 0.0);
    std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Reference samples `[zs, zu, zs', zu', zs'', zu'']` relative to the equilibrium, every
/// `sample` s up to `t_end`, for a road step of `dz` at `t_step` (tire-damper impulse applied).
fn reference(p: &Params, dz: f64, t_step: f64, t_end: f64, sample: f64) -> Vec<[f64; 6]> {
    let dt = 1e-5;
    let per_sample = (sample / dt).round() as usize;
    let zu0 = -(p.vehicle.ms + p.vehicle.mu) * p.g / p.vehicle.kt;
    let zs0 = zu0 - p.vehicle.ms * p.g / p.vehicle.ks;
    let mut x = [zs0, zu0, 0.0, 0.0];
    let mut zr = 0.0;
    let step_at = (t_step / sample).round() as usize;
    let n = (t_end / sample).round() as usize;
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..=n {
        if k == step_at {
            zr += dz;
            x[3] += p.vehicle.bt * dz / p.vehicle.mu;
        }
        let a = rhs(p, x, zr, 0.0, 0.0);
        out.push([x[0] - zs0, x[1] - zu0, x[2], x[3], a[2], a[3]]);
        for _ in 0..per_sample {
            x = rk4(p, x, zr, dt);
        }
    }
    out
}

fn sample(o: &Outputs) -> [f64; 6] {
    [o.zs, o.zu, o.zs_dot, o.zu_dot, o.zs_ddot, o.zu_ddot]
}

/// Plant samples at every communication point, road stepped by `dz` at step index `step_at`.
fn run(p: &Params, h: f64, dz: f64, step_at: usize, n: usize) -> Vec<[f64; 6]> {
    let mut plant = Plant::new(p.clone(), 0.0).unwrap();
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..=n {
        if k == step_at {
            plant.set_road(dz).unwrap();
        }
        out.push(sample(&plant.outputs()));
        if k < n {
            plant.step(h).unwrap();
        }
    }
    out
}

#[test]
fn linear_step_response_matches_rk4_at_every_step_size() {
    let p = Params::linear();
    let (t_step, t_end, base) = (1.0, 3.0, 1e-4);
    let reference = reference(&p, 0.1, t_step, t_end, base);
    for h in [1e-4, 1e-3, 1e-2] {
        let ratio = (h / base).round() as usize;
        let n = (t_end / h).round() as usize;
        let got = run(&p, h, 0.1, (t_step / h).round() as usize, n);
        for c in 0..6 {
            let scale = reference.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let err = got
                .iter()
                .enumerate()
                .map(|(k, g)| (g[c] - reference[k * ratio][c]).abs())
                .fold(0.0, f64::max);
            eprintln!("h = {h}, component {c}: max error {err:e}, scale {scale:e}");
            assert!(
                err <= 1e-9 * scale,
                "h = {h}, component {c}: max error {err:e}, scale {scale:e}"
            );
        }
    }
}

#[test]
fn linear_up_and_down_steps_are_mirror_images() {
    let p = Params::linear();
    let up = run(&p, 1e-3, 0.1, 100, 3000);
    let down = run(&p, 1e-3, -0.1, 100, 3000);
    for (u, d) in up.iter().zip(&down) {
        for c in 0..6 {
            assert!(
                (u[c] + d[c]).abs() <= 1e-12 * (1.0 + u[c].abs()),
                "{u:?} vs {d:?}"
            );
        }
    }
}

#[test]
fn gravity_does_not_change_the_linear_response() {
    let with = run(&Params::linear(), 1e-3, 0.1, 100, 3000);
    let without = run(
        &Params {
            g: 0.0,
            ..Params::linear()
        },
        1e-3,
        0.1,
        100,
        3000,
    );
    for (a, b) in with.iter().zip(&without) {
        for c in 0..6 {
            assert!(
                (a[c] - b[c]).abs() <= 1e-12 * (1.0 + a[c].abs()),
                "{a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn at_rest_on_a_flat_road_nothing_moves() {
    let cases = [
        (Params::linear(), 0.0),
        (Params::default(), 0.0),
        (Params::default(), 123.456),
        (
            Params {
                g: 0.0,
                ..Params::default()
            },
            -7.0,
        ),
    ];
    for (p, zr0) in cases {
        let mut plant = Plant::new(p.clone(), zr0).unwrap();
        for h in [1e-3, 0.05, 0.3, 2.0] {
            for _ in 0..20 {
                plant.set_road(zr0).unwrap();
                plant.set_force(0.0).unwrap();
                plant.step(h).unwrap();
                let o = plant.outputs();
                for v in [
                    o.zs,
                    o.zu,
                    o.zs_dot,
                    o.zu_dot,
                    o.zs_ddot,
                    o.zu_ddot,
                    o.susp_deflection,
                    o.tire_deflection,
                    o.damper_force,
                ] {
                    assert!(v.abs() <= 1e-12, "{p:?} zr0 = {zr0}: {o:?}");
                }
                let static_tire = (p.vehicle.ms + p.vehicle.mu) * p.g;
                assert!((o.tire_force - static_tire).abs() <= 1e-9 * (1.0 + static_tire));
                assert!(
                    (o.spring_force - p.vehicle.ms * p.g).abs()
                        <= 1e-9 * (1.0 + p.vehicle.ms * p.g)
                );
                assert_eq!(o.airborne_time, 0.0_f64.max(plant.outputs().airborne_time));
            }
        }
        assert_eq!(plant.event_count(), 0, "{p:?}");
    }
}
