//! Ctrl-C ends a run cleanly: the signal only sets a flag, an observer sees it at the next
//! communication point and stops the run, so the engine finishes the other observers (the CSV
//! is flushed, every row complete) and terminates the FMUs as after any other stop; `qcar` then
//! exits with 130.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

use engine::algorithm::{Layout, Observer, ObserverError, RunInfo, Values, Wanted};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler (once per process; later calls do nothing).
pub fn install() {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        // Without a handler Ctrl-C kills the process at once, which is what it did before.
        let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::Relaxed));
    });
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// Stops the run at the first communication point after Ctrl-C.
#[derive(Debug, Default)]
pub struct Interrupt;

impl Observer for Interrupt {
    fn wants(&self) -> Wanted {
        Wanted::Only(Vec::new())
    }

    fn samples(&self, _step: u64) -> bool {
        false
    }

    fn started(&mut self, _layout: &Layout, _info: &RunInfo) -> Result<(), ObserverError> {
        install();
        Ok(())
    }

    fn observed(&mut self, _step: u64, _time: f64, _values: &Values) -> Result<(), ObserverError> {
        match interrupted() {
            true => Err(ObserverError::Interrupted),
            false => Ok(()),
        }
    }
}

/// Whether `error` is a run stopped by Ctrl-C.
pub fn is_interruption(error: &engine::algorithm::RunError) -> bool {
    matches!(
        error,
        engine::algorithm::RunError::Observer {
            source: ObserverError::Interrupted,
            ..
        }
    )
}

/// The message of a run stopped by Ctrl-C at `time`, its results in `target`.
pub fn stopped(time: f64, target: &str) -> super::Interrupted {
    super::Interrupted(format!(
        "interrupted at t = {time} s; the results up to then are in {target}"
    ))
}
