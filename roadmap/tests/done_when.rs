//! Issue 16's "done when", map part: 10 passes over 1 km of an ISO 8608 class C road, each with
//! a GNSS error of 3 m (forward or back at random) and an estimator-like error (5 mm, correlated
//! over 0.5 m), fill a map whose RMS error against the true road is at most half that of a
//! single pass.
//!
//! The error compared is the shape error of `roadmap::evaluate` (after the best along-road
//! shift) for the single pass and the map alike: no map built from GNSS alone knows the road's
//! absolute position better than the mean of its passes' errors, and the test checks that it
//! does know it that well (the map's datum lies within one cell of that mean).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use engine::road::RoadClass;
use roadmap::evaluate::Truth;
use roadmap::store::Options;
use roadmap::synthetic::{SyntheticPass, gnss_offsets};

#[test]
fn ten_passes_with_3_m_gnss_error_halve_the_error_of_one() {
    let truth = common::iso_road(RoadClass::C, 16);
    let (_dir, _path, mut store) = common::temp_map(&Options::default());
    let gnss = gnss_offsets(10, 3.0, 16);
    let sampled = Truth::sample(&truth, -10.0, 1010.0, 0.01);
    let range = (20.0, 980.0);
    let mut shape = Vec::new();
    for (i, &error) in gnss.iter().enumerate() {
        let mut spec = SyntheticPass::new(&format!("car-{i}"), 1000.0, 160 + i as u64);
        spec.gnss_offset = error;
        let receipt = store.upload("c", &spec.synthesize(&truth)).unwrap();
        assert!(receipt.status.fused(), "pass {i}: {receipt:?}");
        let profile = store.profile("c", None).unwrap();
        let errors = sampled.errors(&profile, range, 6.0).unwrap();
        eprintln!(
            "after {} passes: shape {:.2} mm, absolute {:.2} mm, shift {:.2} m (GNSS error {error} m, offset {:.3} m)",
            i + 1,
            errors.shape * 1e3,
            errors.absolute * 1e3,
            errors.shift,
            receipt.offset.unwrap()
        );
        shape.push(errors);
    }
    let (one, ten) = (shape[0], shape[9]);
    assert!(
        ten.shape <= 0.5 * one.shape,
        "10 passes: {} m against {} m for one",
        ten.shape,
        one.shape
    );
    // The single pass sits where its GNSS put it, the map where the mean of ten put it (a cell
    // at x holds the true road at x - error, found at shift -error).
    assert!(
        (one.shift + gnss[0]).abs() <= 0.05,
        "{one:?}, GNSS {}",
        gnss[0]
    );
    let mean = gnss.iter().sum::<f64>() / gnss.len() as f64;
    assert!(
        (ten.shift + mean).abs() <= 0.05,
        "{ten:?}, mean GNSS error {mean} m"
    );
}
