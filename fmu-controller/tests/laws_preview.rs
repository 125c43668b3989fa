//! The preview law: its gains against an independent computation, its degradation to the lqr
//! law at confidence 0, and its benefit on a bump it sees coming.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_controller::controller::{Controller, ControllerParams};
use fmu_controller::laws::preview::{PREVIEW_SAMPLES, Preview, design_preview};
use fmu_controller::laws::{Law, Lqr};
use fmu_controller::lqr::{DesignModel, LqrWeights, Vehicle, design_lqr};
use fmu_controller::measurements::{Measurements, PerSample, PreviewInputs};
use nalgebra::{Matrix4, RowVector4, Vector4};

/// The preview gains by integrating the costate equation `g' = -Ac' g - P E w` backwards from
/// `g(T) = 0` with classical Runge-Kutta, one road sample at a time (`r = e_i`, the road a
/// straight line between samples), `kp_i = -B' g(0) / R`. Uses neither the matrix exponential
/// nor the per-interval regrouping of the closed form; P and K come from the (separately
/// verified) LQR design.
fn costate_gains(vehicle: &Vehicle, weights: &LqrWeights, n: usize, dt: f64) -> Vec<f64> {
    let lqr = design_lqr(vehicle, weights).unwrap();
    let model = DesignModel::new(vehicle);
    let k_row = -RowVector4::from_row_slice(&lqr.k);
    let ac_t: Matrix4<f64> = (model.a - model.b * k_row).transpose();
    let r = weights.r + weights.q_acc / (vehicle.ms * vehicle.ms);
    let pe = lqr.riccati_solution * Vector4::new(0.0, 0.0, -1.0, vehicle.bt / vehicle.mu);
    let substeps = 400;
    let h = dt / substeps as f64;
    (0..n)
        .map(|i| {
            // Backward time tau = T - s; dg/dtau = Ac' g + P E w(T - tau).
            let mut g = Vector4::zeros();
            for interval in (0..n - 1).rev() {
                let w = if interval + 1 == i {
                    1.0 / dt
                } else if interval == i {
                    -1.0 / dt
                } else {
                    0.0
                };
                let f = |g: &Vector4<f64>| ac_t * g + pe * w;
                for _ in 0..substeps {
                    let k1 = f(&g);
                    let k2 = f(&(g + k1 * (h / 2.0)));
                    let k3 = f(&(g + k2 * (h / 2.0)));
                    let k4 = f(&(g + k3 * h));
                    g += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
                }
            }
            -model.b.dot(&g) / r
        })
        .collect()
}

fn assert_gains_match(vehicle: &Vehicle, weights: &LqrWeights, n: usize, dt: f64) {
    let design = design_preview(vehicle, weights, n, dt).unwrap();
    let reference = costate_gains(vehicle, weights, n, dt);
    let scale = reference.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    assert!(scale > 0.0);
    for (j, (got, want)) in design.gains.iter().zip(&reference).enumerate() {
        assert!(
            (got - want).abs() <= 1e-9 * scale,
            "kp_{j}: closed form {got:e} N/m, costate integration {want:e} N/m (scale {scale:e})"
        );
    }
    // A level road ahead, whatever its height, gives no feedforward.
    let sum: f64 = design.gains.iter().sum();
    assert!(
        sum.abs() <= 1e-12 * scale * n as f64,
        "sum of kp = {sum:e} N/m"
    );
}

#[test]
fn preview_gains_match_a_backward_integration_of_the_costate() {
    assert_gains_match(
        &Vehicle::DEFAULT,
        &LqrWeights::DEFAULT,
        PREVIEW_SAMPLES,
        0.01,
    );
    assert_gains_match(&Vehicle::DEFAULT, &LqrWeights::DEFAULT, 30, 0.02);
    let heavy = Vehicle {
        ms: Vehicle::DEFAULT.ms * 1.2,
        bt: 300.0,
        ..Vehicle::DEFAULT
    };
    let firm = LqrWeights {
        q_acc: 4.0,
        ..LqrWeights::DEFAULT
    };
    assert_gains_match(&heavy, &firm, 20, 0.05);
}

#[test]
fn the_preview_law_runs_the_designed_gains_and_the_lqr_state_feedback() {
    let c = Controller::new(ControllerParams::with_law(Preview::DEFAULT)).unwrap();
    let lqr = Lqr::DEFAULT;
    let design = design_preview(
        &lqr.vehicle,
        &lqr.weights,
        PREVIEW_SAMPLES,
        Preview::DEFAULT.preview_dt,
    )
    .unwrap();
    assert_eq!(c.designed_gains(), Some(design.lqr.k));
    assert_eq!(
        c.preview_gains().unwrap().as_slice(),
        design.gains.as_slice()
    );
}

/// A deterministic pseudo-random number in [-1, 1).
fn noise(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn confidence_zero_gives_the_lqr_force_bit_for_bit() {
    for semi_active in [false, true] {
        let mut lqr = Controller::new(ControllerParams {
            semi_active,
            ..ControllerParams::with_law(Lqr::DEFAULT)
        })
        .unwrap();
        let mut preview = Controller::new(ControllerParams {
            semi_active,
            ..ControllerParams::with_law(Preview::DEFAULT)
        })
        .unwrap();
        let mut seed = 17;
        for k in 0..2000 {
            let m = Measurements {
                susp_deflection: 0.05 * noise(&mut seed),
                zs_dot: 0.5 * noise(&mut seed),
                tire_deflection: 0.01 * noise(&mut seed),
                zu_dot: 2.0 * noise(&mut seed),
                zs: 0.1 * noise(&mut seed),
                zs_ddot: 5.0 * noise(&mut seed),
            };
            let mut ahead = PerSample::default();
            for zr in &mut ahead.0 {
                *zr = 0.1 * noise(&mut seed);
            }
            // 0, and values the clamp takes to 0.
            let confidence = [0.0, -0.0, -0.5, -1e300][k % 4];
            lqr.set_measurements(m).unwrap();
            preview.set_measurements(m).unwrap();
            preview
                .set_preview_inputs(PreviewInputs {
                    zr_ahead: ahead,
                    confidence,
                })
                .unwrap();
            let (a, b) = (lqr.outputs(), preview.outputs());
            assert_eq!(a.f.to_bits(), b.f.to_bits(), "sample {k}");
            assert_eq!(a.f_demand.to_bits(), b.f_demand.to_bits(), "sample {k}");
            lqr.step(1e-3).unwrap();
            preview.step(1e-3).unwrap();
        }
    }
}

#[test]
fn confidence_scales_the_feedforward_and_is_clamped() {
    let mut c = Controller::new(ControllerParams::with_law(Preview::DEFAULT)).unwrap();
    let gains = *c.preview_gains().unwrap();
    let mut ahead = PerSample::default();
    for (j, zr) in ahead.0.iter_mut().enumerate() {
        *zr = 0.001 * (j * j) as f64;
    }
    let feedforward: f64 = gains.iter().zip(&ahead.0).map(|(k, z)| k * z).sum();
    assert!(feedforward.abs() > 1.0, "feedforward {feedforward} N");
    for (confidence, scale) in [(0.25, 0.25), (1.0, 1.0), (3.0, 1.0)] {
        c.set_preview_inputs(PreviewInputs {
            zr_ahead: ahead,
            confidence,
        })
        .unwrap();
        let f = c.outputs().f;
        assert!((f - scale * feedforward).abs() <= 1e-12 * feedforward.abs());
    }
    let bad = PreviewInputs {
        zr_ahead: ahead,
        confidence: f64::NAN,
    };
    assert_eq!(
        c.set_preview_inputs(bad).unwrap_err().name,
        "preview_confidence"
    );
    let mut bad = ahead;
    bad.0[7] = f64::INFINITY;
    let err = c
        .set_preview_inputs(PreviewInputs {
            zr_ahead: bad,
            confidence: 1.0,
        })
        .unwrap_err();
    assert_eq!(err.name, "zr_ahead_7");
}

/// The bump: 1 - cos, 0.05 m high, 0.2 s long (4 m at 20 m/s), starting at 1 s.
fn bump(t: f64) -> (f64, f64) {
    let (t0, len, height) = (1.0, 0.2, 0.05);
    if !(t0..t0 + len).contains(&t) {
        return (0.0, 0.0);
    }
    let phase = std::f64::consts::TAU * (t - t0) / len;
    (
        0.5 * height * (1.0 - phase.cos()),
        0.5 * height * phase.sin() * std::f64::consts::TAU / len,
    )
}

/// The LQR cost `integral of q_acc*zs''^2 + q_susp*(zs-zu)^2 + q_tire*(zu-zr)^2 + r*F^2` of the
/// linear quarter car (the design model) over the bump, 4 s, the force from `force(t, x)` held
/// over each 1 ms sample, the plant integrated with RK4 at 0.1 ms.
fn bump_cost(mut force: impl FnMut(f64, &Vector4<f64>) -> f64) -> f64 {
    let v = Vehicle::DEFAULT;
    let w = LqrWeights::DEFAULT;
    let model = DesignModel::new(&v);
    let e = Vector4::new(0.0, 0.0, -1.0, v.bt / v.mu);
    let (sample, substeps) = (1e-3, 10);
    let h = sample / substeps as f64;
    let mut x = Vector4::zeros();
    let mut cost = 0.0;
    for k in 0..4000 {
        let t = k as f64 * sample;
        let u = force(t, &x);
        for s in 0..substeps {
            let ts = t + s as f64 * h;
            let zs_ddot = (model.c.row(0) * x)[0] + model.d[0] * u;
            cost += h
                * (w.q_acc * zs_ddot * zs_ddot
                    + w.q_susp * x[0] * x[0]
                    + w.q_tire * x[2] * x[2]
                    + w.r * u * u);
            let f = |t: f64, x: &Vector4<f64>| model.a * x + model.b * u + e * bump(t).1;
            let k1 = f(ts, &x);
            let k2 = f(ts + h / 2.0, &(x + k1 * (h / 2.0)));
            let k3 = f(ts + h / 2.0, &(x + k2 * (h / 2.0)));
            let k4 = f(ts + h, &(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
    }
    cost
}

fn measurements(x: &Vector4<f64>) -> Measurements {
    Measurements {
        susp_deflection: x[0],
        zs_dot: x[1],
        tire_deflection: x[2],
        zu_dot: x[3],
        ..Measurements::default()
    }
}

/// The controller FMU's law on the true road ahead: lower LQR cost than the lqr law.
#[test]
fn preview_with_the_true_road_beats_lqr_on_a_bump() {
    let mut lqr = Controller::new(ControllerParams::with_law(Lqr::DEFAULT)).unwrap();
    let j_lqr = bump_cost(|_, x| {
        lqr.set_measurements(measurements(x)).unwrap();
        let f = lqr.outputs().f;
        lqr.step(1e-3).unwrap();
        f
    });
    let dt = Preview::DEFAULT.preview_dt;
    let mut preview = Controller::new(ControllerParams::with_law(Preview::DEFAULT)).unwrap();
    let j_preview = bump_cost(|t, x| {
        let mut ahead = PerSample::default();
        for (j, zr) in ahead.0.iter_mut().enumerate() {
            *zr = bump(t + j as f64 * dt).0;
        }
        preview.set_measurements(measurements(x)).unwrap();
        preview
            .set_preview_inputs(PreviewInputs {
                zr_ahead: ahead,
                confidence: 1.0,
            })
            .unwrap();
        let f = preview.outputs().f;
        preview.step(1e-3).unwrap();
        f
    });
    println!(
        "bump 0.05 m: LQR cost lqr {j_lqr:.6e}, preview {j_preview:.6e} ({:.1} % lower)",
        100.0 * (1.0 - j_preview / j_lqr)
    );
    assert!(j_preview < j_lqr);
    assert_eq!(
        ControllerParams::with_law(Preview::DEFAULT).law,
        Law::Preview
    );
}

/// More road ahead, lower cost: the design's horizon from 1 sample (no preview, = lqr) up to the
/// law's 50 (0.49 s at 0.01 s), each longer horizon strictly cheaper. Beyond 0.5 s the preview
/// gains are below 1 % of their peak and the cost is flat: measured 31.20 % of lqr's at 50
/// samples, 31.02 % at 75 and at 100 (100 is 8.5e-5 relative above 75, the size of the error of
/// reading the smooth bump as straight lines between samples, which the design assumes), so
/// there the test asserts only that a longer horizon never does worse than the law's.
#[test]
fn the_cost_falls_with_the_horizon() {
    let v = Vehicle::DEFAULT;
    let w = LqrWeights::DEFAULT;
    let dt = 0.01;
    let lqr_k = design_lqr(&v, &w).unwrap().k;
    let j_lqr = bump_cost(|_, x| RowVector4::from_row_slice(&lqr_k).dot(&x.transpose()));
    let cost = |n: usize| {
        let design = design_preview(&v, &w, n, dt).unwrap();
        let k = RowVector4::from_row_slice(&design.lqr.k);
        let j = bump_cost(|t, x| {
            let ff: f64 = design
                .gains
                .iter()
                .enumerate()
                .map(|(i, kp)| kp * bump(t + i as f64 * dt).0)
                .sum();
            k.dot(&x.transpose()) + ff
        });
        println!(
            "horizon {n} samples ({:.2} s): LQR cost {j:.6e} ({:.2} % of lqr)",
            (n - 1) as f64 * dt,
            100.0 * j / j_lqr
        );
        j
    };
    assert_eq!(cost(1), j_lqr, "one sample: no preview");
    let mut previous = j_lqr;
    for n in [2, 3, 5, 10, 20, 35, PREVIEW_SAMPLES] {
        let j = cost(n);
        assert!(j < previous, "horizon {n}: {j:e} >= {previous:e}");
        previous = j;
    }
    for n in [75, 100, 150] {
        let j = cost(n);
        assert!(j < previous, "horizon {n}: {j:e} >= the law's {previous:e}");
    }
}

/// Through the FMU's variables: `law = 8`, the road ahead and the confidence as inputs, `F` the
/// library controller's force for the same inputs.
#[test]
fn the_fmu_inputs_reach_the_preview_law() {
    use fmi_export::instance::Instance;
    use fmi_export::{Log, Model};
    use fmu_controller::SuspensionController as M;
    let vr = |name: &str| M::VARIABLES.iter().find(|v| v.name == name).unwrap().vr;
    let guid = fmi_export::guid::<M>();
    let mut fmu = Instance::<M>::new("controller", true, &guid, None, Log::detached())
        .map_err(|(_, message)| message)
        .unwrap();
    fmu.set_integer(&[vr("law")], &[8]).unwrap();
    fmu.setup_experiment(0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    let mut ahead = PerSample::default();
    for (j, zr) in ahead.0.iter_mut().enumerate() {
        *zr = 0.002 * j as f64;
    }
    let names: Vec<String> = (0..PREVIEW_SAMPLES)
        .map(|j| format!("zr_ahead_{j}"))
        .collect();
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    fmu.set_real(&vrs, &ahead.0).unwrap();
    fmu.set_real(&[vr("preview_confidence"), vr("zs_dot")], &[0.6, 0.1])
        .unwrap();
    let mut f = [f64::NAN];
    fmu.get_real(&[vr("F")], &mut f).unwrap();
    let mut c = Controller::new(ControllerParams::with_law(Preview::DEFAULT)).unwrap();
    c.set_measurements(Measurements {
        zs_dot: 0.1,
        ..Measurements::default()
    })
    .unwrap();
    c.set_preview_inputs(PreviewInputs {
        zr_ahead: ahead,
        confidence: 0.6,
    })
    .unwrap();
    assert_eq!(f[0].to_bits(), c.outputs().f.to_bits());
    // The road rises 0.002 m per sample ahead: the feedforward acts, beyond the state feedback.
    let feedback = c.designed_gains().unwrap()[1] * 0.1;
    assert!(
        (f[0] - feedback).abs() > 1.0,
        "F = {} N, feedback {feedback} N",
        f[0]
    );
}
