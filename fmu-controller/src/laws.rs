//! The control laws, one module each, and the registry that makes them the `law` parameter.
//!
//! A law is one unit ([`ControlLaw`], [`Parameters`]): its module holds its parameters (struct,
//! defaults, checks, FMU variables), its formula and its enumeration item. `laws!` below lists
//! every law once, with its enumeration value, and derives from that one list the [`Law`]
//! enumeration, its items in modelDescription.xml, the parameters of every law ([`LawParams`])
//! with their FMU variables, and the dispatch to the selected law. Adding a law is a module and
//! a line here (see the README, "Adding a control law").
//!
//! Sign convention (physics.md): `F` is the actuator force between the masses, `+F` on the sprung
//! mass (body), `-F` on the unsprung mass (wheel). Every signal is a deviation from the static
//! equilibrium, so each law gives `F = 0` at rest.

mod unit;

use std::marker::PhantomData;

use fmi_export::Variable;
use fmi_export::variables::EnumerationItem;
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
pub use crate::measurements::{InputError, Measurements};
pub use unit::{ControlLaw, Has, Parameters, Sample, Tunes};

/// Declares the laws: `value Variant => module::Type`, where `value` is the law's item value
/// in the `ControlLaw` enumeration (the number experiment files and tools use: never reuse or
/// renumber one) and `module` the law's file in `laws/`. The order is the order of the laws'
/// parameters in modelDescription.xml.
macro_rules! laws {
    ($($value:literal $variant:ident => $module:ident::$law:ident),+ $(,)?) => {
        $(pub mod $module;)+
        $(pub use $module::$law;)+

        /// The control law, chosen by the `law` parameter. Discriminants are its FMI values.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum Law {
            $(
                #[doc = concat!("[`", stringify!($law), "`]")]
                $variant = $value,
            )+
        }

        impl Law {
            /// Every law, in registration order.
            pub const ALL: [Law; [$($value),+].len()] = [$(Law::$variant),+];

            /// The items of the `ControlLaw` enumeration.
            pub const ITEMS: &'static [EnumerationItem] = &[$(EnumerationItem {
                name: <$law as ControlLaw<LawParams>>::NAME,
                value: $value,
                description: <$law as ControlLaw<LawParams>>::DESCRIPTION,
            }),+];

            /// Item name for modelDescription.xml.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Law::$variant => <$law as ControlLaw<LawParams>>::NAME,)+
                }
            }

            /// The force the law demands at this sample.
            pub fn force(self, sample: &Sample<'_, LawParams>) -> f64 {
                match self {
                    $(Law::$variant => Has::<$law>::get(sample.laws).force(sample),)+
                }
            }
        }

        /// The parameters of every law: each law keeps its own, whichever is selected.
        #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
        pub struct LawParams {
            $(
                #[doc = concat!("[`", stringify!($law), "`]")]
                pub $module: $law,
            )+
        }

        impl LawParams {
            pub const DEFAULT: LawParams = LawParams { $($module: $law::DEFAULT,)+ };

            /// Checks every law's parameters, law by law, naming the first one that is wrong.
            pub fn check(&self) -> Result<(), ConfigError> {
                $(ControlLaw::<LawParams>::check(&self.$module)?;)+
                Ok(())
            }
        }

        $(
            impl Has<$law> for LawParams {
                fn get(&self) -> &$law {
                    &self.$module
                }
                fn get_mut(&mut self) -> &mut $law {
                    &mut self.$module
                }
            }

            impl Registered for $law {
                const LAW: Law = Law::$variant;
            }
        )+

        /// The FMU parameters of every law, law by law, for a model `M` that holds them.
        pub struct LawVariables<M>(PhantomData<M>);

        impl<M: 'static $(+ Tunes<$law>)+> LawVariables<M> {
            pub const PARTS: &'static [&'static [Variable<M>]] =
                &[$(<$law as Parameters<M>>::VARIABLES),+];
        }
    };
}

laws! {
    1 Passive => passive::Passive,
    2 FullState => full_state::FullState,
    3 Skyhook => skyhook::Skyhook,
    5 Groundhook => groundhook::Groundhook,
    6 Hybrid => hybrid::Hybrid,
    4 Pid => pid::Pid,
    7 Lqr => lqr::Lqr,
    8 Preview => preview::Preview,
}

/// A law's place in the registry: which [`Law`] its parameters are for.
pub trait Registered {
    const LAW: Law;
}

impl Law {
    /// The default law: skyhook, the thesis's semi-active benchmark.
    pub const DEFAULT: Law = Law::Skyhook;

    /// The FMI Enumeration value.
    pub const fn fmi_value(self) -> i32 {
        self as i32
    }

    /// The law of an FMI Enumeration value, `None` for a value no law has.
    pub fn from_fmi(value: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.fmi_value() == value)
    }
}

impl Default for Law {
    fn default() -> Self {
        Self::DEFAULT
    }
}
