//! Aligning a pass to the map: the along-road shift that best lays its profile on the map's.
//!
//! GNSS puts a pass's positions off by a few metres, nearly the same all along a pass of a
//! minute or so. The pass, resampled on cells of its own frame, is compared with the map's fused
//! cells at every whole-cell shift k in the search window: the score is the normalised
//! cross-correlation (Pearson r) over the cells both have, which ignores a difference of mean
//! height and of scale. The best k is refined to a fraction of a cell by the parabola through
//! r(k-1), r(k), r(k+1) (a road profile is smooth at the scale of a cell, so r is too).
//!
//! The confidence is r at the peak. A pass is fused only if r reaches `min_correlation` and the
//! peak lies inside the window (a peak on its edge means the true shift may lie outside it); a
//! pass overlapping the map by less than `min_overlap` cannot be aligned at all.

use crate::resample::Samples;

/// How a pass is aligned. Every field is configurable (`qcar map serve --window ...`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignConfig {
    /// The shift is searched within +-window m of the map's datum (the mean shift of the passes
    /// fused so far), m. While the datum is the first pass's own frame, a pass 5 m back against
    /// a first pass 5 m ahead lies 10 m from it: 12 m covers GNSS errors of 1-5 m on both with a
    /// margin for the peak's neighbours.
    pub window: f64,
    /// Smallest peak correlation (Pearson r) for a pass to be fused.
    pub min_correlation: f64,
    /// Smallest overlap of pass and map for a correlation to count, m.
    pub min_overlap: f64,
}

impl Default for AlignConfig {
    fn default() -> Self {
        Self {
            window: 12.0,
            min_correlation: 0.5,
            min_overlap: 20.0,
        }
    }
}

/// What the alignment found.
#[derive(Debug, Clone, PartialEq)]
pub enum Alignment {
    /// Shift in m to add to the pass's positions; r at the peak.
    Found { offset: f64, confidence: f64 },
    /// The best there was, too weak to fuse, and why.
    Weak {
        offset: f64,
        confidence: f64,
        reason: String,
    },
    /// No shift in the window overlaps the map by `min_overlap`.
    NoOverlap { reason: String },
}

/// Running sums of a Pearson correlation.
#[derive(Default)]
struct Sums {
    n: f64,
    a: f64,
    b: f64,
    aa: f64,
    bb: f64,
    ab: f64,
}

impl Sums {
    fn add(&mut self, a: f64, b: f64) {
        self.n += 1.0;
        self.a += a;
        self.b += b;
        self.aa += a * a;
        self.bb += b * b;
        self.ab += a * b;
    }

    /// Pearson r; 0 when either side is constant.
    fn r(&self) -> f64 {
        let cov = self.ab - self.a * self.b / self.n;
        let va = self.aa - self.a * self.a / self.n;
        let vb = self.bb - self.b * self.b / self.n;
        if va > 0.0 && vb > 0.0 {
            cov / (va * vb).sqrt()
        } else {
            0.0
        }
    }
}

/// Aligns `pass` (cells of its own frame) to `map` (cells of the map's frame, heights only),
/// searching whole-cell shifts within `center` +- `config.window` m.
pub fn align(
    pass: &Samples,
    map: &Samples,
    cell_size: f64,
    center: f64,
    config: &AlignConfig,
) -> Alignment {
    let half = (config.window / cell_size).round() as i64;
    let middle = (center / cell_size).round() as i64;
    let min_cells = (config.min_overlap / cell_size).ceil().max(2.0);
    let scores: Vec<Option<f64>> = (middle - half..=middle + half)
        .map(|k| correlate(pass, map, k, min_cells))
        .collect();
    let best = scores
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.map(|r| (i, r)))
        .max_by(|x, y| x.1.total_cmp(&y.1));
    let Some((index, r)) = best else {
        return Alignment::NoOverlap {
            reason: format!(
                "the pass overlaps the map by less than {} m at every shift within {} m",
                config.min_overlap, config.window
            ),
        };
    };
    let neighbour = |d: i64| {
        usize::try_from(index as i64 + d)
            .ok()
            .and_then(|i| scores.get(i).copied().flatten())
    };
    let (left, right) = (neighbour(-1), neighbour(1));
    let k = middle - half + index as i64;
    let offset = (k as f64 + refine(left, r, right)) * cell_size;
    if left.is_none() || right.is_none() {
        return Alignment::Weak {
            offset,
            confidence: r,
            reason: format!(
                "the correlation peaks at the edge of the search window ({offset:.2} m, window +-{} m)",
                config.window
            ),
        };
    }
    if r < config.min_correlation {
        return Alignment::Weak {
            offset,
            confidence: r,
            reason: format!(
                "the best correlation with the map, {r:.3}, is below the threshold {}",
                config.min_correlation
            ),
        };
    }
    Alignment::Found {
        offset,
        confidence: r,
    }
}

/// r between pass cell j and map cell j + k over the cells both have, if there are enough.
fn correlate(pass: &Samples, map: &Samples, k: i64, min_cells: f64) -> Option<f64> {
    let mut sums = Sums::default();
    for (j, value) in pass.values.iter().enumerate() {
        if let (Some((a, _)), Some((b, _))) = (value, map.get(pass.first + j as i64 + k)) {
            sums.add(*a, b);
        }
    }
    (sums.n >= min_cells).then(|| sums.r())
}

/// The vertex of the parabola through (-1, l), (0, c), (1, r), within half a cell.
fn refine(left: Option<f64>, centre: f64, right: Option<f64>) -> f64 {
    let (Some(l), Some(r)) = (left, right) else {
        return 0.0;
    };
    let curvature = l - 2.0 * centre + r;
    if curvature < 0.0 {
        (0.5 * (l - r) / curvature).clamp(-0.5, 0.5)
    } else {
        0.0
    }
}
