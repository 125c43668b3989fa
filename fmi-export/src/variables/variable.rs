//! One model variable, declared once.

use super::kind::Kind;
use modeldesc::{Causality, Initial, Variability};

/// One model variable of the model `M`: its interface (name, causality, attributes) and its
/// binding into `M`, in one entry. Built with the constructors below, which name the
/// causality and set the variability the standard expects of it; collected with
/// [`table`](super::table), which numbers the value references.
#[derive(Debug)]
pub struct Variable<M> {
    pub name: &'static str,
    /// Value reference, unique per base type; assigned by [`table`](super::table).
    pub vr: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` lets the standard's default apply (written as no attribute).
    pub initial: Option<Initial>,
    pub kind: Kind<M>,
    /// For outputs: the names of the inputs this output depends on at the same instant (direct
    /// feedthrough); `&[]` = none. Names, not indices, so the table reads as the physics does.
    pub depends_on: &'static [&'static str],
}

// By hand: derived impls would demand `M: Clone`.
impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Variable<M> {}

impl<M> Variable<M> {
    const fn new(
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        kind: Kind<M>,
    ) -> Self {
        Variable {
            name,
            vr: 0,
            description,
            causality,
            variability,
            initial: None,
            kind,
            depends_on: &[],
        }
    }

    /// A fixed parameter: set before initialisation, starting from its (exact) start value.
    pub const fn parameter(name: &'static str, description: &'static str, kind: Kind<M>) -> Self {
        Self::new(
            name,
            description,
            Causality::Parameter,
            Variability::Fixed,
            kind,
        )
    }

    /// A tunable parameter: set before initialisation and between steps.
    pub const fn tunable(name: &'static str, description: &'static str, kind: Kind<M>) -> Self {
        Self::new(
            name,
            description,
            Causality::Parameter,
            Variability::Tunable,
            kind,
        )
    }

    /// A calculated parameter: computed from the parameters, never set.
    pub const fn calculated_parameter(
        name: &'static str,
        description: &'static str,
        kind: Kind<M>,
    ) -> Self {
        let causality = Causality::CalculatedParameter;
        Self::new(name, description, causality, Variability::Fixed, kind)
    }

    /// An input: continuous if Real, discrete otherwise.
    pub const fn input(name: &'static str, description: &'static str, kind: Kind<M>) -> Self {
        let variability = time_varying(&kind);
        Self::new(name, description, Causality::Input, variability, kind)
    }

    /// An output (continuous if Real, discrete otherwise) that depends on the inputs named in
    /// `depends_on` at the same instant.
    pub const fn output(
        name: &'static str,
        description: &'static str,
        depends_on: &'static [&'static str],
        kind: Kind<M>,
    ) -> Self {
        let variability = time_varying(&kind);
        Variable {
            depends_on,
            ..Self::new(name, description, Causality::Output, variability, kind)
        }
    }

    /// The `initial` in force, with the standard's defaults (FMI 2.0, section 2.2.7).
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| modeldesc::default_initial(self.causality, self.variability))
    }

    /// Whether fmi2Set* may change the variable in the given phase of the FMI state machine
    /// (FMI 2.0 CS, section 4.2.4 and the table of section 2.2.7).
    pub fn settable_in(&self, phase: SetPhase) -> bool {
        if self.variability == Variability::Constant {
            return false;
        }
        let initial = self.effective_initial();
        match phase {
            SetPhase::Instantiated => {
                matches!(initial, Some(Initial::Exact | Initial::Approx))
                    || self.causality == Causality::Input
            }
            SetPhase::Initialization => {
                initial == Some(Initial::Exact) || self.causality == Causality::Input
            }
            SetPhase::Stepping => {
                self.causality == Causality::Input
                    || (self.causality == Causality::Parameter
                        && self.variability == Variability::Tunable)
            }
        }
    }
}

/// What a time-varying variable of this type is: Reals change continuously, the others only
/// at events.
const fn time_varying<M>(kind: &Kind<M>) -> Variability {
    match kind {
        Kind::Real(..) => Variability::Continuous,
        _ => Variability::Discrete,
    }
}

/// The phases in which fmi2Set* is allowed at all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetPhase {
    Instantiated,
    Initialization,
    Stepping,
}
