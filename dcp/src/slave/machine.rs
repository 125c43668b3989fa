//! The slave's state machine: datagrams in, datagrams (and reports) out, with the clock passed
//! in so that it can be tested without sockets or sleeping.
//!
//! Checks run in DCPLib's order, and each failure gets DCPLib's answer: an unknown type, a
//! wrong receiver, a datagram too short for a header, a DAT of an unknown data id, of the wrong
//! length or in a state that takes none are dropped in silence; a wrong sequence id, a length
//! that does not match the type, a PDU not allowed in the state, a wrong state id and every
//! semantic error get RSP_nack with the code; a good request gets RSP_ack first, then the
//! NTF_state_changed of every state it passes through.

use std::collections::{BTreeMap, HashMap};
use std::net::{SocketAddr, SocketAddrV4};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use super::allowed::allowed;
use super::failsafe::{FailSafe, Phase};
use super::{Model, ModelFactory};
use crate::constants::{DataType, ErrorCode, OpMode, State, UDP_IPV4, pdu_type as t, scope};
use crate::dcpx::{Causality, SlaveDescription};
use crate::pdu::{DecodeError, Pdu, StcKind};
use crate::value::{self, Value};

/// What the server must do for the slave.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Send a datagram from the control socket.
    Send(SocketAddr, Vec<u8>),
    /// Listen for DAT on this endpoint too (CFG_source_network_information, at STC_prepare).
    BindData(SocketAddrV4),
    /// Something the operator should read (errors, the fail-safe).
    Report(String),
    /// The master deregistered: the session is over.
    Deregistered,
}

/// Counts of what the slave received and did, for reports and tests.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SlaveStats {
    pub dat_received: u64,
    /// DAT whose sequence id did not follow the last one (a gap, a duplicate or reordering).
    pub dat_gaps: u64,
    /// Sequence ids skipped by the newest DAT applied: inputs never applied (lost, or arrived
    /// after a newer one and then stale).
    pub dat_lost: u64,
    /// DAT older than (or equal to) the newest received, not applied.
    pub dat_stale: u64,
    /// DAT dropped for a wrong length or undecodable payload.
    pub dat_dropped: u64,
    /// Datagrams dropped without an answer (unknown type, receiver, too short).
    pub dropped: u64,
    pub nacks: u64,
    /// SRT ticks computed.
    pub ticks: u64,
    /// SRT ticks whose input of the previous point had not arrived (the value before held).
    pub late_inputs: u64,
    /// SRT ticks computed more than one tick after their deadline.
    pub late_ticks: u64,
    /// How long after the last input the fail-safe reached its safe values, if it did: the
    /// silence at the due time of the first tick with the safe values in force.
    pub safe_after: Option<Duration>,
}

/// The real-time clock of a running SRT slave.
#[derive(Debug, Clone, Copy)]
struct Clock {
    origin: Instant,
    tick: Duration,
}

/// A DCP slave.
pub struct Slave {
    desc: SlaveDescription,
    failsafe: FailSafe,
    factory: ModelFactory,
    model: Option<Box<dyn Model>>,
    state: State,
    dcp_id: u8,
    op_mode: OpMode,
    last_seq: u16,
    register_seq: u16,
    master: Option<SocketAddr>,
    reply_to: Option<SocketAddr>,
    time_res: Option<(u32, u32)>,
    steps: BTreeMap<u16, u32>,
    /// data id -> pos -> (target vr, source data type).
    inputs: BTreeMap<u16, BTreeMap<u16, (u64, DataType)>>,
    /// data id -> pos -> source vr.
    outputs: BTreeMap<u16, BTreeMap<u16, u64>>,
    scopes: BTreeMap<u16, u8>,
    sources: BTreeMap<u16, SocketAddrV4>,
    targets: BTreeMap<u16, SocketAddrV4>,
    /// The current value of every input (start values until the master sends others).
    values: HashMap<u64, Value>,
    data_in: HashMap<u16, u16>,
    data_out: HashMap<u16, u16>,
    /// The state a computed step returns to after STC_send_outputs.
    run_exit: State,
    ticks: u64,
    sync_at: Option<Instant>,
    clock: Option<Clock>,
    last_input: Option<Instant>,
    heartbeat_from: Instant,
    error: Option<String>,
    stats: SlaveStats,
}

/// The steps of a request that passed every check.
type Outcome = Result<(), ErrorCode>;

impl Slave {
    pub fn new(desc: SlaveDescription, failsafe: FailSafe, factory: ModelFactory) -> Self {
        let values = desc
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| {
                (
                    v.value_reference,
                    start_value(v.data_type, v.start.as_deref()),
                )
            })
            .collect();
        Self {
            desc,
            failsafe,
            factory,
            model: None,
            state: State::Alive,
            dcp_id: 0,
            op_mode: OpMode::Hrt,
            last_seq: 0,
            register_seq: 0,
            master: None,
            reply_to: None,
            time_res: None,
            steps: BTreeMap::new(),
            inputs: BTreeMap::new(),
            outputs: BTreeMap::new(),
            scopes: BTreeMap::new(),
            sources: BTreeMap::new(),
            targets: BTreeMap::new(),
            values,
            data_in: HashMap::new(),
            data_out: HashMap::new(),
            run_exit: State::Running,
            ticks: 0,
            sync_at: None,
            clock: None,
            last_input: None,
            heartbeat_from: Instant::now(),
            error: None,
            stats: SlaveStats::default(),
        }
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn stats(&self) -> &SlaveStats {
        &self.stats
    }

    /// The error that sent the slave to ERROR_HANDLING, if one did.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    pub fn description(&self) -> &SlaveDescription {
        &self.desc
    }

    /// One datagram from `from`, received at `now`.
    pub fn handle(&mut self, bytes: &[u8], from: SocketAddr, now: Instant) -> Vec<Action> {
        let mut out = Vec::new();
        match Pdu::decode(bytes) {
            Ok(Pdu::Data {
                seq,
                data_id,
                payload,
            }) => self.data(seq, data_id, &payload, now),
            Ok(pdu) => match pdu.request_header() {
                Some((seq, receiver)) => {
                    self.request(&pdu, pdu.type_id(), seq, receiver, from, now, &mut out)
                }
                None => self.stats.dropped += 1,
            },
            Err(DecodeError::Length {
                type_id,
                header: Some((seq, receiver)),
                ..
            }) => self.refuse(
                type_id,
                seq,
                receiver,
                from,
                ErrorCode::INVALID_LENGTH,
                &mut out,
            ),
            Err(DecodeError::Unsupported {
                type_id,
                header: Some((seq, receiver)),
            }) => self.refuse(
                type_id,
                seq,
                receiver,
                from,
                ErrorCode::NOT_SUPPORTED_PDU,
                &mut out,
            ),
            Err(_) => self.stats.dropped += 1,
        }
        out
    }

    /// A request that cannot be decoded but whose header was read: the receiver and sequence
    /// checks come first, as in DCPLib, then the NACK.
    fn refuse(
        &mut self,
        type_id: u8,
        seq: u16,
        receiver: u8,
        from: SocketAddr,
        code: ErrorCode,
        out: &mut Vec<Action>,
    ) {
        if !self.accepts_header(type_id, seq, receiver, from, out) {
            return;
        }
        self.nack(seq, code, out);
    }

    /// The receiver and sequence checks; false when the request is already answered or dropped.
    fn accepts_header(
        &mut self,
        type_id: u8,
        seq: u16,
        receiver: u8,
        from: SocketAddr,
        out: &mut Vec<Action>,
    ) -> bool {
        if self.state != State::Alive && receiver != self.dcp_id {
            self.stats.dropped += 1;
            return false;
        }
        self.reply_to = Some(from);
        if self.state != State::Alive && type_id != t::STC_REGISTER {
            if seq != self.last_seq.wrapping_add(1) {
                self.nack(seq, ErrorCode::INVALID_SEQUENCE_ID, out);
                return false;
            }
            self.last_seq = seq;
        }
        true
    }

    #[allow(clippy::too_many_arguments)]
    fn request(
        &mut self,
        pdu: &Pdu,
        type_id: u8,
        seq: u16,
        receiver: u8,
        from: SocketAddr,
        now: Instant,
        out: &mut Vec<Action>,
    ) {
        if !self.accepts_header(type_id, seq, receiver, from, out) {
            return;
        }
        if type_id == t::STC_DO_STEP && self.op_mode != OpMode::Nrt {
            return self.nack(seq, ErrorCode::NOT_SUPPORTED_PDU, out);
        }
        if !allowed(self.state, type_id) {
            return self.nack(
                seq,
                ErrorCode::PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE,
                out,
            );
        }
        match *pdu {
            Pdu::Register { .. } => return self.register(pdu, from, now, out),
            Pdu::InfState { .. } => {
                self.heartbeat_from = now;
                let sender = if self.state == State::Alive {
                    receiver
                } else {
                    self.dcp_id
                };
                let ack = Pdu::StateAck {
                    resp_seq: seq,
                    sender,
                    state: self.state as u8,
                };
                return self.reply(ack, out);
            }
            Pdu::InfError { .. } => {
                let code = self
                    .error
                    .as_ref()
                    .map_or(0, |_| ErrorCode::PROTOCOL_ERROR_GENERIC.0);
                let ack = Pdu::ErrorAck {
                    resp_seq: seq,
                    sender: self.dcp_id,
                    error_code: code,
                };
                return self.reply(ack, out);
            }
            _ => {}
        }
        let state_id = match *pdu {
            Pdu::Stc { state, .. } | Pdu::Run { state, .. } | Pdu::DoStep { state, .. } => {
                Some(state)
            }
            _ => None,
        };
        if state_id.is_some_and(|s| s != self.state as u8) {
            return self.nack(seq, ErrorCode::INVALID_STATE_ID, out);
        }
        let checked = match pdu {
            Pdu::Stc { kind, .. } => self.check_stc(*kind),
            Pdu::Run { start_time, .. } => self.check_run(*start_time),
            Pdu::DoStep { steps, .. } => check(*steps > 0, ErrorCode::INVALID_STEPS),
            _ => self.configure(pdu),
        };
        if let Err(code) = checked {
            return self.nack(seq, code, out);
        }
        self.reply(
            Pdu::Ack {
                resp_seq: seq,
                sender: self.dcp_id,
            },
            out,
        );
        match *pdu {
            Pdu::Stc { kind, .. } => self.transition(kind, now, out),
            Pdu::Run { start_time, .. } => self.run(start_time, now, out),
            Pdu::DoStep { steps, .. } => self.do_step(steps, out),
            Pdu::Clear { .. } => {
                self.clear();
                self.last_seq = self.register_seq;
            }
            _ => {}
        }
    }

    fn register(&mut self, pdu: &Pdu, from: SocketAddr, now: Instant, out: &mut Vec<Action>) {
        let Pdu::Register {
            seq,
            receiver,
            state,
            uuid,
            op_mode,
            major,
            minor,
        } = *pdu
        else {
            return;
        };
        let mode = OpMode::from_u8(op_mode);
        let code = if state != self.state as u8 {
            Some(ErrorCode::INVALID_STATE_ID)
        } else if uuid != self.desc.uuid.0 {
            Some(ErrorCode::INVALID_UUID)
        } else if !mode.is_some_and(|m| self.supports(m)) {
            Some(ErrorCode::INVALID_OP_MODE)
        } else if major != 1 {
            Some(ErrorCode::INVALID_MAJOR_VERSION)
        } else if minor != 0 {
            Some(ErrorCode::INVALID_MINOR_VERSION)
        } else {
            None
        };
        if let Some(code) = code {
            self.stats.nacks += 1;
            let nack = Pdu::Nack {
                resp_seq: seq,
                sender: receiver,
                exp_seq: seq.wrapping_add(1),
                error_code: code.0,
            };
            return self.reply(nack, out);
        }
        self.reply(
            Pdu::Ack {
                resp_seq: seq,
                sender: receiver,
            },
            out,
        );
        self.dcp_id = receiver;
        self.op_mode = mode.unwrap_or(OpMode::Nrt);
        self.last_seq = seq;
        self.register_seq = seq;
        self.master = Some(from);
        self.heartbeat_from = now;
        self.error = None;
        self.enter(State::Configuration, out);
    }

    fn supports(&self, mode: OpMode) -> bool {
        match mode {
            OpMode::Hrt => self.desc.hard_real_time,
            OpMode::Srt => self.desc.soft_real_time,
            OpMode::Nrt => self.desc.non_real_time,
        }
    }

    /// The semantic checks of the CFG PDUs, and what they configure when they pass.
    fn configure(&mut self, pdu: &Pdu) -> Outcome {
        match *pdu {
            Pdu::TimeRes {
                numerator,
                denominator,
                ..
            } => {
                let supported = denominator > 0
                    && self.desc.resolutions.iter().any(|r| {
                        u64::from(r.numerator) * u64::from(denominator)
                            == u64::from(numerator) * u64::from(r.denominator)
                    });
                check(supported, ErrorCode::INVALID_TIME_RESOLUTION)?;
                self.time_res = Some((numerator, denominator));
            }
            Pdu::Steps { steps, data_id, .. } => {
                check(steps > 0, ErrorCode::INVALID_STEPS)?;
                self.steps.insert(data_id, steps);
            }
            Pdu::Input {
                data_id,
                pos,
                target_vr,
                source_data_type,
                ..
            } => {
                let var = self
                    .desc
                    .variable(target_vr)
                    .filter(|v| v.causality == Causality::Input)
                    .ok_or(ErrorCode::INVALID_VALUE_REFERENCE)?;
                let source = DataType::from_u8(source_data_type)
                    .filter(|s| var.data_type.accepts(*s))
                    .ok_or(ErrorCode::INVALID_SOURCE_DATA_TYPE)?;
                self.inputs
                    .entry(data_id)
                    .or_default()
                    .insert(pos, (target_vr, source));
            }
            Pdu::Output {
                data_id,
                pos,
                source_vr,
                ..
            } => {
                check(
                    self.desc
                        .variable(source_vr)
                        .is_some_and(|v| v.causality == Causality::Output),
                    ErrorCode::INVALID_VALUE_REFERENCE,
                )?;
                self.outputs
                    .entry(data_id)
                    .or_default()
                    .insert(pos, source_vr);
            }
            Pdu::NetworkInfo {
                target,
                data_id,
                transport_protocol,
                port,
                ip,
                ..
            } => {
                check(
                    transport_protocol == UDP_IPV4,
                    ErrorCode::INVALID_TRANSPORT_PROTOCOL,
                )?;
                let endpoint = SocketAddrV4::new(ip, port);
                if target {
                    self.targets.insert(data_id, endpoint);
                } else {
                    let (from, to) = self.desc.data_ports;
                    let control = self.desc.control.as_ref().map(|c| c.1);
                    let usable = (from..=to).contains(&port) || Some(port) == control;
                    check(usable, ErrorCode::INVALID_NETWORK_INFORMATION)?;
                    self.sources.insert(data_id, endpoint);
                }
            }
            Pdu::Scope { data_id, scope, .. } => {
                check(scope <= 2, ErrorCode::INVALID_SCOPE)?;
                self.scopes.insert(data_id, scope);
            }
            _ => {}
        }
        Ok(())
    }

    /// The semantic checks of the STC PDUs without a body.
    fn check_stc(&self, kind: StcKind) -> Outcome {
        if kind != StcKind::Prepare {
            return Ok(());
        }
        check(
            self.inputs.values().all(|m| no_gaps(m.keys())),
            ErrorCode::INCOMPLETE_CONFIG_GAP_INPUT_POS,
        )?;
        check(
            self.outputs.values().all(|m| no_gaps(m.keys())),
            ErrorCode::INCOMPLETE_CONFIG_GAP_OUTPUT_POS,
        )?;
        check(
            self.inputs.keys().all(|d| self.sources.contains_key(d)),
            ErrorCode::INCOMPLETE_CONFIG_NW_INFO_INPUT,
        )?;
        check(
            self.outputs.keys().all(|d| self.targets.contains_key(d)),
            ErrorCode::INCOMPLETE_CONFIG_NW_INFO_OUTPUT,
        )?;
        check(
            self.outputs.keys().all(|d| self.steps.contains_key(d)),
            ErrorCode::INCOMPLETE_CONFIG_STEPS,
        )?;
        check(
            self.time_res.is_some(),
            ErrorCode::INCOMPLETE_CONFIG_TIME_RESOLUTION,
        )?;
        check(
            self.inputs
                .keys()
                .chain(self.outputs.keys())
                .all(|d| self.scopes.contains_key(d)),
            ErrorCode::INCOMPLETE_CONFIG_SCOPE,
        )
    }

    fn check_run(&self, start_time: i64) -> Outcome {
        let past = start_time > 0 && start_time < unix_seconds();
        check(
            self.op_mode == OpMode::Nrt || !past,
            ErrorCode::INVALID_START_TIME,
        )
    }

    fn transition(&mut self, kind: StcKind, now: Instant, out: &mut Vec<Action>) {
        match kind {
            StcKind::Prepare => {
                self.enter(State::Preparing, out);
                let control = self.desc.control.as_ref().map(|c| c.1);
                for endpoint in self.sources.values() {
                    if Some(endpoint.port()) != control {
                        out.push(Action::BindData(*endpoint));
                    }
                }
                self.enter(State::Prepared, out);
            }
            StcKind::Configure => {
                self.enter(State::Configuring, out);
                self.enter(State::Configured, out);
            }
            StcKind::Initialize => {
                self.enter(State::Initializing, out);
                match self.start_model() {
                    Ok(()) => self.enter(State::Initialized, out),
                    Err(message) => self.fail(message, out),
                }
            }
            StcKind::SendOutputs => {
                if self.state == State::Initialized {
                    self.enter(State::SendingI, out);
                    self.send_outputs(scope::INITIALIZATION, out);
                    self.enter(State::Configured, out);
                } else {
                    self.enter(State::SendingD, out);
                    self.send_outputs(scope::RUN_NON_REAL_TIME, out);
                    let back = self.run_exit;
                    self.enter(back, out);
                }
            }
            StcKind::Stop => {
                self.enter(State::Stopping, out);
                self.end_model();
                self.enter(State::Stopped, out);
            }
            StcKind::Reset => {
                self.end_model();
                self.error = None;
                self.heartbeat_from = now;
                self.enter(State::Configuration, out);
            }
            StcKind::Deregister => {
                self.end_model();
                self.clear();
                self.op_mode = OpMode::Hrt;
                self.enter(State::Alive, out);
                self.dcp_id = 0;
                out.push(Action::Deregistered);
            }
        }
    }

    fn run(&mut self, start_time: i64, now: Instant, out: &mut Vec<Action>) {
        let start = instant_of(start_time, now);
        if self.state == State::Configured {
            self.enter(State::Synchronizing, out);
            if self.op_mode == OpMode::Nrt {
                self.enter(State::Synchronized, out);
            } else {
                self.sync_at = Some(start);
            }
            return;
        }
        // SYNCHRONIZED -> RUNNING; the tick clock starts at the start time (now if past).
        self.enter(State::Running, out);
        if self.op_mode != OpMode::Nrt {
            let origin = start.max(now);
            self.clock = Some(Clock {
                origin,
                tick: self.tick(),
            });
            self.ticks = 0;
            self.last_input = Some(origin);
        }
    }

    fn do_step(&mut self, steps: u32, out: &mut Vec<Action>) {
        self.run_exit = self.state;
        self.enter(State::Computing, out);
        let h = self.tick().as_secs_f64();
        let mut result = self.apply_inputs(None);
        for _ in 0..steps {
            if result.is_err() {
                break;
            }
            let time = self.ticks as f64 * h;
            result = match self.model.as_mut() {
                Some(model) => model.step(time, h),
                None => Err("no model to step".to_owned()),
            };
            self.ticks += 1;
        }
        match result {
            Ok(()) => self.enter(State::Computed, out),
            Err(message) => self.fail(format!("the step failed: {message}"), out),
        }
    }

    fn start_model(&mut self) -> Result<(), String> {
        self.end_model();
        self.model = Some((self.factory)()?);
        self.ticks = 0;
        self.apply_inputs(None)?;
        match self.model.as_mut() {
            Some(model) => model.initialize(),
            None => Ok(()),
        }
    }

    fn end_model(&mut self) {
        if let Some(mut model) = self.model.take() {
            model.stop();
        }
        self.clock = None;
        self.sync_at = None;
    }

    /// Sets every configured input on the model: its last value, or in `phase` the fail-safe
    /// value of the inputs that have one.
    fn apply_inputs(&mut self, phase: Option<Phase>) -> Result<(), String> {
        let Some(model) = self.model.as_mut() else {
            return Ok(());
        };
        for (vr, value) in &self.values {
            let safe = self
                .failsafe
                .safe_values
                .iter()
                .find(|(v, _)| v == vr)
                .map(|(_, s)| *s);
            let value = match (phase, safe, value.as_f64()) {
                (Some(phase), Some(safe), Some(last)) => {
                    Value::Real(FailSafe::value(last, safe, phase))
                }
                _ => value.clone(),
            };
            model.set_input(*vr, &value)?;
        }
        Ok(())
    }

    fn send_outputs(&mut self, phase: u8, out: &mut Vec<Action>) {
        let mut messages = Vec::new();
        let data_ids: Vec<u16> = self.outputs.keys().copied().collect();
        for data_id in data_ids {
            let in_phase = match self.scopes.get(&data_id).copied() {
                Some(scope::INITIALIZATION_RUN_NON_REAL_TIME) => true,
                Some(s) => s == phase,
                None => false,
            };
            if !in_phase {
                continue;
            }
            match self.output_pdu(data_id) {
                Ok(Some((to, bytes))) => out.push(Action::Send(SocketAddr::V4(to), bytes)),
                Ok(None) => {}
                Err(message) => messages.push(message),
            }
        }
        for message in messages {
            out.push(Action::Report(format!(
                "cannot send the outputs: {message}"
            )));
        }
    }

    fn output_pdu(&mut self, data_id: u16) -> Result<Option<(SocketAddrV4, Vec<u8>)>, String> {
        let (Some(to), Some(vrs), Some(model)) = (
            self.targets.get(&data_id).copied(),
            self.outputs.get(&data_id),
            self.model.as_mut(),
        ) else {
            return Ok(None);
        };
        let mut payload = Vec::with_capacity(8 * vrs.len());
        for vr in vrs.values() {
            let data_type = self
                .desc
                .variable(*vr)
                .map_or(DataType::Float64, |v| v.data_type);
            let value = model.get_output(*vr)?;
            value::pack(&value, data_type, &mut payload).map_err(|e| e.to_string())?;
        }
        let seq = self.data_out.entry(data_id).or_insert(0);
        let pdu = Pdu::Data {
            seq: *seq,
            data_id,
            payload,
        };
        *seq = seq.wrapping_add(1);
        Ok(Some((to, pdu.encode())))
    }

    /// A DAT from the master: applied unless it is older than the newest one received.
    fn data(&mut self, seq: u16, data_id: u16, payload: &[u8], now: Instant) {
        let Some(layout) = self.inputs.get(&data_id) else {
            self.stats.dropped += 1;
            return;
        };
        if !allowed(self.state, t::DAT_INPUT_OUTPUT) {
            self.stats.dropped += 1;
            return;
        }
        let types: Vec<DataType> = layout.values().map(|(_, ty)| *ty).collect();
        let Ok(values) = value::unpack_all(payload, &types) else {
            self.stats.dat_dropped += 1;
            return;
        };
        self.stats.dat_received += 1;
        if let Some(&last) = self.data_in.get(&data_id) {
            let ahead = seq.wrapping_sub(last);
            if ahead != 1 {
                self.stats.dat_gaps += 1;
            }
            if ahead == 0 || ahead > u16::MAX / 2 {
                self.stats.dat_stale += 1;
                return;
            }
            self.stats.dat_lost += u64::from(ahead - 1);
        }
        self.data_in.insert(data_id, seq);
        for ((vr, _), value) in layout.values().zip(values) {
            self.values.insert(*vr, value);
        }
        self.last_input = Some(now);
    }

    /// When [`Slave::poll`] has something to do next.
    pub fn next_deadline(&self) -> Option<Instant> {
        let tick = self
            .clock
            .filter(|_| self.state == State::Running)
            .map(|c| c.origin + c.tick * (self.ticks as u32 + 1));
        let sync = self.sync_at.filter(|_| self.state == State::Synchronizing);
        let heartbeat = self
            .heartbeat_limit()
            .filter(|_| !matches!(self.state, State::Alive | State::ErrorResolved))
            .map(|limit| self.heartbeat_from + limit);
        [tick, sync, heartbeat].into_iter().flatten().min()
    }

    /// Does what is due at `now`: synchronisation, SRT ticks, heartbeat and fail-safe checks.
    pub fn poll(&mut self, now: Instant) -> Vec<Action> {
        let mut out = Vec::new();
        if self.state == State::Synchronizing && self.sync_at.is_some_and(|s| s <= now) {
            self.sync_at = None;
            self.enter(State::Synchronized, &mut out);
        }
        if let Some(limit) = self.heartbeat_limit()
            && !matches!(self.state, State::Alive | State::ErrorResolved)
            && now.saturating_duration_since(self.heartbeat_from) > limit
        {
            let message = format!(
                "no INF_state for {:.1} ms (the heartbeat interval is {:.1} ms)",
                ms(now.saturating_duration_since(self.heartbeat_from)),
                ms(limit)
            );
            self.fail(message, &mut out);
            return out;
        }
        while self.state == State::Running {
            let Some(clock) = self.clock else { break };
            let due = clock.origin + clock.tick * (self.ticks as u32 + 1);
            if due > now {
                break;
            }
            if now.saturating_duration_since(due) > clock.tick {
                self.stats.late_ticks += 1;
            }
            self.tick_once(clock, due, &mut out);
        }
        out
    }

    /// One SRT tick: inputs (or the fail-safe's values), one step, the outputs when due.
    /// The tick due at `due`. The inputs are fresh when a packet came after the tick before
    /// (the master sends one per point); only then does silence count.
    fn tick_once(&mut self, clock: Clock, due: Instant, out: &mut Vec<Action>) {
        let last = self.last_input.unwrap_or(clock.origin);
        // The silence at the tick's due time, not at the instant the OS let it be computed: the
        // value in force over a tick depends on the schedule alone, and a tick the OS runs late
        // (counted in `late_ticks`) does not move the fail-safe's deadline.
        let silence = due.saturating_duration_since(last);
        let fresh = last >= due.checked_sub(clock.tick).unwrap_or(clock.origin);
        let phase = match fresh {
            true => Phase::Hold,
            false => self.failsafe.phase(silence, clock.tick),
        };
        if phase == Phase::Stop {
            let _ = self.apply_inputs(Some(Phase::Safe));
            let message = format!(
                "no input for {:.1} ms: stopped stepping at t = {} s (fail-safe: hold {:.1} ms, \
                 ramp {:.1} ms, stop {:.1} ms)",
                ms(silence),
                self.ticks as f64 * clock.tick.as_secs_f64(),
                ms(self.failsafe.hold),
                ms(self.failsafe.ramp),
                ms(self.failsafe.stop)
            );
            return self.fail(message, out);
        }
        if phase == Phase::Safe && self.stats.safe_after.is_none() {
            self.stats.safe_after = Some(silence);
            out.push(Action::Report(format!(
                "fail-safe: no input for {:.1} ms, the safe values are in force",
                ms(silence)
            )));
        }
        if fresh {
            self.stats.safe_after = None;
        }
        let expected = (self.ticks + 1) as u16;
        let newest = self.data_in.values().copied().min().unwrap_or(0);
        if !self.inputs.is_empty() && newest.wrapping_sub(expected) > u16::MAX / 2 {
            self.stats.late_inputs += 1;
        }
        let h = clock.tick.as_secs_f64();
        let time = self.ticks as f64 * h;
        let result = self
            .apply_inputs(Some(phase))
            .and_then(|()| match self.model.as_mut() {
                Some(model) => model.step(time, h),
                None => Err("no model to step".to_owned()),
            });
        self.ticks += 1;
        self.stats.ticks += 1;
        if let Err(message) = result {
            return self.fail(format!("the step at t = {time} s failed: {message}"), out);
        }
        let due: Vec<u16> = self
            .outputs
            .keys()
            .copied()
            .filter(|d| {
                let every = u64::from(self.steps.get(d).copied().unwrap_or(1).max(1));
                self.ticks.is_multiple_of(every)
                    && self
                        .scopes
                        .get(d)
                        .is_some_and(|s| *s != scope::INITIALIZATION)
            })
            .collect();
        for data_id in due {
            match self.output_pdu(data_id) {
                Ok(Some((to, bytes))) => out.push(Action::Send(SocketAddr::V4(to), bytes)),
                Ok(None) => {}
                Err(message) => out.push(Action::Report(format!(
                    "cannot send the outputs: {message}"
                ))),
            }
        }
    }

    fn heartbeat_limit(&self) -> Option<Duration> {
        let (n, d) = self.desc.heartbeat?;
        (self.desc.can_monitor_heartbeat && d > 0)
            .then(|| Duration::from_secs_f64(f64::from(n) / f64::from(d)))
    }

    /// The time resolution's tick (1 ms when none was configured, which STC_prepare refuses).
    fn tick(&self) -> Duration {
        let (n, d) = self.time_res.unwrap_or((1, 1000));
        Duration::from_secs_f64(f64::from(n) / f64::from(d.max(1)))
    }

    /// ERROR_HANDLING, then at once ERROR_RESOLVED (as DCPLib does); the model stops.
    fn fail(&mut self, message: String, out: &mut Vec<Action>) {
        self.enter(State::ErrorHandling, out);
        self.end_model();
        self.enter(State::ErrorResolved, out);
        out.push(Action::Report(format!("ERROR_HANDLING: {message}")));
        self.error = Some(message);
    }

    fn enter(&mut self, state: State, out: &mut Vec<Action>) {
        self.state = state;
        if let Some(master) = self.master {
            let ntf = Pdu::StateChanged {
                sender: self.dcp_id,
                state: state as u8,
            };
            out.push(Action::Send(master, ntf.encode()));
        }
    }

    fn reply(&mut self, pdu: Pdu, out: &mut Vec<Action>) {
        if let Some(to) = self.reply_to {
            out.push(Action::Send(to, pdu.encode()));
        }
    }

    fn nack(&mut self, seq: u16, code: ErrorCode, out: &mut Vec<Action>) {
        self.stats.nacks += 1;
        let nack = Pdu::Nack {
            resp_seq: seq,
            sender: self.dcp_id,
            exp_seq: self.last_seq.wrapping_add(1),
            error_code: code.0,
        };
        self.reply(nack, out);
    }

    fn clear(&mut self) {
        self.time_res = None;
        self.steps.clear();
        self.inputs.clear();
        self.outputs.clear();
        self.scopes.clear();
        self.sources.clear();
        self.targets.clear();
        self.data_in.clear();
        self.data_out.clear();
    }
}

/// Whether the (sorted) positions are 0, 1, ..., n-1.
fn no_gaps<'a>(positions: impl Iterator<Item = &'a u16>) -> bool {
    positions.enumerate().all(|(i, p)| usize::from(*p) == i)
}

fn check(ok: bool, code: ErrorCode) -> Outcome {
    if ok { Ok(()) } else { Err(code) }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn unix_seconds() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64)
}

/// The instant of a Unix start time in whole seconds (0 or past: now).
fn instant_of(start_time: i64, now: Instant) -> Instant {
    let wait = SystemTime::UNIX_EPOCH
        .checked_add(Duration::from_secs(start_time.max(0) as u64))
        .and_then(|at| at.duration_since(SystemTime::now()).ok());
    match wait {
        Some(wait) if start_time > 0 => now + wait,
        _ => now,
    }
}

/// An input's start value from the dcpx text, else the zero of its type.
fn start_value(data_type: DataType, start: Option<&str>) -> Value {
    let Some(text) = start else {
        return Value::zero(data_type);
    };
    match data_type {
        DataType::Float32 | DataType::Float64 => text
            .trim()
            .parse()
            .map_or(Value::zero(data_type), Value::Real),
        DataType::String => Value::Text(text.to_owned()),
        DataType::Binary => Value::zero(data_type),
        _ => text
            .trim()
            .parse()
            .map_or(Value::zero(data_type), Value::Integer),
    }
}
