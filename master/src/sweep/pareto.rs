//! The Pareto front of a trade-off: the runs no other run beats on both metrics, smaller being
//! better on each (every metric of a study is a cost: acceleration, tire load, travel).

/// Indices of the points of `points` (x, y) on the front, in order of increasing x. A point
/// is on it if no other point has x and y both at most its own and one of them smaller;
/// points with a NaN are never on it.
pub fn front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| !points[i].0.is_nan() && !points[i].1.is_nan())
        .collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.0.total_cmp(&pb.0).then(pa.1.total_cmp(&pb.1))
    });
    let mut best = f64::INFINITY;
    let mut on = Vec::new();
    for i in order {
        let (x, y) = points[i];
        // Sorted by x then y: a point is beaten iff an earlier one has a y at most its own
        // (an equal point is kept, it beats nothing).
        let equal_to_last = on.last().is_some_and(|&j: &usize| points[j] == (x, y));
        if y < best || equal_to_last {
            best = best.min(y);
            on.push(i);
        }
    }
    on
}

#[cfg(test)]
mod tests {
    use super::front;

    /// Brute force: the definition, pair by pair.
    fn dominated(points: &[(f64, f64)], i: usize) -> bool {
        let (x, y) = points[i];
        points
            .iter()
            .any(|&(a, b)| a <= x && b <= y && (a < x || b < y))
    }

    #[test]
    fn the_front_is_what_no_point_dominates() {
        let points: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                let t = f64::from(i) * 0.37;
                ((t.sin() * 7.0).round(), (t.cos() * 5.0 + t.sin()).round())
            })
            .collect();
        let mut on = front(&points);
        on.sort_unstable();
        let expected: Vec<usize> = (0..points.len())
            .filter(|&i| !dominated(&points, i))
            .collect();
        assert_eq!(on, expected);
    }
}
