//! Lowering an FMI 3.0 description into the FMI 2.0 types the rest of the project reads, so
//! ports, `qcar info`, the plot's units and validation are shared: Float32/64 become Real, the
//! integer types Integer, Binary a String of hexadecimal digits, Enumeration stays, Clocks are
//! left out (and reported); an array becomes one scalar per element, `y[1]`, `A[2,1]`, each
//! with a value reference of its own above the FMU's, which [`ElementRef`] maps back.

use std::collections::HashMap;

use crate::types::enums::{Causality, DependenciesKind};
use crate::types::model::ModelDescription;
use crate::types::simple_type::{
    EnumerationType, IntegerType, Item, RealType, SimpleType, SimpleTypeKind,
};
use crate::types::structure::{ModelStructure, Unknown};
use crate::types::variable::{
    BooleanAttributes, EnumerationAttributes, IntegerAttributes, RealAttributes, ScalarVariable,
    StringAttributes, VariableKind,
};
use crate::validate::problem::{Problem, Rule};

use super::read::{Dimension, RawType, RawUnknown, RawVariable};
use super::types::{ElementRef, Fmi3Type, Fmi3Variable};

/// The lowered variables, where each lives, and what lowering could not carry over.
pub(super) struct Lowered {
    pub variables: Vec<Fmi3Variable>,
    pub scalars: Vec<ScalarVariable>,
    pub elements: Vec<ElementRef>,
    pub structure: ModelStructure,
    pub problems: Vec<Problem>,
}

/// The lowered 1-based indices of one FMI 3 variable's elements: first and count.
type Span = (u32, u32);

/// One lowered scalar's place: its own value reference, position and the array's size.
struct Element {
    value_reference: u32,
    offset: usize,
    count: usize,
}

/// Per FMI 3 value reference: the span of the variable, then those of its aliases.
type Spans = HashMap<u32, Vec<Span>>;

pub(super) fn lower(raw: &[RawVariable], unknowns: &[RawUnknown]) -> Lowered {
    let mut problems = Vec::new();
    let variables = declared(raw, &mut problems);
    let mut next_synthetic = raw
        .iter()
        .map(|v| v.value_reference)
        .max()
        .map_or(0, |m| m.saturating_add(1));
    let mut spans: Spans = HashMap::new();
    let mut calculated_aliases = Vec::new();
    let mut scalars = Vec::new();
    let mut elements = Vec::new();
    for (variable, declared) in raw.iter().zip(&variables) {
        if declared.kind == Fmi3Type::Clock {
            continue;
        }
        let count = usize::try_from(declared.size()).unwrap_or(0);
        let aliases = variable
            .aliases
            .iter()
            .map(|(name, description, unit)| (name.as_str(), Some((description, unit))));
        for (base, alias) in std::iter::once((variable.name.as_str(), None)).chain(aliases) {
            let first = u32::try_from(scalars.len() + 1).unwrap_or(u32::MAX);
            for offset in 0..count {
                let value_reference = if declared.dimensions.is_empty() {
                    variable.value_reference
                } else {
                    let vr = next_synthetic;
                    next_synthetic = next_synthetic.saturating_add(1);
                    vr
                };
                let name = element_name(base, &declared.dimensions, offset);
                let at = Element {
                    value_reference,
                    offset,
                    count,
                };
                let mut lowered = scalar(variable, declared.kind, name, at, &mut problems);
                if let Some((description, unit)) = alias {
                    alias_of(&mut lowered);
                    if lowered.causality == Some(Causality::Output) {
                        calculated_aliases.push(u32::try_from(scalars.len() + 1).unwrap_or(0));
                    }
                    lowered.description.clone_from(description);
                    if let VariableKind::Real(real) = &mut lowered.kind {
                        real.display_unit.clone_from(unit);
                    }
                }
                scalars.push(lowered);
                elements.push(ElementRef {
                    value_reference: variable.value_reference,
                    kind: declared.kind,
                    offset,
                    count,
                });
            }
            let span = (first, u32::try_from(count).unwrap_or(0));
            spans
                .entry(variable.value_reference)
                .or_default()
                .push(span);
        }
    }
    link_derivatives(raw, &spans, &mut scalars);
    let clocks: Vec<u32> = variables
        .iter()
        .filter(|v| v.kind == Fmi3Type::Clock)
        .map(|v| v.value_reference)
        .collect();
    // Clocks are refused as a whole (see `validate`); their structure entries are not errors too.
    let unknowns: Vec<RawUnknown> = unknowns
        .iter()
        .filter(|u| !clocks.contains(&u.value_reference))
        .cloned()
        .collect();
    let mut structure = structure(&unknowns, &spans, &mut problems);
    // A calculated output alias is an initial unknown in the FMI 2 sense.
    for index in calculated_aliases {
        if !structure.initial_unknowns.iter().any(|u| u.index == index) {
            structure.initial_unknowns.push(Unknown {
                index,
                ..Unknown::default()
            });
        }
    }
    structure.initial_unknowns.sort_by_key(|u| u.index);
    Lowered {
        variables,
        scalars,
        elements,
        structure,
        problems,
    }
}

/// Every variable with its dimensions resolved from fixed sizes or structural parameters' starts.
fn declared(raw: &[RawVariable], problems: &mut Vec<Problem>) -> Vec<Fmi3Variable> {
    let starts: HashMap<u32, u64> = raw
        .iter()
        .filter_map(|v| {
            let first = v.start.as_ref()?.first()?;
            Some((v.value_reference, first.parse().ok()?))
        })
        .collect();
    raw.iter()
        .map(|v| {
            let dimensions = v
                .dimensions
                .iter()
                .map(|d| match d {
                    Dimension::Start(size) => *size,
                    Dimension::Reference(vr) => starts.get(vr).copied().unwrap_or_else(|| {
                        problems.push(Problem::variable_error(
                            Rule::StructureIndex,
                            &v.name,
                            format!("a dimension refers to value reference {vr}, which is no structural parameter with an unsigned start value"),
                        ));
                        0
                    }),
                })
                .collect();
            let kind = v.kind.unwrap_or(Fmi3Type::Float64);
            Fmi3Variable {
                name: v.name.clone(),
                value_reference: v.value_reference,
                kind,
                dimensions,
                causality: v.causality.clone().unwrap_or_else(|| "local".to_owned()),
            }
        })
        .collect()
}

/// An alias carries the variable's value, not a start of its own: FMI 2 (whose rules the
/// lowered description is checked by) lets only one of a set of aliases be other than
/// calculated.
fn alias_of(lowered: &mut ScalarVariable) {
    if matches!(
        lowered.causality,
        Some(Causality::Output | Causality::Local) | None
    ) {
        lowered.initial = Some(crate::Initial::Calculated);
        if let VariableKind::Real(real) = &mut lowered.kind {
            real.start = None;
        }
    }
}

/// `y` for a scalar; `y[2]`, `A[1,3]` (1-based, row-major) for array elements.
fn element_name(name: &str, dimensions: &[u64], offset: usize) -> String {
    if dimensions.is_empty() {
        return name.to_owned();
    }
    let mut rest = offset as u64;
    let mut index = vec![0u64; dimensions.len()];
    for (slot, size) in index.iter_mut().zip(dimensions).rev() {
        let size = (*size).max(1);
        *slot = rest % size + 1;
        rest /= size;
    }
    let parts: Vec<String> = index.iter().map(u64::to_string).collect();
    format!("{name}[{}]", parts.join(","))
}

fn causality(variable: &RawVariable, problems: &mut Vec<Problem>) -> Option<Causality> {
    let text = variable.causality.as_deref()?;
    if text == "structuralParameter" {
        return Some(Causality::Parameter);
    }
    Causality::from_xml(text).or_else(|| {
        problems.push(Problem::variable_error(
            Rule::CausalityVariability,
            &variable.name,
            format!("causality \"{text}\" is not one of FMI 3.0's"),
        ));
        None
    })
}

fn scalar(
    variable: &RawVariable,
    kind: Fmi3Type,
    name: String,
    at: Element,
    problems: &mut Vec<Problem>,
) -> ScalarVariable {
    let Element {
        value_reference,
        offset,
        count,
    } = at;
    let start = variable.start.as_ref().and_then(|s| {
        if s.len() == count {
            s.get(offset)
        } else {
            s.first()
        }
        .cloned()
    });
    let causality = causality(variable, problems);
    // FMI 3 lets an input say initial="exact", what FMI 2 means by giving none.
    let initial = match (causality, variable.initial) {
        (Some(Causality::Input), Some(crate::Initial::Exact)) => None,
        (_, initial) => initial,
    };
    ScalarVariable {
        name,
        value_reference,
        description: variable.description.clone(),
        causality,
        variability: variable.variability,
        initial,
        can_handle_multiple_set_per_time_instant: variable.can_handle_multiple_set,
        kind: kind_of(variable, kind, start.as_deref(), problems),
        annotations: Vec::new(),
    }
}

fn kind_of(
    variable: &RawVariable,
    kind: Fmi3Type,
    start: Option<&str>,
    problems: &mut Vec<Problem>,
) -> VariableKind {
    let float = |text: Option<&str>| text.and_then(crate::lexical::Lexical::parse_xml);
    let mut integer = |text: Option<&str>, what: &str| narrow(variable, text, what, problems);
    match kind {
        Fmi3Type::Float32 | Fmi3Type::Float64 => VariableKind::Real(RealAttributes {
            declared_type: variable.declared_type.clone(),
            quantity: variable.quantity.clone(),
            unit: variable.unit.clone(),
            display_unit: variable.display_unit.clone(),
            relative_quantity: variable.relative_quantity,
            min: float(variable.min.as_deref()),
            max: float(variable.max.as_deref()),
            nominal: float(variable.nominal.as_deref()),
            unbounded: variable.unbounded,
            start: float(start),
            derivative: None,
            reinit: variable.reinit,
        }),
        Fmi3Type::Boolean => VariableKind::Boolean(BooleanAttributes {
            declared_type: variable.declared_type.clone(),
            start: start.and_then(|s| match s {
                "true" | "1" => Some(true),
                "false" | "0" => Some(false),
                _ => None,
            }),
        }),
        Fmi3Type::String | Fmi3Type::Binary | Fmi3Type::Clock => {
            VariableKind::String(StringAttributes {
                declared_type: variable.declared_type.clone(),
                start: start.map(str::to_owned),
            })
        }
        Fmi3Type::Enumeration => VariableKind::Enumeration(EnumerationAttributes {
            declared_type: variable.declared_type.clone().unwrap_or_default(),
            quantity: variable.quantity.clone(),
            min: integer(variable.min.as_deref(), "min"),
            max: integer(variable.max.as_deref(), "max"),
            start: integer(start, "start"),
        }),
        _ => VariableKind::Integer(IntegerAttributes {
            declared_type: variable.declared_type.clone(),
            quantity: variable.quantity.clone(),
            min: integer(variable.min.as_deref(), "min"),
            max: integer(variable.max.as_deref(), "max"),
            start: integer(start, "start"),
        }),
    }
}

/// An integer attribute as the 32-bit Integer of the shared types; a value outside that range
/// is left out with a warning (the port carries i32).
fn narrow(
    variable: &RawVariable,
    text: Option<&str>,
    what: &str,
    problems: &mut Vec<Problem>,
) -> Option<i32> {
    let text = text?;
    let wide: i128 = text.trim().parse().ok()?;
    i32::try_from(wide).ok().or_else(|| {
        let message = format!(
            "{what} = {text} does not fit the 32-bit Integer ports qcar exchanges; left out"
        );
        problems.push(Problem::variable_error(Rule::Bounds, &variable.name, message).as_warning());
        None
    })
}

/// FMI 3's `derivative` names the state's value reference; the shared types want the state's
/// 1-based index, element by element for arrays.
fn link_derivatives(raw: &[RawVariable], spans: &Spans, scalars: &mut [ScalarVariable]) {
    for variable in raw {
        let (Some(state), Some(own)) = (variable.derivative, spans.get(&variable.value_reference))
        else {
            continue;
        };
        let Some(&(state_first, state_count)) = spans.get(&state).and_then(|s| s.first()) else {
            continue;
        };
        for &(first, count) in own {
            for element in 0..count.min(state_count) {
                let position = (first + element - 1) as usize;
                if let Some(VariableKind::Real(real)) =
                    scalars.get_mut(position).map(|s| &mut s.kind)
                {
                    real.derivative = Some(state_first + element);
                }
            }
        }
    }
}

fn structure(
    unknowns: &[RawUnknown],
    spans: &Spans,
    problems: &mut Vec<Problem>,
) -> ModelStructure {
    let mut out = ModelStructure::default();
    for unknown in unknowns {
        let list = match unknown.list.as_str() {
            "Output" => &mut out.outputs,
            "ContinuousStateDerivative" => &mut out.derivatives,
            "InitialUnknown" => &mut out.initial_unknowns,
            _ => continue,
        };
        let Some(own) = spans.get(&unknown.value_reference) else {
            problems.push(Problem::error(
                Rule::StructureIndex,
                format!(
                    "ModelStructure/{} names value reference {}, which no variable has",
                    unknown.list, unknown.value_reference
                ),
            ));
            continue;
        };
        let (dependencies, kinds) = dependencies(unknown, spans);
        for &(first, count) in own {
            for index in first..first + count {
                list.push(Unknown {
                    index,
                    dependencies: dependencies.clone(),
                    dependencies_kind: kinds.clone(),
                });
            }
        }
    }
    for list in [
        &mut out.outputs,
        &mut out.derivatives,
        &mut out.initial_unknowns,
    ] {
        list.sort_by_key(|u| u.index);
    }
    out
}

fn dependencies(
    unknown: &RawUnknown,
    spans: &Spans,
) -> (Option<Vec<u32>>, Option<Vec<DependenciesKind>>) {
    let Some(references) = &unknown.dependencies else {
        return (None, None);
    };
    let mut indices = Vec::new();
    let mut kinds = Vec::new();
    for (position, vr) in references.iter().enumerate() {
        let Some(&(first, count)) = spans.get(vr).and_then(|s| s.first()) else {
            continue;
        };
        let kind = unknown
            .dependencies_kind
            .as_ref()
            .and_then(|k| k.get(position))
            .and_then(|k| DependenciesKind::from_xml(k))
            .unwrap_or(DependenciesKind::Dependent);
        for index in first..first + count {
            indices.push(index);
            kinds.push(kind);
        }
    }
    let kinds = unknown.dependencies_kind.as_ref().map(|_| kinds);
    (Some(indices), kinds)
}

/// The type definitions in the shared types; Clock types are left out.
pub(super) fn simple_types(raw: &[RawType]) -> Vec<SimpleType> {
    raw.iter()
        .filter_map(|t| {
            let kind = match t.kind? {
                Fmi3Type::Float32 | Fmi3Type::Float64 => SimpleTypeKind::Real(RealType {
                    quantity: t.quantity.clone(),
                    unit: t.unit.clone(),
                    display_unit: t.display_unit.clone(),
                    min: t
                        .min
                        .as_deref()
                        .and_then(crate::lexical::Lexical::parse_xml),
                    max: t
                        .max
                        .as_deref()
                        .and_then(crate::lexical::Lexical::parse_xml),
                    nominal: t
                        .nominal
                        .as_deref()
                        .and_then(crate::lexical::Lexical::parse_xml),
                    ..RealType::default()
                }),
                Fmi3Type::Boolean => SimpleTypeKind::Boolean,
                Fmi3Type::String | Fmi3Type::Binary => SimpleTypeKind::String,
                Fmi3Type::Enumeration => SimpleTypeKind::Enumeration(EnumerationType {
                    quantity: t.quantity.clone(),
                    items: t
                        .items
                        .iter()
                        .filter_map(|(name, value, description)| {
                            Some(Item {
                                name: name.clone(),
                                value: i32::try_from(*value).ok()?,
                                description: description.clone(),
                            })
                        })
                        .collect(),
                }),
                Fmi3Type::Clock => return None,
                _ => SimpleTypeKind::Integer(IntegerType {
                    quantity: t.quantity.clone(),
                    min: t.min.as_deref().and_then(|m| m.trim().parse().ok()),
                    max: t.max.as_deref().and_then(|m| m.trim().parse().ok()),
                }),
            };
            Some(SimpleType {
                name: t.name.clone(),
                description: t.description.clone(),
                kind,
            })
        })
        .collect()
}

/// The description with `model_variables` and `model_structure` filled from `lowered`.
pub(super) fn into_model(mut md: ModelDescription, lowered: &Lowered) -> ModelDescription {
    md.model_variables = lowered.scalars.clone();
    md.model_structure = lowered.structure.clone();
    md
}
