//! The GNSS model of a vehicle reading the map: its position along the road is off by a bias
//! (constant over a run) plus a random walk, both in metres, reproducible from a seed.

use crate::sensors::standard_normal;

/// The error model: `e(t_k) = bias + w_k`, `w_0 = 0`, `w_{k+1} = w_k + walk * sqrt(h) * n_k`,
/// `n_k` standard normal, a pure function of (`seed`, k) so a run is reproducible bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Gnss {
    bias: f64,
    /// m/sqrt(s).
    walk: f64,
    seed: u64,
    drift: f64,
    index: u64,
}

impl Gnss {
    pub fn new(bias: f64, walk: f64, seed: u64) -> Self {
        Self {
            bias,
            walk,
            seed,
            drift: 0.0,
            index: 0,
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.drift = 0.0;
        self.index = 0;
    }

    /// The error now, m.
    pub fn error(&self) -> f64 {
        self.bias + self.drift
    }

    /// Advances the walk over a step of `h` s.
    pub fn advance(&mut self, h: f64) {
        if self.walk > 0.0 {
            self.drift += self.walk * h.max(0.0).sqrt() * standard_normal(self.seed, 1, self.index);
        }
        self.index += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walk_of_zero_is_the_bias_and_a_walk_is_reproducible() {
        let mut still = Gnss::new(3.0, 0.0, 1);
        (0..100).for_each(|_| still.advance(1e-3));
        assert_eq!(still.error(), 3.0);
        let run = |seed| {
            let mut g = Gnss::new(-1.0, 0.5, seed);
            (0..1000)
                .map(|_| {
                    g.advance(1e-2);
                    g.error()
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(4), run(4));
        assert_ne!(run(4), run(5));
    }

    #[test]
    fn the_walk_grows_as_the_square_root_of_time() {
        // Var w(T) = walk^2 T: 400 walks of 10 s at 0.5 m/sqrt(s) -> 2.5 m^2, within 5 sigma
        // of the sample variance (sqrt(2/400) relative).
        let finals: Vec<f64> = (0..400)
            .map(|seed| {
                let mut g = Gnss::new(0.0, 0.5, seed);
                (0..1000).for_each(|_| g.advance(1e-2));
                g.error()
            })
            .collect();
        let var = finals.iter().map(|e| e * e).sum::<f64>() / finals.len() as f64;
        assert!(
            (var / 2.5 - 1.0).abs() < 5.0 * (2.0f64 / 400.0).sqrt(),
            "{var}"
        );
    }
}
