//! FMI 2.0 modelDescription.xml: the types, a writer, a strict reader and a validator.
//!
//! Both sides of the project use it: the FMU export layer builds a [`ModelDescription`] from a
//! model's variable table and [`write()`]s it at packaging time; the co-simulation master
//! [`read()`]s any vendor's file and [`validate()`]s it before running.
//!
//! Reading and writing work directly on quick-xml's event reader and a small indenting emitter
//! rather than through serde: errors must name the element and line, children come in the
//! orders real tools write them, and vendor annotations must survive byte for byte.
//!
//! ```
//! use modeldesc::*;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let md = ModelDescription {
//!     model_name: "Gain".into(),
//!     guid: "{0d8e1f3c-0000-4000-8000-000000000001}".into(),
//!     co_simulation: Some(CoSimulation { model_identifier: "Gain".into(), ..Default::default() }),
//!     model_variables: vec![
//!         ScalarVariable {
//!             name: "u".into(),
//!             value_reference: 0,
//!             causality: Some(Causality::Input),
//!             kind: VariableKind::Real(RealAttributes { start: Some(0.0), ..Default::default() }),
//!             ..Default::default()
//!         },
//!         ScalarVariable {
//!             name: "y".into(),
//!             value_reference: 1,
//!             causality: Some(Causality::Output),
//!             ..Default::default()
//!         },
//!     ],
//!     model_structure: ModelStructure {
//!         // y depends on u (index 1) at run time; at initialization too.
//!         outputs: vec![Unknown { index: 2, dependencies: Some(vec![1]), ..Default::default() }],
//!         initial_unknowns: vec![Unknown { index: 2, dependencies: Some(vec![1]), ..Default::default() }],
//!         ..Default::default()
//!     },
//!     ..Default::default()
//! };
//! assert_eq!(validate(&md), vec![]);
//! let xml = write(&md)?;
//! let back = read(&xml)?;
//! assert_eq!(back, md);
//! assert_eq!(back.outputs().map(|(i, v)| (i, v.name.as_str())).collect::<Vec<_>>(), [(2, "y")]);
//! # Ok(())
//! # }
//! ```

mod error;
pub mod fmi3;
pub mod lexical;
pub mod read;
pub mod types;
pub mod validate;
pub mod write;
mod xml;

pub use read::error::{ReadError, ReadErrorKind};
pub use read::read;
pub use types::annotation::Tool;
pub use types::combinations::{allowed_initials, default_initial, is_legal_combination};
pub use types::enums::{
    Causality, DependenciesKind, Initial, ValueType, Variability, VariableNamingConvention,
};
pub use types::interface::{CoSimulation, ModelExchange, SourceFile};
pub use types::model::{Category, DefaultExperiment, ModelDescription};
pub use types::simple_type::{
    EnumerationType, IntegerType, Item, RealType, SimpleType, SimpleTypeKind,
};
pub use types::structure::{ModelStructure, Unknown};
pub use types::units::{BaseUnit, DisplayUnit, Unit};
pub use types::variable::{
    BooleanAttributes, EnumerationAttributes, IntegerAttributes, RealAttributes, ScalarVariable,
    StringAttributes, VariableKind,
};
pub use validate::problem::{Problem, Rule, Severity};
pub use validate::validate;
pub use write::{WriteError, write};
/// The indenting emitter the writer uses, for documents of other shapes (fmi-export writes FMI
/// 3.0 descriptions with it).
pub use xml::emit::{Emitter, Tag};
