//! The communication points of a run: t_n = start + n*h, computed from the index and never
//! accumulated, so no drift builds up over millions of steps. When the stop time is not a whole
//! number of steps after the start, the last step is shortened to end exactly at it, as fmpy
//! does; the last point is the stop time itself.

use super::RunError;

/// The time grid of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub start: f64,
    pub stop: f64,
    /// Base communication step in s.
    pub step: f64,
    /// Number of base steps; points are numbered 0 ..= steps.
    pub steps: u64,
    /// Whether the last step is shorter than `step`.
    shortened: bool,
}

impl Grid {
    /// Checks start, stop and step. A stop time within 1e-9 steps of a grid point counts as on
    /// it (t = start + n*h is only correct to an ulp).
    pub fn new(start: f64, stop: f64, step: f64) -> Result<Self, RunError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(RunError::Settings(format!(
                "the step must be positive, not {step} s"
            )));
        }
        if !(start.is_finite() && stop.is_finite() && stop >= start) {
            return Err(RunError::Settings(format!(
                "the stop time {stop} s must not be before the start time {start} s"
            )));
        }
        let span = stop - start;
        let steps = if span == 0.0 {
            0.0
        } else {
            (span / step - 1e-9).ceil().max(1.0)
        };
        if steps > 9.0e15 {
            return Err(RunError::Settings(format!(
                "{steps} steps of {step} s are too many"
            )));
        }
        let steps = steps as u64;
        let mut grid = Self {
            start,
            stop,
            step,
            steps,
            shortened: false,
        };
        if steps > 0 {
            let rest = stop - grid.time(steps - 1);
            grid.shortened = (rest - step).abs() > 1e-9 * step;
        }
        Ok(grid)
    }

    /// The time of point `n` in s.
    pub fn time(&self, n: u64) -> f64 {
        if n >= self.steps {
            self.stop
        } else {
            self.start + n as f64 * self.step
        }
    }

    /// The length in s of a step of `multiple` base steps from point `n`: a whole number of
    /// base steps (the same number every time, so an FMU that caches per step size computes
    /// once), cut at the stop time.
    pub fn length(&self, n: u64, multiple: u64) -> f64 {
        let k = multiple.min(self.steps.saturating_sub(n));
        if self.shortened && n + k >= self.steps {
            self.stop - self.time(n)
        } else {
            k as f64 * self.step
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_whole_number_of_steps_ends_on_the_grid() {
        let grid = Grid::new(0.0, 50.0, 1e-3).ok();
        let grid = grid
            .as_ref()
            .map(|g| (g.steps, g.time(50_000), g.length(49_999, 1)));
        assert_eq!(grid, Some((50_000, 50.0, 1e-3)));
    }

    #[test]
    fn a_stop_between_points_shortens_the_last_step() {
        let Ok(grid) = Grid::new(1.0, 1.34, 0.025) else {
            unreachable!("valid settings")
        };
        assert_eq!(grid.steps, 14);
        assert_eq!(grid.time(13), 1.0 + 13.0 * 0.025);
        assert_eq!(grid.time(14), 1.34);
        assert_eq!(grid.length(12, 1), 0.025);
        assert_eq!(grid.length(13, 1), 1.34 - (1.0 + 13.0 * 0.025));
        // A multiple of 4 from point 12 covers the last two steps, ending at the stop time.
        assert_eq!(grid.length(12, 4), 1.34 - (1.0 + 12.0 * 0.025));
        // 1.35 is on the grid, within rounding: 14 whole steps.
        let on_grid = Grid::new(1.0, 1.35, 0.025).ok();
        assert_eq!(
            on_grid.map(|g| (g.steps, g.length(13, 1))),
            Some((14, 0.025))
        );
    }

    #[test]
    fn nonsense_is_refused() {
        assert!(Grid::new(0.0, 1.0, 0.0).is_err());
        assert!(Grid::new(1.0, 0.0, 0.1).is_err());
        assert!(Grid::new(0.0, f64::NAN, 0.1).is_err());
        assert_eq!(Grid::new(2.0, 2.0, 0.1).map(|g| g.steps).ok(), Some(0));
    }
}
