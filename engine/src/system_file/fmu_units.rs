//! The unit and the enumeration items of an FMU's variable, from its model description (the variable's `unit`, else its
//! declared type's) and the FMU's `UnitDefinitions`: where an SSD does not restate a
//! connector's unit, the FMU says what it is.

use std::path::Path;

use modeldesc::{BaseUnit, ModelDescription, SimpleTypeKind, VariableKind};

use crate::loader::Loader;

/// Model descriptions opened on first need through the run's loader, whose cache the run then
/// instantiates from (each FMU is unpacked once).
pub(super) struct Descriptions<'l> {
    pub loader: &'l Loader,
}

impl Descriptions<'_> {
    /// The value of the item named `item` of the enumeration type of `variable` in the FMU at
    /// `path`.
    pub fn item_value(&self, path: &Path, variable: &str, item: &str) -> Option<i32> {
        self.with(path, |md| {
            let v = md.model_variables.iter().find(|v| v.name == variable)?;
            let VariableKind::Enumeration(e) = &v.kind else {
                return None;
            };
            let t = md
                .type_definitions
                .iter()
                .find(|t| t.name == e.declared_type)?;
            let SimpleTypeKind::Enumeration(items) = &t.kind else {
                return None;
            };
            items.items.iter().find(|i| i.name == item).map(|i| i.value)
        })
    }

    fn with<T>(&self, path: &Path, f: impl FnOnce(&ModelDescription) -> Option<T>) -> Option<T> {
        let fmu = self.loader.open(path).ok()?;
        f(fmu.description())
    }

    /// The unit of `variable` in the FMU at `path` and its definition, if both are known.
    pub fn unit(&self, path: &Path, variable: &str) -> Option<(String, BaseUnit)> {
        self.with(path, |md| Self::unit_in(md, variable))
    }

    fn unit_in(md: &ModelDescription, variable: &str) -> Option<(String, BaseUnit)> {
        let v = md.model_variables.iter().find(|v| v.name == variable)?;
        let VariableKind::Real(real) = &v.kind else {
            return None;
        };
        let name = real.unit.clone().or_else(|| {
            let declared = real.declared_type.as_deref()?;
            md.type_definitions
                .iter()
                .find(|t| t.name == declared)
                .and_then(|t| match &t.kind {
                    SimpleTypeKind::Real(r) => r.unit.clone(),
                    _ => None,
                })
        })?;
        let base = md
            .unit_definitions
            .as_ref()?
            .iter()
            .find(|u| u.name == name)?
            .base_unit
            .clone()?;
        Some((name, base))
    }
}
