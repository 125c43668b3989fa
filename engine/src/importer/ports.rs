//! The ports an FMU offers, derived from its model description.
//!
//! Inputs, outputs and parameters become ports in ModelVariables order (String variables have no
//! port type and are left out). An output's direct feedthrough comes from its
//! ModelStructure/Outputs entry: the listed dependencies that are inputs, mapped to port
//! indices; a missing entry or a missing `dependencies` attribute means "every input".

use std::collections::HashMap;

use modeldesc::{Causality, ModelDescription, ScalarVariable, ValueType};

use super::instance::KnownReferences;
use crate::participant::{Direction, Port, PortType};

/// The port type of a base type; enumerations travel as integers, strings have none.
pub fn port_type(value_type: ValueType) -> Option<PortType> {
    match value_type {
        ValueType::Real => Some(PortType::Real),
        ValueType::Integer | ValueType::Enumeration => Some(PortType::Integer),
        ValueType::Boolean => Some(PortType::Boolean),
        ValueType::String => None,
    }
}

fn direction(variable: &ScalarVariable) -> Option<Direction> {
    match variable.effective_causality() {
        Causality::Input => Some(Direction::Input),
        Causality::Output => Some(Direction::Output),
        Causality::Parameter => Some(Direction::Parameter),
        _ => None,
    }
}

/// Every port of the FMU, feedthrough included.
pub fn ports(md: &ModelDescription) -> Vec<Port> {
    let mut ports = Vec::new();
    // 1-based ModelVariables index of an input -> its port index.
    let mut input_port = HashMap::new();
    let mut output_index = Vec::new();
    for (index, variable) in md.indexed_variables() {
        let (Some(direction), Some(kind)) = (direction(variable), port_type(variable.value_type()))
        else {
            continue;
        };
        match direction {
            Direction::Input => {
                input_port.insert(index, ports.len());
            }
            Direction::Output => output_index.push((ports.len(), index)),
            Direction::Parameter => {}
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
