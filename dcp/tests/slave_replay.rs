//! The master's half of DCPLib's sessions (`shared/dcp/`) replayed into our slave, without
//! sockets: every datagram our slave sends back equals, byte for byte and in order, the one
//! DCPLib's slave sent. The model is scripted with the outputs DCPLib's slave computed, so the
//! test is about the protocol, not the physics.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod support;

use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use dcp::pdu::Pdu;
use dcp::slave::{Action, FailSafe, Model, Slave};
use dcp::{SlaveDescription, Value};
use support::trace::{Entry, read_trace};

/// Returns, after k steps, the k-th output DAT of the capture; records the inputs it gets.
struct Scripted {
    outputs: Vec<Vec<f64>>,
    steps: usize,
    inputs: Arc<Mutex<Vec<(u64, f64)>>>,
}

impl Model for Scripted {
    fn set_input(&mut self, vr: u64, value: &Value) -> Result<(), String> {
        self.inputs
            .lock()
            .unwrap()
            .push((vr, value.as_f64().unwrap()));
        Ok(())
    }
    fn get_output(&mut self, vr: u64) -> Result<Value, String> {
        Ok(Value::Real(self.outputs[self.steps][(vr - 9) as usize]))
    }
    fn initialize(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn step(&mut self, time: f64, step: f64) -> Result<(), String> {
        assert_eq!(step, 0.01);
        assert!((time - self.steps as f64 * 0.01).abs() < 1e-12);
        self.steps += 1;
        Ok(())
    }
    fn stop(&mut self) {}
}

fn description() -> SlaveDescription {
    let path = support::trace::folder().join("slave-description.dcpx");
    SlaveDescription::read(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn outputs_of(entries: &[Entry]) -> Vec<Vec<f64>> {
    entries
        .iter()
        .filter(|e| e.from_port == 8080 && e.kind == "DAT_input_output")
        .map(|e| {
            e.bytes[5..]
                .chunks(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect()
        })
        .collect()
}

fn slave_for(entries: &[Entry], inputs: Arc<Mutex<Vec<(u64, f64)>>>) -> Slave {
    let outputs = outputs_of(entries);
    let factory = Box::new(move || {
        Ok(Box::new(Scripted {
            outputs: outputs.clone(),
            steps: 0,
            inputs: inputs.clone(),
        }) as Box<dyn Model>)
    });
    Slave::new(description(), FailSafe::default(), factory)
}

/// Feeds the master's datagrams up to (not including) entry `until`; returns what the slave
/// sent, and checks it against the capture's slave datagrams of that stretch.
fn replay(entries: &[Entry], slave: &mut Slave, until: usize) -> Vec<Action> {
    let master: SocketAddr = "127.0.0.1:8081".parse().unwrap();
    let mut sent = Vec::new();
    let now = Instant::now();
    for entry in entries.iter().take(until).filter(|e| e.from_port == 8081) {
        sent.extend(slave.handle(&entry.bytes, master, now));
    }
    let expected: Vec<&Entry> = entries
        .iter()
        .take(until)
        .filter(|e| e.from_port == 8080)
        .collect();
    let ours: Vec<(SocketAddr, Vec<u8>)> = sent
        .iter()
        .filter_map(|a| match a {
            Action::Send(to, bytes) => Some((*to, bytes.clone())),
            _ => None,
        })
        .collect();
    for (i, (theirs, (to, bytes))) in expected.iter().zip(&ours).enumerate() {
        assert_eq!(*to, master, "datagram {i}");
        assert_eq!(
            bytes,
            &theirs.bytes,
            "datagram {i}: ours {:?}, DCPLib's #{} {}",
            Pdu::decode(bytes),
            theirs.index,
            theirs.text
        );
    }
    assert_eq!(ours.len(), expected.len());
    sent
}

#[test]
fn the_nrt_session_gets_dcplibs_answers_byte_for_byte() {
    let entries = read_trace("session-nrt.txt");
    let inputs = Arc::new(Mutex::new(Vec::new()));
    let mut slave = slave_for(&entries, inputs.clone());
    let sent = replay(&entries, &mut slave, entries.len());
    // 259 datagrams, 152 of them the slave's; the DAT port bound at STC_prepare.
    assert!(sent.contains(&Action::BindData("127.0.0.1:8082".parse().unwrap())));
    assert!(sent.contains(&Action::Deregistered));
    assert_eq!(slave.state(), dcp::State::Alive);
    // F = 0 N at initialisation, then 1000 N before each of the 20 steps (zr, not
    // configured, keeps its start value 0 m).
    let all = inputs.lock().unwrap();
    assert!(
        all.iter()
            .filter(|(vr, _)| *vr == 7)
            .all(|&(_, v)| v == 0.0)
    );
    let inputs: Vec<(u64, f64)> = all.iter().copied().filter(|(vr, _)| *vr == 8).collect();
    assert_eq!(inputs[0], (8, 0.0));
    assert_eq!(inputs.len(), 1 + 20);
    assert!(inputs[1..].iter().all(|&(vr, v)| vr == 8 && v == 1000.0));
    assert_eq!(slave.stats().nacks, 0);
}

#[test]
fn the_srt_session_gets_dcplibs_answers_up_to_the_run() {
    let entries = read_trace("session-srt-heartbeat.txt");
    let mut slave = slave_for(&entries, Arc::new(Mutex::new(Vec::new())));
    // Up to STC_run(CONFIGURED, 1797497858): register, configuration, the heartbeat in
    // SENDING_I answered after the outputs, as DCPLib did.
    let run = entries.iter().position(|e| e.kind == "STC_run").unwrap();
    replay(&entries, &mut slave, run);
    assert_eq!(slave.state(), dcp::State::Configured);
    // That start time is now in the past: INVALID_START_TIME, as DCPLib answers it.
    let master: SocketAddr = "127.0.0.1:8081".parse().unwrap();
    let answer = slave.handle(&entries[run].bytes, master, Instant::now());
    let Action::Send(_, bytes) = &answer[0] else {
        panic!("{answer:?}")
    };
    if entries[run].text.contains("start_time=1797497858")
        && std::time::SystemTime::now()
            > std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_797_497_859)
    {
        assert_eq!(
            Pdu::decode(bytes).unwrap(),
            Pdu::Nack {
                resp_seq: 18,
                sender: 1,
                exp_seq: 19,
                error_code: 0x200C
            }
        );
    }
}
