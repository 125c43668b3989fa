//! Thinning of dense series for drawing.

/// Thins a dense series for drawing: in each of `buckets` equal slices of the x range it
/// keeps the first, lowest, highest and last point, in time order. Every extreme survives
/// (a peak is never cut), and lines are not drawn as thousands of overlapping stubs.
pub fn envelope(points: &[(f64, f64)], x: (f64, f64), buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 4 * buckets || x.1 <= x.0 {
        return points.to_vec();
    }
    let slice = |px: f64| (((px - x.0) / (x.1 - x.0)) * buckets as f64) as usize;
    let mut kept = Vec::with_capacity(4 * buckets);
    let mut start = 0;
    while start < points.len() {
        let bucket = slice(points[start].0);
        let end = start + points[start..].partition_point(|p| slice(p.0) == bucket);
        let chunk = &points[start..end.max(start + 1)];
        let by_y = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
        let low = chunk.iter().min_by(by_y);
        let high = chunk.iter().max_by(by_y);
        let mut picks: Vec<(f64, f64)> = [chunk.first(), low, high, chunk.last()]
            .into_iter()
            .flatten()
            .copied()
            .collect();
        picks.sort_by(|a, b| a.0.total_cmp(&b.0));
        picks.dedup();
        kept.extend(picks);
        start = end.max(start + 1);
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::envelope;

    #[test]
    fn the_envelope_keeps_every_extreme_in_time_order() {
        let points: Vec<(f64, f64)> = (0..40_000)
            .map(|i| {
                let t = f64::from(i) * 1e-4;
                (t, (40.0 * t).sin() + if i == 12_345 { 5.0 } else { 0.0 })
            })
            .collect();
        let kept = envelope(&points, (0.0, 4.0), 500);
        assert!(kept.len() <= 4 * 500 && kept.len() > 500);
        assert!(kept.windows(2).all(|p| p[0].0 < p[1].0));
        let top = |v: &[(f64, f64)]| v.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let bottom = |v: &[(f64, f64)]| v.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!(top(&kept), top(&points));
        assert_eq!(bottom(&kept), bottom(&points));
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
    }

    #[test]
    fn a_sparse_series_is_kept_whole() {
        let points = [(0.0, 1.0), (1.0, 3.0), (2.0, 2.0)];
        assert_eq!(envelope(&points, (0.0, 2.0), 500), points);
    }
}
