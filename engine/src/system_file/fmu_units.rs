//! The unit of an FMU's variable, from its model description (the variable's `unit`, else its
//! declared type's) and the FMU's `UnitDefinitions`: where an SSD does not restate a
//! connector's unit, the FMU says what it is.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use modeldesc::{BaseUnit, ModelDescription, SimpleTypeKind, VariableKind};

use crate::importer::Fmu;

/// Model descriptions opened on first need, one per FMU file.
#[derive(Default)]
pub(super) struct Descriptions {
    opened: RefCell<HashMap<PathBuf, Option<ModelDescription>>>,
}

impl Descriptions {
    /// The unit of `variable` in the FMU at `path` and its definition, if both are known.
    pub fn unit(&self, path: &Path, variable: &str) -> Option<(String, BaseUnit)> {
        let mut opened = self.opened.borrow_mut();
        let description = opened
            .entry(path.to_path_buf())
            .or_insert_with(|| Fmu::open(path).ok().map(|f| f.description().clone()));
        let md = description.as_ref()?;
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
