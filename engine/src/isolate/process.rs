//! The parent's handle on one host process: the child, its channel, and why it died once it
//! did. The isolated participants of a run share one host (one process, one channel, one call
//! at a time): a coupled step then hands over between two processes, which may both spin on a
//! two-core machine, instead of among three, which may not (the rule: [`super::patience`]; the
//! figures: BENCHMARKS.md). Nothing is lost by sharing: a run stops at its first error, and the
//! call in flight when the host dies names the FMU, the call and the time, as before. Runs
//! never share a host (a sweep's rows stay independent): the participants a thread builds share
//! the host it started last, while that host lives and until a new run begins
//! ([`super::new_run`], called by every experiment's assembly).

use std::cell::RefCell;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::rc::{Rc, Weak};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use super::channel::{Channel, Field, Side};
use super::host::SUBCOMMAND;
use super::patience::{SPIN_MAX, SPIN_VARIABLE};
use super::protocol::Op;

/// How often a waiting parent looks whether the child is still alive.
const SLICE: Duration = Duration::from_millis(5);
/// How long a child may take to exit when asked before it is killed.
pub const EXIT_GRACE: Duration = Duration::from_secs(2);

/// A host shared by the participants of one run (one thread's).
pub type Shared = Rc<RefCell<HostProcess>>;

thread_local! {
    /// The host this thread started last, while any participant of it lives.
    static CURRENT: RefCell<Weak<RefCell<HostProcess>>> = const { RefCell::new(Weak::new()) };
}

/// Why a host is gone, and whose call it was in.
#[derive(Debug, Clone)]
pub struct Gone {
    /// `killed by SIGSEGV`, `no answer within 10 s (call_timeout): killed`, ...
    pub cause: String,
    pub participant: String,
}

/// How an exchange failed: the host died during it (`cause`), or was gone before.
#[derive(Debug, Clone)]
pub enum Failure {
    Died(String),
    Gone(Gone),
}

/// One child process hosting participants, and its end of the channel.
#[derive(Debug)]
pub struct HostProcess {
    channel: Channel,
    child: Child,
    /// The shared file's name, until the child has mapped it (then nothing is left in /dev/shm).
    file: Option<tempfile::NamedTempFile>,
    gone: Option<Gone>,
    /// Participants built in it so far: the next one's index.
    members: u32,
}

impl HostProcess {
    /// The host of the run this thread is building, or a new one started with `program`
    /// (`qcar` itself); `started_for` names the first FMU on its command line, for `ps`.
    pub fn for_this_run(program: &Path, started_for: &Path) -> Result<Shared, String> {
        let current = CURRENT.with(|c| c.borrow().upgrade());
        if let Some(host) = current
            && host.borrow().gone.is_none()
        {
            return Ok(host);
        }
        let host = Rc::new(RefCell::new(Self::start(program, started_for)?));
        CURRENT.with(|c| *c.borrow_mut() = Rc::downgrade(&host));
        Ok(host)
    }

    /// Makes the next [`HostProcess::for_this_run`] on this thread start a new host.
    pub fn forget_current() {
        CURRENT.with(|c| *c.borrow_mut() = Weak::new());
    }

    fn start(program: &Path, started_for: &Path) -> Result<Self, String> {
        let file = shared_file().map_err(|e| format!("cannot create the shared file: {e}"))?;
        let channel = Channel::open(file.as_file(), Side::Parent)
            .map_err(|e| format!("cannot map the shared file: {e}"))?;
        let child = spawn_child(program, file.path(), started_for)?;
        // Counted until the drop (which reaps it), whatever happens from here.
        HOSTS.fetch_add(1, Ordering::Relaxed);
        Ok(Self {
            channel,
            child,
            file: Some(file),
            gone: None,
            members: 0,
        })
    }

    pub fn channel(&self) -> &Channel {
        &self.channel
    }

    /// Participants built here so far: the index the next one gets.
    pub fn members(&self) -> u32 {
        self.members
    }

    /// Counts a participant built.
    pub fn enrol(&mut self) {
        self.members += 1;
    }

    pub fn gone(&self) -> Option<&Gone> {
        self.gone.as_ref()
    }

    /// The child's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Sends the request written in the channel for `participant` and waits for the answer,
    /// at most `timeout` (then the host is killed). A host that dies is gone for every
    /// participant it held.
    pub fn exchange(
        &mut self,
        participant: &str,
        timeout: Option<Duration>,
    ) -> Result<(), Failure> {
        if let Some(gone) = &self.gone {
            return Err(Failure::Gone(gone.clone()));
        }
        self.channel.allow_spin(spin_limit());
        self.channel.send();
        let deadline = timeout.map(|t| Instant::now() + t);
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
            // Mapped by both now: the name may go.
            self.file = None;
            return Ok(());
        }
        let cause = match exited {
            Some(status) => death(status),
            None => self.kill_for_timeout(timeout),
        };
        self.gone = Some(Gone {
            cause: cause.clone(),
            participant: participant.to_owned(),
        });
        Err(Failure::Died(cause))
    }

    /// Kills a child that did not answer in time, and says so.
    fn kill_for_timeout(&mut self, timeout: Option<Duration>) -> String {
        let _ = self.child.kill();
        let _ = self.child.wait();
        match timeout {
            Some(t) => format!(
                "no answer within {} s (call_timeout): killed",
                t.as_secs_f64()
            ),
            None => "no answer: killed".to_owned(),
        }
    }

    /// Asks the child to exit, kills it if it does not in time, and reaps it.
    fn end(&mut self) {
        if self.gone.is_none() {
            self.channel.set(Field::Op, Op::Exit as u32);
            self.channel.set(Field::Current, Op::Exit as u32);
            self.channel.set_point(None);
            let _ = self.exchange("", Some(EXIT_GRACE));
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

impl Drop for HostProcess {
    fn drop(&mut self) {
        self.end();
        HOSTS.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Host processes alive in this process (all runs, all threads of a sweep).
static HOSTS: AtomicUsize = AtomicUsize::new(0);

/// Whether a side may spin, and how long: only when every host and a parent thread could each
/// have a core of their own (more cores than hosts), since a spin is only answered by a side
/// that is on a CPU (the rule and its measurements: [`super::patience`]).
/// `QCAR_ISOLATE_SPIN_US` overrides it (0: never spin).
fn spin_limit() -> Option<Duration> {
    static SETTING: OnceLock<(usize, Option<u64>)> = OnceLock::new();
    let (cores, forced) = *SETTING.get_or_init(|| {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        (cores, super::patience::setting(SPIN_VARIABLE))
    });
    match forced {
        Some(micros) => (micros > 0).then(|| Duration::from_micros(micros)),
        None => (cores > HOSTS.load(Ordering::Relaxed)).then_some(SPIN_MAX),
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
    let shm = Path::new("/dev/shm");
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
fn spawn_child(program: &Path, channel: &Path, started_for: &Path) -> Result<Child, String> {
    let stdout = std::io::stderr()
        .as_fd_owned()
        .map_or_else(|_| Stdio::null(), Stdio::from);
    let args: [OsString; 7] = [
        SUBCOMMAND.into(),
        "--channel".into(),
        channel.into(),
        "--parent".into(),
        std::process::id().to_string().into(),
        "--started-for".into(),
        PathBuf::from(started_for).into(),
    ];
    Command::new(program)
        .args(args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .spawn()
        .map_err(|e| format!("cannot start {} to host the FMU: {e}", program.display()))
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
