//! One communication step: exact propagation over sub-intervals, with the events inside located
//! and the solution restarted in the new mode from the event state.

use thiserror::Error;

use super::events::{Event, SwitchRows, kinds_between, locate_crossing};
use super::exact::{Derived, advance};
use super::mode::{Aug, AugVector, Mode};
use super::servo::{Cylinder, servo_mode_at};

/// More mode switches than this in one step means a chattering (Zeno) contact: refused rather
/// than looping forever.
pub const MAX_SWITCHES_PER_STEP: u32 = 10_000;

/// More sub-intervals than this in one step is a step far outside any co-simulation's range.
pub const MAX_SUBINTERVALS: f64 = 1e9;

/// A step the plant refuses; the plant's state is left unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepError {
    /// The step size must be finite and > 0.
    #[error("step size h = {h} must be finite and > 0")]
    InvalidStep {
        /// The rejected step size.
        h: f64,
    },
    /// The step is so long that the event search would not end in reasonable time.
    #[error("step size h = {h} s is too long (more than 1e9 event-search sub-intervals)")]
    TooLong {
        /// The rejected step size.
        h: f64,
    },
    /// The contact chattered: too many switches in one step.
    #[error("more than {MAX_SWITCHES_PER_STEP} mode switches in one step near t = {time} s")]
    Chattering {
        /// Time of the last switch found.
        time: f64,
    },
}

/// The running state of one step.
#[derive(Debug, Clone)]
pub struct Run {
    /// Augmented vector at the current instant.
    pub y: AugVector,
    /// Current mode.
    pub mode: Mode,
    /// Time spent airborne in this step, s.
    pub airborne: f64,
    /// Mode switches in this step.
    pub events: u32,
    /// Switching-function crossings handled in this step (switches or not).
    pub crossings: u32,
    /// The last switch of the step.
    pub last_event: Option<Event>,
}

impl Derived {
    /// The mode consistent with `y` just after the current instant (ties resolved by the
    /// derivatives in `current`, which are those of every adjacent mode on the boundary since the
    /// clipped force is zero there, and the servos' rates are continuous across their pieces).
    pub fn mode_at(&self, y: &AugVector, current: Mode) -> Mode {
        let table = self.table(current);
        let mut mode = Mode::LINEAR;
        if self.watched.contains(&true) {
            let f = table.switch_f * y;
            let side = |k: usize| {
                let rows = &table.switches[k];
                sign_of(f[k], (rows.d1 * y)[0], || (rows.d2 * y)[0])
            };
            let [gap_watched, _, spring_watched] = self.watched;
            mode.contact = !gap_watched || (side(0) > 0 && side(1) > 0);
            mode.seated = !spring_watched || side(2) >= 0;
        }
        let p = self.params();
        if let Some(s) = p.actuator_servo() {
            mode.actuator = servo_mode_at(&s, Cylinder::Actuator, y, &table.m);
        }
        if let Some(s) = p.pan_servo() {
            mode.pan = servo_mode_at(&s, Cylinder::Pan, y, &table.m);
        }
        mode
    }

    /// Advances `run` over one sub-interval of length `dt` starting at time `t_start`.
    pub fn advance_subinterval(
        &mut self,
        run: &mut Run,
        dt: f64,
        t_start: f64,
        on_event: &mut dyn FnMut(&Event),
    ) -> Result<(), StepError> {
        let mut done = 0.0;
        loop {
            let len = dt - done;
            let y_end = if done == 0.0 {
                advance(self.cached(run.mode, dt), &run.y, len)
            } else {
                advance(&self.fresh(run.mode, len), &run.y, len)
            };
            let Some(tau) = self.first_crossing(run.mode, &run.y, &y_end, len) else {
                if !run.mode.contact {
                    run.airborne += len;
                }
                run.y = y_end;
                return Ok(());
            };
            let y_event = if tau >= len {
                y_end
            } else {
                advance(&self.fresh(run.mode, tau), &run.y, tau)
            };
            if !run.mode.contact {
                run.airborne += tau.min(len);
            }
            done = if tau >= len { dt } else { done + tau };
            self.switch(run, y_event, t_start + done, on_event)?;
            if done >= dt {
                return Ok(());
            }
        }
    }

    /// Restarts `run` in the mode consistent with `y` at `time`, reporting the switches.
    fn switch(
        &self,
        run: &mut Run,
        y: AugVector,
        time: f64,
        on_event: &mut dyn FnMut(&Event),
    ) -> Result<(), StepError> {
        let new_mode = self.mode_at(&y, run.mode);
        for kind in kinds_between(run.mode, new_mode) {
            let event = event_at(time, kind, &y);
            on_event(&event);
            run.events += 1;
            run.last_event = Some(event);
        }
        run.mode = new_mode;
        run.y = y;
        run.crossings += 1;
        if run.crossings > MAX_SWITCHES_PER_STEP {
            return Err(StepError::Chattering { time });
        }
        Ok(())
    }

    /// The earliest local time in `(0, len]` just past a sign change of a watched switching
    /// function (the car's, then the servos'), given the exact solution `y0 -> y1` in `mode`.
    fn first_crossing(&self, mode: Mode, y0: &AugVector, y1: &AugVector, len: f64) -> Option<f64> {
        let car = self.watched.contains(&true);
        if !car && self.servo_watched.iter().all(|w| !w) {
            return None;
        }
        let mut earliest: Option<f64> = None;
        let table = self.table(mode);
        if car {
            let (f0, f1) = (table.switch_f * y0, table.switch_f * y1);
            let (d0, d1) = (table.switch_d1 * y0, table.switch_d1 * y1);
            for (k, rows) in table.switches.iter().enumerate() {
                if self.watched[k] {
                    let ends = Ends {
                        f0: f0[k],
                        f1: f1[k],
                        d0: d0[k],
                        d1: d1[k],
                    };
                    self.crossing(mode, rows, y0, len, ends, &mut earliest);
                }
            }
        }
        if let Some(servo) = &table.servo {
            let (f0, f1) = (servo.switch_f * y0, servo.switch_f * y1);
            let (d0, d1) = (servo.switch_d1 * y0, servo.switch_d1 * y1);
            for (k, rows) in servo.switches.iter().enumerate() {
                if self.servo_watched[k] {
                    let ends = Ends {
                        f0: f0[k],
                        f1: f1[k],
                        d0: d0[k],
                        d1: d1[k],
                    };
                    self.crossing(mode, rows, y0, len, ends, &mut earliest);
                }
            }
        }
        earliest
    }

    /// Lowers `earliest` to the crossing of one switching function (rows `rows`, values and
    /// slopes at the ends `ends` of the interval) if it has one before it.
    #[inline(always)]
    fn crossing(
        &self,
        mode: Mode,
        rows: &SwitchRows,
        y0: &AugVector,
        len: f64,
        ends: Ends,
        earliest: &mut Option<f64>,
    ) {
        let side = sign_of(ends.f0, ends.d0, || (rows.d2 * y0)[0]);
        if side == 0 {
            return;
        }
        let s = f64::from(side);
        let crossed_by = if s * ends.f1 <= 0.0 {
            Some(len)
        } else if grazing_candidate(s, ends.f0, ends.d0, ends.d1, len) {
            self.grazing_crossing(mode, rows, y0, len, side)
        } else {
            None
        };
        let Some(mut hi) = crossed_by else { return };
        if let Some(e) = *earliest {
            // Only a crossing before the earliest one found so far matters.
            if hi > e {
                if s * self.value_at(mode, &rows.f, &rows.d1, y0, e).0 > 0.0 {
                    return;
                }
                hi = e;
            }
        }
        let tau = locate_crossing(
            |t| self.value_at(mode, &rows.f, &rows.d1, y0, t),
            0.0,
            hi,
            side,
        );
        *earliest = Some(earliest.map_or(tau, |e| e.min(tau)));
    }

    /// A crossing hidden between two values of the same sign: the function turns inside the
    /// interval and its extremum lies beyond zero. Returns a time at which it is past zero.
    fn grazing_crossing(
        &self,
        mode: Mode,
        rows: &SwitchRows,
        y0: &AugVector,
        len: f64,
        side: i8,
    ) -> Option<f64> {
        let s = f64::from(side);
        let t_ext = locate_crossing(
            |t| self.value_at(mode, &rows.d1, &rows.d2, y0, t),
            0.0,
            len,
            -side,
        );
        (s * self.value_at(mode, &rows.f, &rows.d1, y0, t_ext).0 <= 0.0).then_some(t_ext)
    }

    /// `(row * y(t), slope * y(t))` on the exact solution from `y0` in `mode`: a function and
    /// its time derivative.
    fn value_at(
        &self,
        mode: Mode,
        row: &super::mode::AugRow,
        slope: &super::mode::AugRow,
        y0: &AugVector,
        t: f64,
    ) -> (f64, f64) {
        let y = advance(&self.fresh(mode, t), y0, t);
        ((row * y)[0], (slope * y)[0])
    }
}

/// A switching function's values and slopes at both ends of an interval.
#[derive(Debug, Clone, Copy)]
struct Ends {
    f0: f64,
    f1: f64,
    d0: f64,
    d1: f64,
}

/// The sign just after the instant: of the value, else of the slope, else of the curvature.
pub fn sign_of(f: f64, d: f64, curvature: impl FnOnce() -> f64) -> i8 {
    let sign = |v: f64| {
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    match (sign(f), sign(d)) {
        (0, 0) => sign(curvature()),
        (0, s) | (s, _) => s,
    }
}

/// Whether a function on side `s` (value `f0`, end slopes `d0`, `d1`) may dip past zero inside
/// the interval: it must turn (slope towards zero at the start, away at the end), and the
/// extremum estimated with a linear slope must come within the estimate's own depth of zero.
/// The estimate is good to ~1% over a sub-interval (0.1 rad of the fastest mode), so the margin
/// of a factor two only screens out the many extrema far from zero.
fn grazing_candidate(s: f64, f0: f64, d0: f64, d1: f64, len: f64) -> bool {
    if s * d0 >= 0.0 || s * d1 <= 0.0 {
        return false;
    }
    let tau_est = len * d0 / (d0 - d1);
    let drop = -0.5 * s * d0 * tau_est;
    s * f0 <= 2.0 * drop
}

/// The event record of a switch at `time` in augmented state `y`.
pub fn event_at(time: f64, kind: super::events::EventKind, y: &AugVector) -> Event {
    Event {
        time,
        kind,
        zs: y[Aug::ZS],
        zu: y[Aug::ZU],
        zs_dot: y[Aug::VS],
        zu_dot: y[Aug::VU],
    }
}
