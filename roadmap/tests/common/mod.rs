//! Shared by the tests: an ISO 8608 road from the engine, temporary map files.

#![allow(dead_code)]

use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};
use roadmap::store::{Options, Store};

/// The engine's ISO 8608 road of `class` (the same generator as the experiments), as a
/// function of distance in m.
pub fn iso_road(class: RoadClass, seed: u64) -> impl Fn(f64) -> f64 {
    let road = RandomRoad::new(RandomRoadSpec::class(class, 20.0, seed)).unwrap();
    move |x| road.height_at(x)
}

/// A fresh map file in a temporary folder (kept alive with the folder).
pub fn temp_map(options: &Options) -> (tempfile::TempDir, std::path::PathBuf, Store) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.sqlite");
    let store = Store::open_with(&path, options).unwrap();
    (dir, path, store)
}
