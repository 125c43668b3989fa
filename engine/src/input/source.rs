//! An input table as a participant: one output per column, sampled at the communication
//! points. `qcar simulate --input-file` couples it to the FMU's inputs, so a run of one FMU goes
//! through the same algorithm as a coupled system.

use super::InputTable;
use crate::participant::{Direction, Participant, ParticipantError, Port, PortType, StepOutcome};

/// The columns of an [`InputTable`] as outputs (reference = column index, no feedthrough).
#[derive(Debug, Clone)]
pub struct TableSource {
    name: String,
    table: InputTable,
    ports: Vec<Port>,
    /// The time of the current communication point, from the grid.
    time: f64,
}

impl TableSource {
    pub fn new(name: &str, table: InputTable) -> Self {
        let ports = (0u32..)
            .zip(table.signals())
            .map(|(reference, signal)| Port {
                name: signal.name.clone(),
                direction: Direction::Output,
                kind: signal.kind,
                reference,
                feedthrough: Some(Vec::new()),
            })
            .collect();
        Self {
            name: name.to_owned(),
            table,
            ports,
            time: 0.0,
        }
    }

    /// The value of column `reference` now, checked to be of `kind`.
    fn value(&self, kind: PortType, reference: u32) -> Result<f64, ParticipantError> {
        match self.ports.get(reference as usize) {
            Some(port) if port.kind == kind => Ok(self.table.value(reference as usize, self.time)),
            _ => Err(ParticipantError::UnknownReference {
                participant: self.name.clone(),
                kind,
                reference,
            }),
        }
    }

    fn read<T>(
        &self,
        kind: PortType,
        refs: &[u32],
        values: &mut [T],
        convert: impl Fn(f64) -> T,
    ) -> Result<(), ParticipantError> {
        for (&reference, value) in refs.iter().zip(values.iter_mut()) {
            *value = convert(self.value(kind, reference)?);
        }
        Ok(())
    }

    fn refuse(&self, kind: PortType, refs: &[u32]) -> Result<(), ParticipantError> {
        match refs.first() {
            None => Ok(()),
            Some(&reference) => Err(ParticipantError::UnknownReference {
                participant: self.name.clone(),
                kind,
                reference,
            }),
        }
    }
}

impl Participant for TableSource {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(&mut self, start: f64, _stop: Option<f64>) -> Result<(), ParticipantError> {
        self.time = start;
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], _: &[f64]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Real, refs)
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        self.read(PortType::Real, refs, values, |v| v)
    }

    fn set_integer(&mut self, refs: &[u32], _: &[i32]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Integer, refs)
    }

    /// Whole and within range: checked when the file was read.
    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        self.read(PortType::Integer, refs, values, |v| v as i32)
    }

    fn set_boolean(&mut self, refs: &[u32], _: &[bool]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Boolean, refs)
    }

    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        self.read(PortType::Boolean, refs, values, |v| v != 0.0)
    }

    fn communication_point(&mut self, time: f64) {
        self.time = time;
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.time = time + step;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        Ok(())
    }
}
