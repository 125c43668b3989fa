//! The one declaration of a model's variables.
//!
//! Each model lists its variables once: name, description, causality, the typed attributes
//! (unit, bounds, start) and the place in the model the value is bound to ([`Access`]). Value
//! references are not written by hand: [`table`] numbers them from the declaration order. The
//! FMU serves get/set from this table (checking type, causality, variability and range before
//! the model sees a call) and the packager writes modelDescription.xml from the same table, so
//! the XML cannot disagree with the binary.
//!
//! ```
//! use fmi_export::variables::{Access, Kind, Real, Variable, table};
//!
//! #[derive(Default)]
//! struct Gain { k: f64, u: f64 }
//!
//! type V = Variable<Gain>;
//! const VARIABLES: [V; 3] = table(&[&[
//!     V::parameter("k", "Gain", Kind::Real(Real::unit("").start(2.0), fmi_export::field!(k))),
//!     V::input("u", "Input", Kind::Real(Real::unit("").start(0.0), fmi_export::field!(u))),
//!     V::output("y", "k*u", &["u"], Kind::Real(Real::unit(""), Access::read(|g| Ok(g.k * g.u)))),
//! ]]);
//! assert_eq!(VARIABLES.map(|v| v.vr), [0, 1, 2]);
//! ```

mod access;
mod attributes;
mod kind;
mod table;
mod variable;

pub use access::Access;
pub use attributes::{Boolean, Enumeration, EnumerationItem, EnumerationType, Integer, Real, Text};
pub use kind::{BaseType, Kind};
pub use modeldesc::{Causality, Initial, Variability};
pub use table::{concat, count, table};
pub use variable::{SetPhase, Variable};
