//! Exact propagation between events: matrix exponentials of the augmented mode matrices, cached
//! per (mode, step length) so a fixed step costs one 4x11 matrix-vector product.

use nalgebra::SMatrix;

use super::events::{Switch, SwitchRows};
use super::mode::{Aug, AugMatrix, AugVector, Mode, N_AUG, spectral_bound, system_matrix};
use super::outputs::{OutputMatrix, output_matrix};
use super::params::Params;

/// The three switching functions (or their derivatives) as one matrix, for one product.
pub type SwitchMatrix = SMatrix<f64, 3, N_AUG>;

/// The mechanical rows of `exp(M*tau)`: the inputs' rows are plain polynomials, advanced in
/// closed form by [`advance`], so only these are needed.
pub type Propagator = SMatrix<f64, 4, N_AUG>;

/// Sub-interval length for the event search, in radians of the fastest mode: a switching
/// function, a sum of modes no faster than that, cannot cross zero twice in 0.1 rad unless it
/// grazes, which the extremum test of the step catches.
const SUBINTERVAL_RADIANS: f64 = 0.1;

/// Cache key of an empty slot.
const EMPTY: u64 = u64::MAX;

/// Everything about one mode that depends only on the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeTable {
    /// `y' = M y`.
    pub m: AugMatrix,
    /// Switching functions and derivatives, in [`Switch::ALL`] order.
    pub switches: [SwitchRows; 3],
    /// The switching functions stacked, [`Switch::ALL`] order.
    pub switch_f: SwitchMatrix,
    /// Their time derivatives in this mode, stacked.
    pub switch_d1: SwitchMatrix,
    /// The outputs, in [`super::outputs::RealOutput::ALL`] order.
    pub outputs: OutputMatrix,
}

impl ModeTable {
    fn new(p: &Params, mode: Mode) -> Self {
        let m = system_matrix(p, mode);
        let switches = Switch::ALL.map(|sw| SwitchRows::new(p, sw, &m));
        let mut switch_f = SwitchMatrix::zeros();
        let mut switch_d1 = SwitchMatrix::zeros();
        for (k, rows) in switches.iter().enumerate() {
            switch_f.set_row(k, &rows.f);
            switch_d1.set_row(k, &rows.d1);
        }
        let outputs = output_matrix(p, &m, &switches, mode);
        Self {
            m,
            switches,
            switch_f,
            switch_d1,
            outputs,
        }
    }
}

/// Tables derived from the parameters, plus the propagator cache; rebuilt identically from the
/// parameters, so never serialised.
#[derive(Debug, Clone)]
pub struct Derived {
    /// Per mode, in [`Mode::index`] order.
    pub modes: [ModeTable; 4],
    /// Which switching functions can switch with these parameters.
    pub watched: [bool; 3],
    /// Longest sub-interval of the event search, s.
    pub max_subinterval: f64,
    /// Per mode: the bits of the cached length and its propagator.
    cache: [(u64, Propagator); 4],
}

impl Derived {
    /// Builds the tables; the parameters must be valid.
    pub fn new(p: &Params) -> Self {
        let modes = Mode::ALL.map(|mode| ModeTable::new(p, mode));
        let rho = Mode::ALL
            .iter()
            .map(|&mode| spectral_bound(p, mode))
            .fold(0.0, f64::max);
        Self {
            modes,
            watched: Switch::ALL.map(|sw| sw.watched(p)),
            max_subinterval: SUBINTERVAL_RADIANS / rho,
            // A NaN bit pattern: matches no step length (those are finite).
            cache: [(EMPTY, Propagator::zeros()); 4],
        }
    }

    /// The tables of `mode`.
    pub fn table(&self, mode: Mode) -> &ModeTable {
        &self.modes[mode.index()]
    }

    /// The propagator of `mode` over `tau`, from the cache when `tau` is the cached length.
    pub fn cached(&mut self, mode: Mode, tau: f64) -> &Propagator {
        let key = tau.to_bits();
        let i = mode.index();
        let slot = &mut self.cache[i];
        if slot.0 != key {
            *slot = (key, propagator(&self.modes[i].m, tau));
        }
        &slot.1
    }

    /// The propagator of `mode` over an arbitrary `tau` (not cached).
    pub fn fresh(&self, mode: Mode, tau: f64) -> Propagator {
        propagator(&self.table(mode).m, tau)
    }
}

/// The mechanical rows of `exp(M*tau)`. `tau` is at most one sub-interval, so `M*tau` is small
/// and finite and the Pade approximant behind `exp` is well conditioned.
pub fn propagator(m: &AugMatrix, tau: f64) -> Propagator {
    (m * tau).exp().fixed_rows::<4>(0).into_owned()
}

/// `y(tau)` from `y(0)`: the mechanics by the propagator, the inputs by their polynomials.
pub fn advance(phi: &Propagator, y: &AugVector, tau: f64) -> AugVector {
    let x = phi * y;
    let mut out = *y;
    out.fixed_rows_mut::<4>(0).copy_from(&x);
    for (v, d1, d2) in [(Aug::ZR, Aug::ZR1, Aug::ZR2), (Aug::F, Aug::F1, Aug::F2)] {
        out[v] = y[v] + tau * (y[d1] + 0.5 * tau * y[d2]);
        out[d1] = y[d1] + tau * y[d2];
    }
    out
}
