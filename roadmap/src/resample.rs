//! A pass laid on the grid: its heights and sigmas at cell centres, by linear interpolation
//! between the two samples around each centre.
//!
//! The cell of index c has its centre at c * cell_size in the frame of the grid. A pass's
//! position p lies at p + shift in that frame, so cell c reads the pass at c * cell_size - shift.
//! Cells between two samples farther apart than `max_gap` get nothing: a pass with a hole (a
//! dropped stretch of the estimate) must not fill it with a straight line.

use crate::pass::Pass;

/// The grid of cells and how to read a pass onto it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// m.
    pub cell_size: f64,
    /// Largest distance between two samples a cell is interpolated across, m.
    pub max_gap: f64,
}

/// A run of consecutive cells, `first` .. `first + values.len()`, each with a height and a
/// sigma (m) or nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    pub first: i64,
    pub values: Vec<Option<(f64, f64)>>,
}

impl Samples {
    /// The value of cell `c`, if it is in the run and has one.
    pub fn get(&self, c: i64) -> Option<(f64, f64)> {
        let i = usize::try_from(c - self.first).ok()?;
        self.values.get(i).copied().flatten()
    }
}

impl Grid {
    /// The pass on the cells its positions cover once shifted by `shift` m.
    pub fn resample(&self, pass: &Pass, shift: f64) -> Samples {
        let (start, end) = pass.span();
        let first = ((start + shift) / self.cell_size).ceil() as i64;
        let last = ((end + shift) / self.cell_size).floor() as i64;
        let count = usize::try_from(last - first + 1).unwrap_or(0);
        let mut values = Vec::with_capacity(count);
        let mut j = 0;
        for i in 0..count {
            let x = (first + i as i64) as f64 * self.cell_size - shift;
            while j + 2 < pass.positions.len() && pass.positions[j + 1] < x {
                j += 1;
            }
            values.push(self.interpolate(pass, j, x));
        }
        Samples { first, values }
    }

    /// The pass at `x` between samples `j` and `j + 1`.
    fn interpolate(&self, pass: &Pass, j: usize, x: f64) -> Option<(f64, f64)> {
        let (x0, x1) = (*pass.positions.get(j)?, *pass.positions.get(j + 1)?);
        // A cell centre computed as c * cell_size - shift may miss the pass's end by an ulp.
        let slack = 1e-9 * self.cell_size;
        if x1 - x0 > self.max_gap || x < x0 - slack || x > x1 + slack {
            return None;
        }
        let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
        let lerp = |v: &[f64]| v[j] + t * (v[j + 1] - v[j]);
        Some((lerp(&pass.heights), lerp(&pass.sigmas)))
    }
}
