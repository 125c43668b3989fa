//! The LQR design against an independent solution: the test builds its own model and cost with
//! the cross term kept explicit, and solves the CARE by Newton-Kleinman iteration from the
//! passive (stable, K = 0) loop, each Lyapunov equation solved through Kronecker products.
//! The crate uses the Hamiltonian's matrix sign function instead.

#![allow(clippy::expect_used)]

use fmu_controller::controller::{ConfigError, Controller, ControllerParams};
use fmu_controller::laws::Lqr;
use fmu_controller::laws::{Law, Measurements};
use fmu_controller::lqr::{LqrError, LqrWeights, Vehicle, design_lqr};
use nalgebra::{DMatrix, DVector, Matrix4, RowVector4, Vector4};
use proptest::prelude::*;

/// The test's own model, x = [zs - zu, zs', zu - zr, zu'], from physics.md's equations.
struct Problem {
    a: Matrix4<f64>,
    b: Vector4<f64>,
    q: Matrix4<f64>,
    n: Vector4<f64>,
    r: f64,
}

fn problem(v: &Vehicle, w: &LqrWeights) -> Problem {
    // zs'' = (-ks*x1 - bs*(x2 - x4) + F)/ms, zu'' = (ks*x1 + bs*(x2 - x4) - kt*x3 - bt*x4 - F)/mu
    let acc_s = RowVector4::new(-v.ks / v.ms, -v.bs / v.ms, 0.0, v.bs / v.ms);
    let acc_u = RowVector4::new(
        v.ks / v.mu,
        v.bs / v.mu,
        -v.kt / v.mu,
        -(v.bs + v.bt) / v.mu,
    );
    let mut a = Matrix4::zeros();
    a.set_row(0, &RowVector4::new(0.0, 1.0, 0.0, -1.0));
    a.set_row(1, &acc_s);
    a.set_row(2, &RowVector4::new(0.0, 0.0, 0.0, 1.0));
    a.set_row(3, &acc_u);
    let b = Vector4::new(0.0, 1.0 / v.ms, 0.0, -1.0 / v.mu);
    // Expand q_acc*(acc_s x + F/ms)^2 + q_susp*x1^2 + q_tire*x3^2 + r*F^2 by hand.
    let mut q = acc_s.transpose() * acc_s * w.q_acc;
    q[(0, 0)] += w.q_susp;
    q[(2, 2)] += w.q_tire;
    let n = acc_s.transpose() * (w.q_acc / v.ms);
    let r = w.r + w.q_acc / (v.ms * v.ms);
    Problem { a, b, q, n, r }
}

/// Solves X' P + P X + M = 0 by vec(X'P + PX) = (I (x) X' + X' (x) I) vec(P).
fn lyapunov(x: &Matrix4<f64>, m: &Matrix4<f64>) -> Matrix4<f64> {
    let id = DMatrix::<f64>::identity(4, 4);
    let xt = DMatrix::from_column_slice(4, 4, x.transpose().as_slice());
    let op = id.kronecker(&xt) + xt.kronecker(&id);
    let rhs = -DVector::from_column_slice(m.as_slice());
    let vec_p = op
        .lu()
        .solve(&rhs)
        .expect("Lyapunov operator regular for a stable X");
    Matrix4::from_column_slice(vec_p.as_slice())
}

fn newton_kleinman(p: &Problem) -> (Matrix4<f64>, RowVector4<f64>) {
    let mut k = RowVector4::zeros();
    let mut sol = Matrix4::zeros();
    for _ in 0..100 {
        let closed = p.a - p.b * k;
        let m = p.q - p.n * k - k.transpose() * p.n.transpose() + k.transpose() * k * p.r;
        let next = lyapunov(&closed, &m);
        let k_next = (p.b.transpose() * next + p.n.transpose()) / p.r;
        let done = (next - sol).norm() <= 1e-14 * next.norm();
        sol = next;
        k = k_next;
        if done {
            break;
        }
    }
    (sol, k)
}

/// Relative residual of A'P + PA - (PB + N) R^-1 (B'P + N') + Q = 0 (the un-transformed form).
fn residual(p: &Problem, sol: &Matrix4<f64>) -> f64 {
    let g = sol * p.b + p.n;
    let terms = [
        p.a.transpose() * sol,
        sol * p.a,
        g * g.transpose() / p.r,
        p.q,
    ];
    let res = terms[0] + terms[1] - terms[2] + terms[3];
    res.norm() / terms.iter().map(|t| t.norm()).sum::<f64>()
}

fn check_design(v: &Vehicle, w: &LqrWeights) {
    let design = design_lqr(v, w).expect("design");
    let prob = problem(v, w);
    assert!(
        design.riccati_residual <= 1e-9,
        "crate residual {}",
        design.riccati_residual
    );
    let own = residual(&prob, &design.riccati_solution);
    assert!(
        own <= 1e-9,
        "residual of the crate's P in the test's form: {own:e}"
    );
    // k = -K and K = R^-1 (B'P + N') for the crate's own P.
    let k_from_p = -(prob.b.transpose() * design.riccati_solution + prob.n.transpose()) / prob.r;
    let k_scale = k_from_p.norm();
    for i in 0..4 {
        assert!(
            (design.k[i] - k_from_p[i]).abs() <= 1e-9 * k_scale,
            "k{} vs P",
            i + 1
        );
    }
    // Closed loop A + B k stable, and its eigenvalues are the reported poles.
    let closed = prob.a + prob.b * RowVector4::from_row_slice(&design.k);
    let mut poles: Vec<_> = closed.complex_eigenvalues().iter().copied().collect();
    let mut reported = design.closed_loop_poles.to_vec();
    let key = |z: &nalgebra::Complex<f64>| (z.re, z.im);
    poles.sort_by(|x, y| key(x).partial_cmp(&key(y)).expect("finite"));
    reported.sort_by(|x, y| key(x).partial_cmp(&key(y)).expect("finite"));
    for (p, r) in poles.iter().zip(&reported) {
        assert!(p.re < 0.0);
        assert!((p - r).norm() <= 1e-8 * (1.0 + p.norm()), "{p} vs {r}");
    }
}

#[test]
fn default_design_satisfies_riccati_and_matches_newton_kleinman() {
    for w in [
        LqrWeights::default(),
        LqrWeights {
            q_acc: 1.0,
            q_susp: 1e4,
            q_tire: 1e5,
            r: 1e-8,
        },
    ] {
        let v = Vehicle::default();
        check_design(&v, &w);
        let design = design_lqr(&v, &w).expect("design");
        let (p_nk, k_nk) = newton_kleinman(&problem(&v, &w));
        assert!(residual(&problem(&v, &w), &p_nk) <= 1e-9);
        let scale = k_nk.norm();
        for i in 0..4 {
            let k_ref = -k_nk[i];
            assert!(
                (design.k[i] - k_ref).abs() <= 1e-8 * scale,
                "k{}: sign function {} vs Newton-Kleinman {}",
                i + 1,
                design.k[i],
                k_ref
            );
        }
        assert!((design.riccati_solution - p_nk).norm() <= 1e-8 * p_nk.norm());
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_designs_are_verified(
        q_acc in log_uniform(1e-3, 1e3),
        q_susp in log_uniform(1e-2, 1e6),
        q_tire in log_uniform(1e-2, 1e7),
        r in log_uniform(1e-10, 1e-4),
        ms in 150.0..600.0f64,
        mu in 25.0..90.0f64,
        bs in 0.0..4000.0f64,
    ) {
        let v = Vehicle { ms, mu, bs, ..Vehicle::default() };
        check_design(&v, &LqrWeights { q_acc, q_susp, q_tire, r });
    }
}

#[test]
fn lqr_law_uses_the_designed_gains() {
    let params = ControllerParams {
        law: Law::Lqr,
        ..Default::default()
    };
    let lqr = &params.laws.lqr;
    let design = design_lqr(&lqr.vehicle, &lqr.weights).expect("design");
    let mut c = Controller::new(params).expect("valid");
    assert_eq!(c.designed_gains(), Some(design.k));
    let m = Measurements {
        susp_deflection: 0.01,
        zs_dot: -0.2,
        tire_deflection: 0.002,
        zu_dot: 0.4,
        ..Default::default()
    };
    c.set_measurements(m).expect("finite");
    let k = design.k;
    let expected = k[0] * 0.01 + k[1] * -0.2 + k[2] * 0.002 + k[3] * 0.4;
    assert!((c.outputs().f - expected).abs() <= 1e-12 * expected.abs());
    let other = Controller::new(ControllerParams::default()).expect("valid");
    assert_eq!(other.designed_gains(), None);
}

#[test]
fn impossible_designs_say_why() {
    let v = Vehicle::default();
    let w = LqrWeights::default();
    let err = design_lqr(&v, &LqrWeights { r: 0.0, ..w }).expect_err("r = 0");
    assert!(
        matches!(
            err,
            LqrError::OutOfRange {
                name: "weights.r",
                ..
            }
        ),
        "{err}"
    );
    let err = design_lqr(
        &v,
        &LqrWeights {
            q_tire: f64::NAN,
            ..w
        },
    )
    .expect_err("NaN");
    assert!(
        matches!(
            err,
            LqrError::NonFinite {
                name: "weights.q_tire",
                ..
            }
        ),
        "{err}"
    );
    let err = design_lqr(&Vehicle { ms: -1.0, ..v }, &w).expect_err("negative mass");
    assert!(
        matches!(
            err,
            LqrError::OutOfRange {
                name: "vehicle.ms",
                ..
            }
        ),
        "{err}"
    );
    // Undamped car, nothing weighted: the loop's modes on the imaginary axis are invisible to
    // the cost, so no stabilising solution exists.
    let undamped = Vehicle {
        bs: 0.0,
        bt: 0.0,
        ..v
    };
    let nothing = LqrWeights {
        q_acc: 0.0,
        q_susp: 0.0,
        q_tire: 0.0,
        r: 1e-6,
    };
    let err = design_lqr(&undamped, &nothing).expect_err("not stabilisable");
    assert!(
        matches!(
            err,
            LqrError::NoStabilisingSolution(_) | LqrError::Rejected { .. }
        ),
        "{err}"
    );
    // Through the controller the error names the LQR and is refused at configuration.
    let params = ControllerParams::with_law(Lqr {
        vehicle: undamped,
        weights: nothing,
    });
    let err = Controller::new(params).expect_err("refused");
    assert!(matches!(err, ConfigError::Lqr(_)), "{err}");
    println!("{err}");
}

/// The cost-to-go matrix P_K of a stabilising gain K: J = x0' P_K x0 from the Lyapunov equation
/// (A - BK)'P + P(A - BK) + Q - NK - K'N' + K'RK = 0.
fn cost_matrix(p: &Problem, k: &RowVector4<f64>) -> Matrix4<f64> {
    let closed = p.a - p.b * k;
    let m = p.q - p.n * k - k.transpose() * p.n.transpose() + k.transpose() * k * p.r;
    lyapunov(&closed, &m)
}

#[test]
fn no_nearby_gain_has_a_lower_cost() {
    // Optimality: for every initial state, the LQR gain's cost is the least, so P_K - P_opt is
    // positive semi-definite for any other stabilising K.
    let (v, w) = (Vehicle::default(), LqrWeights::default());
    let prob = problem(&v, &w);
    let design = design_lqr(&v, &w).expect("design");
    let k_opt = -RowVector4::from_row_slice(&design.k);
    let p_opt = cost_matrix(&prob, &k_opt);
    assert!((p_opt - design.riccati_solution).norm() <= 1e-8 * p_opt.norm());
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..50 {
        let perturbed = k_opt.map(|k| k * (1.0 + 0.2 * uniform()));
        let extra = cost_matrix(&prob, &perturbed) - p_opt;
        let min_eig = extra.symmetric_eigenvalues().min();
        assert!(
            min_eig >= -1e-9 * p_opt.norm(),
            "a lower cost at {perturbed}: {min_eig}"
        );
    }
}
