//! A DCP slave as a participant: the run is the DCP master.
//!
//! NRT: each `do_step` sends the inputs, STC_do_step and STC_send_outputs, and waits for the
//! outputs; the slave's outputs at t_n are those of its step to t_n, so the run equals the
//! same experiment with the FMU in process, for every output without direct feedthrough (DCP
//! has no way to read outputs after setting inputs without a step).
//!
//! SRT: the slave steps on its own clock from STC_run; the participant runs on the engine's
//! pacer (absolute deadlines), reads at each point the output DAT of that point, waiting for it
//! up to half a step past the point's time counted from when STC_run was sent (late or
//! missing: counted, the last value held), and streams the inputs as soon as they are set.
//! After `max_missed` consecutive misses the run stops with an error, the results so far kept.
//!
//! Both modes time the data round trip: NRT the exchange of a step (the input DAT out, the
//! output DAT after STC_do_step and STC_send_outputs back), SRT the loop from the input DAT of
//! point n to the output DAT of point n + 1, the first the slave computed with it.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use dcp::dcpx::{Causality, SlaveDescription};
use dcp::master::{MasterConfig, MasterError, Session};
use dcp::value::Value;
use dcp::{DataType, OpMode};

use crate::pacer::{Lateness, Pace, Pacer};
use crate::participant::{Direction, Participant, ParticipantError, Port, PortType, StepOutcome};

/// NRT or SRT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
pub enum Mode {
    #[serde(rename = "NRT")]
    Nrt,
    #[serde(rename = "SRT")]
    Srt,
}

/// A remote DCP slave.
pub struct DcpParticipant {
    name: String,
    ports: Vec<Port>,
    /// Per port: its index among the inputs or the outputs.
    slots: Vec<usize>,
    mode: Mode,
    bind: SocketAddr,
    config: MasterConfig,
    tick: f64,
    max_missed: u32,
    inputs: Vec<Value>,
    session: Option<Session>,
    pacer: Option<Pacer>,
    origin: Instant,
    start_time: f64,
    point: u64,
    fetched: bool,
    /// SRT: when the inputs of the last point went out.
    inputs_sent: Option<Instant>,
    round_trip: Lateness,
}

impl DcpParticipant {
    /// A participant for the slave `desc` describes, stepping every `step` s, bound to `bind`.
    pub fn new(
        name: &str,
        desc: &SlaveDescription,
        bind: SocketAddr,
        mode: Mode,
        step: f64,
        max_missed: u32,
        timeout: Duration,
    ) -> Result<Self, String> {
        let resolution = desc.resolution_for(step).ok_or_else(|| {
            let offered: Vec<String> = desc
                .resolutions
                .iter()
                .map(|r| format!("{} s", r.seconds()))
                .collect();
            format!(
                "the step {step} s is none of the slave's time resolutions ({})",
                offered.join(", ")
            )
        })?;
        let supported = match mode {
            Mode::Nrt => desc.non_real_time,
            Mode::Srt => desc.soft_real_time,
        };
        if !supported {
            return Err(format!("the slave does not offer {mode:?}"));
        }
        let (host, port) = desc
            .control
            .clone()
            .ok_or("the slave description names no control endpoint (<Control host port>)")?;
        let slave: SocketAddr = format!("{host}:{port}")
            .parse()
            .map_err(|_| format!("the control endpoint {host}:{port} is not an IPv4 address"))?;
        let mut ports = Vec::new();
        let mut slots = Vec::new();
        let (mut inputs, mut outputs) = (Vec::new(), Vec::new());
        for v in &desc.variables {
            let (direction, list, feedthrough) = match v.causality {
                Causality::Input => (Direction::Input, &mut inputs, None),
                Causality::Output => (Direction::Output, &mut outputs, Some(Vec::new())),
            };
            slots.push(list.len());
            list.push((v.value_reference, v.data_type));
            ports.push(Port {
                name: v.name.clone(),
                direction,
                kind: port_type(v.data_type),
                reference: ports.len() as u32,
                feedthrough,
            });
        }
        let values = inputs.iter().map(|(_, t)| Value::zero(*t)).collect();
        let (from, to) = desc.data_ports;
        let source_port = if (from..=to).contains(&port.saturating_add(2)) {
            port + 2
        } else {
            from
        };
        let config = MasterConfig {
            slave,
            uuid: desc.uuid,
            op_mode: match mode {
                Mode::Nrt => OpMode::Nrt,
                Mode::Srt => OpMode::Srt,
            },
            dcp_id: 1,
            time_res: (resolution.numerator, resolution.denominator),
            inputs,
            outputs,
            source_port,
            timeout,
            heartbeat: desc
                .heartbeat
                .filter(|_| desc.can_monitor_heartbeat)
                .map(|(n, d)| Duration::from_secs_f64(f64::from(n) / f64::from(d.max(1)) / 4.0)),
        };
        Ok(Self {
            name: name.to_owned(),
            ports,
            slots,
            mode,
            bind,
            config,
            tick: resolution.seconds(),
            max_missed,
            inputs: values,
            session: None,
            pacer: None,
            origin: Instant::now(),
            start_time: 0.0,
            point: 0,
            fetched: true,
            inputs_sent: None,
            round_trip: Lateness::default(),
        })
    }

    fn error(&self, message: impl std::fmt::Display) -> ParticipantError {
        ParticipantError::Other {
            participant: self.name.clone(),
            message: message.to_string(),
        }
    }

    fn session(&mut self) -> Result<&mut Session, ParticipantError> {
        let name = self.name.clone();
        self.session.as_mut().ok_or(ParticipantError::Other {
            participant: name,
            message: "the DCP session is not initialised".to_owned(),
        })
    }

    fn set(&mut self, refs: &[u32], values: Vec<Value>) -> Result<(), ParticipantError> {
        for (r, value) in refs.iter().zip(values) {
            let index = *r as usize;
            match self.ports.get(index) {
                Some(p) if p.direction == Direction::Input => {
                    self.inputs[self.slots[index]] = value;
                }
                _ => return Err(self.unknown(*r)),
            }
        }
        Ok(())
    }

    fn output(&mut self, r: u32) -> Result<Value, ParticipantError> {
        self.fetch()?;
        let index = r as usize;
        match (self.ports.get(index), &self.session) {
            (Some(p), Some(session)) if p.direction == Direction::Output => {
                Ok(session.outputs()[self.slots[index]].clone())
            }
            (Some(p), None) if p.direction == Direction::Output => {
                Ok(Value::zero(DataType::Float64))
            }
            _ => Err(self.unknown(r)),
        }
    }

    fn unknown(&self, reference: u32) -> ParticipantError {
        ParticipantError::UnknownReference {
            participant: self.name.clone(),
            kind: PortType::Real,
            reference,
        }
    }

    /// SRT: waits (once per point) for the output DAT of this point.
    fn fetch(&mut self) -> Result<(), ParticipantError> {
        if self.fetched || self.mode != Mode::Srt {
            return Ok(());
        }
        self.fetched = true;
        let offset = (self.point as f64 * self.tick).max(0.0);
        let seq = self.point as u16;
        let (max_missed, slave) = (self.max_missed, self.config.slave);
        let (origin, wait) = (
            self.origin,
            Duration::from_secs_f64(offset + self.tick / 2.0),
        );
        let session = self.session()?;
        let deadline = session.run_origin().unwrap_or(origin) + wait;
        let arrived = session
            .await_point(seq, deadline)
            .map_err(|e| self.master_error(e))?;
        let Some(session) = self.session.as_ref() else {
            return Ok(());
        };
        let consecutive = session.consecutive_missed();
        if arrived {
            if let Some(sent) = self.inputs_sent.take()
                && session.output_seq() == Some(seq)
            {
                let loop_delay = session.output_read_at().saturating_duration_since(sent);
                self.round_trip.record(loop_delay, false);
            }
            return Ok(());
        }
        self.inputs_sent = None;
        if consecutive >= max_missed {
            return Err(self.error(format!(
                "{consecutive} consecutive outputs late or missing (max_missed = {max_missed}): \
                 the link to the slave at {slave} is lost"
            )));
        }
        Ok(())
    }

    fn master_error(&self, e: MasterError) -> ParticipantError {
        self.error(format!("DCP: {e}"))
    }

    fn report(&self) {
        let Some(session) = &self.session else { return };
        let stats = session.stats();
        let round_trip = self.round_trip.report();
        let counts = format!(
            "output sequence gaps {}, skipped {}, stale {}, dropped {}; resent requests {}",
            stats.gaps, stats.lost, stats.stale, stats.dropped, stats.resends
        );
        match self.mode {
            Mode::Srt => {
                let pacing = self
                    .pacer
                    .as_ref()
                    .map(|p| p.report().to_string())
                    .unwrap_or_default();
                crate::eprintln_or_drop!(
                    "{}: DCP SRT {pacing}; outputs late or missing at {} of {} points (last \
                     value held); {counts}; loop from input DAT n to output DAT n+1: {} \
                     points, {}",
                    self.name,
                    stats.missed,
                    stats.points,
                    round_trip.points,
                    round_trip.quantiles()
                );
            }
            Mode::Nrt => crate::eprintln_or_drop!(
                "{}: DCP NRT {} steps; step exchange (input DAT, STC_do_step, STC_send_outputs, \
                 output DAT back): {}; {counts}",
                self.name,
                round_trip.points,
                round_trip.quantiles()
            ),
        }
    }
}

fn port_type(data_type: DataType) -> PortType {
    match data_type {
        DataType::Float32 | DataType::Float64 => PortType::Real,
        DataType::String | DataType::Binary => PortType::String,
        _ => PortType::Integer,
    }
}

impl Participant for DcpParticipant {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(
        &mut self,
        start_time: f64,
        _stop_time: Option<f64>,
    ) -> Result<(), ParticipantError> {
        let socket = UdpSocket::bind(self.bind)
            .map_err(|e| self.error(format!("cannot bind {}: {e}", self.bind)))?;
        let mut session = Session::new(socket, self.config.clone());
        let inputs = self.inputs.clone();
        let result = session
            .setup()
            .and_then(|()| session.initialize(&inputs))
            .and_then(|()| session.start());
        self.session = Some(session);
        result.map_err(|e| self.master_error(e))?;
        self.start_time = start_time;
        if self.mode == Mode::Srt {
            let mut pacer = Pacer::real_time(1.0).map_err(|e| self.error(e))?;
            pacer.begin(start_time);
            self.origin = Instant::now();
            self.pacer = Some(pacer);
        }
        Ok(())
    }

    fn communication_point(&mut self, time: f64) {
        self.point = ((time - self.start_time) / self.tick).round() as u64;
        if let Some(pacer) = self.pacer.as_mut() {
            pacer.wait(time);
            self.fetched = false;
        }
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        self.set(refs, values.iter().map(|v| Value::Real(*v)).collect())
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        for (r, out) in refs.iter().zip(values.iter_mut()) {
            *out = self.output(*r)?.as_f64().unwrap_or(f64::NAN);
        }
        Ok(())
    }

    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        self.set(
            refs,
            values
                .iter()
                .map(|v| Value::Integer(i128::from(*v)))
                .collect(),
        )
    }

    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        for (r, out) in refs.iter().zip(values.iter_mut()) {
            *out = match self.output(*r)? {
                Value::Integer(i) => {
                    i32::try_from(i).unwrap_or(if i < 0 { i32::MIN } else { i32::MAX })
                }
                _ => 0,
            };
        }
        Ok(())
    }

    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        self.set(
            refs,
            values
                .iter()
                .map(|v| Value::Integer(i128::from(*v)))
                .collect(),
        )
    }

    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        for (r, out) in refs.iter().zip(values.iter_mut()) {
            *out = matches!(self.output(*r)?, Value::Integer(i) if i != 0);
        }
        Ok(())
    }

    fn set_string(&mut self, refs: &[u32], values: &[&str]) -> Result<(), ParticipantError> {
        self.set(
            refs,
            values
                .iter()
                .map(|v| Value::Text((*v).to_owned()))
                .collect(),
        )
    }

    fn get_string(&mut self, refs: &[u32], values: &mut [String]) -> Result<(), ParticipantError> {
        for (r, out) in refs.iter().zip(values.iter_mut()) {
            *out = match self.output(*r)? {
                Value::Text(t) => t,
                _ => String::new(),
            };
        }
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        let inputs = self.inputs.clone();
        match self.mode {
            Mode::Nrt => {
                let steps = (step / self.tick).round();
                if steps < 1.0 || ((steps * self.tick - step) / step).abs() > 1e-9 {
                    return Err(self.error(format!(
                        "a step of {step} s is not a whole number of the slave's ticks of {} s",
                        self.tick
                    )));
                }
                let started = Instant::now();
                let result = self.session()?.step(&inputs, steps as u32);
                result.map_err(|e| self.master_error(e))?;
                self.round_trip.record(started.elapsed(), false);
            }
            Mode::Srt => {
                self.fetch()?;
                let result = self.session()?.send_inputs(&inputs);
                result.map_err(|e| self.master_error(e))?;
                self.inputs_sent = Some(Instant::now());
            }
        }
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        self.report();
        let Some(session) = self.session.as_mut() else {
            return Ok(());
        };
        let result = session.finish();
        result.map_err(|e| self.master_error(e))
    }
}
