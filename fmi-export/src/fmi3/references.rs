//! FMI 3 value references. FMI 2.0 numbers each base type from 0 (the table does so), FMI 3.0
//! wants one number per variable: 0 is `time`, the independent variable FMI 3 requires, and
//! the variable at position p of [`Model::VARIABLES`] is p + 1. Computed, not stored: the table
//! is the one source, and a look-up is an index.

use crate::model::Model;
use crate::variables::{Kind, Variable};

/// The value reference of `time`.
pub const TIME: u32 = 0;

/// What an FMI 3 value reference names.
pub enum Target<M: 'static> {
    Time,
    Variable(&'static Variable<M>),
}

/// The FMI 3 value reference of the variable at `position` in the table.
pub fn of_position(position: usize) -> u32 {
    u32::try_from(position + 1).unwrap_or(u32::MAX)
}

/// The variable behind an FMI 3 value reference, or `None` for one the FMU does not have.
pub fn target<M: Model>(vr: u32) -> Option<Target<M>> {
    if vr == TIME {
        return Some(Target::Time);
    }
    M::VARIABLES
        .get(vr as usize - 1)
        .map(|v| Target::Variable(v))
}

/// The FMI 3 type name of a variable: Real is Float64, Integer Int32, the rest keep their names.
pub fn type_name<M>(kind: &Kind<M>) -> &'static str {
    match kind {
        Kind::Real(..) => "Float64",
        Kind::Integer(..) => "Int32",
        Kind::Boolean(..) => "Boolean",
        Kind::Enumeration(..) => "Enumeration",
        Kind::String(..) => "String",
    }
}
