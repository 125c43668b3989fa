//! The parent's side: a [`Participant`] whose every call is a request to the child process that
//! holds the real participant. The algorithms cannot tell it from the participant itself; when
//! the child dies or stops answering, the call returns [`ParticipantError::Crashed`], an
//! ordinary error, so the run (or the sweep's row) ends with a report instead of with `qcar`.

use std::any::Any;
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use super::channel::{CAPACITY, Channel, Field, Side};
use super::patience::{SPIN_MAX, SPIN_VARIABLE};
use super::protocol::{COMPLETED, DISCARDED, Hello, Op, Status, TERMINATED, WireError};
use crate::participant::{
    EnumerationItem, Participant, ParticipantError, Port, Snapshot, StepOutcome,
};

/// How often a waiting parent looks whether the child is still alive.
const SLICE: Duration = Duration::from_millis(5);
/// How long a child may take to exit when asked before it is killed.
const EXIT_GRACE: Duration = Duration::from_secs(2);

/// How to start the child and how long to wait for it.
#[derive(Debug, Clone)]
pub struct HostCommand {
    /// The program (`qcar` itself) and the arguments that make it host the participant.
    pub program: PathBuf,
    pub args: Vec<OsString>,
    /// The FMU as the user named it, for messages.
    pub fmu: String,
    /// Instance name, for messages until the child says its own.
    pub instance: String,
    /// Longest wait for any one call (instantiation included); None waits forever.
    pub call_timeout: Option<Duration>,
    /// `fmi2` or `fmi3`: how the calls are named in a crash report.
    pub call_prefix: &'static str,
}

/// A participant living in a child process.
pub struct Isolated {
    name: String,
    fmu: String,
    ports: Vec<Port>,
    enumerations: Vec<(usize, Vec<EnumerationItem>)>,
    can_save_state: bool,
    channel: Channel,
    child: Child,
    /// Why the child is gone, once it is.
    gone: Option<String>,
    /// Simulation time of the call being made, for the crash report.
    time: f64,
    /// The communication point to hand on with the next request.
    point: Option<f64>,
    /// Sets made since the last request, handed on with the next one.
    pending: Pending,
    /// The outputs the child read right after the last step, for the reads that follow it.
    ahead: ReadAhead,
    call_timeout: Option<Duration>,
    call_prefix: &'static str,
    /// Whatever must outlive the child (the parent's unpacked FMU folder).
    _keep: Option<Arc<dyn Any + Send + Sync>>,
}

impl std::fmt::Debug for Isolated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Isolated")
            .field("name", &self.name)
            .field("fmu", &self.fmu)
            .field("pid", &self.child.id())
            .finish_non_exhaustive()
    }
}

impl Isolated {
    /// Starts the child, lets it build its participant and describe it. `keep` is held as long
    /// as the child runs.
    pub fn spawn(
        host: HostCommand,
        keep: Option<Arc<dyn Any + Send + Sync>>,
    ) -> Result<Self, String> {
        let file = shared_file().map_err(|e| format!("cannot create the shared file: {e}"))?;
        let channel = Channel::open(file.as_file(), Side::Parent)
            .map_err(|e| format!("cannot map the shared file: {e}"))?;
        // The first request is written before the child exists: it answers it once ready.
        channel.set(Field::Op, Op::Hello as u32);
        channel.set_point(None);
        channel.send();
        let child = spawn_child(&host, file.path())?;
        // Counted until the drop (which reaps it), whatever happens from here.
        CHILDREN.fetch_add(1, Ordering::Relaxed);
        let mut isolated = Self {
            name: host.instance.clone(),
            fmu: host.fmu.clone(),
            ports: Vec::new(),
            enumerations: Vec::new(),
            can_save_state: false,
            channel,
            child,
            gone: None,
            time: 0.0,
            point: None,
            pending: Pending::default(),
            ahead: ReadAhead::default(),
            call_timeout: host.call_timeout,
            call_prefix: host.call_prefix,
            _keep: keep,
        };
        let answered = isolated.wait(Op::Hello);
        // Mapped by both now: the name may go (nothing is left in /dev/shm, whatever happens).
        drop(file);
        answered.map_err(|e| e.to_string())?;
        let hello: Hello = postcard::from_bytes(&isolated.channel.read_bytes())
            .map_err(|e| format!("the child's description of the FMU is unreadable: {e}"))?;
        isolated.name = hello.name;
        isolated.ports = hello.ports;
        isolated.enumerations = hello.enumerations;
        isolated.can_save_state = hello.can_save_state;
        Ok(isolated)
    }

    /// The child's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Sends the request written and waits for its answer.
    fn call(&mut self, op: Op) -> Result<(), ParticipantError> {
        if let Some(cause) = &self.gone {
            return Err(self.crashed(op, cause.clone()));
        }
        self.channel.set(Field::Op, op as u32);
        self.channel.set(Field::Current, op as u32);
        self.channel.set_point(self.point.take());
        self.channel.allow_spin(spin_limit());
        self.pending.hand_over(&self.channel);
        self.channel.send();
        self.wait(op)
    }

    /// Sends the sets waiting, with no request of their own.
    fn flush(&mut self) -> Result<(), ParticipantError> {
        match self.pending.is_empty() {
            true => Ok(()),
            false => self.call(Op::CommunicationPoint),
        }
    }

    fn wait(&mut self, op: Op) -> Result<(), ParticipantError> {
        let deadline = self.call_timeout.map(|t| Instant::now() + t);
        let child = &mut self.child;
        let mut exited = None;
        let answered = self
            .channel
            .receive(deadline, SLICE, || match child.try_wait() {
                Ok(None) => true,
                Ok(Some(status)) => {
                    exited = Some(status);
                    false
                }
                Err(_) => false,
            });
        if answered {
            return self.status();
        }
        let cause = match exited {
            Some(status) => death(status),
            None => self.kill_for_timeout(),
        };
        self.gone = Some(cause.clone());
        // The child says which call it was in (a carried set, the request's own, or the read
        // after a step, which happens at the step's end).
        let current = Op::from_code(self.channel.get(Field::Current)).unwrap_or(op);
        if op == Op::DoStep && current == Op::GetReal {
            let (time, step) = self.channel.time();
            self.time = time + step;
        }
        Err(self.crashed(current, cause))
    }

    /// Kills a child that did not answer in time, and says so.
    fn kill_for_timeout(&mut self) -> String {
        let _ = self.child.kill();
        let _ = self.child.wait();
        match self.call_timeout {
            Some(t) => format!(
                "no answer within {} s (call_timeout): killed",
                t.as_secs_f64()
            ),
            None => "no answer: killed".to_owned(),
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
    fn status(&self) -> Result<(), ParticipantError> {
        match self.channel.get(Field::Status) {
            s if s == Status::Ok as u32 => Ok(()),
            s if s == Status::Failed as u32 => {
                let bytes = self.channel.read_bytes();
                match postcard::from_bytes::<WireError>(&bytes) {
                    Ok(wire) => Err(wire.into_error(&self.name)),
                    Err(e) => Err(self.other(format!("unreadable error from the child: {e}"))),
                }
            }
            _ => {
                let text = String::from_utf8_lossy(&self.channel.read_bytes()).into_owned();
                Err(self.other(format!("the child refused the request: {text}")))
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
        op: Op,
        refs: &[u32],
        values: &[T],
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
                self.flush()?;
            }
            self.pending.push(op, *r, bits(*v));
        }
        Ok(())
    }

    /// Gets values of one type, in batches of [`CAPACITY`].
    fn get_values<T>(
        &mut self,
        op: Op,
        refs: &[u32],
        values: &mut [T],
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
            put_refs(&self.channel, refs);
            self.call(op)?;
            for (slot, v) in self.channel.values().iter().zip(values.iter_mut()) {
                *v = from_bits(slot.load(Ordering::Relaxed));
            }
        }
        Ok(())
    }

    fn put_bytes(&self, bytes: &[u8]) -> Result<(), ParticipantError> {
        self.channel.write_bytes(bytes).map_err(|room| {
            self.other(format!(
                "{} bytes do not fit the {room} bytes of the isolation's shared memory",
                bytes.len()
            ))
        })
    }

    /// Asks the child to exit, kills it if it does not in time, and reaps it.
    fn end_child(&mut self) {
        if self.gone.is_none() {
            let timeout = self.call_timeout;
            self.call_timeout = Some(timeout.map_or(EXIT_GRACE, |t| t.min(EXIT_GRACE)));
            let _ = self.call(Op::Exit);
            self.call_timeout = timeout;
        }
        let deadline = Instant::now() + EXIT_GRACE;
        while Instant::now() < deadline {
            match self.child.try_wait() {
                Ok(None) => std::thread::sleep(Duration::from_millis(1)),
                _ => return,
            }
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Isolated {
    fn drop(&mut self) {
        self.end_child();
        CHILDREN.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Writes `refs` into the reference slots.
fn put_refs(channel: &Channel, refs: &[u32]) {
    for (slot, r) in channel.refs().iter().zip(refs) {
        slot.store(u64::from(*r), Ordering::Relaxed);
    }
    channel.set(Field::Count, refs.len() as u32);
}

/// Isolated children alive in this process (all runs, all threads of a sweep).
static CHILDREN: AtomicUsize = AtomicUsize::new(0);

/// Whether a side may spin, and how long: only when every child and a parent thread could each
/// have a core of their own (more cores than children), since a spin is only answered by a
/// side that is on a CPU (the rule and its measurements: [`super::patience`]).
/// `QCAR_ISOLATE_SPIN_US` overrides it (0: never spin).
fn spin_limit() -> Option<Duration> {
    static SETTING: OnceLock<(usize, Option<u64>)> = OnceLock::new();
    let (cores, forced) = *SETTING.get_or_init(|| {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        (cores, super::patience::setting(SPIN_VARIABLE))
    });
    match forced {
        Some(micros) => (micros > 0).then(|| Duration::from_micros(micros)),
        None => (cores > CHILDREN.load(Ordering::Relaxed)).then_some(SPIN_MAX),
    }
}

/// How a child's end reads in a crash report: `killed by SIGSEGV`, `exited with status 3`.
fn death(status: ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.signal(), status.code()) {
        (Some(signal), _) => {
            let core = if status.core_dumped() {
                " (core dumped)"
            } else {
                ""
            };
            format!("killed by {}{core}", super::os::signal_name(signal))
        }
        (None, Some(code)) => format!("the process exited with status {code}"),
        (None, None) => format!("the process ended ({status})"),
    }
}

/// A file for the channel in shared memory (/dev/shm where there is one).
fn shared_file() -> std::io::Result<tempfile::NamedTempFile> {
    let shm = std::path::Path::new("/dev/shm");
    let dir = if shm.is_dir() {
        shm.to_path_buf()
    } else {
        std::env::temp_dir()
    };
    tempfile::Builder::new()
        .prefix("qcar-isolate-")
        .tempfile_in(dir)
}

/// Starts the host: its standard output goes to our standard error, so an FMU that prints
/// cannot mix into a CSV written to standard output.
fn spawn_child(host: &HostCommand, channel: &std::path::Path) -> Result<Child, String> {
    let stdout = std::io::stderr()
        .as_fd_owned()
        .map_or_else(|_| Stdio::null(), Stdio::from);
    Command::new(&host.program)
        .args(&host.args)
        .arg("--channel")
        .arg(channel)
        .arg("--parent")
        .arg(std::process::id().to_string())
        .stdin(Stdio::null())
        .stdout(stdout)
        .spawn()
        .map_err(|e| {
            format!(
                "cannot start {} to host the FMU: {e}",
                host.program.display()
            )
        })
}

/// Our standard error as an owned descriptor, to give to the child as its standard output.
trait AsFdOwned {
    fn as_fd_owned(&self) -> std::io::Result<std::os::fd::OwnedFd>;
}

impl AsFdOwned for std::io::Stderr {
    fn as_fd_owned(&self) -> std::io::Result<std::os::fd::OwnedFd> {
        use std::os::fd::AsFd;
        self.as_fd().try_clone_to_owned()
    }
}

impl Participant for Isolated {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ParticipantError> {
        self.time = start_time;
        self.ahead.forget();
        self.channel
            .set_time(start_time, stop_time.unwrap_or(f64::NAN));
        self.channel
            .set(Field::Count, u32::from(stop_time.is_some()));
        self.call(Op::Initialize)
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        self.set_values(Op::SetReal, refs, values, f64::to_bits)
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        if self.ahead.serve(refs, values) {
            return Ok(());
        }
        self.get_values(Op::GetReal, refs, values, f64::from_bits)?;
        self.ahead.learn(refs);
        Ok(())
    }

    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        self.set_values(Op::SetInteger, refs, values, |v| u64::from(v as u32))
    }

    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        self.get_values(Op::GetInteger, refs, values, |b| b as u32 as i32)
    }

    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        self.set_values(Op::SetBoolean, refs, values, u64::from)
    }

    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        self.get_values(Op::GetBoolean, refs, values, |b| b != 0)
    }

    fn set_string(&mut self, refs: &[u32], values: &[&str]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        self.ahead.forget();
        self.flush()?;
        let bytes = postcard::to_allocvec(values).map_err(|e| self.other(e.to_string()))?;
        self.put_bytes(&bytes)?;
        if refs.len() > CAPACITY {
            return Err(self.other(format!("more than {CAPACITY} strings in one call")));
        }
        put_refs(&self.channel, refs);
        self.call(Op::SetString)
    }

    fn get_string(&mut self, refs: &[u32], values: &mut [String]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        self.flush()?;
        if refs.len() > CAPACITY || refs.len() != values.len() {
            return Err(self.other(format!(
                "{} string references for {} values (at most {CAPACITY})",
                refs.len(),
                values.len()
            )));
        }
        put_refs(&self.channel, refs);
        self.call(Op::GetString)?;
        let got: Vec<String> = postcard::from_bytes(&self.channel.read_bytes())
            .map_err(|e| self.other(format!("unreadable strings from the child: {e}")))?;
        for (value, text) in values.iter_mut().zip(got) {
            *value = text;
        }
        Ok(())
    }

    fn enumeration(&self, port: usize) -> Option<&[EnumerationItem]> {
        self.enumerations
            .iter()
            .find(|(p, _)| *p == port)
            .map(|(_, items)| items.as_slice())
    }

    fn communication_point(&mut self, time: f64) {
        // Sets waiting belong before the point: hand them over first (rarely: sets follow it).
        if !self.pending.is_empty() && self.flush().is_err() {
            // The error comes back with the next call, which finds the child gone or answers.
        }
        self.time = time;
        self.point = Some(time);
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.time = time;
        self.channel.set_time(time, step);
        let follow = self.ahead.next_step();
        put_refs(&self.channel, follow);
        self.channel
            .set(Field::Follow, u32::from(!follow.is_empty()));
        self.call(Op::DoStep)?;
        let outcome = match self.channel.get(Field::Count) {
            COMPLETED => StepOutcome::Completed,
            DISCARDED => StepOutcome::Discarded,
            TERMINATED => StepOutcome::Terminated {
                at: self.channel.result(),
            },
            other => return Err(self.other(format!("unknown step outcome {other}"))),
        };
        if outcome == StepOutcome::Completed {
            self.time = time + step;
            let read = self.channel.get(Field::Follow) == 1;
            self.ahead.stepped(read.then(|| self.channel.values()));
        }
        Ok(outcome)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        // A child that died has reported so already; there is nothing left to terminate.
        if self.gone.is_some() {
            return Ok(());
        }
        self.ahead.forget();
        self.call(Op::Terminate)
    }

    fn can_save_state(&self) -> bool {
        self.can_save_state
    }

    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        self.call(Op::SaveState)?;
        Ok(Snapshot(self.channel.read_bytes()))
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        self.ahead.forget();
        self.flush()?;
        self.put_bytes(&snapshot.0)?;
        self.call(Op::RestoreState)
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

/// The outputs the parent reads right after a step, read by the child with the step itself:
/// a coupled step reads a participant's outputs just after its step (to hand them on), and
/// without this each read is one more exchange between the processes. What to read is learned:
/// the references read after one step, before any set, are asked for with the next. A value
/// is served only while nothing could have changed it since the step: any set, restore,
/// initialization or termination forgets them. A communication point does not: the child
/// hosts an FMU, whose outputs only sets and steps change (it keeps its own clock).
#[derive(Debug, Default)]
struct ReadAhead {
    /// The references asked for with the last step, in the order of `values`.
    follow: Vec<u32>,
    /// Their values (bits) as the child read them after the step, while `fresh`.
    values: Vec<u64>,
    fresh: bool,
    /// References read since the last step and before any set: what to ask for next time.
    read: Vec<u32>,
    /// Whether reads now are still "right after the step".
    after_step: bool,
}

/// The most references searched one by one for a read that is not the whole set asked for.
const SEARCH_MAX: usize = 64;

impl ReadAhead {
    /// What to ask for with the step about to be made (what was read after the last one); the
    /// values held so far are forgotten.
    fn next_step(&mut self) -> &[u32] {
        self.forget();
        self.follow = std::mem::take(&mut self.read);
        &self.follow
    }

    /// The step completed; `values` holds what the child read with it (None: it read nothing).
    fn stepped(&mut self, values: Option<&[std::sync::atomic::AtomicU64]>) {
        self.after_step = true;
        self.read.clear();
        if let Some(slots) = values {
            self.values.clear();
            self.values.extend(
                slots[..self.follow.len()]
                    .iter()
                    .map(|s| s.load(Ordering::Relaxed)),
            );
            self.fresh = true;
        }
    }

    /// Something may have changed the outputs: nothing held is served any more.
    fn forget(&mut self) {
        self.fresh = false;
        self.after_step = false;
    }

    /// Serves a read from the values held, if they are fresh and hold every reference.
    fn serve(&mut self, refs: &[u32], values: &mut [f64]) -> bool {
        if !self.fresh || refs.len() != values.len() {
            return false;
        }
        if refs == self.follow.as_slice() {
            for (value, bits) in values.iter_mut().zip(&self.values) {
                *value = f64::from_bits(*bits);
            }
        } else {
            if self.follow.len() > SEARCH_MAX {
                return false;
            }
            let find = |r: &u32| self.follow.iter().position(|f| f == r);
            if refs.iter().any(|r| find(r).is_none()) {
                return false;
            }
            for (value, r) in values.iter_mut().zip(refs) {
                if let Some(i) = find(r) {
                    *value = f64::from_bits(self.values[i]);
                }
            }
        }
        self.learn(refs);
        true
    }

    /// Remembers the references of a read made right after the step, to ask for next time.
    fn learn(&mut self, refs: &[u32]) {
        if !self.after_step {
            return;
        }
        if self.read.is_empty() {
            self.read.extend(refs.iter().take(CAPACITY));
        } else if self.read.len() + refs.len() <= SEARCH_MAX {
            for r in refs {
                if !self.read.contains(r) {
                    self.read.push(*r);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    /// The value slots of a child that read `values` after the step.
    fn slots(values: &[f64]) -> Vec<AtomicU64> {
        values.iter().map(|v| AtomicU64::new(v.to_bits())).collect()
    }

    /// A read-ahead that has learned to follow `refs` and holds `values` read with the step.
    fn after_a_step(refs: &[u32], values: &[f64]) -> ReadAhead {
        let mut ahead = ReadAhead::default();
        assert!(
            ahead.next_step().is_empty(),
            "nothing is asked before a read"
        );
        ahead.stepped(None);
        ahead.learn(refs);
        assert_eq!(ahead.next_step(), refs);
        ahead.stepped(Some(&slots(values)));
        ahead
    }

    #[test]
    fn the_reads_after_one_step_are_asked_for_with_the_next_and_served() {
        let mut ahead = after_a_step(&[4, 0, 7], &[1.5, -2.0, 3.25]);
        let mut got = [0.0; 3];
        assert!(ahead.serve(&[4, 0, 7], &mut got));
        assert_eq!(got, [1.5, -2.0, 3.25]);
        // A part of them, in any order, as well; and they are asked for again.
        let mut part = [0.0; 2];
        assert!(ahead.serve(&[7, 4], &mut part));
        assert_eq!(part, [3.25, 1.5]);
        assert_eq!(ahead.next_step(), [4, 0, 7]);
    }

    #[test]
    fn a_reference_not_read_with_the_step_is_not_served() {
        let mut ahead = after_a_step(&[4, 0], &[1.0, 2.0]);
        let mut got = [0.0; 2];
        assert!(!ahead.serve(&[4, 9], &mut got));
    }

    #[test]
    fn a_set_or_the_next_step_forgets_the_values() {
        let mut ahead = after_a_step(&[1, 2], &[1.0, 2.0]);
        ahead.forget();
        let mut got = [0.0; 2];
        assert!(!ahead.serve(&[1, 2], &mut got), "after a set");
        // A read after the set is not one to follow: the next step asks for nothing.
        ahead.learn(&[1, 2]);
        assert!(ahead.next_step().is_empty());

        let mut ahead = after_a_step(&[1, 2], &[1.0, 2.0]);
        ahead.next_step();
        assert!(!ahead.serve(&[1, 2], &mut got), "during the next step");
    }

    #[test]
    fn a_step_whose_read_failed_serves_nothing_but_keeps_learning() {
        let mut ahead = after_a_step(&[1], &[1.0]);
        ahead.next_step();
        ahead.stepped(None);
        let mut got = [0.0];
        assert!(!ahead.serve(&[1], &mut got));
        ahead.learn(&[1]);
        assert_eq!(ahead.next_step(), [1]);
    }

    #[test]
    fn reads_after_a_step_are_followed_together_once_each() {
        let mut ahead = ReadAhead::default();
        ahead.next_step();
        ahead.stepped(None);
        ahead.learn(&[3, 1]);
        ahead.learn(&[1, 5]);
        assert_eq!(ahead.next_step(), [3, 1, 5]);
    }
}
