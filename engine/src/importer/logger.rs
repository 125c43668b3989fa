//! Routing an FMU's log messages to the master, attributed to the instance that sent them.
//!
//! Each instance gets its own [`LogEnvironment`], passed to the FMU as componentEnvironment. The C
//! shim (csrc/logger.c) formats the printf-like message and calls `deliver` through the function
//! pointer stored first in that environment. The environment also keeps the last few messages, so
//! an error report can say what the FMU said just before it failed.

use std::collections::VecDeque;
use std::ffi::{CStr, c_char, c_void};
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use fmi_abi::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};

/// How many recent messages an instance keeps for error reports.
const RECENT_CAPACITY: usize = 16;

/// The category of messages the importer itself adds (an fmi2Warning return, for instance).
pub const IMPORTER_CATEGORY: &str = "qcar";

/// One message, from an FMU or from the importer about an FMU.
#[derive(Debug, Clone, Copy)]
pub struct LogMessage<'a> {
    /// The importer's name of the instance (not the string the FMU passed back, which may be
    /// missing or wrong).
    pub instance: &'a str,
    pub status: fmi2Status,
    pub category: &'a str,
    pub message: &'a str,
}

impl fmt::Display for LogMessage<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}] {}", self.instance, self.status)?;
        if !self.category.is_empty() {
            write!(f, " ({})", self.category)?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Where messages go: the master's log. Shared between threads, since each instance may run on
/// its own thread.
pub trait MessageSink: Send + Sync {
    fn log(&self, message: &LogMessage<'_>);
}

/// The default sink: one line per message on standard error.
#[derive(Debug, Default, Clone, Copy)]
pub struct StderrSink;

impl MessageSink for StderrSink {
    fn log(&self, message: &LogMessage<'_>) {
        crate::eprintln_or_drop!("{message}");
    }
}

/// The per-instance context behind componentEnvironment. `repr(C)` with `deliver` first: the
/// C shim reads that field through the environment pointer.
#[repr(C)]
pub struct LogEnvironment {
    deliver:
        unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char),
    instance: String,
    sink: Arc<dyn MessageSink>,
    /// How many messages were recorded so far; marks where a call's messages begin.
    count: AtomicU64,
    /// The last messages with their sequence numbers.
    recent: Mutex<VecDeque<(u64, String)>>,
}

unsafe extern "C" {
    /// The logger in csrc/logger.c.
    fn qcar_fmi2_logger(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: *const c_char,
        status: fmi2Status,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// The logger callback to hand to fmi2Instantiate.
pub fn logger_callback() -> fmi2CallbackLogger {
    qcar_fmi2_logger
}

impl LogEnvironment {
    /// In an `Arc`, so the address given to the FMU stays put while the instance moves, and the
    /// FMU's pointer is a shared one (an `Arc` claims no exclusive access, unlike a `Box`).
    pub fn new(instance: &str, sink: Arc<dyn MessageSink>) -> Arc<Self> {
        Arc::new(Self {
            deliver,
            instance: instance.to_owned(),
            sink,
            count: AtomicU64::new(0),
            recent: Mutex::new(VecDeque::with_capacity(RECENT_CAPACITY)),
        })
    }

    /// The pointer to pass as componentEnvironment; valid as long as the `Arc` lives. The
    /// FMU only ever gets shared access through it (`deliver` makes a `&LogEnvironment`).
    pub fn as_environment(self: &Arc<Self>) -> fmi2ComponentEnvironment {
        Arc::as_ptr(self).cast_mut().cast()
    }

    pub fn instance(&self) -> &str {
        &self.instance
    }

    /// Logs a message of the importer's own about this instance.
    pub fn note(&self, status: fmi2Status, message: &str) {
        self.record(status, IMPORTER_CATEGORY, message);
    }

    /// A mark to take before calling the FMU: [`LogEnvironment::take_since`] then gives what
    /// the FMU logged during the call. A plain atomic load, cheap enough for every call.
    pub fn mark(&self) -> u64 {
        self.count.load(Ordering::Relaxed)
    }

    /// For an error's detail: the messages logged since `mark` (during the failed call), or, if
    /// the FMU said nothing then, the last ones it said before; oldest first. Clears the record.
    pub fn take_since(&self, mark: u64) -> String {
        let mut recent = self
            .recent
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let during = recent.iter().any(|(sequence, _)| *sequence >= mark);
        let joined = recent
            .iter()
            .filter(|(sequence, _)| !during || *sequence >= mark)
            .map(|(_, text)| text.as_str())
            .collect::<Vec<_>>()
            .join("; ");
        recent.clear();
        joined
    }

    /// Every message on record, oldest first (for fmi2Instantiate, whose messages are all about
    /// the failed call). Clears the record.
    pub fn take_recent(&self) -> String {
        self.take_since(0)
    }

    /// Records a message the FMU sent through a callback other than the C shim's (FMI 3's
    /// logMessage, whose message needs no formatting). FMI 3 statuses have FMI 2's values.
    pub fn record_foreign(&self, status: fmi2Status, category: &str, message: &str) {
        self.record(status, category, message);
    }

    fn record(&self, status: fmi2Status, category: &str, message: &str) {
        let entry = LogMessage {
            instance: &self.instance,
            status,
            category,
            message,
        };
        self.sink.log(&entry);
        let mut recent = self
            .recent
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if recent.len() == RECENT_CAPACITY {
            recent.pop_front();
        }
        let sequence = self.count.fetch_add(1, Ordering::Relaxed);
        recent.push_back((sequence, format!("{status} ({category}): {message}")));
    }
}

/// Called by the C shim with the formatted message.
unsafe extern "C" fn deliver(
    environment: *mut c_void,
    _instance_name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the shim only calls `deliver` through the pointer stored first in a LogEnvironment,
    // so `environment` points to that LogEnvironment, which the instance keeps alive until after
    // fmi2FreeInstance.
    let environment = unsafe { &*environment.cast::<LogEnvironment>() };
    // SAFETY: both are NULL or NUL-terminated strings valid for this call (FMI 2.0 logger rules;
    // `message` is the shim's own buffer).
    let (category, message) = unsafe { (c_text(category), c_text(message)) };
    // A panicking sink must not unwind into the FMU's C code.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        environment.record(status, &category, &message)
    }));
}

/// # Safety
/// `text` is NULL or points to a NUL-terminated string valid for the returned borrow.
unsafe fn c_text<'a>(text: *const c_char) -> std::borrow::Cow<'a, str> {
    if text.is_null() {
        std::borrow::Cow::Borrowed("")
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(text) }.to_string_lossy()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;

    #[derive(Default)]
    struct Capture(Mutex<Vec<String>>);

    impl MessageSink for Capture {
        fn log(&self, message: &LogMessage<'_>) {
            self.0.lock().unwrap().push(message.to_string());
        }
    }

    #[test]
    fn the_shim_formats_and_attributes_messages_of_any_length() {
        let capture = Arc::new(Capture::default());
        let environment = LogEnvironment::new("plant", capture.clone());
        let logger = logger_callback();
        let long = "x".repeat(5000);
        let format = CString::new("%s has %d wheels and %s").unwrap();
        let word = CString::new("car").unwrap();
        let long = CString::new(long).unwrap();
        let category = CString::new("logStatusError").unwrap();
        // SAFETY: the format matches the arguments; every pointer is a live C string.
        unsafe {
            logger(
                environment.as_environment(),
                std::ptr::null(),
                fmi2Status::ERROR,
                category.as_ptr(),
                format.as_ptr(),
                word.as_ptr(),
                4,
                long.as_ptr(),
            );
        }
        let lines = capture.0.lock().unwrap();
        let expected = format!(
            "[plant] fmi2Error (logStatusError): car has 4 wheels and {}",
            "x".repeat(5000)
        );
        assert_eq!(lines.as_slice(), [expected]);
        let recent = environment.take_recent();
        assert!(recent.starts_with("fmi2Error (logStatusError): car has 4 wheels"));
        assert_eq!(
            recent.len(),
            "fmi2Error (logStatusError): car has 4 wheels and ".len() + 5000
        );
        assert_eq!(environment.take_recent(), "");
    }

    #[test]
    fn a_report_prefers_what_was_said_during_the_failed_call() {
        let environment = LogEnvironment::new("c", Arc::new(Capture::default()));
        environment.note(fmi2Status::OK, "earlier");
        let mark = environment.mark();
        environment.note(fmi2Status::ERROR, "now");
        assert_eq!(environment.take_since(mark), "fmi2Error (qcar): now");
        environment.note(fmi2Status::OK, "before");
        let mark = environment.mark();
        assert_eq!(environment.take_since(mark), "fmi2OK (qcar): before");
    }

    #[test]
    fn only_the_last_messages_are_kept_for_reports() {
        let environment = LogEnvironment::new("c", Arc::new(Capture::default()));
        for i in 0..40 {
            environment.note(fmi2Status::WARNING, &format!("m{i}"));
        }
        let recent = environment.take_recent();
        assert!(recent.starts_with("fmi2Warning (qcar): m24;"), "{recent}");
        assert!(recent.ends_with("m39"));
    }
}
