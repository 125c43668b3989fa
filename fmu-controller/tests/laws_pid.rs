//! The sampled PID against discrete-time closed forms derived by hand.
//!
//! With a constant step h, r = 0 and a = tf/(tf + h), the backward-Euler forms of `laws/pid.rs` give:
//! - step y_0 = 0, y_k = Y (k >= 1): u_k = -kp*Y - ki*h*Y*k - kd*Y/(tf + h)*a^(k-1);
//! - ramp y_k = R*h*k: u_k = -kp*R*h*k - ki*R*h^2*k*(k+1)/2 - kd*R*(1 - a^k)
//!   (the derivative recursion D_k = a*D_(k-1) - kd*R*h/(tf + h) sums to a geometric series).

#![allow(clippy::expect_used)]

use fmu_controller::actuator::Actuator;
use fmu_controller::controller::{Controller, ControllerParams};
use fmu_controller::laws::Measurements;
use fmu_controller::laws::pid::{Pid, PidMeasurement};

fn pid_controller(pid: Pid, f_max: f64) -> Controller {
    let actuator = Actuator {
        f_max,
        ..Actuator::default()
    };
    Controller::new(ControllerParams {
        actuator,
        ..ControllerParams::with_law(pid)
    })
    .expect("valid")
}

fn on_zs(kp: f64, ki: f64, kd: f64, tf: f64) -> Pid {
    Pid {
        kp,
        ki,
        kd,
        tf,
        setpoint: 0.0,
        measurement: PidMeasurement::BodyDisplacement,
    }
}

/// Sets y = zs, reads F, steps h.
fn sample(c: &mut Controller, y: f64, h: f64) -> f64 {
    c.set_measurements(Measurements {
        zs: y,
        ..Default::default()
    })
    .expect("finite");
    let f = c.outputs().f;
    assert_eq!(c.outputs().f, f, "a second read gives the same force");
    c.step(h).expect("valid step");
    f
}

fn assert_close(actual: f64, expected: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= 1e-10 * (1.0 + expected.abs()),
        "{what}: {actual} vs {expected}"
    );
}

#[test]
fn step_response_matches_closed_form() {
    let (kp, ki, kd, tf, h, y) = (800.0, 300.0, 50.0, 0.02, 0.005, 0.03);
    let mut c = pid_controller(on_zs(kp, ki, kd, tf), f64::INFINITY);
    let a = tf / (tf + h);
    assert_eq!(sample(&mut c, 0.0, h), 0.0);
    for k in 1..400 {
        let expected = -kp * y - ki * h * y * k as f64 - kd * y / (tf + h) * a.powi(k - 1);
        assert_close(sample(&mut c, y, h), expected, &format!("step k = {k}"));
    }
}

#[test]
fn ramp_response_matches_closed_form() {
    let (kp, ki, kd, tf, h, rate) = (800.0, 300.0, 50.0, 0.02, 0.005, 0.4);
    let mut c = pid_controller(on_zs(kp, ki, kd, tf), f64::INFINITY);
    let a = tf / (tf + h);
    for k in 0..400 {
        let kf = k as f64;
        let expected = -kp * rate * h * kf
            - ki * rate * h * h * kf * (kf + 1.0) / 2.0
            - kd * rate * (1.0 - a.powi(k));
        assert_close(
            sample(&mut c, rate * h * kf, h),
            expected,
            &format!("ramp k = {k}"),
        );
    }
}

#[test]
fn variable_step_ramp_uses_the_previous_step() {
    // tf = 0: D_k = -kd*(y_k - y_(k-1))/h_(k-1) = -kd*R exactly for y = R*t, and the
    // backward-Euler integral is the right Riemann sum -ki*R*sum(h_(j-1)*t_j).
    let (kd, ki, rate) = (70.0, 200.0, 0.3);
    let mut c = pid_controller(on_zs(0.0, ki, kd, 0.0), f64::INFINITY);
    let steps: Vec<f64> = (0..200).map(|k| 1e-3 * (1.0 + (k % 7) as f64)).collect();
    let mut t = 0.0;
    let mut riemann = 0.0;
    for (k, h) in steps.iter().enumerate() {
        let f = sample(&mut c, rate * t, *h);
        if k == 0 {
            assert_eq!(f, 0.0);
        } else {
            riemann += steps[k - 1] * t;
            assert_close(f, -kd * rate - ki * rate * riemann, &format!("k = {k}"));
        }
        t += h;
    }
}

#[test]
fn anti_windup_keeps_the_integrator_bounded_and_unwinds_at_once() {
    let (ki, f_max, h) = (1000.0, 100.0, 1e-3);
    let mut c = pid_controller(on_zs(0.0, ki, 0.0, 0.0), f_max);
    // e = r - y = +1 for 10 s: a plain integrator would reach ki*10 = 10000 N.
    for _ in 0..10_000 {
        let f = sample(&mut c, -1.0, h);
        assert!(f <= f_max);
        assert!(
            c.pid_state().integral <= f_max + ki * h,
            "{}",
            c.pid_state().integral
        );
    }
    c.set_measurements(Measurements {
        zs: -1.0,
        ..Default::default()
    })
    .expect("finite");
    let out = c.outputs();
    assert!(out.saturated);
    assert!((out.f - f_max).abs() <= 1e-9 * f_max, "{}", out.f);
    // The error reverses: the output leaves the limit at the very next sample.
    let f = sample(&mut c, 1.0, h);
    assert!(f < f_max, "{f}");
    let f = sample(&mut c, 1.0, h);
    assert!(f < f_max - ki * h, "{f}");
}

#[test]
fn setpoint_change_gives_no_derivative_kick() {
    let (kp, ki, kd, tf, h, y) = (500.0, 100.0, 5000.0, 0.01, 1e-3, 0.02);
    let mut pid = on_zs(kp, ki, kd, tf);
    let mut c = pid_controller(pid, f64::INFINITY);
    for _ in 0..2000 {
        sample(&mut c, y, h);
    }
    c.set_measurements(Measurements {
        zs: y,
        ..Default::default()
    })
    .expect("finite");
    let before = c.outputs().f;
    let derivative_before = c.pid_state().derivative;
    let dr = 0.05;
    pid.setpoint += dr;
    let mut params = *c.params();
    params.laws.pid = pid;
    c.set_params(params).expect("valid");
    // Only P and the current integral increment see the setpoint: kp*dr + ki*h*dr.
    let after = c.outputs().f;
    assert_close(after - before, kp * dr + ki * h * dr, "setpoint jump");
    // Memory untouched by the change: the filtered derivative stays decayed (no kick).
    assert_eq!(c.pid_state().derivative, derivative_before);
    assert!(derivative_before.abs() < 1e-9);
}

#[test]
fn each_measurement_is_selected() {
    let m = Measurements {
        susp_deflection: 0.01,
        zs_dot: 0.2,
        tire_deflection: -0.003,
        zu_dot: -0.5,
        zs: 0.04,
        zs_ddot: 3.0,
    };
    let expected = [m.zs, m.zs_dot, m.zs_ddot, m.susp_deflection];
    for (measurement, y) in PidMeasurement::ALL.into_iter().zip(expected) {
        let pid = Pid {
            kp: 2.0,
            ki: 0.0,
            kd: 0.0,
            tf: 0.0,
            setpoint: 0.5,
            measurement,
        };
        let mut c = pid_controller(pid, f64::INFINITY);
        c.set_measurements(m).expect("finite");
        assert_close(c.outputs().f, 2.0 * (0.5 - y), measurement.name());
    }
}
