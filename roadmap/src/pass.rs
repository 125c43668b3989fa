//! A pass: one vehicle's estimate of one road, as uploaded, and what the map made of it.

use serde::{Deserialize, Serialize};

use crate::error::MapError;
use crate::limits::Limits;
use crate::road_id;

/// One drive over a road: the estimated road height at a series of positions along it. The
/// JSON body of `POST /roads/{id}/passes`; unknown fields are refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pass {
    /// Who drove: 1 to 64 characters of `A-Z a-z 0-9 . _ -`.
    pub vehicle_id: String,
    /// When the pass started, in s since 1970-01-01T00:00:00Z.
    pub time: f64,
    /// The driving speed in m/s (the mean, if it varied).
    pub speed: f64,
    /// Distance along the road in m, from GNSS (so off by a few metres), strictly increasing.
    pub positions: Vec<f64>,
    /// Estimated road height in m at each position.
    pub heights: Vec<f64>,
    /// Standard deviation in m of each height, positive.
    pub sigmas: Vec<f64>,
}

/// What became of a pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PassStatus {
    /// The first pass of its road: fused as it came, its positions define the map's cells.
    Reference,
    /// Aligned by cross-correlation and fused.
    Aligned,
    /// Stored but not fused: the correlation was below the threshold or peaked at the edge of
    /// the search window.
    Weak,
    /// Stored but not fused: it overlaps the map by less than the minimum overlap.
    NoOverlap,
}

impl PassStatus {
    /// The name stored in the `passes.status` column and used in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            PassStatus::Reference => "reference",
            PassStatus::Aligned => "aligned",
            PassStatus::Weak => "weak",
            PassStatus::NoOverlap => "no_overlap",
        }
    }

    pub fn parse(text: &str) -> Option<Self> {
        [
            PassStatus::Reference,
            PassStatus::Aligned,
            PassStatus::Weak,
            PassStatus::NoOverlap,
        ]
        .into_iter()
        .find(|s| s.as_str() == text)
    }

    /// Whether the pass went into the map's cells.
    pub fn fused(self) -> bool {
        matches!(self, PassStatus::Reference | PassStatus::Aligned)
    }
}

/// The answer to an upload (the JSON body of a 201).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassReceipt {
    pub pass_id: i64,
    pub status: PassStatus,
    /// Added to the pass's positions to lay it on the map's cells, in m (None if it found
    /// none: no overlap).
    pub offset: Option<f64>,
    /// Peak normalised cross-correlation (Pearson r) of the alignment, -1 to 1; None for the
    /// reference pass and without overlap.
    pub confidence: Option<f64>,
    /// Cells the pass went into (0 if not fused).
    pub cells_fused: u64,
    /// Why the pass was not fused, if it was not.
    pub reason: Option<String>,
}

/// A stored pass without its samples (`GET /roads/{id}/passes`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassSummary {
    pub pass_id: i64,
    pub vehicle_id: String,
    pub time: f64,
    pub speed: f64,
    pub samples: u64,
    /// First and last reported position, m.
    pub from: f64,
    pub to: f64,
    pub status: PassStatus,
    pub offset: Option<f64>,
    pub confidence: Option<f64>,
    /// When the map received it, s since 1970-01-01T00:00:00Z.
    pub received: f64,
}

impl Pass {
    /// Checks every rule of the schema against `limits`; the message names the field, the index
    /// and the rule.
    pub fn validate(&self, limits: &Limits) -> Result<(), MapError> {
        road_id::check_id("vehicle_id", &self.vehicle_id, limits.max_id_chars)?;
        if !(self.time.is_finite() && self.time >= 0.0) {
            return invalid(format!(
                "time = {} s must be a finite number of seconds since 1970, not negative",
                self.time
            ));
        }
        if !(self.speed.is_finite() && self.speed > 0.0 && self.speed <= limits.max_speed) {
            return invalid(format!(
                "speed = {} m/s must be positive and at most {} m/s",
                self.speed, limits.max_speed
            ));
        }
        self.check_lengths(limits)?;
        self.check_positions(limits)?;
        check_each(
            "heights",
            &self.heights,
            |h| h.abs() <= limits.max_height,
            || {
                format!(
                    "a finite height of at most {} m in magnitude",
                    limits.max_height
                )
            },
        )?;
        check_each(
            "sigmas",
            &self.sigmas,
            |s| s > 0.0 && s <= limits.max_sigma,
            || format!("a positive sigma of at most {} m", limits.max_sigma),
        )
    }

    fn check_lengths(&self, limits: &Limits) -> Result<(), MapError> {
        let n = self.positions.len();
        if self.heights.len() != n || self.sigmas.len() != n {
            return invalid(format!(
                "positions, heights and sigmas must have one entry per sample, not {n}, {} and {}",
                self.heights.len(),
                self.sigmas.len()
            ));
        }
        if n < 2 {
            return invalid(format!("a pass needs at least 2 samples, not {n}"));
        }
        if n > limits.max_samples {
            return invalid(format!(
                "a pass has at most {} samples, not {n}",
                limits.max_samples
            ));
        }
        Ok(())
    }

    fn check_positions(&self, limits: &Limits) -> Result<(), MapError> {
        check_each(
            "positions",
            &self.positions,
            |x| x >= limits.min_position && x <= limits.max_position,
            || {
                format!(
                    "a position within the road, {} to {} m (a road is at most {} km)",
                    limits.min_position,
                    limits.max_position,
                    limits.max_position / 1000.0
                )
            },
        )?;
        let (from, to) = self.span();
        if to - from > limits.max_pass_length {
            return invalid(format!(
                "the pass covers {from} m to {to} m, {} m, more than the limit of {} m for one pass",
                to - from,
                limits.max_pass_length
            ));
        }
        for (i, pair) in self.positions.windows(2).enumerate() {
            if pair[1] <= pair[0] {
                return invalid(format!(
                    "positions must be strictly increasing: positions[{}] = {} m follows positions[{i}] = {} m",
                    i + 1,
                    pair[1],
                    pair[0]
                ));
            }
        }
        Ok(())
    }

    /// The first and the last position, m.
    pub fn span(&self) -> (f64, f64) {
        (
            self.positions.first().copied().unwrap_or(0.0),
            self.positions.last().copied().unwrap_or(0.0),
        )
    }
}

fn invalid<T>(message: String) -> Result<T, MapError> {
    Err(MapError::Invalid(message))
}

/// Every value finite and satisfying `ok`; else a message naming `field[i]`, the value and
/// `rule` (in m).
fn check_each(
    field: &str,
    values: &[f64],
    ok: impl Fn(f64) -> bool,
    rule: impl Fn() -> String,
) -> Result<(), MapError> {
    match values.iter().position(|&v| !(v.is_finite() && ok(v))) {
        None => Ok(()),
        Some(i) => invalid(format!("{field}[{i}] = {} m is not {}", values[i], rule())),
    }
}
