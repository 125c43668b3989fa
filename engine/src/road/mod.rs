//! Built-in road sources: participants with two Real outputs, the road height `zr` (m) and its
//! rate `zr_dot` (m/s), and no inputs.
//!
//! Profiles are functions of time; distance-based ones (CSV by distance, ISO 8608) are driven at
//! a constant speed, x = speed * t. Conventions, chosen so the plant sees what it expects:
//! - Built-in shapes and the random road start at height 0 (the plant starts in equilibrium on
//!   the road height at t = 0); a table is taken as given.
//! - Edges (steps, pothole rims) take the value after the jump at the edge time itself: a step
//!   at t = 1 s shows in the value read at the communication point t = 1 s. A communication point
//!   within 1e-9 s per s of an edge counts as at the edge, since t = start + n*h is only correct
//!   to an ulp.
//! - `zr_dot` is the derivative of the continuous part: 0 across a jump (the jump's impulse is
//!   the plant's to apply from the height change, see physics.md).

mod iso8608;
mod table;

use serde::Deserialize;
use thiserror::Error;

use crate::participant::StepOutcome;
use crate::participant::{Direction, Participant, ParticipantError, Port, PortType, Snapshot};

pub use iso8608::{N0, RandomRoad, RandomRoadSpec, RoadClass};
pub use table::{Table, TableAxis};

/// A road that cannot be built from its parameters.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RoadError {
    #[error("{0}")]
    Parameter(String),
    #[error("{path}:{line}: {message}")]
    Csv {
        path: String,
        line: usize,
        message: String,
    },
}

/// A change of the road height at an instant.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// When, in s.
    pub time: f64,
    /// The signed change of height in m (+0.1 up, -0.1 down).
    pub height: f64,
}

/// The shape of a road as a function of time. In a file it is a table tagged on `kind`:
/// `kind = "steps"`, `steps = [{ time = 1.0, height = 0.1 }]`, and so on for each variant.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Profile {
    /// Steps, each adding its change from its time on.
    Steps { steps: Vec<Step> },
    /// A linear rise of `height` m over `duration` s from `start` s, then level.
    Ramp {
        start: f64,
        duration: f64,
        height: f64,
    },
    /// A raised-cosine bump of `height` m and `duration` s from `start` s:
    /// zr = height/2 * (1 - cos(2 pi (t - start)/duration)), smooth at both ends.
    Bump {
        start: f64,
        duration: f64,
        height: f64,
    },
    /// A sharp-edged hole `depth` m deep (positive) from `start` s for `duration` s.
    Pothole {
        start: f64,
        duration: f64,
        depth: f64,
    },
    /// Samples interpolated linearly, by time or by distance at a speed.
    #[serde(rename = "csv")]
    Table(Table),
    /// An ISO 8608 random road.
    #[serde(rename = "iso8608")]
    Random(RandomRoad),
}

/// Edge tolerance: see the module doc.
fn reached(time: f64, edge: f64) -> bool {
    time >= edge - 1e-9 * edge.abs().max(1.0)
}

impl Profile {
    /// Checks the parameters once, so evaluation never fails.
    pub fn validate(&self) -> Result<(), RoadError> {
        let finite = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(RoadError::Parameter(format!(
                    "{name} must be a finite number, not {v}"
                )))
            }
        };
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(RoadError::Parameter(format!(
                    "{name} must be positive, not {v}"
                )))
            }
        };
        match self {
            Profile::Steps { steps } => steps.iter().try_for_each(|s| {
                finite("a step's time (s)", s.time)?;
                finite("a step's height (m)", s.height)
            }),
            Profile::Ramp {
                start,
                duration,
                height,
            }
            | Profile::Bump {
                start,
                duration,
                height,
            }
            | Profile::Pothole {
                start,
                duration,
                depth: height,
            } => {
                finite("start (s)", *start)?;
                positive("duration (s)", *duration)?;
                finite("height (m)", *height)
            }
            Profile::Table(_) | Profile::Random(_) => Ok(()),
        }
    }

    /// Height in m at `time` s.
    pub fn height(&self, time: f64) -> f64 {
        match self {
            Profile::Steps { steps } => steps
                .iter()
                .filter(|s| reached(time, s.time))
                .fold(0.0, |sum, s| sum + s.height),
            Profile::Ramp {
                start,
                duration,
                height,
            } => height * ((time - start) / duration).clamp(0.0, 1.0),
            Profile::Bump {
                start,
                duration,
                height,
            } => {
                let phase = ((time - start) / duration).clamp(0.0, 1.0);
                height / 2.0 * (1.0 - (2.0 * std::f64::consts::PI * phase).cos())
            }
            Profile::Pothole {
                start,
                duration,
                depth,
            } => {
                let inside = reached(time, *start) && !reached(time, start + duration);
                if inside { -depth } else { 0.0 }
            }
            Profile::Table(table) => table.height(time),
            Profile::Random(road) => road.height(time),
        }
    }

    /// Rate of the height in m/s at `time` s (the continuous part; see the module doc). Out of
    /// line: inlined into a read of the height, the compiler computed a bump's sine on every
    /// read, whatever the profile.
    #[inline(never)]
    pub fn rate(&self, time: f64) -> f64 {
        match self {
            Profile::Steps { .. } | Profile::Pothole { .. } => 0.0,
            Profile::Ramp {
                start,
                duration,
                height,
            } => {
                let inside = time >= *start && time < start + duration;
                if inside { height / duration } else { 0.0 }
            }
            Profile::Bump {
                start,
                duration,
                height,
            } => {
                if time < *start || time > start + duration {
                    return 0.0;
                }
                let omega = 2.0 * std::f64::consts::PI / duration;
                height / 2.0 * omega * (omega * (time - start)).sin()
            }
            Profile::Table(table) => table.rate(time),
            Profile::Random(road) => road.rate(time),
        }
    }
}

/// Reference of the `zr` output.
pub const ZR: u32 = 0;
/// Reference of the `zr_dot` output.
pub const ZR_DOT: u32 = 1;

/// The unit of each output, for tools that label results (`qcar plot`).
pub const UNITS: [(&str, &str); 2] = [("zr", "m"), ("zr_dot", "m/s")];

/// A road source participant.
#[derive(Debug, Clone)]
pub struct Road {
    name: String,
    profile: Profile,
    ports: Vec<Port>,
    time: f64,
}

impl Road {
    pub fn new(name: &str, profile: Profile) -> Result<Self, RoadError> {
        profile.validate()?;
        let output = |name: &str, reference| Port {
            name: name.to_owned(),
            direction: Direction::Output,
            kind: PortType::Real,
            reference,
            feedthrough: Some(Vec::new()),
        };
        Ok(Self {
            name: name.to_owned(),
            profile,
            ports: vec![output("zr", ZR), output("zr_dot", ZR_DOT)],
            time: 0.0,
        })
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    fn unknown(&self, kind: PortType, reference: u32) -> ParticipantError {
        ParticipantError::UnknownReference {
            participant: self.name.clone(),
            kind,
            reference,
        }
    }

    fn refuse_any(&self, kind: PortType, refs: &[u32]) -> Result<(), ParticipantError> {
        match refs.first() {
            Some(&r) => Err(self.unknown(kind, r)),
            None => Ok(()),
        }
    }
}

impl Participant for Road {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(&mut self, start: f64, _stop: Option<f64>) -> Result<(), ParticipantError> {
        self.time = start;
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], _values: &[f64]) -> Result<(), ParticipantError> {
        self.refuse_any(PortType::Real, refs)
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        for (&r, value) in refs.iter().zip(values.iter_mut()) {
            *value = match r {
                ZR => self.profile.height(self.time),
                ZR_DOT => self.profile.rate(self.time),
                _ => return Err(self.unknown(PortType::Real, r)),
            };
        }
        Ok(())
    }

    fn set_integer(&mut self, refs: &[u32], _: &[i32]) -> Result<(), ParticipantError> {
        self.refuse_any(PortType::Integer, refs)
    }

    fn get_integer(&mut self, refs: &[u32], _: &mut [i32]) -> Result<(), ParticipantError> {
        self.refuse_any(PortType::Integer, refs)
    }

    fn set_boolean(&mut self, refs: &[u32], _: &[bool]) -> Result<(), ParticipantError> {
        self.refuse_any(PortType::Boolean, refs)
    }

    fn get_boolean(&mut self, refs: &[u32], _: &mut [bool]) -> Result<(), ParticipantError> {
        self.refuse_any(PortType::Boolean, refs)
    }

    /// The road keeps the FMUs' clock, `time + step`, rather than the grid's time of the next
    /// point (which an input table samples): the two differ by an ulp now and then, and the
    /// results of every experiment so far are defined on this clock.
    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.time = time + step;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        Ok(())
    }

    fn can_save_state(&self) -> bool {
        true
    }

    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        Ok(Snapshot(self.time.to_le_bytes().to_vec()))
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        let bytes: [u8; 8] =
            snapshot
                .0
                .as_slice()
                .try_into()
                .map_err(|_| ParticipantError::Other {
                    participant: self.name.clone(),
                    message: format!("a road snapshot has 8 bytes, not {}", snapshot.0.len()),
                })?;
        self.time = f64::from_le_bytes(bytes);
        Ok(())
    }
}
