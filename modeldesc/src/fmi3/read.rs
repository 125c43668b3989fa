//! Reading an FMI 3.0 modelDescription.xml into its raw parts, before lowering.
//!
//! Lenient about attributes it does not use (FMI 3 adds many, and vendors more), strict about
//! the values it does use: a malformed number names its element, attribute and line.

use std::str::FromStr;

use crate::error::read::{ReadError, ReadErrorKind};
use crate::types::enums::{Initial, Variability};
use crate::types::model::{Category, DefaultExperiment};
use crate::types::units::{BaseUnit, DisplayUnit, Unit};
use crate::xml::dom::Element;

use super::types::{Fmi3CoSimulation, Fmi3Type};

/// A dimension: a fixed size, or the value reference of the structural parameter giving it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Dimension {
    Start(u64),
    Reference(u32),
}

/// A variable as written, attributes as text where lowering decides their type.
#[derive(Debug, Clone, Default)]
pub(super) struct RawVariable {
    pub kind: Option<Fmi3Type>,
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Option<String>,
    pub variability: Option<Variability>,
    pub initial: Option<Initial>,
    pub can_handle_multiple_set: Option<bool>,
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub unbounded: Option<bool>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub nominal: Option<String>,
    /// Start values, one per element (arrays list them space-separated; String and Binary
    /// in `<Start value=".."/>` children).
    pub start: Option<Vec<String>>,
    /// The value reference of the state this is the derivative of.
    pub derivative: Option<u32>,
    pub reinit: Option<bool>,
    pub dimensions: Vec<Dimension>,
    /// `<Alias>` children: name, description, displayUnit.
    pub aliases: Vec<(String, Option<String>, Option<String>)>,
}

/// A type definition as written.
#[derive(Debug, Clone, Default)]
pub(super) struct RawType {
    pub kind: Option<Fmi3Type>,
    pub name: String,
    pub description: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub nominal: Option<String>,
    /// Enumeration items: name, value, description.
    pub items: Vec<(String, i64, Option<String>)>,
}

/// A ModelStructure entry as written: which list, the unknown's reference, its dependencies.
#[derive(Debug, Clone, Default)]
pub(super) struct RawUnknown {
    pub list: String,
    pub value_reference: u32,
    pub dependencies: Option<Vec<u32>>,
    pub dependencies_kind: Option<Vec<String>>,
}

fn attr<'e>(element: &'e Element, name: &str) -> Option<&'e str> {
    element
        .attributes
        .iter()
        .find(|(k, _)| k == name)
        .map(|(_, v)| v.as_str())
}

fn invalid(element: &Element, name: &str, value: &str, expected: &str) -> ReadError {
    ReadError::new(
        element.line,
        ReadErrorKind::InvalidValue {
            element: element.name.clone(),
            attribute: name.to_owned(),
            value: value.to_owned(),
            expected: expected.to_owned(),
        },
    )
}

fn text(element: &Element, name: &str) -> Option<String> {
    attr(element, name).map(str::to_owned)
}

fn required(element: &Element, name: &str) -> Result<String, ReadError> {
    text(element, name).ok_or_else(|| {
        ReadError::new(
            element.line,
            ReadErrorKind::MissingAttribute {
                element: element.name.clone(),
                attribute: name.to_owned(),
            },
        )
    })
}

fn parsed<T: FromStr>(
    element: &Element,
    name: &str,
    expected: &str,
) -> Result<Option<T>, ReadError> {
    match attr(element, name) {
        None => Ok(None),
        Some(value) => value
            .trim()
            .parse()
            .map(Some)
            .map_err(|_| invalid(element, name, value, expected)),
    }
}

fn flag(element: &Element, name: &str) -> Result<Option<bool>, ReadError> {
    match attr(element, name).map(str::trim) {
        None => Ok(None),
        Some("true" | "1") => Ok(Some(true)),
        Some("false" | "0") => Ok(Some(false)),
        Some(value) => Err(invalid(element, name, value, "true or false")),
    }
}

fn reference(element: &Element, name: &str) -> Result<Option<u32>, ReadError> {
    parsed(element, name, "an unsigned 32-bit value reference")
}

fn real(element: &Element, name: &str) -> Result<Option<f64>, ReadError> {
    match attr(element, name) {
        None => Ok(None),
        Some(value) => crate::lexical::Lexical::parse_xml(value)
            .map(Some)
            .ok_or_else(|| invalid(element, name, value, "a number")),
    }
}

fn enumerated<T>(
    element: &Element,
    name: &str,
    from: fn(&str) -> Option<T>,
    expected: &str,
) -> Result<Option<T>, ReadError> {
    match attr(element, name) {
        None => Ok(None),
        Some(value) => from(value)
            .map(Some)
            .ok_or_else(|| invalid(element, name, value, expected)),
    }
}

fn children<'e>(element: &'e Element, name: &'e str) -> impl Iterator<Item = &'e Element> {
    element.children.iter().filter(move |c| c.name == name)
}

pub(super) fn child<'e>(element: &'e Element, name: &str) -> Option<&'e Element> {
    element.children.iter().find(|c| c.name == name)
}

pub(super) fn header_text(element: &Element, name: &str) -> Option<String> {
    text(element, name)
}

pub(super) fn required_text(element: &Element, name: &str) -> Result<String, ReadError> {
    required(element, name)
}

pub(super) fn co_simulation(element: &Element) -> Result<Fmi3CoSimulation, ReadError> {
    let f = |name| flag(element, name).map(Option::unwrap_or_default);
    Ok(Fmi3CoSimulation {
        model_identifier: required(element, "modelIdentifier")?,
        needs_execution_tool: f("needsExecutionTool")?,
        can_be_instantiated_only_once_per_process: f("canBeInstantiatedOnlyOncePerProcess")?,
        can_get_and_set_fmu_state: f("canGetAndSetFMUState")?,
        can_serialize_fmu_state: f("canSerializeFMUState")?,
        provides_directional_derivatives: f("providesDirectionalDerivatives")?,
        provides_adjoint_derivatives: f("providesAdjointDerivatives")?,
        can_handle_variable_communication_step_size: f("canHandleVariableCommunicationStepSize")?,
        fixed_internal_step_size: real(element, "fixedInternalStepSize")?,
        max_output_derivative_order: parsed(
            element,
            "maxOutputDerivativeOrder",
            "an unsigned integer",
        )?
        .unwrap_or(0),
        recommended_intermediate_input_smoothness: parsed(
            element,
            "recommendedIntermediateInputSmoothness",
            "an integer",
        )?,
        provides_intermediate_update: f("providesIntermediateUpdate")?,
        might_return_early_from_do_step: f("mightReturnEarlyFromDoStep")?,
        can_return_early_after_intermediate_update: f("canReturnEarlyAfterIntermediateUpdate")?,
        has_event_mode: f("hasEventMode")?,
        provides_evaluate_discrete_states: f("providesEvaluateDiscreteStates")?,
    })
}

pub(super) fn default_experiment(element: &Element) -> Result<DefaultExperiment, ReadError> {
    Ok(DefaultExperiment {
        start_time: real(element, "startTime")?,
        stop_time: real(element, "stopTime")?,
        tolerance: real(element, "tolerance")?,
        step_size: real(element, "stepSize")?,
    })
}

pub(super) fn log_categories(element: &Element) -> Result<Vec<Category>, ReadError> {
    children(element, "Category")
        .map(|c| {
            Ok(Category {
                name: required(c, "name")?,
                description: text(c, "description"),
            })
        })
        .collect()
}

pub(super) fn units(element: &Element) -> Result<Vec<Unit>, ReadError> {
    children(element, "Unit").map(unit).collect()
}

fn unit(element: &Element) -> Result<Unit, ReadError> {
    let base_unit = child(element, "BaseUnit")
        .map(|b| {
            let e = |name| parsed::<i32>(b, name, "an integer").map(Option::unwrap_or_default);
            Ok::<_, ReadError>(BaseUnit {
                kg: e("kg")?,
                m: e("m")?,
                s: e("s")?,
                a: e("A")?,
                k: e("K")?,
                mol: e("mol")?,
                cd: e("cd")?,
                rad: e("rad")?,
                factor: real(b, "factor")?.unwrap_or(1.0),
                offset: real(b, "offset")?.unwrap_or(0.0),
            })
        })
        .transpose()?;
    let display_units = children(element, "DisplayUnit")
        .map(|d| {
            Ok(DisplayUnit {
                name: required(d, "name")?,
                factor: real(d, "factor")?.unwrap_or(1.0),
                offset: real(d, "offset")?.unwrap_or(0.0),
            })
        })
        .collect::<Result<_, ReadError>>()?;
    Ok(Unit {
        name: required(element, "name")?,
        base_unit,
        display_units,
    })
}

pub(super) fn type_definitions(element: &Element) -> Result<Vec<RawType>, ReadError> {
    element.children.iter().map(type_definition).collect()
}

fn type_definition(element: &Element) -> Result<RawType, ReadError> {
    let kind = element
        .name
        .strip_suffix("Type")
        .and_then(Fmi3Type::from_element);
    let mut items = Vec::new();
    for item in children(element, "Item") {
        let value = parsed::<i64>(item, "value", "a 64-bit integer")?;
        let value = value.ok_or_else(|| {
            ReadError::new(
                item.line,
                ReadErrorKind::MissingAttribute {
                    element: "Item".to_owned(),
                    attribute: "value".to_owned(),
                },
            )
        })?;
        items.push((required(item, "name")?, value, text(item, "description")));
    }
    Ok(RawType {
        kind,
        name: required(element, "name")?,
        description: text(element, "description"),
        quantity: text(element, "quantity"),
        unit: text(element, "unit"),
        display_unit: text(element, "displayUnit"),
        min: text(element, "min"),
        max: text(element, "max"),
        nominal: text(element, "nominal"),
        items,
    })
}

pub(super) fn model_variables(element: &Element) -> Result<Vec<RawVariable>, ReadError> {
    element
        .children
        .iter()
        .filter(|c| c.name != "Annotations")
        .map(variable)
        .collect()
}

fn variable(element: &Element) -> Result<RawVariable, ReadError> {
    let kind = Fmi3Type::from_element(&element.name);
    let value_reference = reference(element, "valueReference")?.ok_or_else(|| {
        ReadError::new(
            element.line,
            ReadErrorKind::MissingAttribute {
                element: element.name.clone(),
                attribute: "valueReference".to_owned(),
            },
        )
    })?;
    let start = match attr(element, "start") {
        Some(list) => Some(list.split_whitespace().map(str::to_owned).collect()),
        None => {
            let values: Vec<String> = children(element, "Start")
                .filter_map(|s| text(s, "value"))
                .collect();
            (!values.is_empty()).then_some(values)
        }
    };
    let mut dimensions = Vec::new();
    for d in children(element, "Dimension") {
        let start = parsed::<u64>(d, "start", "an unsigned integer")?;
        let vr = reference(d, "valueReference")?;
        dimensions.push(match (start, vr) {
            (Some(size), _) => Dimension::Start(size),
            (None, Some(vr)) => Dimension::Reference(vr),
            (None, None) => {
                return Err(ReadError::new(
                    d.line,
                    ReadErrorKind::MissingAttribute {
                        element: "Dimension".to_owned(),
                        attribute: "start or valueReference".to_owned(),
                    },
                ));
            }
        });
    }
    Ok(RawVariable {
        kind,
        name: required(element, "name")?,
        value_reference,
        description: text(element, "description"),
        causality: text(element, "causality"),
        variability: enumerated(
            element,
            "variability",
            Variability::from_xml,
            &Variability::expected(),
        )?,
        initial: enumerated(element, "initial", Initial::from_xml, &Initial::expected())?,
        can_handle_multiple_set: flag(element, "canHandleMultipleSetPerTimeInstant")?,
        declared_type: text(element, "declaredType"),
        quantity: text(element, "quantity"),
        unit: text(element, "unit"),
        display_unit: text(element, "displayUnit"),
        relative_quantity: flag(element, "relativeQuantity")?,
        unbounded: flag(element, "unbounded")?,
        min: text(element, "min"),
        max: text(element, "max"),
        nominal: text(element, "nominal"),
        start,
        derivative: reference(element, "derivative")?,
        reinit: flag(element, "reinit")?,
        dimensions,
        aliases: children(element, "Alias")
            .map(|a| {
                Ok((
                    required(a, "name")?,
                    text(a, "description"),
                    text(a, "displayUnit"),
                ))
            })
            .collect::<Result<_, ReadError>>()?,
    })
}

pub(super) fn model_structure(element: &Element) -> Result<Vec<RawUnknown>, ReadError> {
    element
        .children
        .iter()
        .map(|u| {
            let deps = match attr(u, "dependencies") {
                None => None,
                Some(list) => Some(
                    list.split_whitespace()
                        .map(|d| {
                            d.parse()
                                .map_err(|_| invalid(u, "dependencies", list, "value references"))
                        })
                        .collect::<Result<Vec<u32>, _>>()?,
                ),
            };
            Ok(RawUnknown {
                list: u.name.clone(),
                value_reference: required(u, "valueReference")?.trim().parse().map_err(|_| {
                    invalid(
                        u,
                        "valueReference",
                        attr(u, "valueReference").unwrap_or(""),
                        "a value reference",
                    )
                })?,
                dependencies: deps,
                dependencies_kind: attr(u, "dependenciesKind")
                    .map(|k| k.split_whitespace().map(str::to_owned).collect()),
            })
        })
        .collect()
}
