//! Alignment by cross-correlation on an ISO 8608 class C road (the engine's generator): known
//! GNSS offsets of 0 to 5 m are recovered to within one cell (5 cm), and a pass that does not
//! correlate is stored but not fused.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use engine::road::RoadClass;
use roadmap::PassStatus;
use roadmap::store::Options;
use roadmap::synthetic::SyntheticPass;

const CELL: f64 = 0.05;

/// A pass of the estimator's kind: 2 cm samples, 5 mm error correlated over 0.5 m.
fn pass(truth: &dyn Fn(f64) -> f64, gnss: f64, seed: u64) -> roadmap::Pass {
    let mut spec = SyntheticPass::new(&format!("car-{seed}"), 300.0, seed);
    spec.start = 10.0;
    spec.gnss_offset = gnss;
    spec.synthesize(truth)
}

#[test]
fn known_offsets_of_0_to_5_m_are_recovered_within_one_cell() {
    let truth = common::iso_road(RoadClass::C, 3);
    let (_dir, _path, mut store) = common::temp_map(&Options::default());
    // The reference pass has exact positions, so the cells' frame is the true one and a pass
    // reported `gnss` m ahead must be shifted by -gnss.
    let first = store.upload("c", &pass(&truth, 0.0, 1)).unwrap();
    assert_eq!(first.status, PassStatus::Reference);
    let offsets = [
        0.0, 0.5, 1.0, 1.37, 2.0, 2.5, 3.0, 3.21, 4.0, 4.5, 5.0, -1.0, -2.63, -4.0, -5.0,
    ];
    for (i, &gnss) in offsets.iter().enumerate() {
        let receipt = store
            .upload("c", &pass(&truth, gnss, 10 + i as u64))
            .unwrap();
        assert_eq!(receipt.status, PassStatus::Aligned, "{gnss} m: {receipt:?}");
        let found = receipt.offset.unwrap();
        assert!(
            (found + gnss).abs() <= CELL,
            "GNSS error {gnss} m: offset found {found} m (confidence {:?})",
            receipt.confidence
        );
        assert!(receipt.confidence.unwrap() > 0.8, "{receipt:?}");
    }
    // Every pass is listed with the offset it got.
    let listed = store.passes("c").unwrap();
    assert_eq!(listed.len(), offsets.len() + 1);
    for (summary, gnss) in listed[1..].iter().zip(offsets) {
        assert!((summary.offset.unwrap() + gnss).abs() <= CELL);
    }
}

#[test]
fn opposite_errors_of_5_m_on_the_first_and_the_next_pass_align() {
    // The worst case of 1-5 m errors for the default window: the map's frame is 5 m ahead, the
    // new pass 5 m back, 10 m apart.
    let truth = common::iso_road(RoadClass::C, 11);
    let (_dir, _path, mut store) = common::temp_map(&Options::default());
    store.upload("c", &pass(&truth, 5.0, 1)).unwrap();
    let receipt = store.upload("c", &pass(&truth, -5.0, 2)).unwrap();
    assert_eq!(receipt.status, PassStatus::Aligned, "{receipt:?}");
    assert!(
        (receipt.offset.unwrap() - 10.0).abs() <= CELL,
        "{receipt:?}"
    );
}

#[test]
fn a_pass_that_does_not_correlate_is_stored_but_not_fused() {
    let truth = common::iso_road(RoadClass::C, 3);
    let other = common::iso_road(RoadClass::C, 99);
    let (_dir, _path, mut store) = common::temp_map(&Options::default());
    store.upload("c", &pass(&truth, 0.0, 1)).unwrap();
    store.upload("c", &pass(&truth, 2.0, 2)).unwrap();
    let before = store.profile("c", None).unwrap();
    // Another road altogether (a wrong road id, a car that took a turn): no shift fits.
    let receipt = store.upload("c", &pass(&other, 0.0, 3)).unwrap();
    assert_eq!(receipt.status, PassStatus::Weak, "{receipt:?}");
    assert!(receipt.confidence.unwrap() < 0.5);
    assert_eq!(receipt.cells_fused, 0);
    assert!(
        receipt
            .reason
            .as_deref()
            .unwrap()
            .contains("below the threshold"),
        "{receipt:?}"
    );
    // The map is unchanged, bit for bit, and the pass is kept with its verdict.
    assert_eq!(store.profile("c", None).unwrap(), before);
    let listed = store.passes("c").unwrap();
    assert_eq!(listed.len(), 3);
    assert_eq!(listed[2].status, PassStatus::Weak);
    assert_eq!(listed[2].confidence, receipt.confidence);
    let stored = store.pass("c", listed[2].pass_id).unwrap().unwrap();
    assert_eq!(stored, pass(&other, 0.0, 3));
}

#[test]
fn a_shift_outside_the_window_is_weak_and_no_overlap_is_not_fused() {
    let truth = common::iso_road(RoadClass::C, 3);
    let options = Options {
        align: roadmap::AlignConfig {
            window: 2.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let (_dir, _path, mut store) = common::temp_map(&options);
    store.upload("c", &pass(&truth, 0.0, 1)).unwrap();
    let before = store.profile("c", None).unwrap();
    // 4 m off with a 2 m window: the best fit lies on the window's edge or below threshold.
    let receipt = store.upload("c", &pass(&truth, 4.0, 2)).unwrap();
    assert_eq!(receipt.status, PassStatus::Weak, "{receipt:?}");
    // Far down the road: nothing to correlate with.
    let mut far = SyntheticPass::new("far", 100.0, 3);
    far.start = 5_000.0;
    let receipt = store.upload("c", &far.synthesize(&truth)).unwrap();
    assert_eq!(receipt.status, PassStatus::NoOverlap, "{receipt:?}");
    assert_eq!(receipt.offset, None);
    assert_eq!(store.profile("c", None).unwrap(), before);
    assert_eq!(store.passes("c").unwrap().len(), 3);
}
