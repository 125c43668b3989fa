//! The fixed-lag smoother of the road height: zr at t_k given every measurement up to t_k+L.
//!
//! With the filter's prior error `e_j = x_j - x̂_j|j-1` and innovation
//! `ν_j = y_j - C x̂_j|j-1 - D F_j` (covariance `S_j`), each new innovation refines an earlier
//! state (Anderson & Moore, *Optimal Filtering*, 1979, ch. 7):
//!
//! ```text
//! x̂_k|j = x̂_k|j-1 + cov(x_k, e_j) Cᵀ S_j⁻¹ ν_j,      P_k|j = P_k|j-1 - cov(x_k, e_j) Cᵀ S_j⁻¹ C cov(x_k, e_j)ᵀ
//! cov(x_k, e_j+1) = cov(x_k, e_j) Φ_jᵀ,   Φ_j = Ad (I - K_j C),   cov(x_k, e_k) = P_k|k-1
//! ```
//!
//! The smoother keeps, for each of the last L samples, the road row of `cov(x_k, e_j)` and
//! the road's smoothed mean and variance, and updates all of them with every innovation: O(L)
//! work per step, exact for the time-varying filter (no steady-state assumption, so it is
//! right from the first step). The oldest sample, L steps back, is what it reports.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::{Matrix, N, Vector};

/// The most samples a smoother may hold (lag / step): 100 000 samples take 7 MB.
pub const MAX_LAG_STEPS: usize = 100_000;

/// One past sample of the road.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// Its time, s.
    pub time: f64,
    /// Smoothed road height, m.
    pub zr: f64,
    /// Its variance, m^2.
    pub var: f64,
    /// The road row of cov(x_k, e_j): how the current prior error correlates with it.
    pub cov: [f64; N],
}

impl Entry {
    /// Its value refined by the innovation (`u = Cᵀ S⁻¹ ν`, `w = Cᵀ S⁻¹ C`), not stored.
    pub fn refined(&self, u: &Vector, w: &Matrix) -> (f64, f64) {
        let c = Vector::from(self.cov);
        let zr = self.zr + c.dot(u);
        let var = (self.var - (w * c).dot(&c)).max(0.0);
        (zr, var)
    }
}

/// The last L samples of the road, oldest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Smoother {
    /// L, fixed at the first step from the lag and that step.
    pub lag_steps: Option<usize>,
    pub entries: VecDeque<Entry>,
}

impl Smoother {
    /// The oldest sample held, refined by the current innovation: (time, zr, variance).
    pub fn oldest(&self, u: &Vector, w: &Matrix) -> Option<(f64, f64, f64)> {
        self.entries.front().map(|e| {
            let (zr, var) = e.refined(u, w);
            (e.time, zr, var)
        })
    }

    /// Takes the innovation of this step into every sample, carries their correlations across
    /// the step (`phi = Ad (I - K C)`), then adds the present sample and drops what is older
    /// than the lag.
    pub fn absorb(&mut self, u: &Vector, w: &Matrix, phi: &Matrix, present: Entry) {
        for entry in &mut self.entries {
            let (zr, var) = entry.refined(u, w);
            let c = phi * Vector::from(entry.cov);
            *entry = Entry {
                zr,
                var,
                cov: c.into(),
                ..*entry
            };
        }
        self.entries.push_back(present);
        let keep = self.lag_steps.unwrap_or(0);
        while self.entries.len() > keep {
            self.entries.pop_front();
        }
    }
}
