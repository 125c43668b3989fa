//! The ports an FMU offers, derived from its model description.
//!
//! Inputs, outputs and parameters become ports in ModelVariables order. An output's direct feedthrough comes from its
//! ModelStructure/Outputs entry: the listed dependencies that are inputs, mapped to port
//! indices; a missing entry or a missing `dependencies` attribute means "every input".

use std::collections::HashMap;
use std::sync::Arc;

use modeldesc::{Causality, ModelDescription, ScalarVariable, SimpleTypeKind, ValueType};

use super::instance::KnownReferences;
use crate::participant::{Direction, EnumerationItem, Port, PortType};

/// The port type of a base type; enumerations travel as integers.
pub fn port_type(value_type: ValueType) -> PortType {
    match value_type {
        ValueType::Real => PortType::Real,
        ValueType::Integer | ValueType::Enumeration => PortType::Integer,
        ValueType::Boolean => PortType::Boolean,
        ValueType::String => PortType::String,
    }
}

/// Per port of [`ports`]: the items of its enumeration type, if it is an enumeration.
pub fn enumerations(md: &ModelDescription) -> Vec<Option<Arc<[EnumerationItem]>>> {
    let mut by_type: HashMap<&str, Arc<[EnumerationItem]>> = HashMap::new();
    for simple in &md.type_definitions {
        if let SimpleTypeKind::Enumeration(enumeration) = &simple.kind {
            let items = enumeration.items.iter().map(|item| EnumerationItem {
                name: item.name.clone(),
                value: item.value,
            });
            by_type.insert(simple.name.as_str(), items.collect());
        }
    }
    md.model_variables
        .iter()
        .filter(|variable| direction(variable).is_some())
        .map(|variable| match variable.value_type() {
            ValueType::Enumeration => variable
                .kind
                .declared_type()
                .and_then(|name| by_type.get(name).cloned()),
            _ => None,
        })
        .collect()
}

fn direction(variable: &ScalarVariable) -> Option<Direction> {
    match variable.effective_causality() {
        Causality::Input => Some(Direction::Input),
        Causality::Output => Some(Direction::Output),
        Causality::Parameter => Some(Direction::Parameter),
        Causality::CalculatedParameter | Causality::Local => Some(Direction::Local),
        Causality::Independent => None,
    }
}

/// Every port of the FMU, feedthrough included.
pub fn ports(md: &ModelDescription) -> Vec<Port> {
    let mut ports = Vec::new();
    // 1-based ModelVariables index of an input -> its port index.
    let mut input_port = HashMap::new();
    let mut output_index = Vec::new();
    for (index, variable) in md.indexed_variables() {
        let Some(direction) = direction(variable) else {
            continue;
        };
        let kind = port_type(variable.value_type());
        match direction {
            Direction::Input => {
                input_port.insert(index, ports.len());
            }
            Direction::Output => output_index.push((ports.len(), index)),
            Direction::Parameter | Direction::Local => {}
        }
        ports.push(Port {
            name: variable.name.clone(),
            direction,
            kind,
            reference: variable.value_reference,
            feedthrough: None,
        });
    }
    for (port, index) in output_index {
        let listed = md.model_structure.outputs.iter().find(|u| u.index == index);
        let dependencies = listed.and_then(|unknown| unknown.dependencies.as_ref());
        ports[port].feedthrough = dependencies.map(|deps| {
            deps.iter()
                .filter_map(|d| input_port.get(d).copied())
                .collect()
        });
    }
    ports
}

/// Every value reference the FMU declares, per base type.
pub fn known_references(md: &ModelDescription) -> KnownReferences {
    let mut known = KnownReferences::default();
    for variable in &md.model_variables {
        let list = match variable.value_type() {
            ValueType::Real => &mut known.real,
            ValueType::Integer | ValueType::Enumeration => &mut known.integer,
            ValueType::Boolean => &mut known.boolean,
            ValueType::String => &mut known.string,
        };
        list.push(variable.value_reference);
    }
    known.finish()
}
