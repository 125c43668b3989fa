//! The FMI Cross-Check band score: how the FMI cross-check rules judge a result against a
//! reference signal.
//!
//! The reference is resampled on a uniform grid (1000 points over its time span), a band is laid
//! around it (10 % of the reference's range, or 0.5 for a constant zero signal and 10 % of the
//! value for another constant one), and the band is widened in time by a min/max filter over 21
//! grid samples, so a result that is only slightly early or late at a jump still passes. A result
//! passes if at most 10 % of its samples inside the reference's time span fall outside the band.
//! It is a coarse bar, meant to compare tools that may differ in algorithm and step; the tight
//! comparisons of the same binaries use relative errors instead.

use thiserror::Error;

/// The numbers of the rules; `Default` is the FMI cross-check's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandRules {
    /// Grid points the reference is resampled on.
    pub points: usize,
    /// Width of the min/max filter, in grid samples.
    pub window: usize,
    /// Half-height of the band as a fraction of the reference's range.
    pub relative_width: f64,
    /// Half-height of the band around a reference that is constantly zero.
    pub zero_width: f64,
    /// Largest fraction of samples outside the band that still passes.
    pub max_outside: f64,
}

impl Default for BandRules {
    fn default() -> Self {
        Self {
            points: 1000,
            window: 21,
            relative_width: 0.1,
            zero_width: 0.5,
            max_outside: 0.1,
        }
    }
}

/// Why a score could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum BandError {
    #[error("{what}: {times} times for {values} values")]
    Length {
        what: &'static str,
        times: usize,
        values: usize,
    },
    #[error("the reference needs at least two samples over a time span longer than zero")]
    ShortReference,
    #[error("{what} is not finite at sample {index}")]
    NotFinite { what: &'static str, index: usize },
    #[error("the reference times decrease at sample {index}")]
    Unordered { index: usize },
    #[error("the rules need at least two points and a window of one")]
    Rules,
}

/// The outcome of one signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandScore {
    /// Result samples strictly inside the reference's time span (the ones judged).
    pub judged: usize,
    /// Of those, the ones outside the band.
    pub outside: usize,
    /// Half-height of the band that was used.
    pub width: f64,
    /// The rules' limit on the fraction outside.
    pub max_outside: f64,
}

impl BandScore {
    /// Fraction of the judged samples outside the band (0 when none was judged).
    pub fn fraction_outside(&self) -> f64 {
        if self.judged == 0 {
            0.0
        } else {
            self.outside as f64 / self.judged as f64
        }
    }

    /// Whether the result passes the rules.
    pub fn passed(&self) -> bool {
        self.fraction_outside() <= self.max_outside
    }
}

/// Scores the result `(t, y)` against the reference `(t_ref, y_ref)` with the default rules.
pub fn band_score(
    t_ref: &[f64],
    y_ref: &[f64],
    t: &[f64],
    y: &[f64],
) -> Result<BandScore, BandError> {
    band_score_with(&BandRules::default(), t_ref, y_ref, t, y)
}

/// Scores the result `(t, y)` against the reference `(t_ref, y_ref)` with `rules`.
pub fn band_score_with(
    rules: &BandRules,
    t_ref: &[f64],
    y_ref: &[f64],
    t: &[f64],
    y: &[f64],
) -> Result<BandScore, BandError> {
    check(rules, t_ref, y_ref, t, y)?;
    let (first, last) = (t_ref[0], t_ref[t_ref.len() - 1]);
    let grid: Vec<f64> = (0..rules.points)
        .map(|i| first + (last - first) * i as f64 / (rules.points - 1) as f64)
        .collect();
    let resampled: Vec<f64> = grid.iter().map(|&x| interpolate(t_ref, y_ref, x)).collect();
    let width = band_width(rules, &resampled);
    let (lower, upper) = filtered(&resampled, rules.window);
    let lower: Vec<f64> = lower.iter().map(|v| v - width).collect();
    let upper: Vec<f64> = upper.iter().map(|v| v + width).collect();
    let mut judged = 0;
    let mut outside = 0;
    for (&time, &value) in t.iter().zip(y) {
        if time <= first || time >= last {
            continue;
        }
        judged += 1;
        let low = interpolate(&grid, &lower, time);
        let high = interpolate(&grid, &upper, time);
        if value < low || value > high {
            outside += 1;
        }
    }
    Ok(BandScore {
        judged,
        outside,
        width,
        max_outside: rules.max_outside,
    })
}

fn check(
    rules: &BandRules,
    t_ref: &[f64],
    y_ref: &[f64],
    t: &[f64],
    y: &[f64],
) -> Result<(), BandError> {
    if rules.points < 2 || rules.window == 0 {
        return Err(BandError::Rules);
    }
    for (what, times, values) in [("reference", t_ref, y_ref), ("result", t, y)] {
        if times.len() != values.len() {
            return Err(BandError::Length {
                what,
                times: times.len(),
                values: values.len(),
            });
        }
        if let Some(index) = times
            .iter()
            .zip(values)
            .position(|(a, b)| !a.is_finite() || !b.is_finite())
        {
            return Err(BandError::NotFinite { what, index });
        }
    }
    if let Some(index) = t_ref.windows(2).position(|w| w[1] < w[0]) {
        return Err(BandError::Unordered { index: index + 1 });
    }
    match (t_ref.first(), t_ref.last()) {
        (Some(a), Some(b)) if b > a => Ok(()),
        _ => Err(BandError::ShortReference),
    }
}

/// Half-height of the band: a fraction of the range, or of a constant value, or the fixed width
/// for a constant zero (where a fraction of nothing would demand bit equality).
fn band_width(rules: &BandRules, values: &[f64]) -> f64 {
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if max > min {
        (max - min) * rules.relative_width
    } else if min == 0.0 {
        rules.zero_width
    } else {
        min.abs() * rules.relative_width
    }
}

/// Running minimum and maximum over `window` samples centred on each sample (clipped at the
/// ends), so the band covers the reference shifted by up to half a window in time.
fn filtered(values: &[f64], window: usize) -> (Vec<f64>, Vec<f64>) {
    let before = window / 2;
    let after = window - 1 - before;
    let n = values.len();
    (0..n)
        .map(|i| {
            let span = &values[i.saturating_sub(before)..(i + after + 1).min(n)];
            let low = span.iter().copied().fold(f64::INFINITY, f64::min);
            let high = span.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (low, high)
        })
        .unzip()
}

/// Linear interpolation in samples with non-decreasing times; at a repeated time (a jump) the
/// value after the jump is taken; outside the span the end values are held.
fn interpolate(times: &[f64], values: &[f64], x: f64) -> f64 {
    let after = times.partition_point(|&t| t <= x);
    if after == 0 {
        return values[0];
    }
    if after == times.len() {
        return values[times.len() - 1];
    }
    let (t0, t1) = (times[after - 1], times[after]);
    let (y0, y1) = (values[after - 1], values[after]);
    y0 + (y1 - y0) * (x - t0) / (t1 - t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, stop: f64) -> Vec<f64> {
        (0..n).map(|i| stop * i as f64 / (n - 1) as f64).collect()
    }

    fn sine(t: &[f64]) -> Vec<f64> {
        t.iter()
            .map(|x| (2.0 * std::f64::consts::PI * x).sin())
            .collect()
    }

    #[test]
    fn an_identical_result_passes_with_nothing_outside() {
        let t = grid(5001, 2.0);
        let y = sine(&t);
        let score = band_score(&t, &y, &t, &y).unwrap();
        assert_eq!(score.outside, 0);
        assert_eq!(score.judged, 4999, "the two end samples are not judged");
        assert!((score.width - 0.2).abs() < 1e-6, "10 % of the range 2");
        assert!(score.passed());
    }

    #[test]
    fn an_offset_inside_the_band_passes_and_one_beyond_it_fails() {
        let t = grid(2001, 1.0);
        let y = sine(&t);
        let near: Vec<f64> = y.iter().map(|v| v + 0.19).collect();
        let far: Vec<f64> = y.iter().map(|v| v + 0.21).collect();
        // The min/max filter widens the band where the sine is steep, never where it is flat:
        // at the extremes the band is exactly 0.2 wide, so +0.21 leaves it there and only there.
        let near_score = band_score(&t, &y, &t, &near).unwrap();
        assert_eq!(near_score.outside, 0);
        let far_score = band_score(&t, &y, &t, &far).unwrap();
        assert!(far_score.outside > 0);
        let everywhere: Vec<f64> = y.iter().map(|v| v + 0.5).collect();
        let score = band_score(&t, &y, &t, &everywhere).unwrap();
        // The filter covers at most the range over 21 grid samples (21/999 of a period), whose
        // sine changes by at most 2*pi*0.021 = 0.13: +0.5 is outside everywhere.
        assert_eq!(score.outside, score.judged);
        assert!(!score.passed());
    }

    #[test]
    fn a_step_late_by_less_than_half_the_window_passes() {
        // Reference: a unit step at t = 1 s on [0, 2]; grid spacing 2/999 s, half window 10
        // samples = 0.02 s. A result late by 0.015 s is covered; one late by 0.1 s is not.
        let t = grid(20001, 2.0);
        let step = |delay: f64| -> Vec<f64> {
            t.iter()
                .map(|&x| if x >= 1.0 + delay { 1.0 } else { 0.0 })
                .collect()
        };
        let reference = step(0.0);
        let slightly = band_score(&t, &reference, &t, &step(0.015)).unwrap();
        assert_eq!(slightly.outside, 0);
        let late = band_score(&t, &reference, &t, &step(0.1)).unwrap();
        // Late by 0.1 s: outside over (1.02, 1.1), 0.08 s of the 2 s run = 4 % of the samples.
        let fraction = late.fraction_outside();
        assert!((fraction - 0.04).abs() < 0.002, "{fraction}");
        assert!(
            late.passed(),
            "4 % outside is within the 10 % the rules allow"
        );
    }

    #[test]
    fn a_constant_zero_reference_gets_a_fixed_half_width_of_one_half() {
        let t = grid(101, 1.0);
        let zero = vec![0.0; t.len()];
        let inside = vec![0.49; t.len()];
        let outside = vec![-0.51; t.len()];
        let a = band_score(&t, &zero, &t, &inside).unwrap();
        assert_eq!((a.width, a.outside), (0.5, 0));
        let b = band_score(&t, &zero, &t, &outside).unwrap();
        assert_eq!(b.outside, b.judged);
        let constant = vec![4.0; t.len()];
        let c = band_score(&t, &constant, &t, &vec![4.39; t.len()]).unwrap();
        assert!((c.width - 0.4).abs() < 1e-12 && c.outside == 0);
    }

    #[test]
    fn the_result_may_be_sampled_differently_from_the_reference() {
        let t_ref = grid(3001, 3.0);
        let y_ref = sine(&t_ref);
        let t = grid(157, 3.0);
        let y = sine(&t);
        let score = band_score(&t_ref, &y_ref, &t, &y).unwrap();
        assert_eq!((score.judged, score.outside), (155, 0));
    }

    #[test]
    fn bad_input_is_named() {
        let t = grid(10, 1.0);
        let y = sine(&t);
        assert_eq!(
            band_score(&t, &y[..5], &t, &y),
            Err(BandError::Length {
                what: "reference",
                times: 10,
                values: 5
            })
        );
        assert_eq!(
            band_score(&[0.0], &[1.0], &t, &y),
            Err(BandError::ShortReference)
        );
        let mut nan = y.clone();
        nan[3] = f64::NAN;
        assert_eq!(
            band_score(&t, &y, &t, &nan),
            Err(BandError::NotFinite {
                what: "result",
                index: 3
            })
        );
        let mut unordered = t.clone();
        unordered.swap(4, 5);
        assert_eq!(
            band_score(&unordered, &y, &t, &y),
            Err(BandError::Unordered { index: 5 })
        );
    }
}
