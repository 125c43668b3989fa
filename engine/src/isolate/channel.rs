//! The fixed layout of the shared file and the handshake on it: one request, then one response,
//! never both at once. No serialization on the way: a request is an op code, a count, the time
//! and step, value references and values, each in its fixed place.
//!
//! Layout: 16 32-bit words of header (the state the futex waits on, who sleeps, op, count,
//! status, byte length, the counts of the carried sets, the call in progress, the spin
//! allowed, the outputs read after a step, the participant addressed), then 64-bit words: time, step, a result, a communication point, then [`CAPACITY`] references and [`CAPACITY`] values of the
//! request, [`CAPACITY`] references and values of the sets carried along (set calls need no
//! answer, so they wait for the next call that does and travel with it), and [`BYTE_WORDS`]
//! words of bytes (strings, messages, snapshots).
//!
//! Handshake: the parent writes a request and sets the state to REQUEST; the child answers and
//! sets it to RESPONSE. Each side waits with [`Patience`]: a short spin where cores allow, a few
//! `sched_yield`s (an answer of a small FMU comes back in microseconds, sooner than a futex sleep
//! and wake-up), then a sleep on the futex; the writer wakes it only if it says it sleeps, so a
//! busy exchange makes no futex call. The parent decides whether both sides may spin (a header
//! word, [`Channel::allow_spin`]).

use std::fs::File;
use std::io;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use super::os::{self, Mapping};
use super::patience::{Patience, Waited};

/// References (and values) one request carries at most; longer batches are split.
pub const CAPACITY: usize = 16 * 1024;
/// Words of the byte area (1 MiB): strings, error messages, the ports, saved states.
pub const BYTE_WORDS: usize = 128 * 1024;

const HEADER_WORDS: usize = 16;
const STATE: usize = 0;
const PARENT_SLEEPS: usize = 1;
const CHILD_SLEEPS: usize = 2;
const OP: usize = 3;
const COUNT: usize = 4;
const STATUS: usize = 5;
const BYTES: usize = 6;
const HAS_POINT: usize = 7;
const PRESET_REALS: usize = 8;
const PRESET_INTEGERS: usize = 9;
const PRESET_BOOLEANS: usize = 10;
const CURRENT: usize = 11;
const MAY_SPIN: usize = 12;
const FOLLOW: usize = 13;
const TARGET: usize = 14;

const TIME: usize = 0;
const STEP: usize = 1;
const RESULT: usize = 2;
const POINT: usize = 3;
const REFS: usize = 8;
const VALUES: usize = REFS + CAPACITY;
const PRESET_REFS: usize = VALUES + CAPACITY;
const PRESET_VALUES: usize = PRESET_REFS + CAPACITY;
const BYTE_AREA: usize = PRESET_VALUES + CAPACITY;
const WORDS: usize = BYTE_AREA + BYTE_WORDS;

/// The size of the shared file in bytes.
pub const SIZE: usize = HEADER_WORDS * 4 + WORDS * 8;

const REQUEST: u32 = 1;
const RESPONSE: u32 = 2;

/// Which end of the channel this process holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Parent,
    Child,
}

/// One end of the channel over a mapped file.
#[derive(Debug)]
pub struct Channel {
    map: Mapping,
    side: Side,
    /// How this side waits: spin, yield, sleep ([`Patience`]).
    patience: Patience,
}

impl Channel {
    /// Maps `file` (resized to [`SIZE`] by the parent).
    pub fn open(file: &File, side: Side) -> io::Result<Self> {
        if side == Side::Parent {
            file.set_len(SIZE as u64)?;
        }
        let len = file.metadata()?.len();
        if len != SIZE as u64 {
            return Err(io::Error::other(format!(
                "the shared file is {len} bytes, not {SIZE}"
            )));
        }
        Ok(Self {
            map: Mapping::new(file, SIZE)?,
            side,
            patience: Patience::default(),
        })
    }

    fn header(&self, index: usize) -> &AtomicU32 {
        &self.map.u32_words(HEADER_WORDS)[index]
    }

    fn word(&self, index: usize) -> &AtomicU64 {
        &self.map.u64_words(HEADER_WORDS * 4)[index]
    }

    /// Sets a header field (op, count, status, byte length) of the message being written.
    pub fn set(&self, field: Field, value: u32) {
        self.header(field.index()).store(value, Ordering::Relaxed);
    }

    /// A header field of the message received.
    pub fn get(&self, field: Field) -> u32 {
        self.header(field.index()).load(Ordering::Relaxed)
    }

    pub fn set_time(&self, time: f64, step: f64) {
        self.word(TIME).store(time.to_bits(), Ordering::Relaxed);
        self.word(STEP).store(step.to_bits(), Ordering::Relaxed);
    }

    pub fn time(&self) -> (f64, f64) {
        let time = f64::from_bits(self.word(TIME).load(Ordering::Relaxed));
        let step = f64::from_bits(self.word(STEP).load(Ordering::Relaxed));
        (time, step)
    }

    /// Tells the child to pass `time` to `communication_point` before it serves the request
    /// (carried along, so the call that has no answer costs no exchange of its own).
    pub fn set_point(&self, time: Option<f64>) {
        if let Some(time) = time {
            self.word(POINT).store(time.to_bits(), Ordering::Relaxed);
        }
        self.header(HAS_POINT)
            .store(u32::from(time.is_some()), Ordering::Relaxed);
    }

    /// The communication point carried by the request, if any.
    pub fn point(&self) -> Option<f64> {
        match self.header(HAS_POINT).load(Ordering::Relaxed) {
            0 => None,
            _ => Some(f64::from_bits(self.word(POINT).load(Ordering::Relaxed))),
        }
    }

    pub fn set_result(&self, value: f64) {
        self.word(RESULT).store(value.to_bits(), Ordering::Relaxed);
    }

    pub fn result(&self) -> f64 {
        f64::from_bits(self.word(RESULT).load(Ordering::Relaxed))
    }

    /// The reference slots, [`CAPACITY`] of them.
    pub fn refs(&self) -> &[AtomicU64] {
        &self.map.u64_words(HEADER_WORDS * 4)[REFS..VALUES]
    }

    /// The value slots, [`CAPACITY`] of them, each one value's bits.
    pub fn values(&self) -> &[AtomicU64] {
        &self.map.u64_words(HEADER_WORDS * 4)[VALUES..BYTE_AREA]
    }

    /// The carried sets' reference slots, [`CAPACITY`] of them: reals, then integers, then
    /// booleans, as many as [`Field::PresetReals`] and the others say.
    pub fn preset_refs(&self) -> &[AtomicU64] {
        &self.map.u64_words(HEADER_WORDS * 4)[PRESET_REFS..PRESET_VALUES]
    }

    /// The carried sets' value slots, in the order of [`Channel::preset_refs`].
    pub fn preset_values(&self) -> &[AtomicU64] {
        &self.map.u64_words(HEADER_WORDS * 4)[PRESET_VALUES..BYTE_AREA]
    }

    /// Writes `bytes` into the byte area (their length into [`Field::Bytes`]); fails if they do
    /// not fit.
    pub fn write_bytes(&self, bytes: &[u8]) -> Result<(), usize> {
        let area = &self.map.u64_words(HEADER_WORDS * 4)[BYTE_AREA..WORDS];
        if bytes.len() > area.len() * 8 || u32::try_from(bytes.len()).is_err() {
            return Err(area.len() * 8);
        }
        for (slot, chunk) in area.iter().zip(bytes.chunks(8)) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            slot.store(u64::from_le_bytes(word), Ordering::Relaxed);
        }
        self.set(Field::Bytes, bytes.len() as u32);
        Ok(())
    }

    /// The bytes of the byte area, as long as [`Field::Bytes`] says (at most the area).
    pub fn read_bytes(&self) -> Vec<u8> {
        let area = &self.map.u64_words(HEADER_WORDS * 4)[BYTE_AREA..WORDS];
        let len = (self.get(Field::Bytes) as usize).min(area.len() * 8);
        let mut bytes = Vec::with_capacity(len);
        for slot in area.iter().take(len.div_ceil(8)) {
            bytes.extend_from_slice(&slot.load(Ordering::Relaxed).to_le_bytes());
        }
        bytes.truncate(len);
        bytes
    }

    /// Hands the message written over to the other side (request or response by our side).
    pub fn send(&self) {
        let (state, sleeper) = match self.side {
            Side::Parent => (REQUEST, CHILD_SLEEPS),
            Side::Child => (RESPONSE, PARENT_SLEEPS),
        };
        // SeqCst with the sleeper's flag: either we see it sleep, or it sees the new state.
        self.header(STATE).store(state, Ordering::SeqCst);
        if self.header(sleeper).load(Ordering::SeqCst) != 0 {
            os::futex_wake(self.header(STATE));
        }
    }

    /// Waits for the other side's message, at most until `deadline`, looking up every `slice`
    /// (`alive` says whether to keep waiting: the child's liveness, or the parent's). Returns
    /// whether the message came.
    pub fn receive(
        &self,
        deadline: Option<Instant>,
        slice: Duration,
        mut alive: impl FnMut() -> bool,
    ) -> bool {
        let (awaited, mine) = match self.side {
            Side::Parent => (RESPONSE, PARENT_SLEEPS),
            Side::Child => (REQUEST, CHILD_SLEEPS),
        };
        let state = self.header(STATE);
        let arrived = || state.load(Ordering::Acquire) == awaited;
        let may_spin = match self.header(MAY_SPIN).load(Ordering::Relaxed) {
            0 => None,
            micros => Some(Duration::from_micros(u64::from(micros))),
        };
        match self.patience.wait(may_spin, arrived) {
            Waited::Arrived => true,
            Waited::Sleep => self.sleep_until(awaited, mine, deadline, slice, &mut alive),
        }
    }

    /// Lets both sides spin at most `limit` before they yield (None: no spin), from the next
    /// exchange on; the parent decides ([`super::proxy`]), the child follows.
    pub fn allow_spin(&self, limit: Option<Duration>) {
        let micros = limit.map_or(0, |l| u32::try_from(l.as_micros()).unwrap_or(u32::MAX));
        self.header(MAY_SPIN).store(micros, Ordering::Relaxed);
    }

    fn sleep_until(
        &self,
        awaited: u32,
        mine: usize,
        deadline: Option<Instant>,
        slice: Duration,
        alive: &mut impl FnMut() -> bool,
    ) -> bool {
        let state = self.header(STATE);
        let flag = self.header(mine);
        loop {
            flag.store(1, Ordering::SeqCst);
            let seen = state.load(Ordering::SeqCst);
            if seen == awaited {
                flag.store(0, Ordering::Relaxed);
                return true;
            }
            let wait = match deadline {
                Some(deadline) => match deadline.checked_duration_since(Instant::now()) {
                    Some(left) => left.min(slice),
                    None => {
                        flag.store(0, Ordering::Relaxed);
                        return state.load(Ordering::Acquire) == awaited;
                    }
                },
                None => slice,
            };
            os::futex_wait(state, seen, Some(wait));
            flag.store(0, Ordering::Relaxed);
            if state.load(Ordering::Acquire) == awaited {
                return true;
            }
            if !alive() {
                return state.load(Ordering::Acquire) == awaited;
            }
        }
    }
}

/// The header fields a message sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The request's operation ([`super::protocol::Op`]).
    Op,
    /// References in the request; in a response, the step outcome.
    Count,
    /// The response's status ([`super::protocol::Status`]).
    Status,
    /// Bytes in the byte area.
    Bytes,
    /// Real values set before the request is served (carried sets).
    PresetReals,
    /// Integer values set before the request is served, after the reals.
    PresetIntegers,
    /// Boolean values set before the request is served, after the integers.
    PresetBooleans,
    /// The operation the child is in (a carried set, or the request's own), written by the
    /// child before each call of its participant, so a crash report names the right call.
    Current,
    /// In a step request, how many real references of the reference slots the child reads
    /// right after a completed step; in the answer, 1 when the value slots hold them (the
    /// read-ahead of [`super::proxy`]), else 0.
    Follow,
    /// Which of the host's participants a request is for (their order of [`super::protocol::Op::Hello`]).
    Target,
}

impl Field {
    fn index(self) -> usize {
        match self {
            Field::Op => OP,
            Field::Count => COUNT,
            Field::Status => STATUS,
            Field::Bytes => BYTES,
            Field::PresetReals => PRESET_REALS,
            Field::PresetIntegers => PRESET_INTEGERS,
            Field::PresetBooleans => PRESET_BOOLEANS,
            Field::Current => CURRENT,
            Field::Follow => FOLLOW,
            Field::Target => TARGET,
        }
    }
}
