//! A vehicle reading the road ahead from the road map: a participant that, at the vehicle's
//! position, outputs the map's heights at `ahead` points spaced `spacing` s of driving apart
//! and a confidence in them, through the one client of the file and the server
//! (`roadmap::connect`).
//!
//! The position is `speed * (t - t0)` plus a GNSS error ([`gnss`]: a bias and a random walk, m,
//! seeded). With `align`, the vehicle also corrects it from the road it feels ([`follow`]): its
//! input `height` (a real-time estimate of the road under the wheel) over the last stretch is
//! aligned to the map as the map aligns passes, and the correlation found is the alignment's
//! confidence. The outputs are `<prefix>0 .. <prefix>{ahead-1}` (m; `_0` at the vehicle) and
//! `<confidence>` (0..1, see [`lookahead::MapView::ahead`]): 0 where the map has no data, before
//! the first alignment and after a weak one. The engine knows no quarter car: the names, the
//! count and the spacing are the experiment's.
//!
//! The map is read once, when the run starts (one profile request), so a pass uploaded by
//! another participant of the same run at its end does not change what this run saw.

pub mod follow;
pub mod gnss;
pub mod lookahead;

use serde::Deserialize;
use thiserror::Error;

use crate::spec_value::{BadValue, require};

use crate::participant::{Direction, Participant, ParticipantError, Port, PortType, StepOutcome};
use follow::{FollowSpec, Follower};
use gnss::Gnss;
use lookahead::MapView;

/// A `map` participant as an experiment file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// The map: a file (`map.sqlite`) or a server (`http://127.0.0.1:8608`).
    pub map: String,
    pub road_id: String,
    /// m/s: the position is speed * (t - t0) (+ the GNSS error).
    pub speed: f64,
    /// How many heights ahead.
    pub ahead: usize,
    /// Their spacing, s of driving (speed * spacing m).
    pub spacing: f64,
    /// The outputs are `<prefix>0 ..`.
    #[serde(default = "default_prefix")]
    pub prefix: String,
    /// The confidence output's name.
    #[serde(default = "default_confidence")]
    pub confidence: String,
    /// GNSS bias, m.
    #[serde(default)]
    pub gnss_bias: f64,
    /// GNSS random walk, m/sqrt(s).
    #[serde(default)]
    pub gnss_walk: f64,
    #[serde(default)]
    pub gnss_seed: u64,
    /// Align the vehicle to the map from its input `height`; without it the alignment's
    /// confidence is taken as 1 (the GNSS position is trusted).
    pub align: Option<FollowSpec>,
}

fn default_prefix() -> String {
    "height_ahead_".to_owned()
}

fn default_confidence() -> String {
    "confidence".to_owned()
}

/// A map description that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MapSpecError {
    #[error(transparent)]
    Value(#[from] BadValue),
    #[error("ahead = {0}: give between 1 and 10000 heights ahead")]
    Ahead(usize),
    #[error("the outputs `{0}` would have the same name as another port")]
    Names(String),
}

impl MapSpec {
    /// Checks every value, so reading never fails on them.
    pub fn validate(&self) -> Result<(), MapSpecError> {
        require("speed", self.speed, "m/s", self.speed > 0.0, "must be > 0")?;
        require(
            "spacing",
            self.spacing,
            "s",
            self.spacing > 0.0,
            "must be > 0",
        )?;
        require("gnss_bias", self.gnss_bias, "m", true, "must be finite")?;
        require(
            "gnss_walk",
            self.gnss_walk,
            "m/sqrt(s)",
            self.gnss_walk >= 0.0,
            "must be >= 0",
        )?;
        if !(1..=10_000).contains(&self.ahead) {
            return Err(MapSpecError::Ahead(self.ahead));
        }
        if let Some(a) = &self.align {
            require("align.length", a.length, "m", a.length > 0.0, "must be > 0")?;
            require(
                "align.interval",
                a.interval,
                "s",
                a.interval > 0.0,
                "must be > 0",
            )?;
            require("align.window", a.window, "m", a.window > 0.0, "must be > 0")?;
            require(
                "align.high_pass",
                a.high_pass,
                "m",
                a.high_pass >= 0.0,
                "must be >= 0",
            )?;
            require(
                "align.min_correlation",
                a.min_correlation,
                "",
                (-1.0..=1.0).contains(&a.min_correlation),
                "must be in -1..1",
            )?;
        }
        let names = self.port_names();
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        if sorted.len() != names.len() || self.prefix.is_empty() {
            return Err(MapSpecError::Names(self.prefix.clone()));
        }
        Ok(())
    }

    /// Every port's name in reference order: the heights ahead, the confidence, then
    /// `position`, `alignment_offset`, `alignment_confidence` (outputs) and `height` (input).
    fn port_names(&self) -> Vec<String> {
        let mut names: Vec<String> = (0..self.ahead)
            .map(|j| format!("{}{j}", self.prefix))
            .collect();
        names.push(self.confidence.clone());
        names.extend(
            [
                "position",
                "alignment_offset",
                "alignment_confidence",
                "height",
            ]
            .map(String::from),
        );
        names
    }
}

/// The participant (see the module's documentation).
pub struct MapReader {
    name: String,
    spec: MapSpec,
    ports: Vec<Port>,
    view: Option<MapView>,
    gnss: Gnss,
    follower: Option<Follower>,
    start: f64,
    time: f64,
    height: f64,
}

impl std::fmt::Debug for MapReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MapReader")
            .field("name", &self.name)
            .field("map", &self.spec.map)
            .field("road", &self.spec.road_id)
            .finish()
    }
}

impl MapReader {
    /// A reader of `spec`; the map is read when the run starts.
    pub fn new(name: &str, spec: MapSpec) -> Self {
        let names = spec.port_names();
        let inputs = names.len() - 1;
        let ports = (0u32..)
            .zip(names)
            .map(|(r, name)| Port {
                name,
                direction: if r as usize == inputs {
                    Direction::Input
                } else {
                    Direction::Output
                },
                kind: PortType::Real,
                reference: r,
                // The outputs at t depend on t and on alignments made in earlier steps only.
                feedthrough: (r as usize != inputs).then(Vec::new),
            })
            .collect();
        Self {
            name: name.to_owned(),
            gnss: Gnss::new(spec.gnss_bias, spec.gnss_walk, spec.gnss_seed),
            follower: spec.align.map(Follower::new),
            spec,
            ports,
            view: None,
            start: 0.0,
            time: 0.0,
            height: 0.0,
        }
    }

    /// The map as it was read at the start (none: the road has no cells, or is not in it).
    pub fn view(&self) -> Option<&MapView> {
        self.view.as_ref()
    }

    /// The position on the map now, m: GNSS, corrected by the last alignment.
    pub fn position(&self) -> f64 {
        let fix = self.follower.as_ref().map_or(0.0, |f| f.fix().offset);
        self.gnss_position() + fix
    }

    fn gnss_position(&self) -> f64 {
        self.spec.speed * (self.time - self.start) + self.gnss.error()
    }

    fn alignment_confidence(&self) -> f64 {
        self.follower.as_ref().map_or(1.0, |f| f.fix().confidence)
    }

    /// The heights ahead and the confidence now.
    fn ahead(&self) -> lookahead::Ahead {
        let x = self.position();
        let step = self.spec.speed * self.spec.spacing;
        match &self.view {
            Some(view) => view.ahead(
                (0..self.spec.ahead).map(|j| x + j as f64 * step),
                self.alignment_confidence(),
            ),
            None => lookahead::Ahead {
                heights: vec![0.0; self.spec.ahead],
                confidence: 0.0,
            },
        }
    }

    fn read_map(&self) -> Result<Option<MapView>, String> {
        let mut map = roadmap::connect(&self.spec.map, &roadmap::store::Options::default())
            .map_err(|e| format!("cannot open the map {}: {e}", self.spec.map))?;
        match map.profile(&self.spec.road_id, None) {
            Ok(profile) => Ok(MapView::new(&profile)),
            Err(roadmap::ClientError::UnknownRoad(_)) => Ok(None),
            Err(e) => Err(format!(
                "reading road {} from {}: {e}",
                self.spec.road_id,
                map.describe()
            )),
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
}

impl Participant for MapReader {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(&mut self, start: f64, _stop: Option<f64>) -> Result<(), ParticipantError> {
        self.view = self.read_map().map_err(|message| ParticipantError::Other {
            participant: self.name.clone(),
            message,
        })?;
        self.start = start;
        self.time = start;
        self.gnss.reset();
        if let Some(f) = self.follower.as_mut() {
            f.reset(start);
        }
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        let input = self.ports.len() as u32 - 1;
        for (&r, &value) in refs.iter().zip(values) {
            if r != input {
                return self.refuse(PortType::Real, &[r]);
            }
            self.height = value;
        }
        Ok(())
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        let n = self.spec.ahead;
        let ahead = refs
            .iter()
            .any(|&r| (r as usize) <= n)
            .then(|| self.ahead());
        for (&r, value) in refs.iter().zip(values.iter_mut()) {
            let r = r as usize;
            *value = match (r, &ahead) {
                (r, Some(a)) if r < n => a.heights[r],
                (r, Some(a)) if r == n => a.confidence,
                (r, _) if r == n + 1 => self.position(),
                (r, _) if r == n + 2 => self.follower.as_ref().map_or(0.0, |f| f.fix().offset),
                (r, _) if r == n + 3 => self.alignment_confidence(),
                (r, _) if r == n + 4 => self.height,
                _ => return self.refuse(PortType::Real, &[r as u32]),
            };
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

    fn communication_point(&mut self, time: f64) {
        self.time = time;
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.time = time;
        let gnss = self.gnss_position();
        if let (Some(f), Some(view)) = (self.follower.as_mut(), self.view.as_ref()) {
            f.record(time, gnss, self.height, view);
        }
        self.gnss.advance(step);
        self.time = time + step;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        Ok(())
    }
}
