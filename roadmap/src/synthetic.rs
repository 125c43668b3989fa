//! Synthetic passes: what a vehicle's road estimator would upload, made from a known road, so the
//! map can be tested and demonstrated against the truth.
//!
//! Noise model (documented in the README): the estimate is the true height plus a stationary
//! Gaussian error of standard deviation `sigma`, first-order Gauss-Markov along the road with
//! correlation length `correlation_length` (an estimator's error is band-limited, not white;
//! 0 gives white noise), independent between passes. The positions are the true ones plus one
//! constant GNSS error per pass (`gnss_offset`): over the minute a pass lasts a GNSS error barely
//! moves. Every pass reports `sigma` as its sigmas.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::pass::Pass;

/// One synthetic pass over `start` .. `start + length` m of the true road.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticPass {
    pub vehicle_id: String,
    /// s since 1970.
    pub time: f64,
    /// m/s.
    pub speed: f64,
    /// True position of the first sample, m.
    pub start: f64,
    /// m.
    pub length: f64,
    /// Distance between samples, m (0.02: an estimator at 1 kHz at 20 m/s).
    pub spacing: f64,
    /// Standard deviation of the height error, m.
    pub sigma: f64,
    /// Correlation length of the height error, m (0: white).
    pub correlation_length: f64,
    /// Added to every true position, m.
    pub gnss_offset: f64,
    pub seed: u64,
}

impl SyntheticPass {
    /// A pass of `length` m from 0 m at 20 m/s, sampled every 2 cm, 5 mm error correlated over
    /// 0.5 m, no GNSS error.
    pub fn new(vehicle_id: &str, length: f64, seed: u64) -> Self {
        Self {
            vehicle_id: vehicle_id.to_owned(),
            time: 1.7e9,
            speed: 20.0,
            start: 0.0,
            length,
            spacing: 0.02,
            sigma: 0.005,
            correlation_length: 0.5,
            gnss_offset: 0.0,
            seed,
        }
    }

    /// The pass over the true road `road` (height in m at a distance in m).
    pub fn synthesize(&self, road: &dyn Fn(f64) -> f64) -> Pass {
        let count = (self.length / self.spacing).floor() as usize + 1;
        let mut random = ChaCha8Rng::seed_from_u64(self.seed);
        let rho = if self.correlation_length > 0.0 {
            (-self.spacing / self.correlation_length).exp()
        } else {
            0.0
        };
        let innovation = (1.0 - rho * rho).sqrt();
        let mut error: f64 = self.sigma * normal(&mut random);
        let mut pass = Pass {
            vehicle_id: self.vehicle_id.clone(),
            time: self.time,
            speed: self.speed,
            positions: Vec::with_capacity(count),
            heights: Vec::with_capacity(count),
            sigmas: vec![self.sigma; count],
        };
        for i in 0..count {
            let x = self.start + i as f64 * self.spacing;
            if i > 0 {
                error = rho * error + innovation * self.sigma * normal(&mut random);
            }
            pass.positions.push(x + self.gnss_offset);
            pass.heights.push(road(x) + error);
        }
        pass
    }
}

fn normal(random: &mut impl Rng) -> f64 {
    StandardNormal.sample(random)
}

/// `count` GNSS errors of `magnitude` m each, forward or back at random (seeded).
pub fn gnss_offsets(count: usize, magnitude: f64, seed: u64) -> Vec<f64> {
    let mut random = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            if random.random::<bool>() {
                magnitude
            } else {
                -magnitude
            }
        })
        .collect()
}
