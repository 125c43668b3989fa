//! The thin layer of operating-system calls the isolation needs and std does not offer: mapping
//! the shared file, the futex that lets either side sleep until the other writes, and the two
//! settings of the child process (die with the parent, leave Ctrl-C to the parent). Every
//! `unsafe` of the isolation is here.

use std::fs::File;
use std::io;
use std::os::fd::AsRawFd;
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU32, AtomicU64};
use std::time::Duration;

/// A shared, read-write mapping of a whole file, unmapped on drop.
#[derive(Debug)]
pub struct Mapping {
    base: NonNull<u8>,
    len: usize,
}

// SAFETY: the mapping is plain memory that is only ever accessed through atomics (see
// `u32_words` and `u64_words`), so sharing it between threads is as sound as sharing atomics.
unsafe impl Send for Mapping {}
// SAFETY: as above; `&Mapping` hands out only `&[Atomic*]`.
unsafe impl Sync for Mapping {}

impl Mapping {
    /// Maps all `len` bytes of `file` shared (writes are seen by every process mapping it).
    pub fn new(file: &File, len: usize) -> io::Result<Self> {
        if len == 0 || !len.is_multiple_of(8) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "the mapping must be a positive multiple of 8 bytes",
            ));
        }
        // SAFETY: a fresh mapping (address chosen by the kernel) of a file descriptor we own for
        // the duration of the call; the result is checked against MAP_FAILED.
        let base = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                len,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED,
                file.as_raw_fd(),
                0,
            )
        };
        if base == libc::MAP_FAILED {
            return Err(io::Error::last_os_error());
        }
        let base = NonNull::new(base.cast::<u8>()).ok_or_else(io::Error::last_os_error)?;
        Ok(Self { base, len })
    }

    /// The first `count` 32-bit words, as atomics (the handshake words, which the futex needs
    /// 32 bits wide).
    pub fn u32_words(&self, count: usize) -> &[AtomicU32] {
        let count = count.min(self.len / 4);
        // SAFETY: the mapping is page-aligned, `count * 4 <= len` bytes long and lives as long as
        // `self`; AtomicU32 has the size and alignment of u32 and every bit pattern is valid.
        // The other process writes the same memory only through atomics too, so there is no
        // data race in the Rust sense (cross-process atomics on shared memory are lock-free).
        unsafe { std::slice::from_raw_parts(self.base.as_ptr().cast::<AtomicU32>(), count) }
    }

    /// The 64-bit words from byte `offset` (a multiple of 8) to the end, as atomics.
    pub fn u64_words(&self, offset: usize) -> &[AtomicU64] {
        let offset = offset.min(self.len) & !7;
        let count = (self.len - offset) / 8;
        // SAFETY: `offset` is a multiple of 8 within the page-aligned mapping, so the pointer is
        // 8-aligned and `count` words fit; lifetime and the data-race argument as in `u32_words`.
        unsafe {
            std::slice::from_raw_parts(self.base.as_ptr().add(offset).cast::<AtomicU64>(), count)
        }
    }
}

impl Drop for Mapping {
    fn drop(&mut self) {
        // SAFETY: `base` and `len` are exactly what mmap returned and took; no reference into
        // the mapping outlives `self` (they all borrow it).
        unsafe {
            libc::munmap(self.base.as_ptr().cast(), self.len);
        }
    }
}

/// Sleeps while `word` holds `expected`, at most `timeout` (forever if None); returns at once
/// if it already differs. Spurious wake-ups happen: callers re-check the word.
pub fn futex_wait(word: &AtomicU32, expected: u32, timeout: Option<Duration>) {
    let spec = timeout.map(|t| libc::timespec {
        tv_sec: t.as_secs().min(i64::MAX as u64) as libc::time_t,
        tv_nsec: libc::c_long::from(t.subsec_nanos() as i32),
    });
    let spec_ptr = spec.as_ref().map_or(std::ptr::null(), std::ptr::from_ref);
    // SAFETY: FUTEX_WAIT (shared, not PRIVATE: the word lives in memory mapped by two processes)
    // reads the aligned 32-bit word at a valid address and sleeps; the timespec lives across the
    // call. The result (timeout, EAGAIN, EINTR) needs no handling: callers re-check the word.
    unsafe {
        libc::syscall(
            libc::SYS_futex,
            word.as_ptr(),
            libc::FUTEX_WAIT,
            expected,
            spec_ptr,
            std::ptr::null::<u32>(),
            0u32,
        );
    }
}

/// Wakes whoever sleeps on `word` (in any process).
pub fn futex_wake(word: &AtomicU32) {
    // SAFETY: FUTEX_WAKE only reads the address as a key; it is a valid, aligned word.
    unsafe {
        libc::syscall(
            libc::SYS_futex,
            word.as_ptr(),
            libc::FUTEX_WAKE,
            i32::MAX,
            std::ptr::null::<libc::timespec>(),
            std::ptr::null::<u32>(),
            0u32,
        );
    }
}

/// Makes the kernel kill this process when its parent dies, so a child is never left behind,
/// also when `qcar` itself is killed; fails if the parent `parent` is gone already.
pub fn die_with_parent(parent: u32) -> io::Result<()> {
    // SAFETY: PR_SET_PDEATHSIG takes a signal number and nothing else; no memory is involved.
    let result = unsafe { libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong) };
    if result != 0 {
        return Err(io::Error::last_os_error());
    }
    // The parent may have died before the call: then we were re-parented already.
    if std::os::unix::process::parent_id() != parent {
        return Err(io::Error::other("the parent process is gone"));
    }
    Ok(())
}

/// Ignores Ctrl-C (SIGINT, which the terminal sends to the whole process group): the parent
/// stops the run cleanly and then ends this child itself.
pub fn ignore_interrupt() {
    // SAFETY: SIG_IGN is a valid disposition for SIGINT; no handler code runs.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_IGN);
    }
}

/// The name of signal `number` (`SIGSEGV`), or `signal N`.
pub fn signal_name(number: i32) -> String {
    let known = [
        (libc::SIGSEGV, "SIGSEGV"),
        (libc::SIGABRT, "SIGABRT"),
        (libc::SIGBUS, "SIGBUS"),
        (libc::SIGFPE, "SIGFPE"),
        (libc::SIGILL, "SIGILL"),
        (libc::SIGKILL, "SIGKILL"),
        (libc::SIGTERM, "SIGTERM"),
        (libc::SIGINT, "SIGINT"),
        (libc::SIGHUP, "SIGHUP"),
        (libc::SIGPIPE, "SIGPIPE"),
        (libc::SIGTRAP, "SIGTRAP"),
        (libc::SIGSYS, "SIGSYS"),
        (libc::SIGXCPU, "SIGXCPU"),
        (libc::SIGXFSZ, "SIGXFSZ"),
        (libc::SIGQUIT, "SIGQUIT"),
    ];
    known.iter().find(|(n, _)| *n == number).map_or_else(
        || format!("signal {number}"),
        |(_, name)| (*name).to_owned(),
    )
}
