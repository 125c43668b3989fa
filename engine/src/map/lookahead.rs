//! The road ahead read from a map profile: heights at any position by linear interpolation
//! between the cells' centres, and how far they can be trusted.

use roadmap::Profile;
use roadmap::resample::Samples;

/// A fused profile as cells, ready to be read at any position.
#[derive(Debug, Clone, PartialEq)]
pub struct MapView {
    /// m.
    pub cell_size: f64,
    /// Height and variance (m, m^2) of each cell, or nothing.
    cells: Samples,
    /// Variance of the map's heights over all its cells, m^2: the relief a reading is
    /// compared with.
    relief: f64,
}

/// The heights ahead and their confidence.
#[derive(Debug, Clone, PartialEq)]
pub struct Ahead {
    pub heights: Vec<f64>,
    /// 0..1; 0 when any position has no data.
    pub confidence: f64,
}

impl MapView {
    /// The cells of `profile`; `None` if it has none.
    pub fn new(profile: &Profile) -> Option<Self> {
        let cs = profile.cell_size;
        if profile.positions.is_empty() || cs <= 0.0 {
            return None;
        }
        let index = |p: f64| (p / cs).round() as i64;
        let first = profile.positions.iter().copied().map(index).min()?;
        let last = profile.positions.iter().copied().map(index).max()?;
        let mut values = vec![None; usize::try_from(last - first + 1).ok()?];
        for ((&p, &h), &s) in profile
            .positions
            .iter()
            .zip(&profile.heights)
            .zip(&profile.sigmas)
        {
            if let Some(slot) = usize::try_from(index(p) - first)
                .ok()
                .and_then(|i| values.get_mut(i))
            {
                *slot = Some((h, s * s));
            }
        }
        let n = profile.heights.len() as f64;
        let mean = profile.heights.iter().sum::<f64>() / n;
        let relief = profile
            .heights
            .iter()
            .map(|h| (h - mean).powi(2))
            .sum::<f64>()
            / n;
        Some(Self {
            cell_size: cs,
            cells: Samples { first, values },
            relief,
        })
    }

    /// The cells (heights, variances), as the alignment reads them.
    pub fn cells(&self) -> &Samples {
        &self.cells
    }

    /// Height and variance at `x` m, linear between the two cells around it (both needed).
    pub fn at(&self, x: f64) -> Option<(f64, f64)> {
        let u = x / self.cell_size;
        let c = u.floor();
        let w = u - c;
        let c = c as i64;
        let (h0, v0) = self.cells.get(c)?;
        if w == 0.0 {
            return Some((h0, v0));
        }
        let (h1, v1) = self.cells.get(c + 1)?;
        Some((h0 + w * (h1 - h0), (1.0 - w) * v0 + w * v1))
    }

    /// The heights at `positions` and their confidence: the weight an estimate of variance
    /// sigma^2 earns against a relief of variance s^2 (the Wiener factor s^2 / (s^2 + sigma^2),
    /// with the mean variance of the positions), times `alignment` (0..1). A position without
    /// data is given the nearest height that has one, and the confidence is 0.
    pub fn ahead(&self, positions: impl Iterator<Item = f64>, alignment: f64) -> Ahead {
        let read: Vec<Option<(f64, f64)>> = positions.map(|x| self.at(x)).collect();
        let complete = read.iter().all(Option::is_some);
        let mut heights = Vec::with_capacity(read.len());
        let mut last = read.iter().flatten().next().map_or(0.0, |r| r.0);
        let mut variance = 0.0;
        for r in &read {
            if let Some((h, v)) = r {
                last = *h;
                variance += v;
            }
            heights.push(last);
        }
        let confidence = if complete && !read.is_empty() {
            let variance = variance / read.len() as f64;
            let wiener = if self.relief > 0.0 {
                self.relief / (self.relief + variance)
            } else {
                0.0
            };
            (wiener * alignment).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Ahead {
            heights,
            confidence,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(heights: &[f64], sigma: f64) -> Profile {
        Profile {
            road: "r".into(),
            cell_size: 0.05,
            datum: 0.0,
            fused_passes: 1,
            positions: (0..heights.len()).map(|i| i as f64 * 0.05).collect(),
            heights: heights.to_vec(),
            sigmas: vec![sigma; heights.len()],
            counts: vec![1; heights.len()],
        }
    }

    #[test]
    fn reads_between_cells_linearly_and_knows_the_edges() {
        let view = MapView::new(&profile(&[0.0, 1.0, 3.0], 0.1)).unwrap();
        assert_eq!(view.at(0.025).map(|r| r.0), Some(0.5));
        assert!((view.at(0.075).unwrap().0 - 2.0).abs() < 1e-12);
        assert_eq!(view.at(-0.01), None);
        assert_eq!(view.at(0.11), None);
    }

    #[test]
    fn confidence_is_the_wiener_factor_times_the_alignment_and_0_off_the_map() {
        let heights = [0.0, 2.0, 0.0, 2.0];
        let view = MapView::new(&profile(&heights, 1.0)).unwrap();
        // relief variance 1 m^2, sigma^2 1 m^2 -> 0.5; times 0.8.
        let a = view.ahead([0.0, 0.05, 0.1].into_iter(), 0.8);
        assert!((a.confidence - 0.4).abs() < 1e-12, "{}", a.confidence);
        let off = view.ahead([0.1, 0.2, 0.3].into_iter(), 1.0);
        assert_eq!(off.confidence, 0.0);
        assert_eq!(off.heights, vec![0.0, 0.0, 0.0]);
    }
}
