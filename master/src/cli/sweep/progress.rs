//! The progress of a study on stderr: on a terminal a bar with done/total, runs per second and
//! the time left; otherwise (a log, a batch job) a plain line every ten seconds and at the end.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::sweep::runner;
use crate::sweep::table::Row;

/// How often a plain line is printed.
const EVERY: Duration = Duration::from_secs(10);

pub struct Progress {
    total: usize,
    done: AtomicUsize,
    failed: AtomicUsize,
    started: Instant,
    bar: Option<ProgressBar>,
    last_line: Mutex<Instant>,
}

impl Progress {
    pub fn new(total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template("{wide_bar} {pos}/{len} runs, {msg}") {
                bar.set_style(style);
            }
            bar
        });
        let now = Instant::now();
        Self {
            total,
            done: AtomicUsize::new(0),
            failed: AtomicUsize::new(0),
            started: now,
            bar,
            last_line: Mutex::new(now),
        }
    }

    /// Runs ended and failed so far.
    pub fn counts(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.failed.load(Ordering::Relaxed),
        )
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }

    /// "12.3 runs/s, 1 failed, ETA 25 s".
    fn status(&self, done: usize, failed: usize) -> String {
        let wall = self.started.elapsed().as_secs_f64();
        let rate = done as f64 / wall.max(f64::MIN_POSITIVE);
        let left = self.total.saturating_sub(done) as f64;
        let eta = if rate > 0.0 {
            format!("ETA {:.0} s", left / rate)
        } else {
            "ETA unknown".to_owned()
        };
        let failed = if failed > 0 {
            format!(", {failed} failed")
        } else {
            String::new()
        };
        format!("{rate:.2} runs/s{failed}, {eta}")
    }
}

impl runner::Progress for Progress {
    fn ended(&self, row: &Row) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let failed = self.failed.load(Ordering::Relaxed) + usize::from(row.outcome.is_err());
        if row.outcome.is_err() {
            self.failed.fetch_add(1, Ordering::Relaxed);
        }
        match &self.bar {
            Some(bar) => {
                bar.set_position(done as u64);
                bar.set_message(self.status(done, failed));
            }
            None => {
                let Ok(mut last) = self.last_line.lock() else {
                    return;
                };
                if last.elapsed() >= EVERY || done == self.total {
                    *last = Instant::now();
                    crate::eprintln_or_drop!(
                        "qcar sweep: {done}/{} runs, {}",
                        self.total,
                        self.status(done, failed)
                    );
                }
            }
        }
    }

    fn stop(&self) -> bool {
        super::super::interrupt::interrupted()
    }
}
