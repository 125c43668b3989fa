//! How far a map is from the true road: the figures of the tests and of `qcar map demo`.
//!
//! Two errors, both RMS over the cells of a stretch of road, in m:
//! - absolute: each cell against the true height at the cell's position;
//! - shape: the same after the one along-road shift that fits best (searched in steps of
//!   `step`). A map built from GNSS positions alone knows where the road is only as well as the
//!   mean of its passes' GNSS errors (3 m / sqrt(10) = 0.95 m for 10 passes of 3 m), and a car
//!   using it aligns its own estimate to it anyway; the shape error is what fusing passes
//!   improves.

use crate::profile::Profile;

/// The true road sampled finely over a stretch, to compare profiles with.
#[derive(Debug, Clone)]
pub struct Truth {
    from: f64,
    step: f64,
    heights: Vec<f64>,
}

/// The errors of one profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// RMS error at the profile's own positions, m.
    pub absolute: f64,
    /// RMS error after the best shift, m.
    pub shape: f64,
    /// That shift, m: the profile's cell at x matches the true road at x + shift.
    pub shift: f64,
    /// Cells compared.
    pub cells: usize,
}

impl Truth {
    /// `road` (height in m at a distance in m) every `step` m over [from, to] m.
    pub fn sample(road: &dyn Fn(f64) -> f64, from: f64, to: f64, step: f64) -> Self {
        let count = ((to - from) / step).round() as usize + 1;
        Self {
            from,
            step,
            heights: (0..count).map(|i| road(from + i as f64 * step)).collect(),
        }
    }

    fn at(&self, x: f64) -> Option<f64> {
        let i = ((x - self.from) / self.step).round();
        if i < 0.0 {
            return None;
        }
        self.heights.get(i as usize).copied()
    }

    /// RMS error of the profile's cells in [from, to] m against the road shifted by `shift` m.
    pub fn rms(&self, profile: &Profile, range: (f64, f64), shift: f64) -> Option<(f64, usize)> {
        let mut sum = 0.0;
        let mut n = 0;
        for (x, h) in profile.positions.iter().zip(&profile.heights) {
            if *x < range.0 || *x > range.1 {
                continue;
            }
            let truth = self.at(x + shift)?;
            sum += (h - truth).powi(2);
            n += 1;
        }
        (n > 0).then(|| ((sum / n as f64).sqrt(), n))
    }

    /// Both errors over [from, to] m, the shift searched within +-window m.
    pub fn errors(&self, profile: &Profile, range: (f64, f64), window: f64) -> Option<Errors> {
        let (absolute, cells) = self.rms(profile, range, 0.0)?;
        // Coarse steps of 5 samples, then every sample around the best: the error is smooth in
        // the shift at the scale of a few centimetres.
        let steps = (window / self.step).round() as i64;
        let at = |k: i64| {
            let shift = k as f64 * self.step;
            self.rms(profile, range, shift).map(|(e, _)| (k, e))
        };
        let best = |ks: &mut dyn Iterator<Item = i64>| {
            ks.filter_map(at).min_by(|a, b| a.1.total_cmp(&b.1))
        };
        let (coarse, _) = best(&mut (-steps..=steps).step_by(5))?;
        let (k, shape) = best(&mut (coarse - 5..=coarse + 5))?;
        let shift = k as f64 * self.step;
        Some(Errors {
            absolute,
            shape,
            shift,
            cells,
        })
    }
}
