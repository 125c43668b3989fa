//! Inverse-variance fusion: the error of a cell falls like sigma / sqrt(passes) for independent
//! noise, and the variance each cell reports is the error it has.
//!
//! The statistics: after N passes a cell's error e is Gaussian of variance v = 1 / sum(1/s_i^2)
//! (the passes' noises are independent draws, fixed seeds). Over M independent cells,
//! sum(e^2 / v) is chi-square with M degrees of freedom: mean M, standard deviation sqrt(2 M).
//! The tests accept the mean of e^2 / v within 1 +- 5 sqrt(2/M) (5 standard deviations: a
//! correct fusion fails it with probability below 1e-6), so M = 20 000 cells check it to 5 %.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use engine::road::RoadClass;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use roadmap::fuse::Cell;
use roadmap::store::Options;
use roadmap::synthetic::SyntheticPass;

const CELLS: usize = 20_000;

/// The chi-square bound of the module doc, for `m` cells.
fn bound(m: usize) -> f64 {
    5.0 * (2.0 / m as f64).sqrt()
}

/// Fuses `passes` noisy measurements into each of CELLS cells; returns the mean of e^2 / v and
/// the largest relative difference between the cell's variance and 1 / sum(1/s_i^2).
fn fuse_cells(
    passes: usize,
    sigmas: &dyn Fn(&mut ChaCha8Rng) -> f64,
    seed: u64,
) -> (f64, f64, f64) {
    let mut random = ChaCha8Rng::seed_from_u64(seed);
    let mut normalised = 0.0;
    let mut squared = 0.0;
    let mut worst: f64 = 0.0;
    for c in 0..CELLS {
        let truth = 0.01 * (c as f64 * 0.37).sin();
        let mut cell: Option<Cell> = None;
        let mut weight = 0.0;
        for _ in 0..passes {
            let sigma = sigmas(&mut random);
            let noise: f64 = StandardNormal.sample(&mut random);
            cell = Some(Cell::fold(cell, truth + sigma * noise, sigma));
            weight += 1.0 / (sigma * sigma);
        }
        let cell = cell.unwrap();
        let expected = 1.0 / weight;
        worst = worst.max((cell.variance - expected).abs() / expected);
        assert_eq!(cell.passes as usize, passes);
        let error = cell.height - truth;
        normalised += error * error / cell.variance;
        squared += error * error;
    }
    (
        normalised / CELLS as f64,
        (squared / CELLS as f64).sqrt(),
        worst,
    )
}

#[test]
fn error_falls_like_one_over_sqrt_passes_with_equal_sigmas() {
    let sigma = 0.005;
    let mut rms = Vec::new();
    for (i, &n) in [1usize, 2, 4, 8, 16, 32, 64].iter().enumerate() {
        let (ratio, error, worst) = fuse_cells(n, &|_| sigma, 100 + i as u64);
        assert!(
            (ratio - 1.0).abs() < bound(CELLS),
            "N = {n}: mean e^2/v = {ratio}"
        );
        assert!(worst < 1e-12, "N = {n}: variance off by {worst} (relative)");
        // The RMS error against sigma / sqrt(N): its square is the chi-square mean above.
        let expected = sigma / (n as f64).sqrt();
        assert!(
            (error / expected - 1.0).abs() < bound(CELLS) / 2.0 + 1e-3,
            "N = {n}: RMS {error} m, expected {expected} m"
        );
        rms.push(((n as f64).ln(), error.ln()));
    }
    // Least-squares slope of log RMS against log N: -1/2.
    let m = rms.len() as f64;
    let (sx, sy) = rms.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / m, sy / m);
    let slope = rms.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / rms.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!((slope + 0.5).abs() < 0.02, "slope {slope}");
}

#[test]
fn unequal_sigmas_are_weighted_by_inverse_variance() {
    // Passes of 2 to 10 mm: the fused variance is 1 / sum(1/s^2), and the error has it.
    for (i, &n) in [1usize, 3, 10, 30].iter().enumerate() {
        let (ratio, _, worst) = fuse_cells(n, &|r| r.random_range(0.002..0.010), 200 + i as u64);
        assert!(
            (ratio - 1.0).abs() < bound(CELLS),
            "N = {n}: mean e^2/v = {ratio}"
        );
        assert!(worst < 1e-12, "N = {n}: variance off by {worst} (relative)");
    }
}

#[test]
fn the_store_fuses_like_the_cells() {
    // Through the whole pipeline (upload, alignment, resampling, SQLite): white noise of 5 mm
    // sampled at the cell centres of a class C road, no GNSS error. The alignment finds shifts of
    // a fraction t of a cell (a few mm), and a cell then reads the pass between two independent
    // samples: its noise variance is ((1-t)^2 + t^2) s^2, not s^2. With equal sigmas the fused
    // error variance is s^2 sum_p ((1-t_p)^2 + t_p^2) / N^2, which the test expects (the cells
    // keep reporting s^2 / N: the sigma of the samples, on the safe side). The shift also moves
    // the road by s_p (mm) times its slope (RMS 0.017 on class C): under 1 % of the error
    // variance here, inside the chi-square bound. Neighbouring cells share a sample, so the
    // cells count as m / 2 independent ones in the bound.
    let truth = common::iso_road(RoadClass::C, 7);
    let (_dir, _path, mut store) = common::temp_map(&Options::default());
    let sigma = 0.005;
    let length = 500.0;
    let mut factors = Vec::new();
    for n in [1usize, 4, 16] {
        while factors.len() < n {
            let index = factors.len();
            let mut spec = SyntheticPass::new(&format!("car-{index}"), length, 1000 + index as u64);
            spec.spacing = 0.05;
            spec.correlation_length = 0.0;
            spec.sigma = sigma;
            let receipt = store.upload("r1", &spec.synthesize(&truth)).unwrap();
            assert!(receipt.status.fused(), "{receipt:?}");
            let offset = receipt.offset.unwrap();
            assert!(offset.abs() < 0.05, "{receipt:?}");
            let t = (-offset / 0.05).rem_euclid(1.0);
            factors.push((1.0 - t).powi(2) + t * t);
        }
        let profile = store.profile("r1", Some((25.0, length - 25.0))).unwrap();
        let m = profile.positions.len();
        let mut sum = 0.0;
        for i in 0..m {
            let e = profile.heights[i] - truth(profile.positions[i]);
            sum += e * e;
            assert_eq!(profile.counts[i] as usize, n);
            let reported = sigma / (n as f64).sqrt();
            assert!((profile.sigmas[i] / reported - 1.0).abs() < 1e-9);
        }
        let expected = sigma * sigma * factors.iter().sum::<f64>() / (n * n) as f64;
        let ratio = sum / m as f64 / expected;
        assert!(
            (ratio - 1.0).abs() < bound(m / 2),
            "N = {n}: RMS {} m against {} m expected, ratio of squares {ratio} over {m} cells",
            (sum / m as f64).sqrt(),
            expected.sqrt()
        );
    }
}
