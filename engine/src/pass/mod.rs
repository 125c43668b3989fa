//! A vehicle's pass over a road: a participant that records an estimated road height and its
//! standard deviation along the road during a run and, at the end, uploads them to the road map
//! as one pass, through the one client of the file and the server (`roadmap::connect`).
//!
//! Inputs: `height` (m) and `sigma` (m) the estimate; `time` (s) the instant the estimate is
//! for, read when `sample_time = "input"` (a fixed-lag smoother's `zr_smoothed_time`); `position`
//! (m along the road), read when `position = "input"`. Otherwise the sample is for the
//! communication point and its position is `speed * (t - t0)`. A sample is recorded whenever its
//! time advances, from `skip` s after the start on, if its height is finite and its sigma
//! positive. Every position gets the GNSS error of the pass: `gnss_offset` m, or one draw of
//! `gnss_sigma` m from seed `gnss_seed`.
//!
//! At the end of a run that reached its stop time, the profile is laid on a uniform grid of its
//! mean spacing, high-passed ([`high_pass`], cutoff `high_pass` m) so that its unobservable
//! absolute height does not reach the map, and uploaded; the receipt (status, offset found,
//! confidence) is printed on stderr. The engine knows no quarter car: any height signal will do.

pub mod high_pass;
mod upload;

use serde::Deserialize;
use thiserror::Error;

use crate::spec_value::{BadValue, require};

use crate::participant::{Direction, Participant, ParticipantError, Port, PortType, StepOutcome};

pub use upload::profile_for_upload;

/// Where the positions of the samples come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PositionSource {
    /// `speed * (t - t0)`, t the sample's time.
    #[default]
    Speed,
    /// The input `position`, m.
    Input,
}

/// Where the time of a sample comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeSource {
    /// The communication point.
    #[default]
    Clock,
    /// The input `time`, s (the estimate is for an earlier instant, as a smoother's is).
    Input,
}

/// A `pass` participant as an experiment file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassSpec {
    /// The map: a file (`map.sqlite`, made if missing) or a server (`http://127.0.0.1:8608`).
    pub map: String,
    /// The road's id in the map.
    pub road_id: String,
    /// The vehicle's id in the map.
    pub vehicle_id: String,
    /// The driving speed, m/s: the positions with `position = "speed"`, and the pass's speed.
    pub speed: f64,
    #[serde(default)]
    pub position: PositionSource,
    #[serde(default)]
    pub sample_time: TimeSource,
    /// A GNSS error of the whole pass, m.
    pub gnss_offset: Option<f64>,
    /// Or a random one: standard deviation, m, and seed.
    pub gnss_sigma: Option<f64>,
    pub gnss_seed: Option<u64>,
    /// The cutoff wavelength of the high-pass before upload, m; 0 uploads the estimate as it is.
    #[serde(default = "default_high_pass")]
    pub high_pass: f64,
    /// Seconds after the start not recorded (the estimator settling), s.
    #[serde(default)]
    pub skip: f64,
    /// When the pass started, s since 1970 (the pass's `time`); default: the wall clock at the
    /// start of the run.
    pub started: Option<f64>,
}

/// 20 m: 1 Hz at 20 m/s, above the 0.5 Hz below which an estimate from the suspension's sensors
/// drifts, below the wheel's and the body's wavelengths at any road speed.
fn default_high_pass() -> f64 {
    20.0
}

/// A pass description that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PassSpecError {
    #[error(transparent)]
    Value(#[from] BadValue),
    #[error(
        "give the GNSS error as `gnss_offset` (m) or as `gnss_sigma` (m) with `gnss_seed`, not both"
    )]
    BothGnss,
    #[error(
        "`gnss_sigma` needs a `gnss_seed` (the draw is reproducible), and `gnss_seed` a `gnss_sigma`"
    )]
    GnssSeed,
}

impl PassSpec {
    /// Checks every value, so recording never fails on them.
    pub fn validate(&self) -> Result<(), PassSpecError> {
        require("speed", self.speed, "m/s", self.speed > 0.0, "must be > 0")?;
        require(
            "high_pass",
            self.high_pass,
            "m",
            self.high_pass >= 0.0,
            "must be >= 0 (0: none)",
        )?;
        require("skip", self.skip, "s", self.skip >= 0.0, "must be >= 0")?;
        if let Some(offset) = self.gnss_offset {
            require("gnss_offset", offset, "m", true, "must be finite")?;
        }
        if let Some(sigma) = self.gnss_sigma {
            require("gnss_sigma", sigma, "m", sigma >= 0.0, "must be >= 0")?;
        }
        if let Some(started) = self.started {
            require("started", started, "s", started >= 0.0, "must be >= 0")?;
        }
        match (self.gnss_offset, self.gnss_sigma, self.gnss_seed) {
            (Some(_), Some(_), _) | (Some(_), None, Some(_)) => Err(PassSpecError::BothGnss),
            (None, Some(_), None) | (None, None, Some(_)) => Err(PassSpecError::GnssSeed),
            _ => Ok(()),
        }
    }

    /// The GNSS error of the pass, m.
    pub fn gnss_error(&self) -> f64 {
        match (self.gnss_offset, self.gnss_sigma, self.gnss_seed) {
            (Some(offset), _, _) => offset,
            (None, Some(sigma), Some(seed)) => sigma * crate::sensors::standard_normal(seed, 0, 0),
            _ => 0.0,
        }
    }
}

/// The samples recorded so far: positions (m, with the GNSS error), heights and sigmas (m).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recorded {
    pub positions: Vec<f64>,
    pub heights: Vec<f64>,
    pub sigmas: Vec<f64>,
    /// Samples left out: a height not finite or a sigma not positive, or a position not after
    /// the last.
    pub dropped: u64,
}

const HEIGHT: u32 = 0;
const SIGMA: u32 = 1;
const TIME: u32 = 2;
const POSITION: u32 = 3;

/// The participant (see the module's documentation).
pub struct PassRecorder {
    name: String,
    spec: PassSpec,
    ports: Vec<Port>,
    inputs: [f64; 4],
    start: f64,
    stop: Option<f64>,
    /// Where the last step ended and how long it was, s.
    reached: f64,
    last_step: f64,
    last_time: Option<f64>,
    gnss_error: f64,
    started: f64,
    recorded: Recorded,
}

impl std::fmt::Debug for PassRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PassRecorder")
            .field("name", &self.name)
            .field("map", &self.spec.map)
            .field("samples", &self.recorded.positions.len())
            .finish()
    }
}

impl PassRecorder {
    /// A recorder of `spec`; the map is opened at the end of the run, to upload (so describing
    /// an experiment, an SSP export, makes no map file).
    pub fn new(name: &str, spec: PassSpec) -> Self {
        let input = |name: &str, reference| Port {
            name: name.to_owned(),
            direction: Direction::Input,
            kind: PortType::Real,
            reference,
            feedthrough: None,
        };
        Self {
            name: name.to_owned(),
            ports: vec![
                input("height", HEIGHT),
                input("sigma", SIGMA),
                input("time", TIME),
                input("position", POSITION),
            ],
            gnss_error: spec.gnss_error(),
            spec,
            inputs: [0.0; 4],
            start: 0.0,
            stop: None,
            reached: 0.0,
            last_step: 0.0,
            last_time: None,
            started: 0.0,
            recorded: Recorded::default(),
        }
    }

    /// What has been recorded.
    pub fn recorded(&self) -> &Recorded {
        &self.recorded
    }

    /// The GNSS error of this pass, m.
    pub fn gnss_error(&self) -> f64 {
        self.gnss_error
    }

    /// Records the inputs as they are at communication point `now`.
    fn record(&mut self, now: f64) {
        let time = match self.spec.sample_time {
            TimeSource::Clock => now,
            TimeSource::Input => self.inputs[TIME as usize],
        };
        if !time.is_finite() || time < self.start + self.spec.skip {
            return;
        }
        if self.last_time.is_some_and(|last| time <= last) {
            return;
        }
        self.last_time = Some(time);
        let position = match self.spec.position {
            PositionSource::Speed => self.spec.speed * (time - self.start),
            PositionSource::Input => self.inputs[POSITION as usize],
        } + self.gnss_error;
        let (height, sigma) = (self.inputs[HEIGHT as usize], self.inputs[SIGMA as usize]);
        let after_last = self.recorded.positions.last().is_none_or(|&p| position > p);
        let usable = height.is_finite() && sigma.is_finite() && sigma > 0.0;
        if !(usable && position.is_finite() && after_last) {
            self.recorded.dropped += 1;
            return;
        }
        self.recorded.positions.push(position);
        self.recorded.heights.push(height);
        self.recorded.sigmas.push(sigma);
    }

    fn error(&self, message: String) -> ParticipantError {
        ParticipantError::Other {
            participant: self.name.clone(),
            message,
        }
    }

    fn refuse(&self, kind: PortType, refs: &[u32]) -> Result<(), ParticipantError> {
        match refs.first() {
            None => Ok(()),
            Some(&reference) => Err(ParticipantError::UnknownReference {
                participant: self.name.clone(),
                kind,
                reference,
            }),
        }
    }

    /// Whether the run got to its stop time (a run that failed on the way uploads nothing).
    fn finished(&self) -> bool {
        self.stop
            .is_none_or(|stop| self.reached >= stop - 0.5 * self.last_step.max(1e-12))
    }
}

impl Participant for PassRecorder {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(&mut self, start: f64, stop: Option<f64>) -> Result<(), ParticipantError> {
        self.start = start;
        self.stop = stop;
        self.reached = start;
        self.last_time = None;
        self.recorded = Recorded::default();
        self.started = self.spec.started.unwrap_or_else(upload::wall_clock);
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        for (&r, &value) in refs.iter().zip(values) {
            match self.inputs.get_mut(r as usize) {
                Some(input) => *input = value,
                None => return self.refuse(PortType::Real, &[r]),
            }
        }
        Ok(())
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        for (&r, value) in refs.iter().zip(values.iter_mut()) {
            match self.inputs.get(r as usize) {
                Some(&input) => *value = input,
                None => return self.refuse(PortType::Real, &[r]),
            }
        }
        Ok(())
    }

    fn set_integer(&mut self, refs: &[u32], _: &[i32]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Integer, refs)
    }

    fn get_integer(&mut self, refs: &[u32], _: &mut [i32]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Integer, refs)
    }

    fn set_boolean(&mut self, refs: &[u32], _: &[bool]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Boolean, refs)
    }

    fn get_boolean(&mut self, refs: &[u32], _: &mut [bool]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Boolean, refs)
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.record(time);
        self.reached = time + step;
        self.last_step = step;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        if !self.finished() {
            crate::pass::upload::note(&format!(
                "{}: the run ended at t = {} s, before its stop time: nothing uploaded",
                self.name, self.reached
            ));
            return Ok(());
        }
        let receipt = upload::upload(self).map_err(|message| self.error(message))?;
        upload::note(&receipt);
        Ok(())
    }
}
