//! Wrong sequence ids, states, receivers, lengths and unknown PDUs get DCPLib's NACKs and
//! silences (`shared/dcp/README.md`), and a resend with the right sequence id works.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod support;

use std::net::SocketAddr;
use std::time::Instant;

use dcp::pdu::{Pdu, StcKind};
use dcp::slave::{Action, FailSafe, Model, Slave};
use dcp::{SlaveDescription, Value};

struct Nothing;
impl Model for Nothing {
    fn set_input(&mut self, _: u64, _: &Value) -> Result<(), String> {
        Ok(())
    }
    fn get_output(&mut self, _: u64) -> Result<Value, String> {
        Ok(Value::Real(0.0))
    }
    fn initialize(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn step(&mut self, _: f64, _: f64) -> Result<(), String> {
        Ok(())
    }
    fn stop(&mut self) {}
}

fn slave() -> Slave {
    let path = support::trace::folder().join("slave-description.dcpx");
    let desc = SlaveDescription::read(&std::fs::read_to_string(path).unwrap()).unwrap();
    Slave::new(
        desc,
        FailSafe::default(),
        Box::new(|| Ok(Box::new(Nothing) as Box<dyn Model>)),
    )
}

fn answers(slave: &mut Slave, bytes: &[u8]) -> Vec<Pdu> {
    let master: SocketAddr = "127.0.0.1:8081".parse().unwrap();
    slave
        .handle(bytes, master, Instant::now())
        .into_iter()
        .filter_map(|a| match a {
            Action::Send(_, b) => Some(Pdu::decode(&b).unwrap()),
            _ => None,
        })
        .collect()
}

fn registered() -> Slave {
    let mut s = slave();
    let register = Pdu::Register {
        seq: 0,
        receiver: 1,
        state: 0,
        uuid: s.description().uuid.0,
        op_mode: 2,
        major: 1,
        minor: 0,
    };
    assert_eq!(
        answers(&mut s, &register.encode()),
        [
            Pdu::Ack {
                resp_seq: 0,
                sender: 1
            },
            Pdu::StateChanged {
                sender: 1,
                state: 1
            }
        ]
    );
    s
}

fn nack(resp_seq: u16, exp_seq: u16, error_code: u16) -> Vec<Pdu> {
    vec![Pdu::Nack {
        resp_seq,
        sender: 1,
        exp_seq,
        error_code,
    }]
}

#[test]
fn a_wrong_sequence_id_is_nacked_and_a_resend_with_the_right_one_works() {
    let mut s = registered();
    let time_res = |seq| {
        Pdu::TimeRes {
            seq,
            receiver: 1,
            numerator: 1,
            denominator: 100,
        }
        .encode()
    };
    assert_eq!(answers(&mut s, &time_res(5)), nack(5, 1, 0x2013));
    assert_eq!(
        answers(&mut s, &time_res(1)),
        [Pdu::Ack {
            resp_seq: 1,
            sender: 1
        }]
    );
    // The same again is a wrong sequence id now.
    assert_eq!(answers(&mut s, &time_res(1)), nack(1, 2, 0x2013));
}

#[test]
fn wrong_states_state_ids_lengths_and_values_get_their_codes() {
    let mut s = registered();
    // STC_configure is not allowed in CONFIGURATION.
    let configure = Pdu::Stc {
        kind: StcKind::Configure,
        seq: 1,
        receiver: 1,
        state: 1,
    };
    assert_eq!(answers(&mut s, &configure.encode()), nack(1, 2, 0x1003));
    // STC_prepare with state_id PREPARED: INVALID_STATE_ID.
    let prepare = Pdu::Stc {
        kind: StcKind::Prepare,
        seq: 2,
        receiver: 1,
        state: 3,
    };
    assert_eq!(answers(&mut s, &prepare.encode()), nack(2, 3, 0x200D));
    // Nothing configured: no time resolution.
    let prepare = Pdu::Stc {
        kind: StcKind::Prepare,
        seq: 3,
        receiver: 1,
        state: 1,
    };
    assert_eq!(answers(&mut s, &prepare.encode()), nack(3, 4, 0x3009));
    // A length that does not match the type.
    assert_eq!(answers(&mut s, &[0x03, 4, 0, 1, 1, 0]), nack(4, 5, 0x2001));
    // An unknown value reference, an impossible cast, a time resolution the slave lacks.
    let input = Pdu::Input {
        seq: 5,
        receiver: 1,
        data_id: 1,
        pos: 0,
        target_vr: 99,
        source_data_type: 9,
    };
    assert_eq!(answers(&mut s, &input.encode()), nack(5, 6, 0x2012));
    let input = Pdu::Input {
        seq: 6,
        receiver: 1,
        data_id: 1,
        pos: 0,
        target_vr: 8,
        source_data_type: 10,
    };
    assert_eq!(answers(&mut s, &input.encode()), nack(6, 7, 0x200B));
    let res = Pdu::TimeRes {
        seq: 7,
        receiver: 1,
        numerator: 1,
        denominator: 7,
    };
    assert_eq!(answers(&mut s, &res.encode()), nack(7, 8, 0x200F));
    // STC_do_step is refused in CONFIGURATION; a PDU type we do not implement is NACKed.
    let step = Pdu::DoStep {
        seq: 8,
        receiver: 1,
        state: 1,
        steps: 1,
    };
    assert_eq!(answers(&mut s, &step.encode()), nack(8, 9, 0x1003));
    assert_eq!(
        answers(&mut s, &[0x27, 9, 0, 1, 0, 0, 0, 0]),
        nack(9, 10, 0x4005)
    );
    // The heartbeat is answered in any state.
    let inf = Pdu::InfState {
        seq: 10,
        receiver: 1,
    };
    assert_eq!(
        answers(&mut s, &inf.encode()),
        [Pdu::StateAck {
            resp_seq: 10,
            sender: 1,
            state: 1
        }]
    );
}

#[test]
fn wrong_receivers_unknown_types_short_datagrams_and_stray_data_get_silence() {
    let mut s = registered();
    let other = Pdu::TimeRes {
        seq: 1,
        receiver: 2,
        numerator: 1,
        denominator: 100,
    };
    assert!(answers(&mut s, &other.encode()).is_empty());
    assert!(answers(&mut s, &[0x55, 1, 0, 1]).is_empty());
    assert!(answers(&mut s, &[]).is_empty());
    assert!(answers(&mut s, &[0x03, 1]).is_empty());
    assert!(
        answers(
            &mut s,
            &Pdu::Data {
                seq: 0,
                data_id: 1,
                payload: vec![0; 8]
            }
            .encode()
        )
        .is_empty()
    );
    // Nothing above moved the sequence counter.
    let res = Pdu::TimeRes {
        seq: 1,
        receiver: 1,
        numerator: 1,
        denominator: 100,
    };
    assert_eq!(
        answers(&mut s, &res.encode()),
        [Pdu::Ack {
            resp_seq: 1,
            sender: 1
        }]
    );
}

#[test]
fn a_register_for_another_slave_or_mode_is_nacked() {
    let mut s = slave();
    let uuid = s.description().uuid.0;
    let mut other = uuid;
    other[0] ^= 1;
    let register = |uuid, op_mode| {
        Pdu::Register {
            seq: 0,
            receiver: 1,
            state: 0,
            uuid,
            op_mode,
            major: 1,
            minor: 0,
        }
        .encode()
    };
    assert_eq!(answers(&mut s, &register(other, 2)), nack(0, 1, 0x2011));
    assert_eq!(answers(&mut s, &register(uuid, 0)), nack(0, 1, 0x2008));
    assert_eq!(s.state(), dcp::State::Alive);
}

#[test]
fn random_bytes_never_crash_the_slave() {
    let mut rng = fastrand::Rng::with_seed(1515);
    let mut s = registered();
    for _ in 0..20_000 {
        let len = rng.usize(0..32);
        let mut bytes: Vec<u8> = (0..len).map(|_| rng.u8(..)).collect();
        if let Some(first) = bytes.first_mut() {
            // Mostly real types, so the checks past decoding are reached.
            if rng.bool() {
                *first =
                    [0x01, 0x03, 0x06, 0x07, 0x20, 0x22, 0x26, 0x2B, 0x80, 0xF0][rng.usize(0..10)];
            }
        }
        let _ = answers(&mut s, &bytes);
        let _ = s.poll(Instant::now());
    }
}
