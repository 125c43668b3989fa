//! The 0.5-20 Hz band of the body's excitation: second-order Butterworth high-pass at 0.5 Hz
//! and low-pass at 20 Hz, bilinear transform prewarped at each corner, run forwards and
//! backwards (zero phase, so an estimate that lags is not forgiven by the filter's own lag).

use std::f64::consts::{PI, SQRT_2};

/// One biquad section, direct form I.
#[derive(Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// Butterworth, Q = 1/sqrt 2, corner `f` Hz at sample period `h` s.
    fn butterworth(f: f64, h: f64, high_pass: bool) -> Self {
        let k = (PI * f * h).tan();
        let norm = 1.0 / (1.0 + SQRT_2 * k + k * k);
        let a = [
            2.0 * (k * k - 1.0) * norm,
            (1.0 - SQRT_2 * k + k * k) * norm,
        ];
        let b = if high_pass {
            [norm, -2.0 * norm, norm]
        } else {
            [k * k * norm, 2.0 * k * k * norm, k * k * norm]
        };
        Self { b, a }
    }

    fn run(&self, x: &[f64]) -> Vec<f64> {
        let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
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

/// The signal in the 0.5-20 Hz band, zero phase.
pub fn band_pass(x: &[f64], h: f64) -> Vec<f64> {
    let sections = [
        Biquad::butterworth(0.5, h, true),
        Biquad::butterworth(20.0, h, false),
    ];
    let mut y = x.to_vec();
    for s in &sections {
        y = s.run(&y);
        y.reverse();
        y = s.run(&y);
        y.reverse();
    }
    y
}

pub fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}
