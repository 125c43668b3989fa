//! Gauss-Seidel and Jacobi against the discrete-time closed forms of small coupled systems,
//! the exchange order derived from feedthrough, algebraic loops, multi-rate hold and exact time.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod system_mocks;

use std::cell::RefCell;
use std::rc::Rc;

use engine::algorithm::{self, Method, RunError, Settings};
use engine::participant::Direction;
use engine::system::System;
use system_mocks::{Collect, Log, Mock, first_order, gain, port};

const H: f64 = 0.1;

fn phi_gamma(a: f64, b: f64, h: f64) -> (f64, f64) {
    let phi = (-a * h).exp();
    (phi, b * (1.0 - phi) / a)
}

fn run(system: &mut System, settings: &Settings) -> Collect {
    let mut collect = Collect::default();
    algorithm::run(system, settings, &mut [&mut collect]).unwrap();
    collect
}

/// Two lags feeding each other without feedthrough: z_{n+1} = M z_n, with M the sampled
/// coupling matrix; the closed form M^n z_0 is taken by exponentiation by squaring.
#[test]
fn two_coupled_lags_follow_the_matrix_power_with_both_methods() {
    let (a1, b1, a2, b2) = (1.0, 0.5, 3.0, -2.0);
    let (p1, g1) = phi_gamma(a1, b1, H);
    let (p2, g2) = phi_gamma(a2, b2, H);
    let m = [[p1, g1], [g2, p2]];
    for method in [Method::GaussSeidel, Method::Jacobi] {
        let mut system = System::new();
        system.add(Box::new(first_order("a", a1, b1, 1.0))).unwrap();
        system
            .add(Box::new(first_order("b", a2, b2, -0.5)))
            .unwrap();
        system.connect_names("a.x", "b.u").unwrap();
        system.connect_names("b.x", "a.u").unwrap();
        let out = run(&mut system, &Settings::fixed(method, 0.0, 5.0, H));
        let (xa, xb) = (out.series("a.x"), out.series("b.x"));
        assert_eq!(xa.len(), 51);
        for n in 0..xa.len() {
            let mn = matrix_power(m, n as u32);
            let expected_a = mn[0][0] * 1.0 + mn[0][1] * -0.5;
            let expected_b = mn[1][0] * 1.0 + mn[1][1] * -0.5;
            assert!((xa[n] - expected_a).abs() < 1e-13, "{method:?} a at {n}");
            assert!((xb[n] - expected_b).abs() < 1e-13, "{method:?} b at {n}");
        }
    }
}

fn matrix_power(m: [[f64; 2]; 2], mut n: u32) -> [[f64; 2]; 2] {
    let mul = |x: [[f64; 2]; 2], y: [[f64; 2]; 2]| {
        let mut r = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                r[i][j] = x[i][0] * y[0][j] + x[i][1] * y[1][j];
            }
        }
        r
    };
    let (mut result, mut base) = ([[1.0, 0.0], [0.0, 1.0]], m);
    while n > 0 {
        if n & 1 == 1 {
            result = mul(result, base);
        }
        base = mul(base, base);
        n >>= 1;
    }
    result
}

/// A lag closed by a static gain (direct feedthrough). Gauss-Seidel reads the gain after its
/// input was set: x_{n+1} = (phi + gamma k) x_n = r^n x_0. Jacobi reads the gain's output of the
/// previous point: x_{n+1} = phi x_n + gamma k x_{n-1} with x_{-1} = 0 (input 0 before start),
/// solved by the roots of r^2 = phi r + gamma k.
#[test]
fn feedthrough_separates_gauss_seidel_from_jacobi_as_the_closed_forms_say() {
    let (a, b, k, x0) = (1.0, 1.0, -0.5, 2.0);
    let (phi, gamma) = phi_gamma(a, b, H);
    let build = || {
        let mut system = System::new();
        system.add(Box::new(gain("g", k))).unwrap();
        system.add(Box::new(first_order("lag", a, b, x0))).unwrap();
        system.connect_names("lag.x", "g.u").unwrap();
        system.connect_names("g.y", "lag.u").unwrap();
        system
    };
    let gs = run(
        &mut build(),
        &Settings::fixed(Method::GaussSeidel, 0.0, 3.0, H),
    );
    let r = phi + gamma * k;
    for (n, x) in gs.series("lag.x").iter().enumerate() {
        assert!(
            (x - x0 * r.powi(n as i32)).abs() < 1e-13,
            "gauss-seidel at {n}"
        );
    }
    let jacobi = run(&mut build(), &Settings::fixed(Method::Jacobi, 0.0, 3.0, H));
    let disc = (phi * phi + 4.0 * gamma * k).sqrt();
    let (r1, r2) = ((phi + disc) / 2.0, (phi - disc) / 2.0);
    // x_0 = c1 + c2 = x0, x_1 = c1 r1 + c2 r2 = phi x0.
    let c1 = x0 * (phi - r2) / (r1 - r2);
    let c2 = x0 - c1;
    let series = jacobi.series("lag.x");
    for (n, x) in series.iter().enumerate() {
        let expected = c1 * r1.powi(n as i32) + c2 * r2.powi(n as i32);
        assert!(
            (x - expected).abs() < 1e-12,
            "jacobi at {n}: {x} vs {expected}"
        );
    }
    assert!(
        (series[5] - x0 * r.powi(5)).abs() > 1e-4,
        "the methods must differ"
    );
}

fn logged(mut mock: Mock, log: &Log) -> Mock {
    mock.log = Some(log.clone());
    mock
}

/// A road (no inputs), a plant whose velocity depends on the road directly and whose
/// acceleration depends on the road and the force, and a controller with direct feedthrough:
/// the master loop of the quarter car.
fn quarter_car_like(log: &Log, controller_input: &str) -> System {
    let road = Mock::new("road", vec![port("zr", Direction::Output, 0, Some(vec![]))]);
    let plant = Mock::new(
        "plant",
        vec![
            port("zr", Direction::Input, 0, None),
            port("F", Direction::Input, 1, None),
            port("zs", Direction::Output, 10, Some(vec![])),
            port("zs_dot", Direction::Output, 11, Some(vec![0])),
            port("zs_ddot", Direction::Output, 12, Some(vec![0, 1])),
        ],
    );
    let controller = Mock::new(
        "controller",
        vec![
            port("v", Direction::Input, 0, None),
            port("F", Direction::Output, 10, None),
        ],
    );
    let mut system = System::new();
    // Added in the reverse of the order the exchanges need.
    system.add(Box::new(logged(controller, log))).unwrap();
    system.add(Box::new(logged(plant, log))).unwrap();
    system.add(Box::new(logged(road, log))).unwrap();
    system.connect_names("road.zr", "plant.zr").unwrap();
    system
        .connect_names(controller_input, "controller.v")
        .unwrap();
    system.connect_names("controller.F", "plant.F").unwrap();
    system
}

/// The exchanges of the first communication point (initialisation left out), before any step.
fn first_point_calls(log: &Log) -> Vec<String> {
    log.borrow()
        .iter()
        .take_while(|c| !c.contains(".step"))
        .filter(|c| !c.ends_with("initialize[]"))
        .cloned()
        .collect()
}

#[test]
fn gauss_seidel_order_follows_the_feedthrough_dependencies() {
    let log: Log = Rc::new(RefCell::new(Vec::new()));
    let mut system = quarter_car_like(&log, "plant.zs_dot");
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 0.1, H);
    algorithm::run(&mut system, &settings, &mut []).unwrap();
    let first_point = first_point_calls(&log);
    assert_eq!(
        first_point,
        [
            "road.get[0]",
            "plant.set[0]",
            "plant.get[11]",
            "controller.set[0]",
            "controller.get[10]",
            "plant.set[1]",
        ],
        "with no observer only the connected outputs are read"
    );
    // Each participant is initialised right before its first read, so the inputs set before
    // are its initial inputs (the plant starts on the road's height); the controller's force
    // reaches the plant after the plant's initialisation, since the force depends on it.
    let calls: Vec<String> = log.borrow().iter().take(9).cloned().collect();
    assert_eq!(
        calls,
        [
            "road.initialize[]",
            "road.get[0]",
            "plant.set[0]",
            "plant.initialize[]",
            "plant.get[11]",
            "controller.set[0]",
            "controller.initialize[]",
            "controller.get[10]",
            "plant.set[1]",
        ]
    );
}

/// An observer that wants every output makes the master read the unconnected ones too, after
/// the inputs they depend on are set.
#[test]
fn unconnected_outputs_are_read_only_for_an_observer_that_wants_them() {
    struct All;
    impl algorithm::Observer for All {
        fn observed(
            &mut self,
            _: u64,
            _: f64,
            _: &algorithm::Values,
        ) -> Result<(), algorithm::ObserverError> {
            Ok(())
        }
    }
    let log: Log = Rc::new(RefCell::new(Vec::new()));
    let mut system = quarter_car_like(&log, "plant.zs_dot");
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 0.1, H);
    algorithm::run(&mut system, &settings, &mut [&mut All]).unwrap();
    let first_point = first_point_calls(&log);
    assert_eq!(
        first_point.last().map(String::as_str),
        Some("plant.get[10, 12]"),
        "{first_point:?}"
    );
}

#[test]
fn an_algebraic_loop_is_reported_with_its_variables() {
    let log: Log = Rc::new(RefCell::new(Vec::new()));
    let mut system = quarter_car_like(&log, "plant.zs_ddot");
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 1.0, H);
    let error = algorithm::run(&mut system, &settings, &mut []).unwrap_err();
    let RunError::AlgebraicLoop(cycle) = &error else {
        panic!("expected an algebraic loop, got {error}");
    };
    let mut names = cycle.variables.clone();
    assert_eq!(names.first(), names.last());
    names.pop();
    names.sort();
    assert_eq!(
        names,
        ["controller.F", "controller.v", "plant.F", "plant.zs_ddot"]
    );
    let message = error.to_string();
    assert!(message.starts_with("algebraic loop: "), "{message}");
    assert!(
        message.contains("plant.zs_ddot -> controller.v"),
        "{message}"
    );
    assert!(message.contains("controller.F -> plant.F"), "{message}");
    // Jacobi has no same-instant dependency, so the same system runs.
    let settings = Settings::fixed(Method::Jacobi, 0.0, 1.0, H);
    algorithm::run(&mut system, &settings, &mut []).unwrap();
}

/// A counter (its output is the number of steps it took) at multiple 3 feeding a recorder at
/// multiple 1, and a fast source feeding the slow one: the slow participant is read, written and
/// stepped only at its own points, with steps of 3 h, the last one shortened to the stop time.
#[test]
fn multi_rate_holds_inputs_and_outputs_between_a_participants_steps() {
    for method in [Method::GaussSeidel, Method::Jacobi] {
        multi_rate_hold(method);
    }
}

fn multi_rate_hold(method: Method) {
    let log: Log = Rc::new(RefCell::new(Vec::new()));
    let mut source = first_order("fast", 1.0, 0.0, 1.0);
    source.advance = Box::new(|state, _, _| state[0] += 1.0);
    let mut slow = Mock::new(
        "slow",
        vec![
            port("u", Direction::Input, 0, None),
            port("count", Direction::Output, 100, Some(vec![])),
            port("held_u", Direction::Output, 101, Some(vec![])),
            port("elapsed", Direction::Output, 102, Some(vec![])),
        ],
    );
    slow.state = vec![0.0, 0.0, 0.0];
    slow.output = Box::new(|state, _, r| state[(r - 100) as usize]);
    slow.advance = Box::new(|state, inputs, h| {
        state[0] += 1.0;
        state[1] = inputs[0];
        state[2] += h;
    });
    let slow_log = log.clone();
    let mut system = System::new();
    system.add(Box::new(source)).unwrap();
    system.add(Box::new(logged(slow, &slow_log))).unwrap();
    system.connect_names("fast.x", "slow.u").unwrap();
    let mut settings = Settings::fixed(method, 0.0, 1.0, H);
    settings.multiples = vec![1, 3];
    let out = run(&mut system, &settings);
    // Points n = 0..=10; slow is due at 0, 3, 6, 9 and at the stop point 10.
    let count = out.series("slow.count");
    let expected: Vec<f64> = (0..=10u32)
        .map(|n| match n {
            0..=2 => 0.0,
            3..=5 => 1.0,
            6..=8 => 2.0,
            9 => 3.0,
            _ => 4.0,
        })
        .collect();
    assert_eq!(count, expected);
    // fast.x = n + 1 at point n; slow saw its input at its own points only: held_u after its
    // step from point m is fast.x at m.
    let held = out.series("slow.held_u");
    let expected_held: Vec<f64> = (0..=10u32)
        .map(|n| match n {
            0..=2 => 0.0,
            3..=5 => 1.0,
            6..=8 => 4.0,
            9 => 7.0,
            _ => 10.0,
        })
        .collect();
    assert_eq!(held, expected_held);
    // Steps of 3 h, 3 h, 3 h and a last one of h that ends at the stop time.
    let elapsed = out.series("slow.elapsed");
    assert!((elapsed[10] - 1.0).abs() < 1e-15, "{elapsed:?}");
    assert!((elapsed[9] - 0.9).abs() < 1e-15, "{elapsed:?}");
    let calls = log.borrow();
    assert_eq!(
        calls.iter().filter(|c| c.as_str() == "slow.step[]").count(),
        4
    );
    assert_eq!(
        calls.iter().filter(|c| c.as_str() == "slow.set[0]").count(),
        5
    );
}

/// Time is start + n h: after 1e6 steps of 1 ms (not a binary fraction) the time is still the
/// correctly rounded n/1000 within 1 ulp, where a running sum would be off by many ulps.
#[test]
fn time_is_start_plus_n_h_without_drift() {
    struct Times {
        worst_ulps: f64,
        last: f64,
    }
    impl engine::algorithm::Observer for Times {
        fn observed(
            &mut self,
            step: u64,
            time: f64,
            _: &engine::algorithm::Values,
        ) -> Result<(), engine::algorithm::ObserverError> {
            let exact = 2.0 + step as f64 / 1000.0;
            let ulp = f64::EPSILON * exact;
            self.worst_ulps = self.worst_ulps.max((time - exact).abs() / ulp);
            self.last = time;
            Ok(())
        }
    }
    let mut system = System::new();
    system
        .add(Box::new(first_order("lag", 1.0, 1.0, 0.0)))
        .unwrap();
    let mut times = Times {
        worst_ulps: 0.0,
        last: 0.0,
    };
    let settings = Settings::fixed(Method::GaussSeidel, 2.0, 1002.0, 1e-3);
    algorithm::run(&mut system, &settings, &mut [&mut times]).unwrap();
    assert_eq!(times.last, 1002.0);
    assert!(times.worst_ulps <= 1.0, "{} ulps", times.worst_ulps);
    let mut sum = 2.0f64;
    (0..1_000_000).for_each(|_| sum += 1e-3);
    assert!(
        (sum - 1002.0).abs() > 1e3 * f64::EPSILON * 1002.0,
        "a sum drifts: {sum}"
    );
}

/// A stop time between grid points ends the run with a shortened step, as fmpy does.
#[test]
fn a_stop_time_off_the_grid_shortens_the_last_step() {
    let mut system = System::new();
    system
        .add(Box::new(first_order("lag", 1.0, 1.0, 1.0)))
        .unwrap();
    let mut collect = Collect::default();
    let settings = Settings::fixed(Method::Jacobi, 0.0, 1.05, 0.1);
    let summary = algorithm::run(&mut system, &settings, &mut [&mut collect]).unwrap();
    assert_eq!((summary.last_step, summary.end_time), (11, 1.05));
    let times: Vec<f64> = collect.rows.iter().map(|(_, t, _)| *t).collect();
    assert_eq!(times.len(), 12);
    assert_eq!(times[10], 1.0);
    assert_eq!(times[11], 1.05);
    // x' = -x from 1 with u = 0: x(1.05) = exp(-1.05) (exact steps of 0.1 and one of 0.05).
    let x = collect.series("lag.x");
    assert!((x[11] - (-1.05f64).exp()).abs() < 1e-14, "{}", x[11]);
    let error = algorithm::run(
        &mut System::new(),
        &Settings::fixed(Method::Jacobi, 0.0, -1.0, 0.1),
        &mut [],
    )
    .unwrap_err();
    assert!(error.to_string().contains("before the start"), "{error}");
}

#[test]
fn a_discarded_step_ends_the_run_cleanly_at_the_last_good_point() {
    let mut lag = first_order("lag", 1.0, 1.0, 0.0);
    lag.discard_at = Some(0.5);
    let mut system = System::new();
    system.add(Box::new(lag)).unwrap();
    let mut collect = Collect::default();
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 1.0, H);
    let summary = algorithm::run(&mut system, &settings, &mut [&mut collect]).unwrap();
    assert_eq!(summary.discarded_by.as_deref(), Some("lag"));
    assert_eq!(summary.last_step, 5);
    assert_eq!(summary.end_time, 0.5);
    assert_eq!(collect.rows.len(), 6);
}

/// Ports of one participant are batched: a controller fed by three plant outputs, one of which
/// depends on nothing, is written once, not once per readiness wave; the plant is written twice
/// (road, then force) and read twice (before and after the force).
#[test]
fn exchanges_are_batched_per_participant() {
    use engine::algorithm::schedule::{self, Exchange};
    let road = Mock::new("road", vec![port("zr", Direction::Output, 0, Some(vec![]))]);
    let plant = Mock::new(
        "plant",
        vec![
            port("zr", Direction::Input, 0, None),
            port("F", Direction::Input, 1, None),
            port("defl", Direction::Output, 10, Some(vec![])),
            port("zs_dot", Direction::Output, 11, Some(vec![0])),
            port("zs_ddot", Direction::Output, 12, Some(vec![0, 1])),
        ],
    );
    let controller = Mock::new(
        "controller",
        vec![
            port("defl", Direction::Input, 0, None),
            port("v", Direction::Input, 1, None),
            port("F", Direction::Output, 10, None),
        ],
    );
    let mut system = System::new();
    system.add(Box::new(road)).unwrap();
    system.add(Box::new(plant)).unwrap();
    system.add(Box::new(controller)).unwrap();
    system.connect_names("road.zr", "plant.zr").unwrap();
    system
        .connect_names("plant.defl", "controller.defl")
        .unwrap();
    system
        .connect_names("plant.zs_dot", "controller.v")
        .unwrap();
    system.connect_names("controller.F", "plant.F").unwrap();
    let exchanges = schedule::gauss_seidel(&system).unwrap();
    let get = |participant, ports: &[usize]| Exchange::Get {
        participant,
        ports: ports.to_vec(),
    };
    let set = |participant, ports: &[usize]| Exchange::Set {
        participant,
        ports: ports.to_vec(),
    };
    assert_eq!(
        exchanges,
        [
            get(0, &[0]),
            set(1, &[0]),
            get(1, &[2, 3]),
            set(2, &[0, 1]),
            get(2, &[2]),
            set(1, &[1]),
            get(1, &[4]),
        ]
    );
}

/// A lag that cannot step more than 0.03 s, closed by a gain, at h = 0.1 s: with rollback each
/// step is restored and covered by four steps of 0.025 s with exchanges in between, so the grid
/// values are x0 r'^(4n) with r' = phi(0.025) + gamma(0.025) k; without enough halvings, or
/// without rollback, the run ends at the first step.
#[test]
fn rollback_halves_a_discarded_step_until_it_is_taken() {
    let (a, b, k, x0) = (1.0, 1.0, -0.5, 2.0);
    let build = || {
        let mut lag = first_order("lag", a, b, x0);
        lag.discard_above = Some(0.03);
        lag.saveable = true;
        let mut g = gain("g", k);
        g.saveable = true;
        let mut system = System::new();
        system.add(Box::new(g)).unwrap();
        system.add(Box::new(lag)).unwrap();
        system.connect_names("lag.x", "g.u").unwrap();
        system.connect_names("g.y", "lag.u").unwrap();
        system
    };
    let mut settings = Settings::fixed(Method::GaussSeidel, 0.0, 1.0, H);
    settings.rollback = Some(2);
    let out = run(&mut build(), &settings);
    let (phi, gamma) = phi_gamma(a, b, H / 4.0);
    let r = phi + gamma * k;
    let x = out.series("lag.x");
    assert_eq!(x.len(), 11);
    for (n, value) in x.iter().enumerate() {
        let expected = x0 * r.powi(4 * n as i32);
        assert!(
            (value - expected).abs() < 1e-13,
            "n = {n}: {value} vs {expected}"
        );
    }
    for halvings in [None, Some(1)] {
        settings.rollback = halvings;
        let mut collect = Collect::default();
        let summary = algorithm::run(&mut build(), &settings, &mut [&mut collect]).unwrap();
        assert_eq!(summary.discarded_by.as_deref(), Some("lag"), "{halvings:?}");
        assert_eq!(summary.end_time, 0.0);
    }
}

#[test]
fn rollback_is_refused_when_a_participant_cannot_save_its_state() {
    let mut system = System::new();
    system
        .add(Box::new(first_order("lag", 1.0, 1.0, 0.0)))
        .unwrap();
    let mut settings = Settings::fixed(Method::Jacobi, 0.0, 1.0, H);
    settings.rollback = Some(3);
    let error = algorithm::run(&mut system, &settings, &mut []).unwrap_err();
    assert!(error.to_string().contains("`lag` cannot"), "{error}");
}
