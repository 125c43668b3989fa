//! Real-time pacing: communication point t_n is exchanged no earlier than its wall-clock
//! deadline `origin + (t_n - t_0) / factor`, as a test rig needs it.
//!
//! Deadlines are absolute, computed from the point's time and the wall-clock origin taken at the
//! first point, never "sleep one step": a point that is late (the machine was busy, the sleep
//! overslept) does not push the ones after it, so lateness does not accumulate. The pacer keeps
//! statistics of how late each point started, so a run can say how well it kept time.

use std::time::{Duration, Instant};

use thiserror::Error;

/// Wall time, as the pacer sees it: the system's monotonic clock, or a fake one in tests.
pub trait Clock {
    /// Time since an arbitrary, fixed origin.
    fn now(&self) -> Duration;
    /// Returns at `deadline` (as `now` counts) or soon after; at once if it has passed.
    fn sleep_until(&mut self, deadline: Duration);
}

/// The monotonic system clock.
#[derive(Debug, Clone, Copy)]
pub struct SystemClock {
    origin: Instant,
}

impl Default for SystemClock {
    fn default() -> Self {
        Self {
            origin: Instant::now(),
        }
    }
}

impl Clock for SystemClock {
    fn now(&self) -> Duration {
        self.origin.elapsed()
    }

    fn sleep_until(&mut self, deadline: Duration) {
        let now = self.now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
    }
}

/// What the algorithm asks of a pacer: it calls `begin` at the first point and `wait` before
/// exchanging every later one.
pub trait Pace {
    fn begin(&mut self, start_time: f64);
    fn wait(&mut self, time: f64);
}

/// A real-time factor that is not a positive number.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("the real-time factor must be a positive number, not {0}")]
pub struct BadFactor(pub f64);

/// Paces a run at `factor` times real time (2 = twice as fast as the wall clock).
#[derive(Debug)]
pub struct Pacer<C: Clock = SystemClock> {
    clock: C,
    factor: f64,
    start_time: f64,
    origin: Duration,
    lateness: Lateness,
}

impl Pacer<SystemClock> {
    pub fn real_time(factor: f64) -> Result<Self, BadFactor> {
        Self::with_clock(SystemClock::default(), factor)
    }
}

impl<C: Clock> Pacer<C> {
    pub fn with_clock(clock: C, factor: f64) -> Result<Self, BadFactor> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(BadFactor(factor));
        }
        Ok(Self {
            clock,
            factor,
            start_time: 0.0,
            origin: Duration::ZERO,
            lateness: Lateness::default(),
        })
    }

    /// The wall-clock deadline of the point at `time`.
    fn deadline(&self, time: f64) -> Duration {
        let offset = ((time - self.start_time) / self.factor).max(0.0);
        self.origin + Duration::from_secs_f64(offset)
    }

    /// How the run kept time so far.
    pub fn report(&self) -> PacingReport {
        self.lateness.report()
    }

    pub fn clock(&self) -> &C {
        &self.clock
    }
}

impl<C: Clock> Pace for Pacer<C> {
    fn begin(&mut self, start_time: f64) {
        self.start_time = start_time;
        self.origin = self.clock.now();
    }

    fn wait(&mut self, time: f64) {
        let deadline = self.deadline(time);
        let arrived = self.clock.now();
        self.clock.sleep_until(deadline);
        let started = self.clock.now();
        self.lateness
            .record(started.saturating_sub(deadline), arrived > deadline);
    }
}

/// Lateness of the points in whole microseconds: exact counts up to 10 ms, above that only the
/// count and the maximum, so memory stays fixed however long the run. Also any other delay
/// that a real-time run reports in quantiles (the DCP participant's round trips).
#[derive(Debug, Clone)]
pub(crate) struct Lateness {
    /// `buckets[k]`: points that started k µs late (k < BUCKETS).
    buckets: Vec<u64>,
    beyond: u64,
    points: u64,
    missed: u64,
    max: Duration,
}

const BUCKETS: usize = 10_000;

impl Default for Lateness {
    fn default() -> Self {
        Self {
            buckets: vec![0; BUCKETS],
            beyond: 0,
            points: 0,
            missed: 0,
            max: Duration::ZERO,
        }
    }
}

impl Lateness {
    pub(crate) fn record(&mut self, late: Duration, missed: bool) {
        self.points += 1;
        self.missed += u64::from(missed);
        self.max = self.max.max(late);
        match usize::try_from(late.as_micros()) {
            Ok(us) if us < BUCKETS => self.buckets[us] += 1,
            _ => self.beyond += 1,
        }
    }

    /// The lateness in µs that `fraction` of the points did not exceed (None above 10 ms).
    fn quantile(&self, fraction: f64) -> Option<u64> {
        if self.points == 0 {
            return Some(0);
        }
        let rank = (fraction * self.points as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        for (us, &count) in self.buckets.iter().enumerate() {
            seen += count;
            if seen >= rank {
                return Some(us as u64);
            }
        }
        None
    }

    pub(crate) fn report(&self) -> PacingReport {
        PacingReport {
            points: self.points,
            p50_us: self.quantile(0.5),
            p99_us: self.quantile(0.99),
            max_us: self.max.as_micros() as u64,
            missed: self.missed,
        }
    }
}

/// How well a paced run kept time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PacingReport {
    /// Points paced (every point after the first).
    pub points: u64,
    /// Median lateness in µs (None: above 10 ms).
    pub p50_us: Option<u64>,
    /// 99th percentile of the lateness in µs (None: above 10 ms).
    pub p99_us: Option<u64>,
    pub max_us: u64,
    /// Points reached after their deadline had passed: the work of the step before overran.
    pub missed: u64,
}

impl PacingReport {
    /// `p50 X us, p99 Y us, max Z us` (the quantiles above 10 ms as `> 10000 us`).
    pub fn quantiles(&self) -> String {
        let us = |q: Option<u64>| q.map_or("> 10000 us".to_owned(), |v| format!("{v} us"));
        format!(
            "p50 {}, p99 {}, max {} us",
            us(self.p50_us),
            us(self.p99_us),
            self.max_us
        )
    }
}

impl std::fmt::Display for PacingReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "real time: {} steps, lateness {}; {} missed deadlines",
            self.points,
            self.quantiles(),
            self.missed
        )
    }
}
