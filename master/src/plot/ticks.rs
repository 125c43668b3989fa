//! Axis ticks: steps of 1, 2 or 5 times a power of ten, about one per `spacing` pixels, and
//! their labels with as many decimals as the step needs and the same number on every label.

/// Tick positions inside `range` for an axis `pixels` long, about one per `spacing` px (at
/// least two ticks for any range).
pub fn ticks(range: (f64, f64), pixels: f64, spacing: f64) -> Vec<f64> {
    let (lo, hi) = range;
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater)
        || !lo.is_finite()
        || !hi.is_finite()
    {
        return Vec::new();
    }
    let wanted = (pixels / spacing).floor().max(2.0);
    let step = nice_step((hi - lo) / wanted);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// The smallest of 1, 2, 5 times a power of ten that is at least `raw`.
pub fn nice_step(raw: f64) -> f64 {
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * power)
}

/// Labels for `ticks` (equally spaced): fixed decimals as the step needs ("0.5", "1.0",
/// "1.5"; "3500"), exact zero as "0", and powers of ten ("2e-6") where fixed notation would
/// need more than five decimals or the numbers reach a million.
pub fn labels(ticks: &[f64]) -> Vec<String> {
    let step = match ticks {
        [a, b, ..] => (b - a).abs(),
        _ => ticks.first().map_or(1.0, |t| t.abs().max(1.0)),
    };
    let biggest = ticks.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    ticks
        .iter()
        .map(|&t| {
            if t.abs() < step * 1e-6 {
                "0".to_owned()
            } else if decimals > 5 || biggest >= 1e6 {
                scientific(t, step)
            } else {
                format!("{t:.decimals$}")
            }
        })
        .collect()
}

/// `t` as mantissa e exponent, with the fewest mantissa digits (up to six) that still say
/// `t` to a millionth of the step.
fn scientific(t: f64, step: f64) -> String {
    let exponent = t.abs().log10().floor();
    let scale = 10f64.powf(exponent);
    let mantissa = t / scale;
    let text = (0..=6)
        .map(|digits| format!("{mantissa:.digits$}"))
        .find(|m| {
            m.parse::<f64>()
                .is_ok_and(|m| (m * scale - t).abs() <= 1e-6 * step)
        })
        .unwrap_or_else(|| format!("{mantissa}"));
    format!("{text}e{exponent}")
}

#[cfg(test)]
mod tests {
    use super::{labels, nice_step, ticks};

    #[test]
    fn steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step(0.3), 0.5);
        assert_eq!(nice_step(0.5), 0.5);
        assert_eq!(nice_step(1.1), 2.0);
        assert_eq!(nice_step(2500.0), 5000.0);
        assert!((nice_step(0.0013) - 0.002).abs() < 1e-15);
        assert_eq!(nice_step(7.0), 10.0);
    }

    #[test]
    fn the_thesis_window_gets_half_seconds() {
        // 24.5 s to 28.5 s over 1050 px, a tick every 100 px at most: 4 s / 10 -> 0.5 s.
        let t = ticks((24.5, 28.5), 1050.0, 100.0);
        assert_eq!(t, [24.5, 25.0, 25.5, 26.0, 26.5, 27.0, 27.5, 28.0, 28.5]);
        assert_eq!(labels(&t)[..3], ["24.5", "25.0", "25.5"]);
    }

    #[test]
    fn ticks_cover_a_range_across_zero() {
        let t = ticks((-16_240.0, 3_100.0), 500.0, 60.0);
        assert_eq!(t, [-15_000.0, -10_000.0, -5_000.0, 0.0]);
        assert_eq!(labels(&t), ["-15000", "-10000", "-5000", "0"]);
        let t = ticks((-0.013, 0.11), 500.0, 60.0);
        assert_eq!(labels(&t), ["0", "0.02", "0.04", "0.06", "0.08", "0.10"]);
    }

    #[test]
    fn tiny_and_huge_numbers_get_powers_of_ten() {
        assert_eq!(labels(&[2e-6, 4e-6, 6e-6]), ["2e-6", "4e-6", "6e-6"]);
        assert_eq!(labels(&[0.0, 2.5e6, 5e6]), ["0", "2.5e6", "5e6"]);
    }

    #[test]
    fn an_empty_or_reversed_range_has_no_ticks() {
        assert!(ticks((1.0, 1.0), 500.0, 50.0).is_empty());
        assert!(ticks((2.0, 1.0), 500.0, 50.0).is_empty());
        assert!(ticks((0.0, f64::NAN), 500.0, 50.0).is_empty());
    }
}
