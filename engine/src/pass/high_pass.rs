//! The high-pass a vehicle applies to its road profile before uploading it.
//!
//! A road estimated from accelerations and a deflection has no absolute height: below the body's
//! band (0.5 Hz, 40 m of road at 20 m/s) the estimate wanders with the accelerometers' biases, by
//! far more than the road's own relief, and differently on every pass. Two such passes of one
//! road correlate poorly, and fused they would average two drifts. So the profile is high-passed
//! in space, the same for every pass of every car: a second-order Butterworth high-pass of cutoff
//! wavelength `cutoff` (m), run forwards and backwards (zero phase, so the alignment finds no
//! shift the filter made; fourth order in effect, -6 dB at the cutoff). The map then holds the
//! road's relief shorter than the cutoff, which is what a suspension feels.
//!
//! Each pass through the filter starts from the steady state of its first sample (a constant
//! height gives zero), so the ends of a pass carry no step transient.

use std::f64::consts::{PI, SQRT_2};

/// A biquad, direct form I, of a second-order Butterworth high-pass.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// Cutoff at `f` cycles per sample spacing `h` (both per metre here), bilinear transform
    /// prewarped at the cutoff.
    fn butterworth_high_pass(f: f64, h: f64) -> Self {
        let k = (PI * f * h).tan();
        let norm = 1.0 / (1.0 + SQRT_2 * k + k * k);
        Self {
            b: [norm, -2.0 * norm, norm],
            a: [
                2.0 * (k * k - 1.0) * norm,
                (1.0 - SQRT_2 * k + k * k) * norm,
            ],
        }
    }

    /// The filter over `x`, from the steady state of a constant `x[0]` (output 0).
    fn run(&self, x: &[f64]) -> Vec<f64> {
        let first = x.first().copied().unwrap_or(0.0);
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, 0.0, 0.0);
        x.iter()
            .map(|&x0| {
                let y0 = self.b[0] * x0 + self.b[1] * x1 + self.b[2] * x2
                    - self.a[0] * y1
                    - self.a[1] * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect()
    }
}

/// `heights` sampled every `spacing` m, without the relief longer than `cutoff` m, zero phase.
/// A cutoff of 0 returns them as they are. Needs `cutoff > 2 * spacing` (below Nyquist).
pub fn high_pass(heights: &[f64], spacing: f64, cutoff: f64) -> Vec<f64> {
    if cutoff <= 0.0 {
        return heights.to_vec();
    }
    let filter = Biquad::butterworth_high_pass(1.0 / cutoff, spacing);
    let mut y = filter.run(heights);
    y.reverse();
    let mut y = filter.run(&y);
    y.reverse();
    y
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

    use super::*;

    fn rms(x: &[f64]) -> f64 {
        (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
    }

    /// A sine of wavelength `l` m over 400 m every 2 cm, and its RMS after the filter over the
    /// middle 200 m (away from the ends).
    fn gain(l: f64, cutoff: f64) -> f64 {
        let h = 0.02;
        let x: Vec<f64> = (0..20_000)
            .map(|i| (2.0 * PI * i as f64 * h / l).sin())
            .collect();
        let y = high_pass(&x, h, cutoff);
        rms(&y[5_000..15_000]) / rms(&x[5_000..15_000])
    }

    /// Forwards and backwards, the gain is |H|^2 of the Butterworth: 1 / (1 + (f_c/f)^4).
    #[test]
    fn the_gain_is_the_squared_butterworth_magnitude() {
        for l in [2.0, 5.0, 10.0, 20.0, 40.0, 80.0] {
            let ratio: f64 = l / 20.0; // f_c / f
            let expected = 1.0 / (1.0 + ratio.powi(4));
            let measured = gain(l, 20.0);
            assert!(
                (measured - expected).abs() < 2e-3,
                "wavelength {l} m: gain {measured}, expected {expected}"
            );
        }
    }

    #[test]
    fn a_constant_and_a_ramp_vanish_and_the_cutoff_zero_is_identity() {
        let h = 0.05;
        let constant = vec![0.3; 4000];
        assert!(rms(&high_pass(&constant, h, 20.0)) < 1e-12);
        let ramp: Vec<f64> = (0..4000).map(|i| 0.01 * i as f64 * h).collect();
        // A second-order high-pass has two zeros at 0: a ramp leaves only the start transient.
        assert!(rms(&high_pass(&ramp, h, 20.0)[1000..3000]) < 1e-6);
        assert_eq!(high_pass(&ramp, h, 0.0), ramp);
    }
}
