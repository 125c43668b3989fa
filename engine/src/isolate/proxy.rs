//! The parent's side: a [`Participant`] whose every call is a request to the host process that
//! holds the real participant. The algorithms cannot tell it from the participant itself; when
//! the host dies or stops answering, the call returns [`ParticipantError::Crashed`], an
//! ordinary error, so the run (or the sweep's row) ends with a report instead of with `qcar`.

use std::any::Any;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use super::channel::{CAPACITY, Channel, Field};
use super::process::{EXIT_GRACE, Failure, Gone, HostProcess, Shared};
use super::protocol::{Build, COMPLETED, DISCARDED, Hello, Op, Status, TERMINATED, WireError};
use super::read_ahead::ReadAhead;
use crate::participant::{
    EnumerationItem, Participant, ParticipantError, Port, Snapshot, StepOutcome,
};

/// What to build in a host and how long to wait for it.
#[derive(Debug, Clone)]
pub struct HostCommand {
    /// The program that hosts (`qcar` itself).
    pub program: PathBuf,
    /// What the host builds.
    pub build: Build,
    /// The FMU as the user named it, for messages.
    pub fmu: String,
    /// Instance name, for messages until the host says its own.
    pub instance: String,
    /// Longest wait for any one call (instantiation included); None waits forever.
    pub call_timeout: Option<Duration>,
    /// `fmi2` or `fmi3`: how the calls are named in a crash report.
    pub call_prefix: &'static str,
}

/// A participant living in a host process (shared with the run's other isolated participants).
pub struct Isolated {
    host: Shared,
    /// Everything but the host, so a call can borrow both at once.
    me: Member,
    /// Whatever must outlive the instance in the host (the parent's unpacked FMU folder).
    _keep: Option<Arc<dyn Any + Send + Sync>>,
}

/// One participant's side of the conversation with its host.
#[derive(Debug)]
struct Member {
    /// Its index in the host ([`Field::Target`]).
    index: u32,
    name: String,
    fmu: String,
    ports: Vec<Port>,
    enumerations: Vec<(usize, Vec<EnumerationItem>)>,
    can_save_state: bool,
    /// Simulation time of the call being made, for the crash report.
    time: f64,
    /// The communication point to hand on with the next request.
    point: Option<f64>,
    /// Sets made since the last request, handed on with the next one.
    pending: Pending,
    /// The outputs the host read right after the last step, for the reads that follow it.
    ahead: ReadAhead,
    call_timeout: Option<Duration>,
    call_prefix: &'static str,
}

impl std::fmt::Debug for Isolated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Isolated")
            .field("name", &self.me.name)
            .field("fmu", &self.me.fmu)
            .field("pid", &self.host.try_borrow().map(|h| h.pid()).ok())
            .finish_non_exhaustive()
    }
}

impl Isolated {
    /// Builds the participant in the host of the run this thread is building (starting one
    /// if there is none) and asks it for its description. `keep` is held as long as the
    /// participant lives.
    pub fn spawn(
        command: HostCommand,
        keep: Option<Arc<dyn Any + Send + Sync>>,
    ) -> Result<Self, String> {
        use std::os::unix::ffi::OsStrExt;
        let root = std::ffi::OsStr::from_bytes(&command.build.root);
        let host = HostProcess::for_this_run(&command.program, root.as_ref())?;
        let bytes = postcard::to_allocvec(&command.build)
            .map_err(|e| format!("cannot encode the FMU to build: {e}"))?;
        let mut me = Member {
            index: 0,
            name: command.instance.clone(),
            fmu: command.fmu.clone(),
            ports: Vec::new(),
            enumerations: Vec::new(),
            can_save_state: false,
            time: 0.0,
            point: None,
            pending: Pending::default(),
            ahead: ReadAhead::default(),
            call_timeout: command.call_timeout,
            call_prefix: command.call_prefix,
        };
        let hello = {
            let mut process = host.borrow_mut();
            me.index = process.members();
            me.put_bytes(process.channel(), &bytes)
                .map_err(|e| e.to_string())?;
            me.call(&mut process, Op::Hello)
                .map_err(|e| e.to_string())?;
            process.enrol();
            postcard::from_bytes::<Hello>(&process.channel().read_bytes())
                .map_err(|e| format!("the host's description of the FMU is unreadable: {e}"))?
        };
        me.name = hello.name;
        me.ports = hello.ports;
        me.enumerations = hello.enumerations;
        me.can_save_state = hello.can_save_state;
        Ok(Self {
            host,
            me,
            _keep: keep,
        })
    }

    /// The host's process id.
    pub fn pid(&self) -> u32 {
        self.host.borrow().pid()
    }

    /// Runs `f` with this participant's state and its host.
    fn with_host<R>(&mut self, f: impl FnOnce(&mut Member, &mut HostProcess) -> R) -> R {
        let mut host = self.host.borrow_mut();
        f(&mut self.me, &mut host)
    }
}

impl Member {
    /// Sends the request written (with the sets waiting) and waits for its answer.
    fn call(&mut self, host: &mut HostProcess, op: Op) -> Result<(), ParticipantError> {
        let channel = host.channel();
        channel.set(Field::Target, self.index);
        channel.set(Field::Op, op as u32);
        channel.set(Field::Current, op as u32);
        channel.set_point(self.point.take());
        self.pending.hand_over(channel);
        match host.exchange(&self.name, self.call_timeout) {
            Ok(()) => self.status(host.channel()),
            Err(Failure::Gone(gone)) => Err(self.crashed(op, self.cause(&gone))),
            Err(Failure::Died(cause)) => {
                // The host says which call it was in (a carried set, the request's own, or the
                // read after a step, which happens at the step's end).
                let channel = host.channel();
                let current = Op::from_code(channel.get(Field::Current)).unwrap_or(op);
                if op == Op::DoStep && current == Op::GetReal {
                    let (time, step) = channel.time();
                    self.time = time + step;
                }
                Err(self.crashed(current, cause))
            }
        }
    }

    /// Sends the sets waiting, with no request of their own.
    fn flush(&mut self, host: &mut HostProcess) -> Result<(), ParticipantError> {
        match self.pending.is_empty() {
            true => Ok(()),
            false => self.call(host, Op::CommunicationPoint),
        }
    }

    /// Why a host that died in another participant's call is gone, as this one reports it.
    fn cause(&self, gone: &Gone) -> String {
        match gone.participant == self.name || gone.participant.is_empty() {
            true => gone.cause.clone(),
            false => format!(
                "{} during a call of `{}`, which shares its process",
                gone.cause, gone.participant
            ),
        }
    }

    fn crashed(&self, op: Op, cause: String) -> ParticipantError {
        ParticipantError::Crashed {
            participant: self.name.clone(),
            fmu: self.fmu.clone(),
            call: op.call(self.call_prefix),
            time: self.time,
            cause,
        }
    }

    /// The answer's status, as the participant's result.
    fn status(&self, channel: &Channel) -> Result<(), ParticipantError> {
        match channel.get(Field::Status) {
            s if s == Status::Ok as u32 => Ok(()),
            s if s == Status::Failed as u32 => {
                let bytes = channel.read_bytes();
                match postcard::from_bytes::<WireError>(&bytes) {
                    Ok(wire) => Err(wire.into_error(&self.name)),
                    Err(e) => Err(self.other(format!("unreadable error from the host: {e}"))),
                }
            }
            _ => {
                let text = String::from_utf8_lossy(&channel.read_bytes()).into_owned();
                Err(self.other(format!("the host refused the request: {text}")))
            }
        }
    }

    fn other(&self, message: String) -> ParticipantError {
        ParticipantError::Other {
            participant: self.name.clone(),
            message,
        }
    }

    /// Sets values of one type, in batches of [`CAPACITY`], each value as 64 bits.
    /// Sets are carried with the next request that needs an answer (their errors come back
    /// with it, still naming the set call), so they cost no exchange of their own.
    fn set_values<T: Copy>(
        &mut self,
        host: &mut HostProcess,
        op: Op,
        (refs, values): (&[u32], &[T]),
        bits: impl Fn(T) -> u64,
    ) -> Result<(), ParticipantError> {
        if refs.len() != values.len() {
            return Err(self.other(format!(
                "{} references but {} values",
                refs.len(),
                values.len()
            )));
        }
        self.ahead.forget();
        for (r, v) in refs.iter().zip(values) {
            if self.pending.len() == CAPACITY {
                self.flush(host)?;
            }
            self.pending.push(op, *r, bits(*v));
        }
        Ok(())
    }

    /// Gets values of one type, in batches of [`CAPACITY`].
    fn get_values<T>(
        &mut self,
        host: &mut HostProcess,
        op: Op,
        (refs, values): (&[u32], &mut [T]),
        from_bits: impl Fn(u64) -> T,
    ) -> Result<(), ParticipantError> {
        if refs.len() != values.len() {
            return Err(self.other(format!(
                "{} references but {} values",
                refs.len(),
                values.len()
            )));
        }
        for (refs, values) in refs.chunks(CAPACITY).zip(values.chunks_mut(CAPACITY)) {
            put_refs(host.channel(), refs);
            self.call(host, op)?;
            for (slot, v) in host.channel().values().iter().zip(values.iter_mut()) {
                *v = from_bits(slot.load(Ordering::Relaxed));
            }
        }
        Ok(())
    }

    fn put_bytes(&self, channel: &Channel, bytes: &[u8]) -> Result<(), ParticipantError> {
        channel.write_bytes(bytes).map_err(|room| {
            self.other(format!(
                "{} bytes do not fit the {room} bytes of the isolation's shared memory",
                bytes.len()
            ))
        })
    }

    fn set_string(
        &mut self,
        host: &mut HostProcess,
        refs: &[u32],
        values: &[&str],
    ) -> Result<(), ParticipantError> {
        self.ahead.forget();
        self.flush(host)?;
        let bytes = postcard::to_allocvec(values).map_err(|e| self.other(e.to_string()))?;
        self.put_bytes(host.channel(), &bytes)?;
        if refs.len() > CAPACITY {
            return Err(self.other(format!("more than {CAPACITY} strings in one call")));
        }
        put_refs(host.channel(), refs);
        self.call(host, Op::SetString)
    }

    fn get_string(
        &mut self,
        host: &mut HostProcess,
        refs: &[u32],
        values: &mut [String],
    ) -> Result<(), ParticipantError> {
        self.flush(host)?;
        if refs.len() > CAPACITY || refs.len() != values.len() {
            return Err(self.other(format!(
                "{} string references for {} values (at most {CAPACITY})",
                refs.len(),
                values.len()
            )));
        }
        put_refs(host.channel(), refs);
        self.call(host, Op::GetString)?;
        let got: Vec<String> = postcard::from_bytes(&host.channel().read_bytes())
            .map_err(|e| self.other(format!("unreadable strings from the host: {e}")))?;
        for (value, text) in values.iter_mut().zip(got) {
            *value = text;
        }
        Ok(())
    }

    fn do_step(
        &mut self,
        host: &mut HostProcess,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, ParticipantError> {
        self.time = time;
        let channel = host.channel();
        channel.set_time(time, step);
        let follow = self.ahead.next_step();
        put_refs(channel, follow);
        channel.set(Field::Follow, u32::from(!follow.is_empty()));
        self.call(host, Op::DoStep)?;
        let channel = host.channel();
        let outcome = match channel.get(Field::Count) {
            COMPLETED => StepOutcome::Completed,
            DISCARDED => StepOutcome::Discarded,
            TERMINATED => StepOutcome::Terminated {
                at: channel.result(),
            },
            other => return Err(self.other(format!("unknown step outcome {other}"))),
        };
        if outcome == StepOutcome::Completed {
            self.time = time + step;
            let read = channel.get(Field::Follow) == 1;
            self.ahead.stepped(read.then(|| channel.values()));
        }
        Ok(outcome)
    }

    /// Frees the instance in the host (the host goes on for the run's others), unless the
    /// host is gone.
    fn free(&mut self, host: &mut HostProcess) {
        if host.gone().is_some() {
            return;
        }
        self.call_timeout = Some(self.call_timeout.map_or(EXIT_GRACE, |t| t.min(EXIT_GRACE)));
        let _ = self.call(host, Op::Free);
    }
}

impl Drop for Isolated {
    fn drop(&mut self) {
        self.with_host(Member::free);
    }
}

/// Writes `refs` into the reference slots.
fn put_refs(channel: &Channel, refs: &[u32]) {
    for (slot, r) in channel.refs().iter().zip(refs) {
        slot.store(u64::from(*r), Ordering::Relaxed);
    }
    channel.set(Field::Count, refs.len() as u32);
}

impl Participant for Isolated {
    fn name(&self) -> &str {
        &self.me.name
    }

    fn ports(&self) -> &[Port] {
        &self.me.ports
    }

    fn initialize(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ParticipantError> {
        self.with_host(|me, host| {
            me.time = start_time;
            me.ahead.forget();
            let channel = host.channel();
            channel.set_time(start_time, stop_time.unwrap_or(f64::NAN));
            channel.set(Field::Count, u32::from(stop_time.is_some()));
            me.call(host, Op::Initialize)
        })
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        self.with_host(|me, host| me.set_values(host, Op::SetReal, (refs, values), f64::to_bits))
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        self.with_host(|me, host| {
            if me.ahead.serve(refs, values) {
                return Ok(());
            }
            me.get_values(host, Op::GetReal, (refs, values), f64::from_bits)?;
            me.ahead.learn(refs);
            Ok(())
        })
    }

    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        self.with_host(|me, host| {
            me.set_values(host, Op::SetInteger, (refs, values), |v| {
                u64::from(v as u32)
            })
        })
    }

    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        self.with_host(|me, host| {
            me.get_values(host, Op::GetInteger, (refs, values), |b| b as u32 as i32)
        })
    }

    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        self.with_host(|me, host| me.set_values(host, Op::SetBoolean, (refs, values), u64::from))
    }

    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        self.with_host(|me, host| me.get_values(host, Op::GetBoolean, (refs, values), |b| b != 0))
    }

    fn set_string(&mut self, refs: &[u32], values: &[&str]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        self.with_host(|me, host| me.set_string(host, refs, values))
    }

    fn get_string(&mut self, refs: &[u32], values: &mut [String]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        self.with_host(|me, host| me.get_string(host, refs, values))
    }

    fn enumeration(&self, port: usize) -> Option<&[EnumerationItem]> {
        self.me
            .enumerations
            .iter()
            .find(|(p, _)| *p == port)
            .map(|(_, items)| items.as_slice())
    }

    fn communication_point(&mut self, time: f64) {
        self.with_host(|me, host| {
            // Sets waiting belong before the point: hand them over first (rarely: sets follow
            // it). An error comes back with the next call, which finds the host gone or answers.
            if !me.pending.is_empty() {
                let _ = me.flush(host);
            }
            me.time = time;
            me.point = Some(time);
        });
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.with_host(|me, host| me.do_step(host, time, step))
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        self.with_host(|me, host| {
            // A host that died has reported so already; there is nothing left to terminate.
            if host.gone().is_some() {
                return Ok(());
            }
            me.ahead.forget();
            me.call(host, Op::Terminate)
        })
    }

    fn can_save_state(&self) -> bool {
        self.me.can_save_state
    }

    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        self.with_host(|me, host| {
            me.call(host, Op::SaveState)?;
            Ok(Snapshot(host.channel().read_bytes()))
        })
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        self.with_host(|me, host| {
            me.ahead.forget();
            me.flush(host)?;
            me.put_bytes(host.channel(), &snapshot.0)?;
            me.call(host, Op::RestoreState)
        })
    }
}

/// Sets not sent yet, by type, in the order made.
#[derive(Debug, Default)]
struct Pending {
    reals: Vec<(u32, u64)>,
    integers: Vec<(u32, u64)>,
    booleans: Vec<(u32, u64)>,
}

impl Pending {
    fn len(&self) -> usize {
        self.reals.len() + self.integers.len() + self.booleans.len()
    }

    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn push(&mut self, op: Op, reference: u32, bits: u64) {
        let list = match op {
            Op::SetInteger => &mut self.integers,
            Op::SetBoolean => &mut self.booleans,
            _ => &mut self.reals,
        };
        list.push((reference, bits));
    }

    /// Writes the sets into the request's carried-sets area and forgets them. The order within
    /// a type is kept; across types it does not matter (FMI sets of different types commute).
    fn hand_over(&mut self, channel: &Channel) {
        let all = self
            .reals
            .iter()
            .chain(&self.integers)
            .chain(&self.booleans);
        let slots = channel.preset_refs().iter().zip(channel.preset_values());
        for ((r, v), (reference, bits)) in slots.zip(all) {
            r.store(u64::from(*reference), Ordering::Relaxed);
            v.store(*bits, Ordering::Relaxed);
        }
        channel.set(Field::PresetReals, self.reals.len() as u32);
        channel.set(Field::PresetIntegers, self.integers.len() as u32);
        channel.set(Field::PresetBooleans, self.booleans.len() as u32);
        self.reals.clear();
        self.integers.clear();
        self.booleans.clear();
    }
}
