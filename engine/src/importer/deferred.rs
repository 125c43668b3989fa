//! Input values set before initialisation, held back until initialization mode.
//!
//! The participant contract lets the master set the initial inputs before `initialize`. FMI 2.0
//! allows setting an input only in initialization mode (or later), not right after
//! fmi2Instantiate, where only variables with initial exact or approx may be set; strict FMUs
//! refuse otherwise. So inputs set early are kept here (the last value per reference wins) and
//! set between fmi2EnterInitializationMode and fmi2ExitInitializationMode, as fmpy does; every
//! other value goes to the FMU at once, so a bad parameter is still reported where it is set.

use crate::participant::{Direction, Port, PortType};

/// The held values per type, and which references are inputs.
#[derive(Debug, Default)]
pub struct DeferredInputs {
    input_real: Vec<u32>,
    input_integer: Vec<u32>,
    input_boolean: Vec<u32>,
    pub real: Vec<(u32, f64)>,
    pub integer: Vec<(u32, i32)>,
    pub boolean: Vec<(u32, bool)>,
}

impl DeferredInputs {
    pub fn new(ports: &[Port]) -> Self {
        let mut deferred = Self::default();
        for port in ports.iter().filter(|p| p.direction == Direction::Input) {
            let list = match port.kind {
                PortType::Real => &mut deferred.input_real,
                PortType::Integer => &mut deferred.input_integer,
                PortType::Boolean => &mut deferred.input_boolean,
                // Strings are set at once: FMUs take String parameters, rarely String inputs.
                PortType::String => continue,
            };
            list.push(port.reference);
        }
        for list in [
            &mut deferred.input_real,
            &mut deferred.input_integer,
            &mut deferred.input_boolean,
        ] {
            list.sort_unstable();
            list.dedup();
        }
        deferred
    }

    /// Keeps the Real inputs of a set call; returns the rest, to be set now.
    pub fn hold_real(&mut self, refs: &[u32], values: &[f64]) -> (Vec<u32>, Vec<f64>) {
        hold(&self.input_real, &mut self.real, refs, values)
    }

    pub fn hold_integer(&mut self, refs: &[u32], values: &[i32]) -> (Vec<u32>, Vec<i32>) {
        hold(&self.input_integer, &mut self.integer, refs, values)
    }

    pub fn hold_boolean(&mut self, refs: &[u32], values: &[bool]) -> (Vec<u32>, Vec<bool>) {
        hold(&self.input_boolean, &mut self.boolean, refs, values)
    }
}

fn hold<T: Copy>(
    inputs: &[u32],
    held: &mut Vec<(u32, T)>,
    refs: &[u32],
    values: &[T],
) -> (Vec<u32>, Vec<T>) {
    let mut now = (Vec::new(), Vec::new());
    for (&reference, &value) in refs.iter().zip(values) {
        if inputs.binary_search(&reference).is_err() {
            now.0.push(reference);
            now.1.push(value);
        } else if let Some(slot) = held.iter_mut().find(|(r, _)| *r == reference) {
            slot.1 = value;
        } else {
            held.push((reference, value));
        }
    }
    now
}

/// Splits held pairs into the reference and value arrays of one batched set call.
pub fn unzip<T: Copy>(held: Vec<(u32, T)>) -> (Vec<u32>, Vec<T>) {
    held.into_iter().unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn port(name: &str, direction: Direction, reference: u32) -> Port {
        Port {
            name: name.to_owned(),
            direction,
            kind: PortType::Real,
            reference,
            feedthrough: None,
        }
    }

    #[test]
    fn inputs_are_held_with_the_last_value_and_the_rest_passes_through() {
        let ports = [
            port("u", Direction::Input, 3),
            port("k", Direction::Parameter, 2),
        ];
        let mut deferred = DeferredInputs::new(&ports);
        assert_eq!(
            deferred.hold_real(&[2, 3], &[1.5, 7.0]),
            (vec![2], vec![1.5])
        );
        assert_eq!(deferred.hold_real(&[3], &[8.0]), (vec![], vec![]));
        assert_eq!(deferred.real, [(3, 8.0)]);
    }
}
