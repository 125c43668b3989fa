//! The typed attributes of a variable, with what the standard allows for each base type.
//!
//! Built with `const` methods, so a declaration reads as the attributes it sets:
//! `Real::unit("kg").start(300.0).min(0.0)`.

/// A Real variable's attributes. An empty unit writes none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real {
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub start: Option<f64>,
}

impl Real {
    /// A Real in `unit` (`""` for none), without bounds or start value.
    pub const fn unit(unit: &'static str) -> Self {
        Real {
            unit,
            min: None,
            max: None,
            nominal: None,
            start: None,
        }
    }

    pub const fn start(self, start: f64) -> Self {
        Real {
            start: Some(start),
            ..self
        }
    }

    pub const fn min(self, min: f64) -> Self {
        Real {
            min: Some(min),
            ..self
        }
    }

    pub const fn max(self, max: f64) -> Self {
        Real {
            max: Some(max),
            ..self
        }
    }

    pub const fn nominal(self, nominal: f64) -> Self {
        Real {
            nominal: Some(nominal),
            ..self
        }
    }
}

/// An Integer variable's attributes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Integer {
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

/// A Boolean variable's attributes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Boolean {
    pub start: Option<bool>,
}

/// A String variable's attributes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Text {
    pub start: Option<&'static str>,
}

/// An Enumeration variable's attributes: its type and start value (an item's value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enumeration {
    pub declared_type: &'static EnumerationType,
    pub start: Option<i32>,
}

/// An enumeration type (FMI TypeDefinitions/SimpleType/Enumeration); values travel as Integer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    /// The items, each with its value; modelDescription.xml lists them by value.
    pub items: &'static [EnumerationItem],
}

/// One item of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumerationItem {
    pub name: &'static str,
    /// The Integer that stands for the item in fmi2Get/SetInteger (unique in its type).
    pub value: i32,
    pub description: &'static str,
}

impl EnumerationType {
    /// Whether `value` stands for one of the items.
    pub fn has_value(&self, value: i32) -> bool {
        self.items.iter().any(|item| item.value == value)
    }
}
