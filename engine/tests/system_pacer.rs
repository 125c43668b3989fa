//! The real-time pacer on a fake clock: deadlines are absolute, so a late point does not delay
//! the ones after it, and the statistics say how late each point started.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod system_mocks;

use std::cell::Cell;
use std::rc::Rc;
use std::time::Duration;

use engine::algorithm::{self, Method, Settings};
use engine::pacer::{Clock, Pacer};
use engine::system::System;
use system_mocks::first_order;

/// Wall time that moves only when someone sleeps or works; every sleep oversleeps a little.
struct FakeClock {
    now: Rc<Cell<Duration>>,
    oversleep: Duration,
}

impl Clock for FakeClock {
    fn now(&self) -> Duration {
        self.now.get()
    }

    fn sleep_until(&mut self, deadline: Duration) {
        if deadline > self.now.get() {
            self.now.set(deadline + self.oversleep);
        }
    }
}

const US: Duration = Duration::from_micros(1);

/// 100 steps of 1 ms; each step works 300 us of wall time, the one from `slow_at` 2500 us.
fn paced_run(factor: f64, slow_at: Option<f64>) -> (engine::pacer::PacingReport, Duration) {
    let now = Rc::new(Cell::new(Duration::from_secs(7)));
    let clock = FakeClock {
        now: now.clone(),
        oversleep: 50 * US,
    };
    let mut lag = first_order("lag", 1.0, 1.0, 0.0);
    let worked = now.clone();
    let time = Rc::new(Cell::new(0.0));
    let stepped = time.clone();
    lag.advance = Box::new(move |_, _, h| {
        let slow = slow_at.is_some_and(|t| (stepped.get() - t).abs() < 1e-9);
        worked.set(worked.get() + if slow { 2500 * US } else { 300 * US });
        stepped.set(stepped.get() + h);
    });
    let mut system = System::new();
    system.add(Box::new(lag)).unwrap();
    let mut pacer = Pacer::with_clock(clock, factor).unwrap();
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 0.1, 1e-3);
    algorithm::run_paced(&mut system, &settings, &mut [], &mut pacer).unwrap();
    (pacer.report(), now.get() - Duration::from_secs(7))
}

#[test]
fn every_point_starts_at_its_deadline() {
    let (report, wall) = paced_run(1.0, None);
    assert_eq!(report.points, 100);
    assert_eq!((report.p50_us, report.p99_us), (Some(50), Some(50)));
    assert_eq!((report.max_us, report.missed), (50, 0));
    // The last point (t = 0.1 s) starts at 100 ms + 50 us; its work is not stepped.
    assert_eq!(wall, Duration::from_millis(100) + 50 * US);
}

#[test]
fn a_late_point_does_not_delay_the_ones_after_it() {
    let (report, wall) = paced_run(1.0, Some(0.02));
    // The step from 20 ms ends at 22.55 ms: the points of 21, 22 and 23 ms arrive late
    // (1550, 850 and 150 us), the one of 24 ms is on time again.
    assert_eq!(report.missed, 3);
    assert_eq!(report.max_us, 1550);
    assert_eq!((report.p50_us, report.p99_us), (Some(50), Some(850)));
    assert_eq!(wall, Duration::from_millis(100) + 50 * US);
}

#[test]
fn the_factor_scales_the_deadlines() {
    // Twice as fast as the clock: 100 points of 0.5 ms wall, each step still works 300 us.
    let (report, wall) = paced_run(2.0, None);
    assert_eq!((report.missed, report.max_us), (0, 50));
    assert_eq!(wall, Duration::from_millis(50) + 50 * US);
    assert!(Pacer::real_time(0.0).is_err());
    assert!(Pacer::real_time(f64::NAN).is_err());
}
