//! The typed part of a declaration: the attributes of the base type and the binding, so that a
//! Real variable can only be bound to an `f64`, a Boolean to a `bool`, and so on.

use super::access::Access;
use super::attributes::{Boolean, Enumeration, Integer, Real, Text};

/// The FMI base type of a variable, which selects the fmi2Get/Set function that serves it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

/// A variable's type, its attributes and its binding into the model `M`.
#[derive(Debug)]
pub enum Kind<M> {
    Real(Real, Access<M, f64>),
    Integer(Integer, Access<M, i32>),
    Boolean(Boolean, Access<M, bool>),
    /// Values travel as Integer, one of the declared type's item values.
    Enumeration(Enumeration, Access<M, i32>),
    String(Text, Access<M, String>),
}

// By hand: derived impls would demand `M: Clone`.
impl<M> Clone for Kind<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Kind<M> {}

impl<M> Kind<M> {
    /// The fmi2Get/Set family that serves the variable (enumerations are Integers in the C API).
    pub const fn base_type(&self) -> BaseType {
        match self {
            Kind::Real(..) => BaseType::Real,
            Kind::Integer(..) | Kind::Enumeration(..) => BaseType::Integer,
            Kind::Boolean(..) => BaseType::Boolean,
            Kind::String(..) => BaseType::String,
        }
    }

    /// Whether the declaration carries a start value.
    pub const fn has_start(&self) -> bool {
        match self {
            Kind::Real(real, _) => real.start.is_some(),
            Kind::Integer(integer, _) => integer.start.is_some(),
            Kind::Enumeration(enumeration, _) => enumeration.start.is_some(),
            Kind::Boolean(boolean, _) => boolean.start.is_some(),
            Kind::String(text, _) => text.start.is_some(),
        }
    }

    /// Whether the binding takes values (an output's does not).
    pub const fn is_settable(&self) -> bool {
        match self {
            Kind::Real(_, access) => access.set.is_some(),
            Kind::Integer(_, access) | Kind::Enumeration(_, access) => access.set.is_some(),
            Kind::Boolean(_, access) => access.set.is_some(),
            Kind::String(_, access) => access.set.is_some(),
        }
    }
}
