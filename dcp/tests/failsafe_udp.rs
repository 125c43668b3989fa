//! The fail-safe over 127.0.0.1: a master streams F = 1000 N at 1 kHz in SRT and goes silent;
//! the slave holds, ramps F to its safe value 0 N, reaches it within hold + ramp = 13 ms of the
//! last packet, and after 100 ms goes to ERROR_HANDLING and stops stepping.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod support;

use std::net::UdpSocket;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use dcp::dcpx::{SlaveDescription, Uuid};
use dcp::master::{MasterConfig, Session};
use dcp::slave::server::{Ended, Server};
use dcp::slave::{FailSafe, Model, Slave, SlaveStats};
use dcp::{DataType, OpMode, State, Value};

/// Output 2 is the input 1 it was stepped with.
#[derive(Default)]
struct Echo {
    input: f64,
    applied: f64,
}

impl Model for Echo {
    fn set_input(&mut self, _: u64, value: &Value) -> Result<(), String> {
        self.input = value.as_f64().unwrap();
        Ok(())
    }
    fn get_output(&mut self, _: u64) -> Result<Value, String> {
        Ok(Value::Real(self.applied))
    }
    fn initialize(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn step(&mut self, _: f64, _: f64) -> Result<(), String> {
        self.applied = self.input;
        Ok(())
    }
    fn stop(&mut self) {}
}

fn description(port: u16) -> SlaveDescription {
    support::echo::description("echo", Uuid([7; 16]), "F_applied", port)
}

#[test]
fn silent_inputs_ramp_to_the_safe_value_within_13_ms_then_the_slave_stops() {
    let control = UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = control.local_addr().unwrap().port();
    let (done, stats) = mpsc::channel::<(Ended, SlaveStats)>();
    let server = std::thread::spawn(move || {
        let failsafe = FailSafe {
            safe_values: vec![(1, 0.0)],
            ..FailSafe::default()
        };
        let mut slave = Slave::new(
            description(port),
            failsafe,
            Box::new(|| Ok(Box::new(Echo::default()) as Box<dyn Model>)),
        );
        let mut server = Server::new(control).unwrap();
        server.error_grace = Duration::from_millis(300);
        let ended = server.serve(&mut slave, true, &mut |_| {});
        done.send((ended, slave.stats().clone())).unwrap();
    });
    let config = MasterConfig {
        slave: format!("127.0.0.1:{port}").parse().unwrap(),
        uuid: Uuid([7; 16]),
        op_mode: OpMode::Srt,
        dcp_id: 1,
        time_res: (1, 1000),
        inputs: vec![(1, DataType::Float64)],
        outputs: vec![(2, DataType::Float64)],
        source_port: port,
        timeout: Duration::from_secs(2),
        heartbeat: None,
    };
    let mut master = Session::new(UdpSocket::bind("127.0.0.1:0").unwrap(), config);
    master.setup().unwrap();
    master.initialize(&[Value::Real(0.0)]).unwrap();
    master.start().unwrap();
    let origin = Instant::now();
    // 200 points at 1 kHz with F = 1000 N.
    for n in 1..=200u16 {
        let deadline = origin + Duration::from_millis(u64::from(n));
        master
            .receive_until(n, deadline + Duration::from_micros(500))
            .unwrap();
        master.send_inputs(&[Value::Real(1000.0)]).unwrap();
    }
    let silent_from = Instant::now();
    assert!(
        master.outputs()[0] == Value::Real(1000.0),
        "{:?}",
        master.outputs()
    );
    // Silence: watch the echoed force and the state until ERROR_HANDLING.
    let mut seen = Vec::new();
    let mut zero_at = None;
    let limit = silent_from + Duration::from_secs(2);
    while !matches!(master.state(), State::ErrorHandling | State::ErrorResolved)
        && Instant::now() < limit
    {
        let next = master.output_seq().unwrap().wrapping_add(1);
        let _ = master.receive_until(next, Instant::now() + Duration::from_millis(5));
        let f = master.outputs()[0].as_f64().unwrap();
        if seen.last() != Some(&f) {
            seen.push(f);
        }
        if f == 0.0 && zero_at.is_none() {
            zero_at = Some(silent_from.elapsed());
        }
    }
    let stopped_after = silent_from.elapsed();
    let (ended, stats) = stats.recv_timeout(Duration::from_secs(5)).unwrap();
    server.join().unwrap();
    assert!(matches!(
        master.state(),
        State::ErrorHandling | State::ErrorResolved
    ));
    assert!(
        matches!(ended, Ended::Error(ref m) if m.contains("no input for")),
        "{ended:?}"
    );
    // The slave measured the silence from the arrival of the last packet to each tick's due
    // time: the safe value was in force for the tick due before 13 ms had passed (whenever
    // the OS let it be computed).
    let safe_after = stats.safe_after.unwrap();
    assert!(safe_after <= Duration::from_millis(13), "{safe_after:?}");
    // The echoed force went down from 1000 N through intermediate values (the ramp), to 0 N.
    assert_eq!(seen.first(), Some(&1000.0), "{seen:?}");
    assert_eq!(seen.last(), Some(&0.0), "{seen:?}");
    assert!(seen.windows(2).all(|w| w[1] < w[0]), "{seen:?}");
    assert!(
        seen.len() >= 5,
        "the ramp has about 10 intermediate values at 1 kHz: {seen:?}"
    );
    assert!(zero_at.is_some());
    // ERROR_HANDLING came once 100 ms of silence had passed (and not before).
    assert!(
        stopped_after >= Duration::from_millis(100),
        "{stopped_after:?}"
    );
    assert!(stats.dat_gaps == 0 && stats.dat_dropped == 0, "{stats:?}");
}
