//! Reading ModelVariables.

use crate::types::variable::{
    BooleanAttributes, EnumerationAttributes, IntegerAttributes, RealAttributes, ScalarVariable,
    StringAttributes, VariableKind,
};
use crate::xml::access::{Attrs, Children};
use crate::xml::dom::Element;

use super::annotation::tools;
use super::error::ReadError;
use super::type_definitions::the_type_element;

pub(super) fn model_variables(element: &Element) -> Result<Vec<ScalarVariable>, ReadError> {
    Attrs::new(element).finish()?;
    let mut c = Children::new(element);
    let variables = c
        .all("ScalarVariable")
        .into_iter()
        .map(scalar_variable)
        .collect();
    c.finish()?;
    variables
}

fn scalar_variable(element: &Element) -> Result<ScalarVariable, ReadError> {
    let mut a = Attrs::new(element);
    let name: String = a.required("name")?;
    let mut variable = ScalarVariable {
        value_reference: a.required("valueReference")?,
        description: a.get("description")?,
        causality: a.get("causality")?,
        variability: a.get("variability")?,
        initial: a.get("initial")?,
        can_handle_multiple_set_per_time_instant: a.get("canHandleMultipleSetPerTimeInstant")?,
        ..ScalarVariable::default()
    };
    a.finish()?;
    let mut c = Children::new(element);
    variable.kind = kind(the_type_element(&mut c, element, &name)?)?;
    if let Some(annotations) = c.one("Annotations")? {
        variable.annotations = tools(annotations)?;
    }
    c.finish()?;
    variable.name = name;
    Ok(variable)
}

fn kind(element: &Element) -> Result<VariableKind, ReadError> {
    let mut a = Attrs::new(element);
    let kind = match element.name.as_str() {
        "Real" => VariableKind::Real(real(&mut a)?),
        "Integer" => VariableKind::Integer(IntegerAttributes {
            declared_type: a.get("declaredType")?,
            quantity: a.get("quantity")?,
            min: a.get("min")?,
            max: a.get("max")?,
            start: a.get("start")?,
        }),
        "Boolean" => VariableKind::Boolean(BooleanAttributes {
            declared_type: a.get("declaredType")?,
            start: a.get("start")?,
        }),
        "String" => VariableKind::String(StringAttributes {
            declared_type: a.get("declaredType")?,
            start: a.get("start")?,
        }),
        _ => VariableKind::Enumeration(EnumerationAttributes {
            declared_type: a.required("declaredType")?,
            quantity: a.get("quantity")?,
            min: a.get("min")?,
            max: a.get("max")?,
            start: a.get("start")?,
        }),
    };
    a.finish()?;
    Children::new(element).finish()?;
    Ok(kind)
}

fn real(a: &mut Attrs<'_>) -> Result<RealAttributes, ReadError> {
    Ok(RealAttributes {
        declared_type: a.get("declaredType")?,
        quantity: a.get("quantity")?,
        unit: a.get("unit")?,
        display_unit: a.get("displayUnit")?,
        relative_quantity: a.get("relativeQuantity")?,
        min: a.get("min")?,
        max: a.get("max")?,
        nominal: a.get("nominal")?,
        unbounded: a.get("unbounded")?,
        start: a.get("start")?,
        derivative: a.get("derivative")?,
        reinit: a.get("reinit")?,
    })
}
