//! A model's variables as the test kit sees them: sorted by what a caller may do with each,
//! and the values a correct importer would set.

use super::rng::Rng;
use crate::{BaseType, Causality, Kind, Model, Real, Variability, Variable};

/// The variables of `M`, sorted by what a caller may do with them.
pub(super) struct Table<M: 'static> {
    pub(super) all: Vec<&'static Variable<M>>,
    /// Settable before initialization ends: parameters (fixed or tunable) and inputs.
    pub(super) initial: Vec<&'static Variable<M>>,
    /// Settable while stepping: inputs and tunable parameters.
    pub(super) running: Vec<&'static Variable<M>>,
    /// Never settable: outputs, locals, calculated parameters, constants.
    pub(super) never: Vec<&'static Variable<M>>,
    pub(super) outputs: Vec<u32>,
    pub(super) inputs: Vec<u32>,
}

impl<M: Model> Table<M> {
    pub(super) fn of() -> Self {
        let all: Vec<_> = M::VARIABLES.iter().collect();
        let is_param = |v: &Variable<M>| {
            v.causality == Causality::Parameter
                && matches!(v.variability, Variability::Fixed | Variability::Tunable)
        };
        let initial = all
            .iter()
            .copied()
            .filter(|v| is_param(v) || v.causality == Causality::Input)
            .collect();
        let running = all
            .iter()
            .copied()
            .filter(|v| {
                v.causality == Causality::Input
                    || (is_param(v) && v.variability == Variability::Tunable)
            })
            .collect();
        let never = all
            .iter()
            .copied()
            .filter(|v| !is_param(v) && v.causality != Causality::Input)
            .collect();
        let real_vrs = |c: Causality| {
            all.iter()
                .filter(|v| v.causality == c && v.kind.base_type() == BaseType::Real)
                .map(|v| v.vr)
                .collect()
        };
        Table {
            outputs: real_vrs(Causality::Output),
            inputs: real_vrs(Causality::Input),
            all,
            initial,
            running,
            never,
        }
    }

    pub(super) fn vrs(&self, base: BaseType) -> Vec<u32> {
        let mut vrs: Vec<u32> = self
            .all
            .iter()
            .filter(|v| v.kind.base_type() == base)
            .map(|v| v.vr)
            .collect();
        vrs.dedup();
        vrs
    }

    /// A value reference no variable of `base` has.
    pub(super) fn unknown_vr(&self, base: BaseType, rng: &mut Rng) -> u32 {
        let used = self.vrs(base);
        loop {
            let vr = match rng.below(3) {
                0 => u32::MAX - rng.below(4) as u32,
                1 => 1_000_000 + rng.below(1000) as u32,
                _ => rng.below(64) as u32,
            };
            if !used.contains(&vr) {
                return vr;
            }
        }
    }
}

/// A value a correct importer might set: near the start value, inside the declared range.
pub(super) fn good_real<M>(v: &Variable<M>, rng: &mut Rng) -> f64 {
    let Kind::Real(
        Real {
            min, max, start, ..
        },
        _,
    ) = v.kind
    else {
        return 0.0;
    };
    let start = start.unwrap_or(0.0);
    let raw = if v.causality == Causality::Input {
        let scale = if start != 0.0 { start.abs() } else { 1.0 };
        start + scale * (2.0 * rng.unit() - 1.0) * 0.5
    } else if start.is_finite() {
        start * (0.8 + 0.45 * rng.unit())
    } else {
        start
    };
    raw.clamp(
        min.unwrap_or(f64::NEG_INFINITY),
        max.unwrap_or(f64::INFINITY),
    )
}
