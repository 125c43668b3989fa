//! Which series of a panel coincide: drawn on top of each other they would look like one, so
//! the legend says so ("(coincides with X)") and both stay identifiable.

/// Two series coincide when, sampled at the same x inside the shown range, they differ
/// nowhere by more than this fraction of the panel's data span (0.1 %: a third of a pixel on
/// a 300 px panel). A constant panel (span 0) asks for equality to 1e-12 of the values.
pub const TOLERANCE: f64 = 1e-3;

/// For each series, the index of the first earlier series it coincides with.
pub fn coincidences(series: &[&[(f64, f64)]], x: (f64, f64)) -> Vec<Option<usize>> {
    let shown: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            s.iter()
                .copied()
                .filter(|(px, _)| *px >= x.0 && *px <= x.1)
                .collect()
        })
        .collect();
    let (lo, hi) = shown
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, y)| {
            (lo.min(*y), hi.max(*y))
        });
    let span = hi - lo;
    let tolerance = if span > 0.0 {
        TOLERANCE * span
    } else {
        1e-12 * lo.abs().max(hi.abs())
    };
    (0..shown.len())
        .map(|j| (0..j).find(|&i| same(&shown[i], &shown[j], tolerance)))
        .collect()
}

fn same(a: &[(f64, f64)], b: &[(f64, f64)], tolerance: f64) -> bool {
    !a.is_empty()
        && a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            (p.0 - q.0).abs() <= 1e-12 * p.0.abs().max(1.0) && (p.1 - q.1).abs() <= tolerance
        })
}

#[cfg(test)]
mod tests {
    use super::coincidences;

    fn line(f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        (0..=100)
            .map(|i| f64::from(i) * 0.1)
            .map(|t| (t, f(t)))
            .collect()
    }

    #[test]
    fn equal_series_coincide_with_the_first_of_them() {
        let a = line(|t| t.sin());
        let b = line(|t| t.cos());
        let c = line(|t| t.sin() + 1e-4);
        let d = line(|t| t.sin());
        let found = coincidences(&[&a, &b, &c, &d], (0.0, 10.0));
        assert_eq!(found, [None, None, Some(0), Some(0)]);
    }

    #[test]
    fn a_difference_outside_the_shown_range_does_not_count() {
        let a = line(|t| t);
        let b = line(|t| if t > 5.0 { 0.0 } else { t });
        assert_eq!(coincidences(&[&a, &b], (0.0, 10.0)), [None, None]);
        assert_eq!(coincidences(&[&a, &b], (0.0, 5.0)), [None, Some(0)]);
    }

    #[test]
    fn a_small_difference_on_a_constant_panel_is_no_coincidence() {
        let a = line(|_| 2.0);
        let b = line(|_| 2.0 + 1e-9);
        let c = line(|_| 2.0);
        assert_eq!(
            coincidences(&[&a, &b, &c], (0.0, 10.0)),
            [None, None, Some(0)]
        );
    }
}
