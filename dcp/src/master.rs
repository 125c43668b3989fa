//! The master's side of a session with one slave, over one UDP socket that sends the requests
//! and the input DAT (to the slave's control port, so a DAT and the STC_do_step after it arrive
//! in order) and receives everything the slave sends.
//!
//! DCPLib has no retransmission; this master resends a request whose answer does not come
//! within the timeout (same sequence id, at most [`ATTEMPTS`] times): if the slave had taken
//! it and only the answer was lost, the slave's NACK INVALID_SEQUENCE_ID expecting the next id
//! says so, and counts as the ACK. A lost NTF is recovered with INF_state (itself resent). A
//! NACK INVALID_SEQUENCE_ID expecting another id means a request of ours never arrived (a
//! heartbeat is sent once): the next request goes with the id the slave expects.
//!
//! In SRT, [`Session::await_point`] counts the points and the outputs late or missing, timed
//! from [`Session::run_origin`], which is never after the slave's own clock started.

use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use thiserror::Error;

use crate::constants::{DataType, ErrorCode, OpMode, State, UDP_IPV4, scope};
use crate::dcpx::Uuid;
use crate::pdu::{Pdu, StcKind};
use crate::value::{self, Value};

/// How often a request is sent before the master gives up.
pub const ATTEMPTS: u32 = 3;

/// The data id of the master's inputs to the slave, and of the slave's outputs (as DCPLib's
/// master numbers them).
pub const INPUTS: u16 = 1;
pub const OUTPUTS: u16 = 2;

/// What the master needs to run a session.
#[derive(Debug, Clone)]
pub struct MasterConfig {
    /// The slave's control endpoint.
    pub slave: SocketAddr,
    pub uuid: Uuid,
    pub op_mode: OpMode,
    /// The dcp id given to the slave in STC_register.
    pub dcp_id: u8,
    pub time_res: (u32, u32),
    /// (value reference, type) of the slave's inputs we send, in pos order.
    pub inputs: Vec<(u64, DataType)>,
    /// (value reference, type) of the slave's outputs we receive, in pos order.
    pub outputs: Vec<(u64, DataType)>,
    /// The port the slave should open for our DAT (CFG_source_network_information).
    pub source_port: u16,
    /// How long to wait for each expected answer.
    pub timeout: Duration,
    /// Send INF_state this often, if the slave monitors a heartbeat.
    pub heartbeat: Option<Duration>,
}

/// What went wrong in a session.
#[derive(Debug, Error)]
pub enum MasterError {
    #[error("network: {0}")]
    Io(#[from] std::io::Error),
    #[error(
        "the slave at {slave} did not answer {request} within {timeout_ms} ms ({attempts} attempts)"
    )]
    Timeout {
        slave: SocketAddr,
        request: String,
        timeout_ms: u128,
        attempts: u32,
    },
    #[error("the slave refused {request}: {code}")]
    Refused { request: String, code: ErrorCode },
    #[error("the slave went to {state} (waiting for {wanted})")]
    SlaveError { state: State, wanted: State },
    #[error("value: {0}")]
    Value(#[from] value::ValueError),
}

/// Counts of the slave's output DAT and of the requests, for reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MasterStats {
    pub outputs_received: u64,
    /// Output DAT whose sequence id did not follow the previous one (a gap, a duplicate or
    /// reordering).
    pub gaps: u64,
    /// Sequence ids skipped by the newest output DAT applied: outputs never applied (lost, or
    /// arrived after a newer one and then stale).
    pub lost: u64,
    /// Output DAT older than the newest, or duplicates: not applied.
    pub stale: u64,
    /// Output DAT of the wrong length or undecodable, and datagrams from the slave that are
    /// no PDU at all.
    pub dropped: u64,
    /// Requests sent again: after a timeout, or with the sequence id a NACK asked for.
    pub resends: u64,
    /// NACK INVALID_SEQUENCE_ID naming another id than the next (a request of ours, an
    /// INF_state, was lost): the request was sent again with that id.
    pub resyncs: u64,
    /// SRT points waited for with [`Session::await_point`].
    pub points: u64,
    /// Points whose output DAT had not arrived by their deadline (the last value held).
    pub missed: u64,
}

/// A session with one slave.
pub struct Session {
    socket: UdpSocket,
    config: MasterConfig,
    next_seq: u16,
    state: State,
    out_types: Vec<DataType>,
    outputs: Vec<Value>,
    out_seq: Option<u16>,
    in_seq: u16,
    last_heartbeat: Instant,
    /// The sequence id of the last heartbeat INF_state.
    heartbeat_seq: Option<u16>,
    run_origin: Option<Instant>,
    /// When the newest output DAT was read.
    out_read_at: Instant,
    consecutive_missed: u32,
    stats: MasterStats,
}

impl Session {
    /// A session over `socket` (bound to our endpoint).
    pub fn new(socket: UdpSocket, config: MasterConfig) -> Self {
        let out_types: Vec<DataType> = config.outputs.iter().map(|(_, t)| *t).collect();
        let outputs = out_types.iter().map(|t| Value::zero(*t)).collect();
        Self {
            socket,
            config,
            next_seq: 0,
            state: State::Alive,
            out_types,
            outputs,
            out_seq: None,
            in_seq: 0,
            last_heartbeat: Instant::now(),
            heartbeat_seq: None,
            run_origin: None,
            out_read_at: Instant::now(),
            consecutive_missed: 0,
            stats: MasterStats::default(),
        }
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn stats(&self) -> MasterStats {
        self.stats
    }

    /// The newest outputs received, in pos order.
    pub fn outputs(&self) -> &[Value] {
        &self.outputs
    }

    /// The sequence id of the newest output DAT received.
    pub fn output_seq(&self) -> Option<u16> {
        self.out_seq
    }

    /// When the newest output DAT was read.
    pub fn output_read_at(&self) -> Instant {
        self.out_read_at
    }

    /// Register, configure every input and output, prepare and configure: the slave is then
    /// CONFIGURED.
    pub fn setup(&mut self) -> Result<(), MasterError> {
        let (id, config) = (self.config.dcp_id, self.config.clone());
        self.request("STC_register", Some(State::Configuration), |seq| {
            Pdu::Register {
                seq,
                receiver: id,
                state: State::Alive as u8,
                uuid: config.uuid.0,
                op_mode: config.op_mode as u8,
                major: 1,
                minor: 0,
            }
        })?;
        let (numerator, denominator) = config.time_res;
        self.request("CFG_time_res", None, |seq| Pdu::TimeRes {
            seq,
            receiver: id,
            numerator,
            denominator,
        })?;
        if !config.outputs.is_empty() {
            self.request("CFG_steps", None, |seq| Pdu::Steps {
                seq,
                receiver: id,
                steps: 1,
                data_id: OUTPUTS,
            })?;
        }
        for (pos, (vr, ty)) in config.inputs.iter().enumerate() {
            self.request("CFG_input", None, |seq| Pdu::Input {
                seq,
                receiver: id,
                data_id: INPUTS,
                pos: pos as u16,
                target_vr: *vr,
                source_data_type: *ty as u8,
            })?;
        }
        for (pos, (vr, _)) in config.outputs.iter().enumerate() {
            self.request("CFG_output", None, |seq| Pdu::Output {
                seq,
                receiver: id,
                data_id: OUTPUTS,
                pos: pos as u16,
                source_vr: *vr,
            })?;
        }
        let ours = self.socket.local_addr()?;
        let ip_of = |addr: SocketAddr| match addr.ip() {
            IpAddr::V4(ip) => ip,
            IpAddr::V6(_) => std::net::Ipv4Addr::LOCALHOST,
        };
        let data_ids = [
            (!config.inputs.is_empty(), INPUTS, false),
            (!config.outputs.is_empty(), OUTPUTS, true),
        ];
        for (used, data_id, _) in data_ids {
            if used {
                self.request("CFG_scope", None, |seq| Pdu::Scope {
                    seq,
                    receiver: id,
                    data_id,
                    scope: scope::INITIALIZATION_RUN_NON_REAL_TIME,
                })?;
            }
        }
        for (used, data_id, target) in data_ids {
            if !used {
                continue;
            }
            let (ip, port) = match target {
                true => (ip_of(ours), ours.port()),
                false => (ip_of(config.slave), config.source_port),
            };
            self.request("CFG_*_network_information", None, |seq| Pdu::NetworkInfo {
                target,
                seq,
                receiver: id,
                data_id,
                transport_protocol: UDP_IPV4,
                port,
                ip,
            })?;
        }
        self.stc(StcKind::Prepare, State::Prepared)?;
        self.stc(StcKind::Configure, State::Configured)
    }

    /// Sends the initial inputs, initialises the slave and reads its initial outputs: the
    /// slave is then CONFIGURED again, ready to run.
    pub fn initialize(&mut self, inputs: &[Value]) -> Result<(), MasterError> {
        self.send_inputs(inputs)?;
        self.stc(StcKind::Initialize, State::Initialized)?;
        self.stc(StcKind::SendOutputs, State::Configured)?;
        self.await_output(0)
    }

    /// STC_run twice (start now): the slave is RUNNING.
    pub fn start(&mut self) -> Result<(), MasterError> {
        for (from, to) in [
            (State::Configured, State::Synchronized),
            (State::Synchronized, State::Running),
        ] {
            let id = self.config.dcp_id;
            self.run_origin = Some(Instant::now());
            self.request("STC_run", Some(to), |seq| Pdu::Run {
                seq,
                receiver: id,
                state: from as u8,
                start_time: 0,
            })?;
        }
        Ok(())
    }

    /// One NRT step of `steps` ticks with these inputs; the outputs after it are then in
    /// [`Session::outputs`].
    pub fn step(&mut self, inputs: &[Value], steps: u32) -> Result<(), MasterError> {
        self.send_inputs(inputs)?;
        let (id, state) = (self.config.dcp_id, self.state);
        self.request("STC_do_step", Some(State::Computed), |seq| Pdu::DoStep {
            seq,
            receiver: id,
            state: state as u8,
            steps,
        })?;
        let wanted = self.out_seq.map_or(0, |s| s.wrapping_add(1));
        self.stc(StcKind::SendOutputs, State::Running)?;
        self.await_output(wanted)
    }

    /// Sends the inputs as the next DAT (to the slave's control port).
    pub fn send_inputs(&mut self, inputs: &[Value]) -> Result<(), MasterError> {
        if self.config.inputs.is_empty() {
            return Ok(());
        }
        let typed: Vec<(Value, DataType)> = inputs
            .iter()
            .cloned()
            .zip(self.config.inputs.iter().map(|(_, t)| *t))
            .collect();
        let pdu = Pdu::Data {
            seq: self.in_seq,
            data_id: INPUTS,
            payload: value::pack_all(&typed)?,
        };
        self.in_seq = self.in_seq.wrapping_add(1);
        self.socket.send_to(&pdu.encode(), self.config.slave)?;
        Ok(())
    }

    /// Reads what arrives until the output DAT `seq` (or a newer one) is in, or `deadline`;
    /// true when it is and was read by `deadline` (one read later, by a master that fell
    /// behind, is late). Sends the heartbeat when due.
    pub fn receive_until(&mut self, seq: u16, deadline: Instant) -> Result<bool, MasterError> {
        self.heartbeat()?;
        loop {
            if self.has_output(seq) {
                return Ok(self.out_read_at <= deadline);
            }
            if self.receive(deadline)?.is_none() {
                return Ok(false);
            }
            if matches!(self.state, State::ErrorHandling | State::ErrorResolved) {
                return Err(MasterError::SlaveError {
                    state: self.state,
                    wanted: State::Running,
                });
            }
        }
    }

    /// When the STC_run that started the slave's clock was first sent: no later than the
    /// slave's own origin (it starts the clock when the request arrives), so the output DAT of
    /// point n + 1 never leaves the slave before `run_origin + n ticks + tick / 2`.
    pub fn run_origin(&self) -> Option<Instant> {
        self.run_origin
    }

    /// SRT: waits until `deadline` for the output DAT of point `seq` (or a newer one), reading
    /// what is already queued once the deadline has passed; counts the point, and a miss when
    /// it did not come (the last value stays).
    pub fn await_point(&mut self, seq: u16, deadline: Instant) -> Result<bool, MasterError> {
        let arrived = self.receive_until(seq, deadline)?;
        self.stats.points += 1;
        if arrived {
            self.consecutive_missed = 0;
        } else {
            self.stats.missed += 1;
            self.consecutive_missed += 1;
        }
        Ok(arrived)
    }

    /// Points missed in a row, up to the last one waited for.
    pub fn consecutive_missed(&self) -> u32 {
        self.consecutive_missed
    }

    fn has_output(&self, seq: u16) -> bool {
        self.out_seq
            .is_some_and(|s| s.wrapping_sub(seq) < u16::MAX / 2)
    }

    /// Stop (if the slave is running or configured) and deregister.
    pub fn finish(&mut self) -> Result<(), MasterError> {
        if !matches!(
            self.state,
            State::Alive | State::Configuration | State::Stopped | State::ErrorResolved
        ) {
            self.stc(StcKind::Stop, State::Stopped)?;
        }
        if self.state != State::Alive {
            self.stc(StcKind::Deregister, State::Alive)?;
        }
        Ok(())
    }

    fn heartbeat(&mut self) -> Result<(), MasterError> {
        let Some(every) = self.config.heartbeat else {
            return Ok(());
        };
        if self.last_heartbeat.elapsed() >= every {
            self.last_heartbeat = Instant::now();
            let pdu = Pdu::InfState {
                seq: self.next_seq,
                receiver: self.config.dcp_id,
            };
            self.heartbeat_seq = Some(self.next_seq);
            self.next_seq = self.next_seq.wrapping_add(1);
            self.socket.send_to(&pdu.encode(), self.config.slave)?;
        }
        Ok(())
    }

    fn stc(&mut self, kind: StcKind, target: State) -> Result<(), MasterError> {
        let (id, state) = (self.config.dcp_id, self.state);
        let name = format!("{kind:?} in {state}");
        self.request(&name, Some(target), |seq| Pdu::Stc {
            kind,
            seq,
            receiver: id,
            state: state as u8,
        })
    }

    /// Sends a request, resending it on a timeout, until it is acknowledged; then, with a
    /// `target`, waits until the slave is in that state.
    ///
    /// A NACK INVALID_SEQUENCE_ID expecting the next id means the slave took this id already
    /// (an earlier copy, or a copy the network duplicated, whose answer was lost): it counts
    /// as the ACK. One expecting another id means a request of ours never arrived (a lost
    /// INF_state): the request goes again with the id the slave expects.
    fn request(
        &mut self,
        name: &str,
        target: Option<State>,
        pdu: impl Fn(u16) -> Pdu,
    ) -> Result<(), MasterError> {
        let mut seq = self.next_seq;
        let mut attempts = 0;
        let mut resyncs = 0;
        loop {
            if attempts == ATTEMPTS {
                return Err(self.timeout(name));
            }
            if attempts > 0 || resyncs > 0 {
                self.stats.resends += 1;
            }
            attempts += 1;
            self.socket.send_to(&pdu(seq).encode(), self.config.slave)?;
            let deadline = Instant::now() + self.config.timeout;
            match self.answer(seq, deadline)? {
                Answer::Taken => break,
                Answer::Expecting(expected) if resyncs < ATTEMPTS => {
                    self.stats.resyncs += 1;
                    resyncs += 1;
                    attempts = 0;
                    seq = expected;
                }
                Answer::Expecting(_) => {
                    self.next_seq = seq.wrapping_add(1);
                    return Err(MasterError::Refused {
                        request: name.to_owned(),
                        code: ErrorCode::INVALID_SEQUENCE_ID,
                    });
                }
                Answer::Refused(code, expected) => {
                    self.next_seq = expected;
                    return Err(MasterError::Refused {
                        request: name.to_owned(),
                        code,
                    });
                }
                Answer::None => {}
            }
        }
        self.next_seq = seq.wrapping_add(1);
        match target {
            Some(target) => self.await_state(name, target),
            None => Ok(()),
        }
    }

    /// Reads until the answer to the request `seq` comes, or `deadline`.
    fn answer(&mut self, seq: u16, deadline: Instant) -> Result<Answer, MasterError> {
        while let Some(answer) = self.receive(deadline)? {
            match answer {
                Pdu::Ack { resp_seq, .. } | Pdu::StateAck { resp_seq, .. } if resp_seq == seq => {
                    return Ok(Answer::Taken);
                }
                Pdu::Nack {
                    resp_seq,
                    exp_seq,
                    error_code,
                    ..
                } if resp_seq == seq => {
                    let code = ErrorCode(error_code);
                    return Ok(match code {
                        ErrorCode::INVALID_SEQUENCE_ID if exp_seq == seq.wrapping_add(1) => {
                            Answer::Taken
                        }
                        ErrorCode::INVALID_SEQUENCE_ID => Answer::Expecting(exp_seq),
                        _ => Answer::Refused(code, exp_seq),
                    });
                }
                _ => {}
            }
        }
        Ok(Answer::None)
    }

    /// Waits for the NTF of `target`, asking with INF_state when it does not come.
    fn await_state(&mut self, name: &str, target: State) -> Result<(), MasterError> {
        for _ in 0..ATTEMPTS {
            let deadline = Instant::now() + self.config.timeout;
            loop {
                if self.state == target {
                    return Ok(());
                }
                if matches!(self.state, State::ErrorHandling | State::ErrorResolved) {
                    return Err(MasterError::SlaveError {
                        state: self.state,
                        wanted: target,
                    });
                }
                if self.receive(deadline)?.is_none() {
                    break;
                }
            }
            let id = self.config.dcp_id;
            self.request(&format!("INF_state ({name})"), None, |seq| Pdu::InfState {
                seq,
                receiver: id,
            })?;
        }
        if self.state == target {
            return Ok(());
        }
        Err(self.timeout(&format!("{name} (waiting for {target})")))
    }

    fn await_output(&mut self, seq: u16) -> Result<(), MasterError> {
        let deadline = Instant::now() + self.config.timeout;
        if self.config.outputs.is_empty() || self.receive_until(seq, deadline)? {
            return Ok(());
        }
        Err(self.timeout(&format!("the output DAT {seq}")))
    }

    fn timeout(&self, request: &str) -> MasterError {
        MasterError::Timeout {
            slave: self.config.slave,
            request: request.to_owned(),
            timeout_ms: self.config.timeout.as_millis(),
            attempts: ATTEMPTS,
        }
    }

    /// Receives one datagram before `deadline` (None: none came), taking in the outputs and
    /// state changes it carries.
    fn receive(&mut self, deadline: Instant) -> Result<Option<Pdu>, MasterError> {
        loop {
            let wait = deadline.saturating_duration_since(Instant::now());
            if wait.is_zero() {
                return Ok(None);
            }
            self.socket.set_read_timeout(Some(wait))?;
            match self.read_one() {
                Ok(Some(pdu)) => return Ok(Some(pdu)),
                Ok(None) => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// Reads one datagram (None: none within the socket's timeout, or one to skip), taking in
    /// the outputs and state changes it carries.
    fn read_one(&mut self) -> Result<Option<Pdu>, MasterError> {
        let mut buffer = [0u8; 2048];
        let (n, from) = match self.socket.recv_from(&mut buffer) {
            Ok(got) => got,
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::ConnectionRefused
                ) =>
            {
                return Ok(None);
            }
            Err(e) => return Err(e.into()),
        };
        if from.ip() != self.config.slave.ip() {
            return Ok(None);
        }
        let Ok(pdu) = Pdu::decode(&buffer[..n]) else {
            self.stats.dropped += 1;
            return Ok(None);
        };
        match &pdu {
            Pdu::Data {
                seq,
                data_id: OUTPUTS,
                payload,
            } => self.take_outputs(*seq, payload),
            Pdu::StateChanged { state, .. } | Pdu::StateAck { state, .. } => {
                if let Some(state) = State::from_u8(*state) {
                    self.state = state;
                }
            }
            // A heartbeat is sent once: if one was lost, the slave expects its id and refuses
            // the next; the next request takes the id the slave expects.
            Pdu::Nack {
                resp_seq,
                exp_seq,
                error_code,
                ..
            } if Some(*resp_seq) == self.heartbeat_seq
                && ErrorCode(*error_code) == ErrorCode::INVALID_SEQUENCE_ID
                && *exp_seq != resp_seq.wrapping_add(1) =>
            {
                self.heartbeat_seq = None;
                self.next_seq = *exp_seq;
                self.stats.resyncs += 1;
            }
            _ => {}
        }
        Ok(Some(pdu))
    }

    fn take_outputs(&mut self, seq: u16, payload: &[u8]) {
        let Ok(values) = value::unpack_all(payload, &self.out_types) else {
            self.stats.dropped += 1;
            return;
        };
        self.stats.outputs_received += 1;
        if let Some(last) = self.out_seq {
            let ahead = seq.wrapping_sub(last);
            if ahead != 1 {
                self.stats.gaps += 1;
            }
            if ahead == 0 || ahead > u16::MAX / 2 {
                self.stats.stale += 1;
                return;
            }
            self.stats.lost += u64::from(ahead - 1);
        }
        self.out_seq = Some(seq);
        self.out_read_at = Instant::now();
        self.outputs = values;
    }
}

/// What came back for a request.
enum Answer {
    /// ACK, RSP_state_ack, or a NACK saying the slave has taken this id.
    Taken,
    /// NACK INVALID_SEQUENCE_ID expecting this other id.
    Expecting(u16),
    /// Any other NACK, and the id the slave expects next.
    Refused(ErrorCode, u16),
    /// Nothing before the deadline.
    None,
}
