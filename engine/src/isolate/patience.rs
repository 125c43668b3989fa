//! How one side of the channel waits for the other's message: a short spin, then a few
//! `sched_yield`s, then a futex sleep. What each phase costs was measured with
//! `cargo xtask bench --only isolate` and `scripts/isolate_rounds.py` (BENCHMARKS.md, "Isolated
//! FMUs"):
//!
//! - A spin answers in a cache line's trip between cores, but only when the other side is on a
//!   CPU of its own; otherwise it burns CPU time until the scheduler takes it away. With both
//!   FMUs isolated there are three processes (qcar and two children), and on a 2-core machine
//!   one of them is always off a CPU: so a side spins only when the machine has more cores than
//!   there are isolated children alive in this `qcar` (each child and qcar could then have one),
//!   and stops spinning (for a while) when spins keep missing, as they do when other work shares
//!   the cores.
//! - A yield gives the CPU to whoever is runnable on it, which is, on a busy or a small machine,
//!   often the other side itself: the hand-over is then one system call and one context switch,
//!   cheaper than a futex sleep and wake-up (two system calls each side, and an inter-processor
//!   wake-up when the other side sleeps on another core).
//! - The futex sleep is the last resort for a long call (an FMU step that takes milliseconds), so
//!   an idle side costs nothing.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// The longest spin, and the shortest before spinning is switched off.
pub const SPIN_MAX: Duration = Duration::from_micros(20);
const SPIN_MIN: Duration = Duration::from_micros(1);
/// Waits without a spin after spinning was switched off, before it is tried again.
const SPIN_PAUSE: u32 = 1000;
/// Yields before the futex sleep.
pub const YIELDS: u32 = 50;

/// Overrides the spin rule, in µs (0: never spin): for a machine with cores to spare, or to
/// measure. Read by qcar, which tells its children.
pub const SPIN_VARIABLE: &str = "QCAR_ISOLATE_SPIN_US";
/// Overrides [`YIELDS`] (0: sleep at once), in both processes (the children inherit it).
pub const YIELDS_VARIABLE: &str = "QCAR_ISOLATE_YIELDS";

/// A whole number from the environment variable `name`, if it holds one.
pub fn setting(name: &str) -> Option<u64> {
    std::env::var(name).ok()?.trim().parse().ok()
}

/// One side's waiting habits, adapted after each wait.
#[derive(Debug)]
pub struct Patience {
    /// How long to spin now: doubled when an answer came while spinning, halved when it did not.
    spin: Cell<Duration>,
    /// Waits left before spinning is tried again, once it was switched off.
    paused: Cell<u32>,
    yields: u32,
}

impl Default for Patience {
    fn default() -> Self {
        Self {
            spin: Cell::new(SPIN_MIN),
            paused: Cell::new(0),
            yields: setting(YIELDS_VARIABLE)
                .and_then(|n| u32::try_from(n).ok())
                .unwrap_or(YIELDS),
        }
    }
}

/// How a wait ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Waited {
    /// The message came.
    Arrived,
    /// It did not come while spinning and yielding: sleep on the futex.
    Sleep,
}

impl Patience {
    /// Spins (when `may_spin` and spinning pays here) and yields until `arrived`; says whether
    /// to sleep.
    pub fn wait(&self, may_spin: Option<Duration>, arrived: impl Fn() -> bool) -> Waited {
        if let Some(max) = may_spin
            && self.spin_allowed()
            && self.spin_for(max, &arrived)
        {
            return Waited::Arrived;
        }
        for _ in 0..self.yields {
            if arrived() {
                return Waited::Arrived;
            }
            std::thread::yield_now();
        }
        match arrived() {
            true => Waited::Arrived,
            false => Waited::Sleep,
        }
    }

    fn spin_allowed(&self) -> bool {
        match self.paused.get() {
            0 => true,
            left => {
                self.paused.set(left - 1);
                if left == 1 {
                    self.spin.set(SPIN_MIN);
                }
                false
            }
        }
    }

    /// Spins at most the current budget; adapts it.
    fn spin_for(&self, max: Duration, arrived: &impl Fn() -> bool) -> bool {
        let budget = self.spin.get().min(max);
        let start = Instant::now();
        let mut spins = 0u32;
        loop {
            if arrived() {
                self.spin.set((budget * 2).min(max));
                return true;
            }
            std::hint::spin_loop();
            spins += 1;
            if spins.is_multiple_of(16) && start.elapsed() > budget {
                break;
            }
        }
        let half = budget / 2;
        if half < SPIN_MIN {
            self.paused.set(SPIN_PAUSE);
        } else {
            self.spin.set(half);
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default habits, whatever QCAR_ISOLATE_YIELDS says.
    fn patience() -> Patience {
        Patience {
            yields: YIELDS,
            ..Patience::default()
        }
    }

    /// A message that comes at the `n`-th look (never if None), counting the looks.
    fn after(n: Option<u32>, looks: &Cell<u32>) -> impl Fn() -> bool + '_ {
        move || {
            looks.set(looks.get() + 1);
            n.is_some_and(|n| looks.get() >= n)
        }
    }

    #[test]
    fn a_message_already_there_is_taken_at_the_first_look() {
        let looks = Cell::new(0);
        let waited = patience().wait(Some(SPIN_MAX), after(Some(1), &looks));
        assert_eq!(waited, Waited::Arrived);
        assert_eq!(looks.get(), 1);
    }

    #[test]
    fn without_spin_a_side_looks_once_per_yield_then_sleeps() {
        let patience = patience();
        let looks = Cell::new(0);
        let waited = patience.wait(None, after(None, &looks));
        assert_eq!(waited, Waited::Sleep);
        assert_eq!(looks.get(), patience.yields + 1);
    }

    #[test]
    fn a_message_during_the_yields_ends_the_wait() {
        let looks = Cell::new(0);
        let waited = patience().wait(None, after(Some(7), &looks));
        assert_eq!(waited, Waited::Arrived);
        assert_eq!(looks.get(), 7);
    }

    #[test]
    fn an_answer_while_spinning_doubles_the_spin_up_to_the_limit() {
        let patience = patience();
        let looks = Cell::new(0);
        assert_eq!(
            patience.wait(Some(SPIN_MAX), after(Some(3), &looks)),
            Waited::Arrived
        );
        assert_eq!(patience.spin.get(), SPIN_MIN * 2);
        for _ in 0..10 {
            looks.set(0);
            patience.wait(Some(SPIN_MAX), after(Some(3), &looks));
        }
        assert_eq!(patience.spin.get(), SPIN_MAX);
    }

    #[test]
    fn spins_that_miss_switch_spinning_off_for_a_while() {
        let patience = patience();
        let looks = Cell::new(0);
        // The shortest spin misses: spinning is off for the next SPIN_PAUSE waits, each of which
        // looks only once per yield.
        assert_eq!(
            patience.wait(Some(SPIN_MAX), after(None, &looks)),
            Waited::Sleep
        );
        let without_spin = patience.yields + 1;
        assert!(looks.get() > without_spin, "it spun first");
        for _ in 0..SPIN_PAUSE {
            looks.set(0);
            patience.wait(Some(SPIN_MAX), after(None, &looks));
            assert_eq!(looks.get(), without_spin);
        }
        // Then it is tried again, from the shortest spin.
        looks.set(0);
        patience.wait(Some(SPIN_MAX), after(None, &looks));
        assert!(looks.get() > without_spin);
    }
}
