//! The master's side of a session with one slave, over one UDP socket that sends the requests
//! and the input DAT (to the slave's control port, so a DAT and the STC_do_step after it arrive
//! in order) and receives everything the slave sends.
//!
//! DCPLib has no retransmission; this master resends a request whose answer does not come
//! within the timeout (same sequence id, at most [`ATTEMPTS`] times): if the slave had taken
//! it and only the answer was lost, the slave's NACK INVALID_SEQUENCE_ID expecting the next id
//! says so, and counts as the ACK. A lost NTF is recovered with INF_state.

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

/// Counts of the slave's output DAT, for reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MasterStats {
    pub outputs_received: u64,
    /// Output DAT whose sequence id did not follow the previous one.
    pub gaps: u64,
    /// Output DAT older than the newest, or duplicates: not applied.
    pub stale: u64,
    /// Output DAT of the wrong length or undecodable.
    pub dropped: u64,
    pub resends: u64,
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
    /// true when it is. Sends the heartbeat when due.
    pub fn receive_until(&mut self, seq: u16, deadline: Instant) -> Result<bool, MasterError> {
        self.heartbeat()?;
        loop {
            if self.has_output(seq) {
                return Ok(true);
            }
            if self.receive(deadline)?.is_none() {
                return Ok(self.has_output(seq));
            }
            if matches!(self.state, State::ErrorHandling | State::ErrorResolved) {
                return Err(MasterError::SlaveError {
                    state: self.state,
                    wanted: State::Running,
                });
            }
        }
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
    fn request(
        &mut self,
        name: &str,
        target: Option<State>,
        pdu: impl Fn(u16) -> Pdu,
    ) -> Result<(), MasterError> {
        let seq = self.next_seq;
        let bytes = pdu(seq).encode();
        let mut acknowledged = false;
        for attempt in 0..ATTEMPTS {
            if attempt > 0 {
                self.stats.resends += 1;
            }
            self.socket.send_to(&bytes, self.config.slave)?;
            let deadline = Instant::now() + self.config.timeout;
            while let Some(answer) = self.receive(deadline)? {
                match answer {
                    Pdu::Ack { resp_seq, .. } if resp_seq == seq => acknowledged = true,
                    Pdu::Nack {
                        resp_seq,
                        exp_seq,
                        error_code,
                        ..
                    } if resp_seq == seq => {
                        let code = ErrorCode(error_code);
                        // Taken before, only the answer was lost.
                        let taken = code == ErrorCode::INVALID_SEQUENCE_ID
                            && exp_seq == seq.wrapping_add(1)
                            && attempt > 0;
                        if !taken {
                            self.next_seq = exp_seq;
                            return Err(MasterError::Refused {
                                request: name.to_owned(),
                                code,
                            });
                        }
                        acknowledged = true;
                    }
                    _ => {}
                }
                if acknowledged {
                    break;
                }
            }
            if acknowledged {
                break;
            }
        }
        if !acknowledged {
            return Err(self.timeout(name));
        }
        self.next_seq = seq.wrapping_add(1);
        match target {
            Some(target) => self.await_state(name, target),
            None => Ok(()),
        }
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
            let pdu = Pdu::InfState {
                seq: self.next_seq,
                receiver: self.config.dcp_id,
            };
            self.next_seq = self.next_seq.wrapping_add(1);
            self.socket.send_to(&pdu.encode(), self.config.slave)?;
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
        let mut buffer = [0u8; 2048];
        loop {
            let wait = deadline.saturating_duration_since(Instant::now());
            if wait.is_zero() {
                return Ok(None);
            }
            self.socket.set_read_timeout(Some(wait))?;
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
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            if from.ip() != self.config.slave.ip() {
                continue;
            }
            let Ok(pdu) = Pdu::decode(&buffer[..n]) else {
                continue;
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
                _ => {}
            }
            return Ok(Some(pdu));
        }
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
        }
        self.out_seq = Some(seq);
        self.outputs = values;
    }
}
