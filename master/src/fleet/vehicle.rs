//! The vehicles of the fleet: each the default quarter car with its own body mass, its own
//! sensors' noise and its own GNSS error, all drawn from the study's seed.

use engine::sensors::standard_normal;

/// One vehicle of the fleet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    /// 1 .. K, the order in which they drive the road.
    pub number: usize,
    /// Body mass, kg.
    pub ms: f64,
    /// Seed of its sensors' noise.
    pub sensor_seed: u64,
    /// The sign of its GNSS bias (+1 ahead, -1 behind); the size is the study's level.
    pub gnss_sign: f64,
}

/// The K vehicles: body mass uniform in `Vehicle::DEFAULT.ms x (1 +- variation)` (the uniform
/// from the normal by its CDF, so one seeded generator serves both).
pub fn fleet(count: usize, variation: f64, seed: u64) -> Vec<Vehicle> {
    let nominal = fmu_plant::Vehicle::DEFAULT.ms;
    (1..=count)
        .map(|number| {
            let k = number as u64;
            let u = normal_cdf(standard_normal(seed, 2, k));
            Vehicle {
                number,
                ms: nominal * (1.0 + variation * (2.0 * u - 1.0)),
                sensor_seed: seed.wrapping_mul(1000).wrapping_add(k),
                gnss_sign: if standard_normal(seed, 3, k) >= 0.0 {
                    1.0
                } else {
                    -1.0
                },
            }
        })
        .collect()
}

/// The standard normal CDF (Abramowitz-Stegun 7.1.26 for erf, |error| < 1.5e-7: a mass drawn
/// to a part in 10^7 is enough).
fn normal_cdf(z: f64) -> f64 {
    let x = z.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erf = 1.0 - poly * (-x * x).exp();
    if z >= 0.0 {
        0.5 * (1.0 + erf)
    } else {
        0.5 * (1.0 - erf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masses_lie_within_the_variation_and_spread_over_it() {
        let nominal = fmu_plant::Vehicle::DEFAULT.ms;
        let cars = fleet(400, 0.2, 7);
        assert!(cars.iter().all(|c| (c.ms / nominal - 1.0).abs() <= 0.2));
        // Uniform on +-20 %: mean 0, standard deviation 0.2/sqrt(3).
        let d: Vec<f64> = cars.iter().map(|c| c.ms / nominal - 1.0).collect();
        let mean = d.iter().sum::<f64>() / 400.0;
        let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 399.0).sqrt();
        assert!(mean.abs() < 4.0 * 0.2 / 3f64.sqrt() / 20.0, "{mean}");
        assert!((sd / (0.2 / 3f64.sqrt()) - 1.0).abs() < 0.15, "{sd}");
        assert_eq!(fleet(12, 0.2, 7), fleet(12, 0.2, 7));
        assert!((normal_cdf(1.0) - 0.841_344_746).abs() < 2e-7);
    }
}
