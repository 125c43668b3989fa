//! ScalarVariable: one variable of the model with its type-specific attributes.
//!
//! Attributes the standard lets a variable inherit from its declared type are `Option`s, so that
//! "not given here" survives a round trip and stays distinguishable from an explicit value.

use super::annotation::Tool;
use super::combinations::default_initial;
use super::enums::{Causality, Initial, ValueType, Variability};

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Option<Causality>,
    pub variability: Option<Variability>,
    pub initial: Option<Initial>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    pub kind: VariableKind,
    /// `<Annotations>`: vendor data, kept verbatim.
    pub annotations: Vec<Tool>,
}

/// Exactly one of `<Real>`, `<Integer>`, `<Boolean>`, `<String>`, `<Enumeration>`.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    Real(RealAttributes),
    Integer(IntegerAttributes),
    Boolean(BooleanAttributes),
    String(StringAttributes),
    Enumeration(EnumerationAttributes),
}

impl Default for VariableKind {
    fn default() -> Self {
        Self::Real(RealAttributes::default())
    }
}

/// `<Real>` inside a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RealAttributes {
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub unbounded: Option<bool>,
    pub start: Option<f64>,
    /// 1-based index of the variable this one is the time derivative of.
    pub derivative: Option<u32>,
    pub reinit: Option<bool>,
}

/// `<Integer>` inside a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct IntegerAttributes {
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

/// `<Boolean>` inside a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct BooleanAttributes {
    pub declared_type: Option<String>,
    pub start: Option<bool>,
}

/// `<String>` inside a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct StringAttributes {
    pub declared_type: Option<String>,
    pub start: Option<String>,
}

/// `<Enumeration>` inside a ScalarVariable; `declaredType` is required by the standard here.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct EnumerationAttributes {
    pub declared_type: String,
    pub quantity: Option<String>,
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

impl VariableKind {
    /// The base type.
    pub fn value_type(&self) -> ValueType {
        match self {
            Self::Real(_) => ValueType::Real,
            Self::Integer(_) => ValueType::Integer,
            Self::Boolean(_) => ValueType::Boolean,
            Self::String(_) => ValueType::String,
            Self::Enumeration(_) => ValueType::Enumeration,
        }
    }

    /// The `declaredType` attribute, whichever the base type.
    pub fn declared_type(&self) -> Option<&str> {
        match self {
            Self::Real(r) => r.declared_type.as_deref(),
            Self::Integer(i) => i.declared_type.as_deref(),
            Self::Boolean(b) => b.declared_type.as_deref(),
            Self::String(s) => s.declared_type.as_deref(),
            Self::Enumeration(e) => Some(e.declared_type.as_str()),
        }
    }

    /// Whether a start value is given, whichever the base type.
    pub fn has_start(&self) -> bool {
        match self {
            Self::Real(r) => r.start.is_some(),
            Self::Integer(i) => i.start.is_some(),
            Self::Boolean(b) => b.start.is_some(),
            Self::String(s) => s.start.is_some(),
            Self::Enumeration(e) => e.start.is_some(),
        }
    }
}

impl ScalarVariable {
    /// The base type (Real, Integer, Boolean, String, Enumeration).
    pub fn value_type(&self) -> ValueType {
        self.kind.value_type()
    }

    /// The causality, `local` when absent.
    pub fn effective_causality(&self) -> Causality {
        self.causality.unwrap_or_default()
    }

    /// The variability when absent is `continuous` in the standard, but only a Real may be
    /// continuous; other base types get `discrete`, as tools (fmpy among them) read it, so that
    /// an Integer without the attribute is not reported as an illegal continuous Integer.
    pub fn effective_variability(&self) -> Variability {
        match (self.variability, self.value_type()) {
            (Some(v), _) => v,
            (None, ValueType::Real) => Variability::Continuous,
            (None, _) => Variability::Discrete,
        }
    }

    /// The initial, or the standard's default for this causality and variability; `None` where
    /// the attribute is not allowed (inputs, the independent variable).
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| default_initial(self.effective_causality(), self.effective_variability()))
    }

    /// The Real attributes, if this is a Real.
    pub fn as_real(&self) -> Option<&RealAttributes> {
        match &self.kind {
            VariableKind::Real(r) => Some(r),
            _ => None,
        }
    }

    /// The 1-based index of the state this variable is the derivative of.
    pub fn derivative_of(&self) -> Option<u32> {
        self.as_real().and_then(|r| r.derivative)
    }

    /// The Real start value, if this is a Real with a start value.
    pub fn real_start(&self) -> Option<f64> {
        self.as_real().and_then(|r| r.start)
    }

    /// The unit attribute, if this is a Real with one.
    pub fn unit(&self) -> Option<&str> {
        self.as_real().and_then(|r| r.unit.as_deref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_the_table() {
        let mut v = ScalarVariable::default();
        assert_eq!(v.effective_causality(), Causality::Local);
        assert_eq!(v.effective_variability(), Variability::Continuous);
        assert_eq!(v.effective_initial(), Some(Initial::Calculated));
        v.causality = Some(Causality::Parameter);
        v.variability = Some(Variability::Fixed);
        assert_eq!(v.effective_initial(), Some(Initial::Exact));
        v.causality = Some(Causality::Input);
        v.variability = None;
        assert_eq!(v.effective_initial(), None);
        v.kind = VariableKind::Integer(IntegerAttributes::default());
        assert_eq!(v.effective_variability(), Variability::Discrete);
        assert_eq!(v.value_type(), ValueType::Integer);
    }
}
