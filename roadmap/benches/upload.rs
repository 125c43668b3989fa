//! What an upload costs: a 1 km pass (50 001 samples at 2 cm, 20 001 cells) aligned within
//! +-12 m (481 shifts) and fused into a map file of 10 passes, and the alignment alone.
//! `cargo bench -p roadmap --bench upload`; figures in BENCHMARKS.md.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use criterion::{Criterion, criterion_group, criterion_main};
use engine::road::{RandomRoad, RandomRoadSpec, RoadClass};
use roadmap::align::{AlignConfig, align};
use roadmap::resample::Grid;
use roadmap::store::Store;
use roadmap::synthetic::SyntheticPass;

fn bench(c: &mut Criterion) {
    let road = RandomRoad::new(RandomRoadSpec::class(RoadClass::C, 20.0, 1)).unwrap();
    let truth = |x: f64| road.height_at(x);
    let passes: Vec<_> = (0..10u64)
        .map(|i| {
            let mut spec = SyntheticPass::new("bench", 1000.0, i);
            spec.gnss_offset = if i % 2 == 0 { 3.0 } else { -3.0 };
            spec.synthesize(&truth)
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let mut store = Store::open(&dir.path().join("bench.sqlite")).unwrap();
    for pass in &passes {
        store.upload("c", pass).unwrap();
    }
    let mut group = c.benchmark_group("roadmap");
    group.sample_size(10);
    group.bench_function("upload 1 km pass into a 10-pass map", |b| {
        b.iter(|| store.upload("c", &passes[1]).unwrap())
    });
    let grid = Grid {
        cell_size: 0.05,
        max_gap: 1.0,
    };
    let map = grid.resample(&passes[0], 0.0);
    let own = grid.resample(&passes[1], 0.0);
    group.bench_function("align 1 km pass, +-12 m window", |b| {
        b.iter(|| align(&own, &map, 0.05, 0.0, &AlignConfig::default()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
