//! Messages to the importer's logger, honouring `loggingOn` and the declared log categories.

use fmi_abi::fmi2::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status,
};
use fmi_abi::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use std::cell::{Cell, RefCell};
use std::collections::VecDeque;
use std::ffi::CString;

/// How many messages an instance without a logger keeps, for inspection.
const KEPT_MESSAGES: usize = 64;

/// The log categories every model declares in modelDescription.xml (the standard's proposals).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Model events: lift-off, touchdown, mode switches.
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    /// Every call into the FMU.
    Calls,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Category::Events => "Model events (contact changes, mode switches)",
            Category::StatusWarning => "Messages with status fmi2Warning",
            Category::StatusDiscard => "Messages with status fmi2Discard",
            Category::StatusError => "Messages with status fmi2Error",
            Category::StatusFatal => "Messages with status fmi2Fatal",
            Category::Calls => "Every FMI function call",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }

    fn for_status(status: fmi2Status) -> Self {
        match status {
            fmi2Status::WARNING => Category::StatusWarning,
            fmi2Status::DISCARD => Category::StatusDiscard,
            fmi2Status::ERROR => Category::StatusError,
            fmi2Status::FATAL => Category::StatusFatal,
            _ => Category::Events,
        }
    }
}

/// The importer's logger and this instance's logging switches.
///
/// Errors and fatal errors are always reported: an fmi2Error without a message tells the user
/// nothing. Everything else is reported only while logging is on and its category is enabled.
#[derive(Debug)]
pub struct Log {
    logger: Option<Logger>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: Cell<u8>,
    /// Without a logger callback, the last messages are kept here instead of being lost.
    kept: RefCell<VecDeque<String>>,
    /// Messages emitted so far (to the logger or kept): lets a caller check that a refusal was
    /// explained even after the kept messages have rolled over.
    emitted: Cell<u64>,
}

/// The importer's callback: FMI 2's (variadic, with the instance name) or FMI 3's (the message
/// alone). Statuses have the same values in both versions.
#[derive(Debug, Clone, Copy)]
enum Logger {
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi3LogMessageCallback),
}

// SAFETY: the environment pointer is opaque to us and only handed back to the importer's logger;
// the standard lets an instance be driven from any one thread at a time.
unsafe impl Send for Log {}

impl Log {
    /// Copies what it needs from the callbacks: the caller may free its struct afterwards.
    pub fn new(callbacks: &fmi2CallbackFunctions, instance_name: &str, logging_on: bool) -> Self {
        Self::with_logger(
            callbacks.logger.map(Logger::Fmi2),
            callbacks.componentEnvironment,
            instance_name,
            logging_on,
        )
    }

    /// The log of an FMI 3 instance: `logMessage` and `instanceEnvironment` of
    /// fmi3InstantiateCoSimulation.
    pub fn new_fmi3(
        logger: Option<fmi3LogMessageCallback>,
        environment: fmi3InstanceEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self::with_logger(
            logger.map(Logger::Fmi3),
            environment,
            instance_name,
            logging_on,
        )
    }

    /// The log of either version's instance (the environment pointers are the same `void *`).
    fn with_logger(
        logger: Option<Logger>,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let log = Log {
            logger,
            environment,
            instance_name: c_string(instance_name),
            enabled: Cell::new(0),
            kept: RefCell::default(),
            emitted: Cell::new(0),
        };
        log.set_all(logging_on);
        log
    }

    /// A log without a logger callback: messages are kept (the last few) for [`Log::recent`].
    pub fn detached() -> Self {
        Log {
            logger: None,
            environment: std::ptr::null_mut(),
            instance_name: CString::default(),
            enabled: Cell::new(0),
            kept: RefCell::default(),
            emitted: Cell::new(0),
        }
    }

    /// The last messages emitted while no logger callback was given, oldest first.
    pub fn recent(&self) -> Vec<String> {
        self.kept.borrow().iter().cloned().collect()
    }

    /// How many messages this log has emitted (to the logger or kept) since it was made.
    pub fn emitted(&self) -> u64 {
        self.emitted.get()
    }

    /// fmi2SetDebugLogging with no categories: every category on or off.
    pub fn set_all(&self, on: bool) {
        let bits = Category::ALL.iter().fold(0, |acc, c| acc | c.bit());
        self.enabled.set(if on { bits } else { 0 });
    }

    pub fn set(&self, category: Category, on: bool) {
        let bits = self.enabled.get();
        self.enabled.set(if on {
            bits | category.bit()
        } else {
            bits & !category.bit()
        });
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled.get() & category.bit() != 0
    }

    /// A model event, shown when `logEvents` is on.
    pub fn event(&self, message: &str) {
        self.emit(fmi2Status::OK, Category::Events, message);
    }

    pub fn warning(&self, message: &str) {
        self.emit(fmi2Status::WARNING, Category::StatusWarning, message);
    }

    /// A message that goes with a returned status.
    pub fn status(&self, status: fmi2Status, message: &str) {
        self.emit(status, Category::for_status(status), message);
    }

    /// Every call says its name when `logCalls` is on; inlined, so with it off a call costs a
    /// bit test.
    #[inline]
    pub fn call(&self, message: &str) {
        if self.is_enabled(Category::Calls) {
            self.emit(fmi2Status::OK, Category::Calls, message);
        }
    }

    #[cold]
    fn emit(&self, status: fmi2Status, category: Category, message: &str) {
        let always = matches!(status, fmi2Status::ERROR | fmi2Status::FATAL);
        if !(always || self.is_enabled(category)) {
            return;
        }
        self.emitted.set(self.emitted.get().wrapping_add(1));
        let Some(logger) = self.logger else {
            let mut kept = self.kept.borrow_mut();
            if kept.len() == KEPT_MESSAGES {
                kept.pop_front();
            }
            kept.push_back(format!("[{status}] [{}] {message}", category.name()));
            return;
        };
        let category = c_string(category.name());
        match logger {
            Logger::Fmi2(logger) => {
                // The message travels as the format string itself, with every `%` doubled:
                // importers that format it (printf-style) print it unchanged, and importers
                // that cannot format a variadic call (fmpy and other ctypes-based tools show
                // the format string) still see the message rather than a bare "%s".
                let format = c_string(&message.replace('%', "%%"));
                // SAFETY: the logger was given to us by the importer for this instance; the
                // format has no conversion left (every `%` is doubled), so no variadic argument
                // is read.
                unsafe {
                    logger(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        format.as_ptr(),
                    );
                }
            }
            Logger::Fmi3(logger) => {
                let message = c_string(message);
                // SAFETY: the logger and its environment were given to us by the importer for
                // this instance; both strings are NUL-terminated and outlive the call.
                unsafe {
                    logger(
                        self.environment,
                        fmi3Status(status.0),
                        category.as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
        }
    }
}

/// A C string of `text`, with interior NULs replaced so nothing is lost silently.
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
