//! Running a participant in a child process, so that an FMU that crashes (a NULL pointer in a
//! vendor's solver, `abort()`) or hangs ends the run with a report instead of taking `qcar`
//! down with it (issue 20).
//!
//! The child is `qcar` itself, started with the hidden subcommand [`host::SUBCOMMAND`]; it
//! builds the real participants and serves requests through a shared-memory [`channel`] whose
//! fixed layout carries op codes, value references, values, time and step without any
//! serialization. The isolated participants of one run share one host process (a crash ends
//! the run anyway; two processes hand over faster than three, `process`), and the outputs read
//! right after a step come back with the step (`read_ahead`). The parent holds an [`Isolated`] participant that implements
//! [`Participant`](crate::participant::Participant) unchanged, so every algorithm, observer and
//! sweep works with it. When the child dies (or a call takes longer than `call_timeout`, and
//! the child is killed), the call returns
//! [`ParticipantError::Crashed`](crate::participant::ParticipantError::Crashed): `plant: Crash:
//! fmi2DoStep at t = 0.5 s: killed by SIGSEGV`. A child never outlives its parent: it is
//! reaped on drop, killed by the kernel if the parent dies (PR_SET_PDEATHSIG), and it ignores
//! Ctrl-C, which the parent handles by ending the run and then the child.
//!
//! The wrapper is importer-agnostic: it needs a command that makes the child build a
//! participant ([`HostCommand`]); [`host`] builds FMI 2 instances today.

// The child process, the shared memory and the futex handshake are Linux's (memfd-like files in
// /dev/shm, futex, PR_SET_PDEATHSIG); elsewhere `isolate = true` is refused with a message and
// the hidden subcommand only says so, so qcar still builds for Windows and macOS.
#[cfg(target_os = "linux")]
pub mod channel;
#[cfg(target_os = "linux")]
pub mod host;
#[cfg(not(target_os = "linux"))]
#[path = "unsupported.rs"]
pub mod host;
#[cfg(target_os = "linux")]
mod os;
#[cfg(target_os = "linux")]
mod patience;
#[cfg(target_os = "linux")]
mod process;
pub mod protocol;
#[cfg(target_os = "linux")]
pub mod proxy;
#[cfg(target_os = "linux")]
mod read_ahead;

use std::time::Duration;

#[cfg(target_os = "linux")]
pub use proxy::{HostCommand, Isolated};

/// Why isolation is refused on this platform.
pub const UNSUPPORTED: &str = "running an FMU in a child process (isolate = true, --isolate) \
     needs Linux; run it in process on this platform";

/// The default longest wait for one call of an isolated participant.
pub const DEFAULT_CALL_TIMEOUT: Duration = Duration::from_secs(10);

/// How a run isolates its FMU participants: the defaults of the command line, which a
/// participant's own `isolate` and `call_timeout` override.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Isolation {
    /// Isolate every FMU participant (`--isolate`), not only those that ask.
    pub all: bool,
    /// The per-call timeout when the participant sets none (`--call-timeout`).
    pub call_timeout: Option<Duration>,
    /// A real-time run: the pacer owns the deadline, so no call times out.
    pub real_time: bool,
}

impl Default for Isolation {
    fn default() -> Self {
        Self {
            all: false,
            call_timeout: Some(DEFAULT_CALL_TIMEOUT),
            real_time: false,
        }
    }
}

impl Isolation {
    /// The timeout for a participant that asks for `own` (None: the default), off in real time.
    pub fn timeout_for(&self, own: Option<Duration>) -> Option<Duration> {
        match self.real_time {
            true => None,
            false => own.or(self.call_timeout),
        }
    }
}

/// Starts a new run on this thread: the isolated participants built from now on get a host
/// process of their own instead of joining the one the last run's participants live in (those
/// of one run share one; see `process`).
pub fn new_run() {
    #[cfg(target_os = "linux")]
    process::HostProcess::forget_current();
}

/// The program that hosts isolated participants: this one.
pub fn host_program() -> Result<std::path::PathBuf, String> {
    std::env::current_exe()
        .map_err(|e| format!("cannot find the qcar program to host the FMU: {e}"))
}

/// Reads a `call_timeout` in s (positive and finite).
pub fn timeout_from_seconds(seconds: f64) -> Result<Duration, String> {
    if seconds.is_finite() && seconds > 0.0 {
        Duration::try_from_secs_f64(seconds).map_err(|e| e.to_string())
    } else {
        Err(format!(
            "the call timeout {seconds} s must be positive and finite"
        ))
    }
}
