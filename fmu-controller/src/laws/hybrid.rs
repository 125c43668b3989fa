//! Hybrid skyhook/groundhook: `alpha*skyhook + (1 - alpha)*groundhook`, with the gains of
//! those two laws; alpha in [0, 1] (1 = pure skyhook, comfort; 0 = pure groundhook, road
//! holding).

use fmi_export::variables::{Kind, Real};
use fmi_export::Variable;
use serde::{Deserialize, Serialize};

use super::groundhook::{self, Groundhook};
use super::skyhook::{self, Skyhook};
use super::unit::{ControlLaw, Has, Parameters, Sample, Tunes, tuned};
use crate::error::{ConfigError, all_finite, require};
use crate::measurements::Measurements;

/// The blend between the skyhook and the groundhook.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hybrid {
    /// In [0, 1]; default 0.5.
    pub alpha: f64,
}

impl Hybrid {
    pub const DEFAULT: Hybrid = Hybrid { alpha: 0.5 };
}

impl Default for Hybrid {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `alpha*kb*zs' + (1 - alpha)*(-kg*zu')`.
pub fn force(alpha: f64, kb: f64, kg: f64, m: &Measurements) -> f64 {
    alpha * skyhook::force(kb, m) + (1.0 - alpha) * groundhook::force(kg, m)
}

impl<P: Has<Skyhook> + Has<Groundhook>> ControlLaw<P> for Hybrid {
    const NAME: &'static str = "hybrid";
    const DESCRIPTION: &'static str = "alpha*skyhook + (1-alpha)*groundhook";

    fn check(&self) -> Result<(), ConfigError> {
        all_finite(&[("alpha", self.alpha)])?;
        let alpha = self.alpha;
        require("alpha", alpha, (0.0..=1.0).contains(&alpha), "in [0, 1]")
    }

    fn force(&self, sample: &Sample<'_, P>) -> f64 {
        let kb = Has::<Skyhook>::get(sample.laws).kb;
        let kg = Has::<Groundhook>::get(sample.laws).kg;
        force(self.alpha, kb, kg, sample.measurements)
    }
}

impl<M: Tunes<Self> + 'static> Parameters<M> for Hybrid {
    const VARIABLES: &'static [Variable<M>] = &[Variable::tunable(
        "alpha",
        "Hybrid blend: 1 = skyhook, 0 = groundhook",
        Kind::Real(
            Real::unit("").start(Self::DEFAULT.alpha).min(0.0).max(1.0),
            tuned!(alpha),
        ),
    )];
}
