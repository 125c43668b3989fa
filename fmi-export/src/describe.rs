//! modelDescription.xml, generated from a model's variable table.

use crate::guid::guid;
use crate::logging::Category;
use crate::model::Model;
use crate::units;
use crate::variables::{Causality, Enumeration, EnumerationType, Initial, Kind, Real, Variable};
use modeldesc::{
    BooleanAttributes, CoSimulation, EnumerationAttributes, IntegerAttributes, Item,
    ModelDescription, ModelStructure, RealAttributes, ScalarVariable, SimpleType, SimpleTypeKind,
    StringAttributes, Unknown, VariableKind, VariableNamingConvention,
};
use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum DescribeError {
    #[error("variable {variable}: unit \"{unit}\" is not in the export layer's unit table")]
    UnknownUnit { variable: String, unit: String },
    #[error("output {output}: depends on \"{input}\", which is not an input")]
    UnknownDependency { output: String, input: String },
}

/// The complete model description of `M`, as the packager writes it.
pub fn describe<M: Model>() -> Result<ModelDescription, DescribeError> {
    let info = &M::INFO;
    let caps = &info.capabilities;
    Ok(ModelDescription {
        model_name: info.model_name.to_owned(),
        guid: guid::<M>(),
        description: non_empty(info.description),
        author: non_empty(info.author),
        version: non_empty(info.version),
        copyright: non_empty(info.copyright),
        license: non_empty(info.license),
        generation_tool: Some(format!("fmi-export {}", env!("CARGO_PKG_VERSION"))),
        variable_naming_convention: Some(VariableNamingConvention::Flat),
        number_of_event_indicators: Some(0),
        co_simulation: Some(CoSimulation {
            model_identifier: info.model_identifier.to_owned(),
            can_handle_variable_communication_step_size: caps
                .can_handle_variable_communication_step_size,
            can_interpolate_inputs: caps.can_interpolate_inputs,
            max_output_derivative_order: caps.max_output_derivative_order,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: caps.provides_directional_derivative,
            ..CoSimulation::default()
        }),
        unit_definitions: unit_definitions(M::VARIABLES)?,
        type_definitions: enumerations(M::VARIABLES)
            .into_iter()
            .map(simple_type)
            .collect(),
        log_categories: Category::ALL
            .iter()
            .map(|c| modeldesc::Category {
                name: c.name().to_owned(),
                description: Some(c.description().to_owned()),
            })
            .collect(),
        default_experiment: Some(modeldesc::DefaultExperiment {
            start_time: Some(info.default_experiment.start_time),
            stop_time: Some(info.default_experiment.stop_time),
            tolerance: info.default_experiment.tolerance,
            step_size: Some(info.default_experiment.step_size),
        }),
        model_variables: M::VARIABLES.iter().map(scalar_variable).collect(),
        model_structure: model_structure(M::VARIABLES)?,
        ..ModelDescription::default()
    })
}

fn non_empty(text: &str) -> Option<String> {
    (!text.is_empty()).then(|| text.to_owned())
}

/// One UnitDefinitions entry per unit in use, in order of first use.
fn unit_definitions<M>(
    variables: &[Variable<M>],
) -> Result<Option<Vec<modeldesc::Unit>>, DescribeError> {
    let mut defined: Vec<modeldesc::Unit> = Vec::new();
    for v in variables {
        let Kind::Real(Real { unit, .. }, _) = v.kind else {
            continue;
        };
        if unit.is_empty() || defined.iter().any(|d| d.name == unit) {
            continue;
        }
        defined.push(
            units::definition(unit).ok_or_else(|| DescribeError::UnknownUnit {
                variable: v.name.to_owned(),
                unit: unit.to_owned(),
            })?,
        );
    }
    Ok((!defined.is_empty()).then_some(defined))
}

/// The enumeration types the variables use, each once.
fn enumerations<M>(variables: &[Variable<M>]) -> Vec<&'static EnumerationType> {
    let mut types: Vec<&'static EnumerationType> = Vec::new();
    for v in variables {
        if let Kind::Enumeration(Enumeration { declared_type, .. }, _) = v.kind
            && !types.iter().any(|t| t.name == declared_type.name)
        {
            types.push(declared_type);
        }
    }
    types
}

/// The type with its items in the order of their values, whatever order they are declared in.
fn simple_type(t: &EnumerationType) -> SimpleType {
    let mut items: Vec<Item> = t
        .items
        .iter()
        .map(|item| Item {
            name: item.name.to_owned(),
            value: item.value,
            description: non_empty(item.description),
        })
        .collect();
    items.sort_by_key(|item| item.value);
    SimpleType {
        name: t.name.to_owned(),
        description: non_empty(t.description),
        kind: SimpleTypeKind::Enumeration(modeldesc::EnumerationType {
            quantity: None,
            items,
        }),
    }
}

fn scalar_variable<M>(v: &Variable<M>) -> ScalarVariable {
    ScalarVariable {
        name: v.name.to_owned(),
        value_reference: v.vr,
        description: non_empty(v.description),
        causality: Some(v.causality),
        variability: Some(v.variability),
        initial: v.initial,
        kind: variable_kind(v),
        ..ScalarVariable::default()
    }
}

fn variable_kind<M>(v: &Variable<M>) -> VariableKind {
    match v.kind {
        Kind::Real(real, _) => VariableKind::Real(RealAttributes {
            unit: non_empty(real.unit),
            min: real.min,
            max: real.max,
            nominal: real.nominal,
            start: real.start,
            ..RealAttributes::default()
        }),
        Kind::Integer(integer, _) => VariableKind::Integer(IntegerAttributes {
            min: integer.min,
            max: integer.max,
            start: integer.start,
            ..IntegerAttributes::default()
        }),
        Kind::Boolean(boolean, _) => VariableKind::Boolean(BooleanAttributes {
            start: boolean.start,
            ..BooleanAttributes::default()
        }),
        Kind::Enumeration(enumeration, _) => VariableKind::Enumeration(EnumerationAttributes {
            declared_type: enumeration.declared_type.name.to_owned(),
            start: enumeration.start,
            ..EnumerationAttributes::default()
        }),
        Kind::String(text, _) => VariableKind::String(StringAttributes {
            start: text.start.map(str::to_owned),
            ..StringAttributes::default()
        }),
    }
}

/// Outputs with their true direct feedthrough, and the initial unknowns FMI 2.0 requires of a
/// Co-Simulation FMU: the calculated outputs and the calculated parameters.
fn model_structure<M>(variables: &[Variable<M>]) -> Result<ModelStructure, DescribeError> {
    let index_of_input = |output: &Variable<M>, name: &str| {
        variables
            .iter()
            .position(|v| v.name == name && v.causality == Causality::Input)
            .map(|i| i as u32 + 1)
            .ok_or_else(|| DescribeError::UnknownDependency {
                output: output.name.to_owned(),
                input: name.to_owned(),
            })
    };
    let mut structure = ModelStructure::default();
    for (i, v) in variables.iter().enumerate() {
        let index = i as u32 + 1;
        if v.causality == Causality::Output {
            let dependencies = v
                .depends_on
                .iter()
                .map(|name| index_of_input(v, name))
                .collect::<Result<Vec<_>, _>>()?;
            structure.outputs.push(Unknown {
                index,
                dependencies: Some(dependencies),
                dependencies_kind: None,
            });
        }
        let calculated = matches!(
            v.effective_initial(),
            Some(Initial::Calculated | Initial::Approx)
        );
        let initial_unknown = (v.causality == Causality::Output && calculated)
            || v.causality == Causality::CalculatedParameter;
        if initial_unknown {
            structure.initial_unknowns.push(Unknown {
                index,
                dependencies: None,
                dependencies_kind: None,
            });
        }
    }
    Ok(structure)
}

/// Why modelDescription.xml could not be produced.
#[derive(Debug, Error)]
pub enum XmlError {
    #[error(transparent)]
    Describe(#[from] DescribeError),
    #[error("writing modelDescription.xml: {0}")]
    Write(String),
    #[error("the generated model description breaks FMI rules:\n{0}")]
    Invalid(String),
}

/// modelDescription.xml of `M`, refused if the description breaks any rule `modeldesc` checks:
/// an FMU we ship must pass our own importer's validation.
pub fn model_description_xml<M: Model>() -> Result<String, XmlError> {
    let description = describe::<M>()?;
    let problems: Vec<String> = modeldesc::validate(&description)
        .iter()
        .map(ToString::to_string)
        .collect();
    if !problems.is_empty() {
        return Err(XmlError::Invalid(problems.join("\n")));
    }
    modeldesc::write(&description).map_err(|e| XmlError::Write(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::EnumerationItem;

    /// Items may be declared in any order (a model may list them as it registers them); the
    /// description lists them by value, with their values.
    #[test]
    fn enumeration_items_are_written_by_value() {
        const TYPE: EnumerationType = EnumerationType {
            name: "Law",
            description: "",
            items: &[
                EnumerationItem {
                    name: "c",
                    value: 5,
                    description: "",
                },
                EnumerationItem {
                    name: "a",
                    value: 1,
                    description: "first",
                },
                EnumerationItem {
                    name: "b",
                    value: 4,
                    description: "",
                },
            ],
        };
        let SimpleTypeKind::Enumeration(e) = simple_type(&TYPE).kind else {
            unreachable!()
        };
        let items: Vec<(&str, i32)> = e.items.iter().map(|i| (i.name.as_str(), i.value)).collect();
        assert_eq!(items, [("a", 1), ("b", 4), ("c", 5)]);
        assert_eq!(e.items[0].description.as_deref(), Some("first"));
    }
}
