//! The fixed-lag smoother of the road height: zr at t_k given every measurement up to at least
//! t_k + L.
//!
//! Why it is needed, and why its lag is seconds: the car's common height above the road's long
//! waves is unobservable (the accelerometers give it only through a double integration that
//! drifts), so the filter's estimate at t_k, the best one from the past alone, shrinks all of
//! the road towards the prior's mean, in band as much as below it (zr_hat is 0.78 of the road
//! at every frequency from 0.5 to 20 Hz on class C at 20 m/s, on the filter's own model as on
//! the plant, without bias states). Data after t_k tell
//! the drift from the road: with 8 s of them the estimate in band is as good as a smoother
//! over the whole run (0.026 of the road against the filter's 0.22, on the filter's own model).
//!
//! The smoother is the modified Bryson-Frazier form (Bierman, *Factorization Methods for
//! Discrete Sequential Estimation*, 1977, ch. 10), run backwards over the samples held. With
//! the filter's prior (x̂_k|k-1, P_k), innovation ν_k (covariance S_k), gain K_k and the prior
//! error's transition Φ_k = Ad (I - K_k C):
//!
//! ```text
//! λ_k = Cᵀ S_k⁻¹ ν_k + Φ_kᵀ λ_k+1,               λ = 0 after the newest sample held
//! Λ_k = Cᵀ S_k⁻¹ C   + Φ_kᵀ Λ_k+1 Φ_k,            Λ = 0 likewise
//! x̂_k|n = x̂_k|k-1 + P_k λ_k,   P_k|n = P_k - P_k Λ_k P_k
//! ```
//!
//! exact for the time-varying filter (no steady state assumed). Only the road's row of P_k is
//! needed. Rather than refine every sample at every step (O(L) matrix products per step), the
//! smoother runs the recursion once per block of B = lag/5 samples, over the lag's samples
//! held, and releases the B oldest, each then smoothed with at least 4/5 of the lag of later
//! data; it
//! hands them out one per step, so the sample reported is always exactly the lag old. The work
//! per step is that of (L + B)/B = 5 backward steps.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::state::ZR;
use super::{M, Matrix, MeasMatrix, MeasSquare, MeasVector, N, Vector};

/// The most samples a smoother may hold (lag / step), 0.5 kB each: 100 000 (the default 8 s
/// lag at steps down to 0.08 ms; 100 s at 1 kHz) take 49 MB.
pub const MAX_LAG_STEPS: usize = 100_000;

/// How many blocks one lag is cut into: each released sample has seen at least
/// (BLOCKS - 1)/BLOCKS of the lag.
pub const BLOCKS: usize = 5;

/// What the filter knew at one sample, all the backward recursion needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Its time, s.
    pub time: f64,
    /// The prior road height x̂_k|k-1, m.
    pub zr: f64,
    /// The filtered road height x̂_k|k (m) and its variance (m^2), reported until the first
    /// block is smoothed.
    pub filtered: (f64, f64),
    /// The road's row of the prior covariance P_k.
    pub p_row: [f64; N],
    /// The innovation ν_k.
    pub nu: [f64; M],
    /// S_k⁻¹.
    pub s_inv: [[f64; M]; M],
    /// The gain K_k, by columns.
    pub gain: [[f64; N]; M],
    /// Which of [`Smoother::transitions`] took the filter from this sample to the next.
    pub transition: u64,
}

/// A sample smoothed and waiting to be reported: (time s, height m, variance m^2).
pub type Smoothed = (f64, f64, f64);

/// The smoother: the samples held, the ones released, the step matrices they refer to.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Smoother {
    /// The lag in steps, fixed at the first step from the lag and that step.
    pub lag_steps: Option<usize>,
    /// The samples not yet released, oldest first.
    pub held: VecDeque<Sample>,
    /// Released samples, oldest first; the first is the one reported.
    pub ready: VecDeque<Smoothed>,
    /// `Ad` of the steps held, each with its key; few, as the step and the speed rarely change.
    pub transitions: Vec<(u64, [[f64; N]; N])>,
}

impl Smoother {
    /// The samples per block for a lag of `lag_steps`.
    pub fn block(lag_steps: usize) -> usize {
        (lag_steps / BLOCKS).max(1)
    }

    /// The sample to report now: the oldest released one, the lag old; until the first block
    /// is released, the oldest held one as the filter had it.
    pub fn report(&self) -> Option<Smoothed> {
        self.ready.front().copied().or_else(|| {
            self.held
                .front()
                .map(|s| (s.time, s.filtered.0, s.filtered.1))
        })
    }

    /// Drops the sample reported at this step, records the one the filter just committed
    /// (its step's `Ad` with it) and, when the lag is full, smooths and releases a block.
    pub fn absorb(&mut self, sample: Sample, ad: &Matrix, c: &MeasMatrix) {
        let lag = self.lag_steps.unwrap_or(0);
        self.ready.pop_front();
        let transition = self.remember(ad);
        self.held.push_back(Sample {
            transition,
            ..sample
        });
        if self.held.len() >= lag.max(1) {
            self.release(Self::block(lag).min(self.held.len()), c);
        }
        self.forget();
    }

    /// Runs the backward recursion over every sample held and releases the `count` oldest.
    fn release(&mut self, count: usize, c: &MeasMatrix) {
        let mut lambda = Vector::zeros();
        let mut big_lambda = Matrix::zeros();
        let mut out = Vec::with_capacity(count);
        for (i, s) in self.held.iter().enumerate().rev() {
            let phi = self.phi(s, c);
            let ct_s_inv = c.transpose() * MeasSquare::from(s.s_inv);
            lambda = ct_s_inv * MeasVector::from(s.nu) + phi.transpose() * lambda;
            big_lambda = ct_s_inv * c + phi.transpose() * big_lambda * phi;
            if i < count {
                let p = Vector::from(s.p_row);
                let zr = s.zr + p.dot(&lambda);
                let var = (p[ZR] - (big_lambda * p).dot(&p)).max(0.0);
                out.push((s.time, zr, var));
            }
        }
        self.ready.extend(out.into_iter().rev());
        self.held.drain(..count);
    }

    /// Φ_k = Ad (I - K_k C) of a sample.
    fn phi(&self, s: &Sample, c: &MeasMatrix) -> Matrix {
        let ad = self
            .transitions
            .iter()
            .find(|(key, _)| *key == s.transition)
            .map_or_else(Matrix::identity, |(_, m)| Matrix::from(*m));
        let k = nalgebra::SMatrix::<f64, N, M>::from(s.gain);
        ad * (Matrix::identity() - k * c)
    }

    /// Every value of a restored smoother is finite.
    pub fn is_finite(&self) -> bool {
        let samples = self.held.iter().all(|s| {
            [s.time, s.zr, s.filtered.0, s.filtered.1]
                .into_iter()
                .chain(s.p_row)
                .chain(s.nu)
                .chain(s.s_inv.into_iter().flatten())
                .chain(s.gain.into_iter().flatten())
                .all(f64::is_finite)
        });
        let ready = self
            .ready
            .iter()
            .all(|&(t, z, v)| t.is_finite() && z.is_finite() && v.is_finite());
        let transitions = self
            .transitions
            .iter()
            .all(|(_, m)| m.iter().flatten().all(|v| v.is_finite()));
        samples && ready && transitions
    }

    /// A restored smoother holds no more samples than its lag, and every sample's step matrix.
    pub fn is_consistent(&self) -> bool {
        let lag = self.lag_steps.unwrap_or(0);
        let known = self
            .held
            .iter()
            .all(|s| self.transitions.iter().any(|(k, _)| *k == s.transition));
        self.held.len() < lag.max(1) + usize::from(lag == 0)
            && self.ready.len() <= Self::block(lag)
            && known
    }

    /// The key of `ad`: the newest transition's if it is the same matrix, else a new one.
    fn remember(&mut self, ad: &Matrix) -> u64 {
        let ad: [[f64; N]; N] = (*ad).into();
        match self.transitions.last() {
            Some((key, m)) if *m == ad => *key,
            last => {
                let key = last.map_or(0, |(k, _)| k + 1);
                self.transitions.push((key, ad));
                key
            }
        }
    }

    /// Drops the step matrices no held sample refers to: the samples' keys never fall, so
    /// those older than the oldest sample's.
    fn forget(&mut self) {
        if let Some(oldest) = self.held.front().map(|s| s.transition) {
            self.transitions.retain(|(key, _)| *key >= oldest);
        }
    }
}
