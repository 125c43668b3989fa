//! Inverse-variance fusion of one cell.
//!
//! n independent measurements z_i of the same height with variances s_i^2 combine into
//! z = sum(z_i / s_i^2) / sum(1 / s_i^2), of variance 1 / sum(1 / s_i^2): the minimum-variance
//! unbiased linear estimate. Folding them in one at a time, as passes arrive, gives the same
//! result as combining them at once, so a cell needs only its mean, variance and count.

/// One cell of the map: the fused height, its variance and how many passes went into it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// m.
    pub height: f64,
    /// m^2.
    pub variance: f64,
    pub passes: u32,
}

impl Cell {
    /// A cell with one measurement.
    pub fn first(height: f64, sigma: f64) -> Self {
        Self {
            height,
            variance: sigma * sigma,
            passes: 1,
        }
    }

    /// The cell with one more measurement `height` of standard deviation `sigma` (m).
    pub fn fuse(self, height: f64, sigma: f64) -> Self {
        let w_old = 1.0 / self.variance;
        let w_new = 1.0 / (sigma * sigma);
        let variance = 1.0 / (w_old + w_new);
        Self {
            height: variance * (w_old * self.height + w_new * height),
            variance,
            passes: self.passes.saturating_add(1),
        }
    }

    /// `cell` fused with one more measurement, or the first one.
    pub fn fold(cell: Option<Cell>, height: f64, sigma: f64) -> Self {
        match cell {
            Some(c) => c.fuse(height, sigma),
            None => Self::first(height, sigma),
        }
    }

    /// Standard deviation, m.
    pub fn sigma(&self) -> f64 {
        self.variance.sqrt()
    }
}
