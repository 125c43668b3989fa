//! Where the vehicle is on the map, from the road it feels: the last stretch of its own
//! estimate of the road, high-passed as every pass is before upload, aligned to the map's cells
//! by the map's own alignment (`roadmap::align`). The offset found corrects the GNSS position;
//! its correlation is the alignment's confidence.

use std::collections::VecDeque;

use roadmap::align::{AlignConfig, Alignment, align};
use roadmap::resample::Grid;

use super::lookahead::MapView;
use crate::pass::high_pass::high_pass;

/// How the vehicle aligns itself to the map (`[participants.map] align = { ... }`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FollowSpec {
    /// The stretch of the estimate aligned, m (the last `length` m driven).
    #[serde(default = "default_length")]
    pub length: f64,
    /// How often it is aligned, s.
    #[serde(default = "default_interval")]
    pub interval: f64,
    /// Shifts searched, +- m around the GNSS position.
    #[serde(default = "default_window")]
    pub window: f64,
    /// Smallest correlation trusted.
    #[serde(default = "default_min_correlation")]
    pub min_correlation: f64,
    /// The high-pass of the estimate before aligning, m (the uploads' cutoff).
    #[serde(default = "default_high_pass")]
    pub high_pass: f64,
}

fn default_length() -> f64 {
    40.0
}
fn default_interval() -> f64 {
    0.5
}
fn default_window() -> f64 {
    12.0
}
fn default_min_correlation() -> f64 {
    0.5
}
fn default_high_pass() -> f64 {
    20.0
}

impl Default for FollowSpec {
    fn default() -> Self {
        Self {
            length: default_length(),
            interval: default_interval(),
            window: default_window(),
            min_correlation: default_min_correlation(),
            high_pass: default_high_pass(),
        }
    }
}

/// What the last alignment found: the shift to add to the GNSS position (m) and its
/// correlation (0 until one is found, and after a weak one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fix {
    pub offset: f64,
    pub confidence: f64,
}

/// The recent estimate and the last fix.
#[derive(Debug, Clone)]
pub struct Follower {
    spec: FollowSpec,
    recent: VecDeque<(f64, f64)>,
    next: f64,
    fix: Fix,
}

impl Follower {
    pub fn new(spec: FollowSpec) -> Self {
        Self {
            spec,
            recent: VecDeque::new(),
            next: 0.0,
            fix: Fix::default(),
        }
    }

    /// Back to the start of a run at `start` s.
    pub fn reset(&mut self, start: f64) {
        self.recent.clear();
        self.next = start + self.spec.interval;
        self.fix = Fix::default();
    }

    pub fn fix(&self) -> Fix {
        self.fix
    }

    /// Records the estimate `height` at GNSS position `position` (time `time`) and, when an
    /// alignment is due and the stretch is long enough, aligns it to `map`.
    pub fn record(&mut self, time: f64, position: f64, height: f64, map: &MapView) {
        if !(height.is_finite() && position.is_finite()) {
            return;
        }
        if self.recent.back().is_some_and(|&(p, _)| position <= p) {
            return;
        }
        self.recent.push_back((position, height));
        while self
            .recent
            .front()
            .is_some_and(|&(p, _)| position - p > self.spec.length)
        {
            self.recent.pop_front();
        }
        if time + 1e-9 < self.next {
            return;
        }
        self.next += self.spec.interval;
        let span = self.recent.front().map_or(0.0, |&(p, _)| position - p);
        if span >= 0.9 * self.spec.length && self.recent.len() > 2 {
            self.fix = self.align(map);
        }
    }

    fn align(&self, map: &MapView) -> Fix {
        let positions: Vec<f64> = self.recent.iter().map(|r| r.0).collect();
        let raw: Vec<f64> = self.recent.iter().map(|r| r.1).collect();
        let spacing =
            (positions[positions.len() - 1] - positions[0]) / (positions.len() - 1) as f64;
        let pass = roadmap::Pass {
            vehicle_id: "self".into(),
            time: 0.0,
            speed: 1.0,
            sigmas: vec![1.0; raw.len()],
            heights: high_pass(&raw, spacing, self.spec.high_pass),
            positions,
        };
        let grid = Grid {
            cell_size: map.cell_size,
            max_gap: 1.0,
        };
        let config = AlignConfig {
            window: self.spec.window,
            min_correlation: self.spec.min_correlation,
            min_overlap: 0.5 * self.spec.length,
        };
        match align(
            &grid.resample(&pass, 0.0),
            map.cells(),
            map.cell_size,
            0.0,
            &config,
        ) {
            Alignment::Found { offset, confidence } => Fix { offset, confidence },
            _ => Fix::default(),
        }
    }
}
