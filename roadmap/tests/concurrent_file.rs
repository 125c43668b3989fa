//! Two connections writing one map file at once (two processes, or `qcar map import` beside a
//! running server): SQLite's lock and the upload's immediate transaction lose nothing.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use engine::road::RoadClass;
use roadmap::store::{Options, Store};
use roadmap::synthetic::SyntheticPass;
use roadmap::{AlignConfig, PassStatus};

#[test]
fn two_writers_on_one_file_lose_nothing() {
    let options = Options {
        align: AlignConfig {
            window: 1.0,
            min_overlap: 10.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let (_dir, path, mut store) = common::temp_map(&options);
    let truth = common::iso_road(RoadClass::C, 4);
    let mut first = SyntheticPass::new("first", 20.0, 1);
    first.spacing = 0.05;
    store.upload("r", &first.synthesize(&truth)).unwrap();
    let writers: Vec<_> = (0..2u64)
        .map(|w| {
            let path = path.clone();
            std::thread::spawn(move || {
                let truth = common::iso_road(RoadClass::C, 4);
                let mut store = Store::open_with(&path, &options).unwrap();
                for i in 0..50 {
                    let mut spec = SyntheticPass::new(&format!("w{w}"), 20.0, 100 * w + i + 2);
                    spec.spacing = 0.05;
                    let receipt = store.upload("r", &spec.synthesize(&truth)).unwrap();
                    assert_eq!(receipt.status, PassStatus::Aligned);
                }
            })
        })
        .collect();
    for w in writers {
        w.join().unwrap();
    }
    assert_eq!(store.passes("r").unwrap().len(), 101);
    let profile = store.profile("r", Some((1.0, 19.0))).unwrap();
    assert_eq!(profile.fused_passes, 101);
    assert!(profile.counts.iter().all(|&c| c == 101));
}
