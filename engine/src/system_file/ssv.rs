//! SSV parameter sets (`ssv:ParameterSet`, in their own file or inline in a binding): each
//! parameter's name and value, as the start value the experiment sets.
//!
//! Real, Integer, Boolean and String values are read as they are, an Enumeration value by its
//! item's name (the port's type resolves it, as `law = "skyhook"` in TOML); Binary values are
//! refused (FMI 2.0 has no Binary variables).

use roxmltree::Node;

use super::error::SystemFileError;
use super::xml::{Xml, child, children, elements};
use crate::experiment::StartValue;

/// One parameter of a set.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ParameterValue {
    pub name: String,
    pub value: StartValue,
    pub line: usize,
}

/// The parameters of the `ssv:ParameterSet` element `set`.
pub(super) fn parameters(xml: &Xml, set: Node) -> Result<Vec<ParameterValue>, SystemFileError> {
    let mut out = Vec::new();
    let Some(list) = child(set, "Parameters") else {
        return Ok(out);
    };
    for parameter in children(list, "Parameter") {
        let name = xml.required(parameter, "name")?;
        let Some(typed) = elements(parameter).find(|e| e.tag_name().name() != "Annotations") else {
            return Err(xml.error(parameter, format!("parameter `{name}` has no value")));
        };
        out.push(ParameterValue {
            name: name.to_owned(),
            value: value(xml, name, typed)?,
            line: xml.line(parameter),
        });
    }
    Ok(out)
}

fn value(xml: &Xml, name: &str, typed: Node) -> Result<StartValue, SystemFileError> {
    let text = xml.required(typed, "value")?;
    Ok(match typed.tag_name().name() {
        "Real" => StartValue::Real(xml.parse_number(typed, "value", text)?),
        "Integer" => StartValue::Integer(text.trim().parse().map_err(|_| {
            xml.error(
                typed,
                format!("parameter `{name}`: {text:?} is not an integer"),
            )
        })?),
        "Boolean" => StartValue::Boolean(xml.parse_boolean(typed, "value", text)?),
        "String" | "Enumeration" => StartValue::Text(text.to_owned()),
        other => {
            return Err(xml.error(
                typed,
                format!("parameter `{name}` is of type {other}, which qcar cannot set (FMI 2.0 has Real, Integer, Boolean, String and Enumeration)"),
            ));
        }
    })
}
