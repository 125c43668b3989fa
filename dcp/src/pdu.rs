//! The PDUs of DCP 1.0 over UDP/IPv4 as DCPLib lays them out: one datagram is one PDU, every
//! field little-endian and unpadded, except the slave UUID of STC_register (its 16 bytes in
//! text order) and nothing else. Decoding takes untrusted bytes: every length is checked, and a
//! PDU whose header can be read but whose length is wrong says so with its sequence id, so a
//! slave can answer it as DCPLib does (RSP_nack INVALID_LENGTH).

use std::net::Ipv4Addr;

use thiserror::Error;

use crate::constants::pdu_type as t;

/// The state-change requests without a body beyond their header.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StcKind {
    Deregister,
    Prepare,
    Configure,
    Initialize,
    SendOutputs,
    Stop,
    Reset,
}

impl StcKind {
    pub fn type_id(self) -> u8 {
        match self {
            StcKind::Deregister => t::STC_DEREGISTER,
            StcKind::Prepare => t::STC_PREPARE,
            StcKind::Configure => t::STC_CONFIGURE,
            StcKind::Initialize => t::STC_INITIALIZE,
            StcKind::SendOutputs => t::STC_SEND_OUTPUTS,
            StcKind::Stop => t::STC_STOP,
            StcKind::Reset => t::STC_RESET,
        }
    }

    fn from_type(type_id: u8) -> Option<StcKind> {
        Some(match type_id {
            t::STC_DEREGISTER => StcKind::Deregister,
            t::STC_PREPARE => StcKind::Prepare,
            t::STC_CONFIGURE => StcKind::Configure,
            t::STC_INITIALIZE => StcKind::Initialize,
            t::STC_SEND_OUTPUTS => StcKind::SendOutputs,
            t::STC_STOP => StcKind::Stop,
            t::STC_RESET => StcKind::Reset,
            _ => return None,
        })
    }
}

/// One PDU. State, op mode and data type fields are kept as the raw byte: the wire may carry
/// any value, and what an invalid one means is the receiver's decision.
#[derive(Debug, Clone, PartialEq)]
pub enum Pdu {
    Register {
        seq: u16,
        receiver: u8,
        state: u8,
        uuid: [u8; 16],
        op_mode: u8,
        major: u8,
        minor: u8,
    },
    Stc {
        kind: StcKind,
        seq: u16,
        receiver: u8,
        state: u8,
    },
    Run {
        seq: u16,
        receiver: u8,
        state: u8,
        /// Unix time in whole seconds; 0 = now.
        start_time: i64,
    },
    DoStep {
        seq: u16,
        receiver: u8,
        state: u8,
        steps: u32,
    },
    TimeRes {
        seq: u16,
        receiver: u8,
        numerator: u32,
        denominator: u32,
    },
    Steps {
        seq: u16,
        receiver: u8,
        steps: u32,
        data_id: u16,
    },
    Input {
        seq: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        target_vr: u64,
        source_data_type: u8,
    },
    Output {
        seq: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        source_vr: u64,
    },
    Clear {
        seq: u16,
        receiver: u8,
    },
    /// CFG_target_network_information (`target`) or CFG_source_network_information.
    NetworkInfo {
        target: bool,
        seq: u16,
        receiver: u8,
        data_id: u16,
        transport_protocol: u8,
        port: u16,
        ip: Ipv4Addr,
    },
    Scope {
        seq: u16,
        receiver: u8,
        data_id: u16,
        scope: u8,
    },
    InfState {
        seq: u16,
        receiver: u8,
    },
    InfError {
        seq: u16,
        receiver: u8,
    },
    Ack {
        resp_seq: u16,
        sender: u8,
    },
    Nack {
        resp_seq: u16,
        sender: u8,
        exp_seq: u16,
        error_code: u16,
    },
    StateAck {
        resp_seq: u16,
        sender: u8,
        state: u8,
    },
    ErrorAck {
        resp_seq: u16,
        sender: u8,
        error_code: u16,
    },
    StateChanged {
        sender: u8,
        state: u8,
    },
    Data {
        seq: u16,
        data_id: u16,
        payload: Vec<u8>,
    },
}

/// Why bytes are not a PDU this crate reads.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DecodeError {
    #[error("an empty datagram is no PDU")]
    Empty,
    #[error("unknown PDU type 0x{0:02X}")]
    UnknownType(u8),
    /// A DCP request type this crate does not implement (CFG_parameter, CFG_logging, INF_log,
    /// DAT_parameter, ...), with its header when there is one.
    #[error("PDU type 0x{type_id:02X} is not supported")]
    Unsupported {
        type_id: u8,
        header: Option<(u16, u8)>,
    },
    /// A known type with the wrong length; `header` is (seq, receiver) when at least those
    /// bytes were there, so the receiver can NACK it.
    #[error("PDU type 0x{type_id:02X} must be {expected} bytes long, not {got}")]
    Length {
        type_id: u8,
        expected: usize,
        got: usize,
        header: Option<(u16, u8)>,
    },
}

/// Little-endian reads from a slice whose length was checked before.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 1 }
    }

    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        if let Some(src) = self.bytes.get(self.at..self.at + N) {
            out.copy_from_slice(src);
        }
        self.at += N;
        out
    }

    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn i64(&mut self) -> i64 {
        i64::from_le_bytes(self.take())
    }
}

/// The length of each fixed-size PDU type (whole PDU, type byte included).
fn fixed_length(type_id: u8) -> Option<usize> {
    Some(match type_id {
        t::STC_REGISTER => 24,
        t::STC_DEREGISTER
        | t::STC_PREPARE
        | t::STC_CONFIGURE
        | t::STC_INITIALIZE
        | t::STC_SEND_OUTPUTS
        | t::STC_STOP
        | t::STC_RESET => 5,
        t::STC_RUN => 13,
        t::STC_DO_STEP => 9,
        t::CFG_TIME_RES => 12,
        t::CFG_STEPS => 10,
        t::CFG_INPUT => 17,
        t::CFG_OUTPUT => 16,
        t::CFG_CLEAR => 4,
        t::CFG_TARGET_NETWORK_INFORMATION | t::CFG_SOURCE_NETWORK_INFORMATION => 13,
        t::CFG_SCOPE => 7,
        t::INF_STATE | t::INF_ERROR => 4,
        t::RSP_ACK => 4,
        t::RSP_NACK => 8,
        t::RSP_STATE_ACK => 5,
        t::RSP_ERROR_ACK => 6,
        t::NTF_STATE_CHANGED => 3,
        _ => return None,
    })
}

/// Types whose bytes 1..4 are (seq u16, receiver u8): the master's requests.
fn has_request_header(type_id: u8) -> bool {
    matches!(type_id, 0x01..=0x0A | 0x20..=0x2B | 0x80..=0x82)
}

impl Pdu {
    /// Reads one PDU from a datagram.
    pub fn decode(bytes: &[u8]) -> Result<Pdu, DecodeError> {
        let Some(&type_id) = bytes.first() else {
            return Err(DecodeError::Empty);
        };
        let header = (has_request_header(type_id) && bytes.len() >= 4)
            .then(|| (u16::from_le_bytes([bytes[1], bytes[2]]), bytes[3]));
        if type_id == t::DAT_INPUT_OUTPUT {
            if bytes.len() < 5 {
                return Err(DecodeError::Length {
                    type_id,
                    expected: 5,
                    got: bytes.len(),
                    header: None,
                });
            }
            let mut r = Reader::new(bytes);
            return Ok(Pdu::Data {
                seq: r.u16(),
                data_id: r.u16(),
                payload: bytes[5..].to_vec(),
            });
        }
        let Some(expected) = fixed_length(type_id) else {
            return Err(if t::is_request(type_id) {
                DecodeError::Unsupported { type_id, header }
            } else {
                DecodeError::UnknownType(type_id)
            });
        };
        if bytes.len() != expected {
            return Err(DecodeError::Length {
                type_id,
                expected,
                got: bytes.len(),
                header,
            });
        }
        Ok(Self::decode_fixed(type_id, &mut Reader::new(bytes)))
    }

    fn decode_fixed(type_id: u8, r: &mut Reader<'_>) -> Pdu {
        if let Some(kind) = StcKind::from_type(type_id) {
            return Pdu::Stc {
                kind,
                seq: r.u16(),
                receiver: r.u8(),
                state: r.u8(),
            };
        }
        match type_id {
            t::STC_REGISTER => Pdu::Register {
                seq: r.u16(),
                receiver: r.u8(),
                state: r.u8(),
                uuid: r.take(),
                op_mode: r.u8(),
                major: r.u8(),
                minor: r.u8(),
            },
            t::STC_RUN => Pdu::Run {
                seq: r.u16(),
                receiver: r.u8(),
                state: r.u8(),
                start_time: r.i64(),
            },
            t::STC_DO_STEP => Pdu::DoStep {
                seq: r.u16(),
                receiver: r.u8(),
                state: r.u8(),
                steps: r.u32(),
            },
            t::CFG_TIME_RES => Pdu::TimeRes {
                seq: r.u16(),
                receiver: r.u8(),
                numerator: r.u32(),
                denominator: r.u32(),
            },
            t::CFG_STEPS => Pdu::Steps {
                seq: r.u16(),
                receiver: r.u8(),
                steps: r.u32(),
                data_id: r.u16(),
            },
            t::CFG_INPUT => Pdu::Input {
                seq: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                pos: r.u16(),
                target_vr: r.u64(),
                source_data_type: r.u8(),
            },
            t::CFG_OUTPUT => Pdu::Output {
                seq: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                pos: r.u16(),
                source_vr: r.u64(),
            },
            t::CFG_CLEAR => Pdu::Clear {
                seq: r.u16(),
                receiver: r.u8(),
            },
            t::CFG_TARGET_NETWORK_INFORMATION | t::CFG_SOURCE_NETWORK_INFORMATION => {
                Pdu::NetworkInfo {
                    target: type_id == t::CFG_TARGET_NETWORK_INFORMATION,
                    seq: r.u16(),
                    receiver: r.u8(),
                    data_id: r.u16(),
                    transport_protocol: r.u8(),
                    port: r.u16(),
                    ip: Ipv4Addr::from(r.u32()),
                }
            }
            t::CFG_SCOPE => Pdu::Scope {
                seq: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                scope: r.u8(),
            },
            t::INF_STATE => Pdu::InfState {
                seq: r.u16(),
                receiver: r.u8(),
            },
            t::INF_ERROR => Pdu::InfError {
                seq: r.u16(),
                receiver: r.u8(),
            },
            t::RSP_ACK => Pdu::Ack {
                resp_seq: r.u16(),
                sender: r.u8(),
            },
            t::RSP_NACK => Pdu::Nack {
                resp_seq: r.u16(),
                sender: r.u8(),
                exp_seq: r.u16(),
                error_code: r.u16(),
            },
            t::RSP_STATE_ACK => Pdu::StateAck {
                resp_seq: r.u16(),
                sender: r.u8(),
                state: r.u8(),
            },
            t::RSP_ERROR_ACK => Pdu::ErrorAck {
                resp_seq: r.u16(),
                sender: r.u8(),
                error_code: r.u16(),
            },
            // Only NTF_state_changed is left among the fixed lengths.
            _ => Pdu::StateChanged {
                sender: r.u8(),
                state: r.u8(),
            },
        }
    }

    /// The type id byte.
    pub fn type_id(&self) -> u8 {
        match self {
            Pdu::Register { .. } => t::STC_REGISTER,
            Pdu::Stc { kind, .. } => kind.type_id(),
            Pdu::Run { .. } => t::STC_RUN,
            Pdu::DoStep { .. } => t::STC_DO_STEP,
            Pdu::TimeRes { .. } => t::CFG_TIME_RES,
            Pdu::Steps { .. } => t::CFG_STEPS,
            Pdu::Input { .. } => t::CFG_INPUT,
            Pdu::Output { .. } => t::CFG_OUTPUT,
            Pdu::Clear { .. } => t::CFG_CLEAR,
            Pdu::NetworkInfo { target: true, .. } => t::CFG_TARGET_NETWORK_INFORMATION,
            Pdu::NetworkInfo { target: false, .. } => t::CFG_SOURCE_NETWORK_INFORMATION,
            Pdu::Scope { .. } => t::CFG_SCOPE,
            Pdu::InfState { .. } => t::INF_STATE,
            Pdu::InfError { .. } => t::INF_ERROR,
            Pdu::Ack { .. } => t::RSP_ACK,
            Pdu::Nack { .. } => t::RSP_NACK,
            Pdu::StateAck { .. } => t::RSP_STATE_ACK,
            Pdu::ErrorAck { .. } => t::RSP_ERROR_ACK,
            Pdu::StateChanged { .. } => t::NTF_STATE_CHANGED,
            Pdu::Data { .. } => t::DAT_INPUT_OUTPUT,
        }
    }

    /// (seq, receiver) of a master's request.
    pub fn request_header(&self) -> Option<(u16, u8)> {
        match *self {
            Pdu::Register { seq, receiver, .. }
            | Pdu::Stc { seq, receiver, .. }
            | Pdu::Run { seq, receiver, .. }
            | Pdu::DoStep { seq, receiver, .. }
            | Pdu::TimeRes { seq, receiver, .. }
            | Pdu::Steps { seq, receiver, .. }
            | Pdu::Input { seq, receiver, .. }
            | Pdu::Output { seq, receiver, .. }
            | Pdu::Clear { seq, receiver }
            | Pdu::NetworkInfo { seq, receiver, .. }
            | Pdu::Scope { seq, receiver, .. }
            | Pdu::InfState { seq, receiver }
            | Pdu::InfError { seq, receiver } => Some((seq, receiver)),
            _ => None,
        }
    }

    /// The PDU as one datagram.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(24);
        out.push(self.type_id());
        self.encode_body(&mut out);
        out
    }

    fn encode_body(&self, out: &mut Vec<u8>) {
        let mut head = |seq: u16, receiver: u8| {
            out.extend_from_slice(&seq.to_le_bytes());
            out.push(receiver);
        };
        match self {
            Pdu::Register {
                seq,
                receiver,
                state,
                uuid,
                op_mode,
                major,
                minor,
            } => {
                head(*seq, *receiver);
                out.push(*state);
                out.extend_from_slice(uuid);
                out.extend_from_slice(&[*op_mode, *major, *minor]);
            }
            Pdu::Stc {
                seq,
                receiver,
                state,
                ..
            } => {
                head(*seq, *receiver);
                out.push(*state);
            }
            Pdu::Run {
                seq,
                receiver,
                state,
                start_time,
            } => {
                head(*seq, *receiver);
                out.push(*state);
                out.extend_from_slice(&start_time.to_le_bytes());
            }
            Pdu::DoStep {
                seq,
                receiver,
                state,
                steps,
            } => {
                head(*seq, *receiver);
                out.push(*state);
                out.extend_from_slice(&steps.to_le_bytes());
            }
            Pdu::TimeRes {
                seq,
                receiver,
                numerator,
                denominator,
            } => {
                head(*seq, *receiver);
                out.extend_from_slice(&numerator.to_le_bytes());
                out.extend_from_slice(&denominator.to_le_bytes());
            }
            Pdu::Steps {
                seq,
                receiver,
                steps,
                data_id,
            } => {
                head(*seq, *receiver);
                out.extend_from_slice(&steps.to_le_bytes());
                out.extend_from_slice(&data_id.to_le_bytes());
            }
            Pdu::Input {
                seq,
                receiver,
                data_id,
                pos,
                target_vr,
                source_data_type,
            } => {
                head(*seq, *receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.extend_from_slice(&pos.to_le_bytes());
                out.extend_from_slice(&target_vr.to_le_bytes());
                out.push(*source_data_type);
            }
            Pdu::Output {
                seq,
                receiver,
                data_id,
                pos,
                source_vr,
            } => {
                head(*seq, *receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.extend_from_slice(&pos.to_le_bytes());
                out.extend_from_slice(&source_vr.to_le_bytes());
            }
            Pdu::Clear { seq, receiver }
            | Pdu::InfState { seq, receiver }
            | Pdu::InfError { seq, receiver } => head(*seq, *receiver),
            Pdu::NetworkInfo {
                seq,
                receiver,
                data_id,
                transport_protocol,
                port,
                ip,
                ..
            } => {
                head(*seq, *receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.push(*transport_protocol);
                out.extend_from_slice(&port.to_le_bytes());
                out.extend_from_slice(&u32::from(*ip).to_le_bytes());
            }
            Pdu::Scope {
                seq,
                receiver,
                data_id,
                scope,
            } => {
                head(*seq, *receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.push(*scope);
            }
            Pdu::Ack { resp_seq, sender } => head(*resp_seq, *sender),
            Pdu::Nack {
                resp_seq,
                sender,
                exp_seq,
                error_code,
            } => {
                head(*resp_seq, *sender);
                out.extend_from_slice(&exp_seq.to_le_bytes());
                out.extend_from_slice(&error_code.to_le_bytes());
            }
            Pdu::StateAck {
                resp_seq,
                sender,
                state,
            } => {
                head(*resp_seq, *sender);
                out.push(*state);
            }
            Pdu::ErrorAck {
                resp_seq,
                sender,
                error_code,
            } => {
                head(*resp_seq, *sender);
                out.extend_from_slice(&error_code.to_le_bytes());
            }
            Pdu::StateChanged { sender, state } => out.extend_from_slice(&[*sender, *state]),
            Pdu::Data {
                seq,
                data_id,
                payload,
            } => {
                out.extend_from_slice(&seq.to_le_bytes());
                out.extend_from_slice(&data_id.to_le_bytes());
                out.extend_from_slice(payload);
            }
        }
    }
}
