//! What a real-time slave does when its inputs stop arriving (link lost, master crashed): hold
//! the last value for `hold`, then ramp each safe-valued input linearly to its safe value over
//! `ramp`, and after `stop` of silence stop stepping (ERROR_HANDLING).
//!
//! The value used for a tick is the one the ramp reaches by the *next* tick (silence + one
//! tick): the input is held over the step, so evaluated that way the safe value is in force
//! no later than `hold + ramp` after the last packet, not one tick after.

use std::time::Duration;

/// The fail-safe settings of a slave.
#[derive(Debug, Clone, PartialEq)]
pub struct FailSafe {
    pub hold: Duration,
    pub ramp: Duration,
    pub stop: Duration,
    /// (value reference, safe value) of the inputs that go to a safe value.
    pub safe_values: Vec<(u64, f64)>,
}

impl Default for FailSafe {
    /// The defaults of `qcar dcp-slave`: hold 3 ms, ramp 10 ms, stop after 100 ms.
    fn default() -> Self {
        Self {
            hold: Duration::from_millis(3),
            ramp: Duration::from_millis(10),
            stop: Duration::from_millis(100),
            safe_values: Vec::new(),
        }
    }
}

/// Where a silent input stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    /// Inputs arrive (or the silence is shorter than `hold`): use the last value.
    Hold,
    /// Ramping: this fraction (0..1) of the way from the last value to the safe value.
    Ramp(f64),
    /// At the safe value.
    Safe,
    /// Silent for `stop` or longer: stop stepping.
    Stop,
}

impl FailSafe {
    /// The phase after `silence` since the last input packet, for a tick of `tick`.
    pub fn phase(&self, silence: Duration, tick: Duration) -> Phase {
        if silence >= self.stop {
            return Phase::Stop;
        }
        let ahead = silence + tick;
        if ahead <= self.hold {
            return Phase::Hold;
        }
        let into = (ahead - self.hold).as_secs_f64();
        let ramp = self.ramp.as_secs_f64();
        if ramp <= 0.0 || into >= ramp {
            Phase::Safe
        } else {
            Phase::Ramp(into / ramp)
        }
    }

    /// The value of an input whose last received value is `last`, in `phase`.
    pub fn value(last: f64, safe: f64, phase: Phase) -> f64 {
        match phase {
            Phase::Hold => last,
            Phase::Ramp(fraction) => last + (safe - last) * fraction,
            Phase::Safe | Phase::Stop => safe,
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::panic)]
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn hold_then_a_linear_ramp_then_safe_then_stop() {
        let f = FailSafe::default();
        // At 1 kHz: the tick computed at silence s uses the value of s + 1 ms.
        assert_eq!(f.phase(Duration::ZERO, MS), Phase::Hold);
        assert_eq!(f.phase(2 * MS, MS), Phase::Hold);
        assert_eq!(f.phase(7 * MS, MS), Phase::Ramp(0.5));
        assert_eq!(f.phase(12 * MS, MS), Phase::Safe);
        assert_eq!(f.phase(99 * MS, MS), Phase::Safe);
        assert_eq!(f.phase(100 * MS, MS), Phase::Stop);
        assert_eq!(FailSafe::value(1000.0, 0.0, Phase::Ramp(0.25)), 750.0);
        assert_eq!(FailSafe::value(1000.0, 0.0, Phase::Hold), 1000.0);
        assert_eq!(FailSafe::value(1000.0, 0.0, Phase::Safe), 0.0);
    }

    #[test]
    fn the_safe_value_is_reached_within_hold_plus_ramp_whatever_the_tick_phase() {
        let f = FailSafe::default();
        // The last packet lands anywhere between two ticks: the first tick at the safe value
        // is less than hold + ramp = 13 ms after it.
        for offset_us in (0..1000).step_by(50) {
            let first_safe = (0..200)
                .map(|k| Duration::from_micros(k * 1000 + offset_us))
                .find(|&s| f.phase(s, MS) == Phase::Safe)
                .unwrap();
            assert!(first_safe <= 13 * MS, "{first_safe:?}");
            assert!(first_safe >= 12 * MS, "{first_safe:?}");
        }
    }
}
