//! Every PDU of the two DCPLib sessions in `shared/dcp/` decoded and encoded again to the same
//! bytes, with the fields the capture's decoder printed; and the PDUs the sessions do not hold
//! against the byte layouts of `shared/dcp/README.md`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod support;

use std::net::Ipv4Addr;

use dcp::pdu::{DecodeError, Pdu, StcKind};
use support::trace::{Entry, read_trace};

/// The field `name=value` of a capture line.
fn field<'a>(entry: &'a Entry, name: &str) -> &'a str {
    let key = format!("{name}=");
    let start = entry
        .text
        .find(&key)
        .unwrap_or_else(|| panic!("#{}: no field {name}", entry.index));
    let rest = &entry.text[start + key.len()..];
    rest.split_whitespace().next().unwrap()
}

fn number(entry: &Entry, name: &str) -> u64 {
    field(entry, name).parse().unwrap()
}

const STATES: [&str; 19] = [
    "ALIVE",
    "CONFIGURATION",
    "PREPARING",
    "PREPARED",
    "CONFIGURING",
    "CONFIGURED",
    "INITIALIZING",
    "INITIALIZED",
    "SENDING_I",
    "SYNCHRONIZING",
    "SYNCHRONIZED",
    "RUNNING",
    "COMPUTING",
    "COMPUTED",
    "SENDING_D",
    "STOPPING",
    "STOPPED",
    "ERROR_HANDLING",
    "ERROR_RESOLVED",
];

fn state(entry: &Entry) -> u8 {
    let name = field(entry, "state_id");
    STATES.iter().position(|s| *s == name).unwrap() as u8
}

/// The decoded PDU agrees with what the capture's decoder printed.
fn check_fields(entry: &Entry, pdu: &Pdu) {
    let kind = entry.kind.as_str();
    match pdu {
        Pdu::Register {
            seq,
            receiver,
            state: st,
            uuid,
            op_mode,
            major,
            minor,
        } => {
            assert_eq!(kind, "STC_register");
            assert_eq!(u64::from(*seq), number(entry, "pdu_seq_id"));
            assert_eq!(u64::from(*receiver), number(entry, "receiver"));
            assert_eq!(*st, state(entry));
            assert_eq!(
                dcp::Uuid(*uuid).to_string(),
                field(entry, "slave_uuid(raw bytes)")
            );
            let mode = ["HRT", "SRT", "NRT"]
                .iter()
                .position(|m| *m == field(entry, "op_mode"));
            assert_eq!(Some(usize::from(*op_mode)), mode);
            assert_eq!(
                (u64::from(*major), u64::from(*minor)),
                (number(entry, "major"), number(entry, "minor"))
            );
        }
        Pdu::Stc {
            kind: k,
            seq,
            receiver,
            state: st,
        } => {
            let name = match k {
                StcKind::Deregister => "STC_deregister",
                StcKind::Prepare => "STC_prepare",
                StcKind::Configure => "STC_configure",
                StcKind::Initialize => "STC_initialize",
                StcKind::SendOutputs => "STC_send_outputs",
                StcKind::Stop => "STC_stop",
                StcKind::Reset => "STC_reset",
            };
            assert_eq!(kind, name);
            assert_eq!(u64::from(*seq), number(entry, "pdu_seq_id"));
            assert_eq!(u64::from(*receiver), number(entry, "receiver"));
            assert_eq!(*st, state(entry));
        }
        Pdu::Run {
            seq,
            state: st,
            start_time,
            ..
        } => {
            assert_eq!(kind, "STC_run");
            assert_eq!(u64::from(*seq), number(entry, "pdu_seq_id"));
            assert_eq!(*st, state(entry));
            assert_eq!(*start_time as u64, number(entry, "start_time"));
        }
        Pdu::DoStep {
            seq,
            state: st,
            steps,
            ..
        } => {
            assert_eq!(kind, "STC_do_step");
            assert_eq!(u64::from(*seq), number(entry, "pdu_seq_id"));
            assert_eq!(*st, state(entry));
            assert_eq!(u64::from(*steps), number(entry, "steps"));
        }
        Pdu::TimeRes {
            numerator,
            denominator,
            ..
        } => {
            assert_eq!(kind, "CFG_time_res");
            assert_eq!(u64::from(*numerator), number(entry, "numerator"));
            assert_eq!(u64::from(*denominator), number(entry, "denominator"));
        }
        Pdu::Steps { steps, data_id, .. } => {
            assert_eq!(kind, "CFG_steps");
            assert_eq!(u64::from(*steps), number(entry, "steps"));
            assert_eq!(u64::from(*data_id), number(entry, "data_id"));
        }
        Pdu::Input {
            data_id,
            pos,
            target_vr,
            source_data_type,
            ..
        } => {
            assert_eq!(kind, "CFG_input");
            assert_eq!(u64::from(*data_id), number(entry, "data_id"));
            assert_eq!(u64::from(*pos), number(entry, "pos"));
            assert_eq!(*target_vr, number(entry, "target_vr"));
            assert_eq!(field(entry, "source_data_type"), "float64");
            assert_eq!(*source_data_type, dcp::DataType::Float64 as u8);
        }
        Pdu::Output {
            data_id,
            pos,
            source_vr,
            ..
        } => {
            assert_eq!(kind, "CFG_output");
            assert_eq!(u64::from(*data_id), number(entry, "data_id"));
            assert_eq!(u64::from(*pos), number(entry, "pos"));
            assert_eq!(*source_vr, number(entry, "source_vr"));
        }
        Pdu::NetworkInfo {
            target,
            data_id,
            transport_protocol,
            port,
            ip,
            ..
        } => {
            let name = if *target {
                "CFG_target_network_information"
            } else {
                "CFG_source_network_information"
            };
            assert_eq!(kind, name);
            assert_eq!(u64::from(*data_id), number(entry, "data_id"));
            assert_eq!(*transport_protocol, 0);
            assert_eq!(field(entry, "transport_protocol"), "UDP_IPv4");
            assert_eq!(u64::from(*port), number(entry, "port"));
            assert_eq!(ip.to_string(), field(entry, "ip_address"));
        }
        Pdu::Scope { data_id, scope, .. } => {
            assert_eq!(kind, "CFG_scope");
            assert_eq!(u64::from(*data_id), number(entry, "data_id"));
            assert_eq!(*scope, 0);
            assert_eq!(field(entry, "scope"), "Initialization_Run_NonRealTime");
        }
        Pdu::InfState { seq, receiver } => {
            assert_eq!(kind, "INF_state");
            assert_eq!(u64::from(*seq), number(entry, "pdu_seq_id"));
            assert_eq!(u64::from(*receiver), number(entry, "receiver"));
        }
        Pdu::Ack { resp_seq, sender } => {
            assert_eq!(kind, "RSP_ack");
            assert_eq!(u64::from(*resp_seq), number(entry, "resp_seq_id"));
            assert_eq!(u64::from(*sender), number(entry, "sender"));
        }
        Pdu::StateAck {
            resp_seq,
            sender,
            state: st,
        } => {
            assert_eq!(kind, "RSP_state_ack");
            assert_eq!(u64::from(*resp_seq), number(entry, "resp_seq_id"));
            assert_eq!(u64::from(*sender), number(entry, "sender"));
            assert_eq!(*st, state(entry));
        }
        Pdu::StateChanged { sender, state: st } => {
            assert_eq!(kind, "NTF_state_changed");
            assert_eq!(u64::from(*sender), number(entry, "sender"));
            assert_eq!(*st, state(entry));
        }
        Pdu::Data {
            seq,
            data_id,
            payload,
        } => {
            assert_eq!(kind, "DAT_input_output");
            assert_eq!(u64::from(*seq), number(entry, "pdu_seq_id"));
            assert_eq!(u64::from(*data_id), number(entry, "data_id"));
            assert_eq!(payload.len() as u64, number(entry, "payload_len"));
            let printed: Vec<f64> = entry.text[entry.text.find("as_float64=[").unwrap() + 12..]
                .trim_end_matches(']')
                .split(", ")
                .map(|v| v.parse().unwrap())
                .collect();
            assert!(!printed.is_empty(), "{printed:?}");
            for (i, v) in printed.iter().enumerate() {
                let wire = f64::from_le_bytes(payload[8 * i..8 * i + 8].try_into().unwrap());
                // The decoder printed 9 significant digits.
                assert!(
                    (wire - v).abs() <= 1e-8 * v.abs().max(1e-300),
                    "#{} pos {i}: {wire} vs {v}",
                    entry.index
                );
            }
        }
        other => panic!("#{}: the sessions hold no {other:?}", entry.index),
    }
}

fn check_session(file: &str) -> usize {
    let entries = read_trace(file);
    assert!(!entries.is_empty());
    for entry in &entries {
        assert_eq!(entry.bytes.len(), entry.length, "#{}", entry.index);
        let pdu = Pdu::decode(&entry.bytes).unwrap_or_else(|e| panic!("#{}: {e}", entry.index));
        assert_eq!(pdu.encode(), entry.bytes, "#{} {}", entry.index, entry.kind);
        check_fields(entry, &pdu);
    }
    entries.len()
}

#[test]
fn every_pdu_of_the_nrt_session_round_trips_to_the_same_bytes() {
    assert_eq!(check_session("session-nrt.txt"), 259);
}

#[test]
fn every_pdu_of_the_srt_session_round_trips_to_the_same_bytes() {
    assert!(check_session("session-srt-heartbeat.txt") > 400);
}

fn hex(text: &str) -> Vec<u8> {
    text.split_whitespace()
        .map(|b| u8::from_str_radix(b, 16).unwrap())
        .collect()
}

#[test]
fn the_readme_examples_encode_to_their_bytes() {
    let nack = Pdu::Nack {
        resp_seq: 6,
        sender: 1,
        exp_seq: 1,
        error_code: 0x2013,
    };
    assert_eq!(nack.encode(), hex("b1 06 00 01 01 00 13 20"));
    assert_eq!(Pdu::decode(&hex("b1 06 00 01 01 00 13 20")).unwrap(), nack);
    let source = Pdu::NetworkInfo {
        target: false,
        seq: 11,
        receiver: 1,
        data_id: 1,
        transport_protocol: 0,
        port: 8082,
        ip: Ipv4Addr::LOCALHOST,
    };
    assert_eq!(
        source.encode(),
        hex("26 0b 00 01 01 00 00 92 1f 01 00 00 7f")
    );
    let data = Pdu::Data {
        seq: 1,
        data_id: 1,
        payload: 1000.0f64.to_le_bytes().to_vec(),
    };
    assert_eq!(data.encode(), hex("f0 01 00 01 00 00 00 00 00 00 40 8f 40"));
}

#[test]
fn the_pdus_the_sessions_do_not_hold_follow_the_readme_layouts() {
    // (pdu, bytes) by the README's table: type byte, then the fields little-endian.
    let cases = [
        (
            Pdu::Clear {
                seq: 0x0102,
                receiver: 3,
            },
            "24 02 01 03",
        ),
        (
            Pdu::InfError {
                seq: 7,
                receiver: 1,
            },
            "81 07 00 01",
        ),
        (
            Pdu::ErrorAck {
                resp_seq: 7,
                sender: 1,
                error_code: 0x1002,
            },
            "b3 07 00 01 02 10",
        ),
        (
            Pdu::Stc {
                kind: StcKind::Reset,
                seq: 9,
                receiver: 1,
                state: 0x12,
            },
            "0a 09 00 01 12",
        ),
        (
            Pdu::Scope {
                seq: 4,
                receiver: 1,
                data_id: 2,
                scope: 2,
            },
            "2b 04 00 01 02 00 02",
        ),
        (
            Pdu::Run {
                seq: 18,
                receiver: 1,
                state: 5,
                start_time: 1_797_497_858,
            },
            "06 12 00 01 05 02 a4 23 6b 00 00 00 00",
        ),
    ];
    for (pdu, bytes) in cases {
        assert_eq!(pdu.encode(), hex(bytes), "{pdu:?}");
        assert_eq!(Pdu::decode(&hex(bytes)).unwrap(), pdu);
    }
}

#[test]
fn bad_bytes_are_errors_never_panics() {
    assert_eq!(Pdu::decode(&[]), Err(DecodeError::Empty));
    assert_eq!(
        Pdu::decode(&[0x55, 0, 0, 1]),
        Err(DecodeError::UnknownType(0x55))
    );
    assert!(matches!(
        Pdu::decode(&hex("03 0d 00 01")),
        Err(DecodeError::Length {
            type_id: 3,
            expected: 5,
            got: 4,
            header: Some((13, 1))
        })
    ));
    assert!(matches!(
        Pdu::decode(&hex("27 01 00 01 00")),
        Err(DecodeError::Unsupported {
            type_id: 0x27,
            header: Some((1, 1))
        })
    ));
    // Every prefix and every single-byte change of every session PDU decodes or errs.
    let mut rng = fastrand::Rng::with_seed(15);
    for entry in read_trace("session-nrt.txt") {
        for end in 0..entry.bytes.len() {
            let _ = Pdu::decode(&entry.bytes[..end]);
        }
        for _ in 0..64 {
            let mut bytes = entry.bytes.clone();
            let i = rng.usize(..bytes.len());
            bytes[i] = rng.u8(..);
            if let Ok(pdu) = Pdu::decode(&bytes) {
                assert_eq!(pdu.encode(), bytes);
            }
        }
    }
}
