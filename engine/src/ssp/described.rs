//! An FMU known only by its model description: enough to check an experiment against its ports
//! and to export it, without loading a binary (which may not even be built for this platform).

use std::sync::Arc;

use crate::importer::Fmu;
use crate::importer::ports::enumerations;
use crate::participant::{
    Direction, EnumerationItem, Participant, ParticipantError, Port, PortType, StepOutcome,
};

/// The ports of an FMU, accepting start values for its inputs and parameters and refusing to run.
#[derive(Debug, Clone)]
pub struct Described {
    name: String,
    ports: Vec<Port>,
    enumerations: Vec<Option<Arc<[EnumerationItem]>>>,
}

impl Described {
    pub fn new(name: &str, fmu: &Fmu) -> Self {
        Self {
            name: name.to_owned(),
            ports: fmu.ports(),
            enumerations: enumerations(fmu.description()),
        }
    }

    fn accept(&self, kind: PortType, refs: &[u32]) -> Result<(), ParticipantError> {
        let settable = |r: u32| {
            self.ports.iter().any(|p| {
                let settable = matches!(p.direction, Direction::Input | Direction::Parameter);
                p.kind == kind && p.reference == r && settable
            })
        };
        match refs.iter().find(|&&r| !settable(r)) {
            None => Ok(()),
            Some(&reference) => Err(ParticipantError::UnknownReference {
                participant: self.name.clone(),
                kind,
                reference,
            }),
        }
    }

    fn cannot_run(&self) -> ParticipantError {
        ParticipantError::Other {
            participant: self.name.clone(),
            message: "known only by its model description: it cannot run".to_owned(),
        }
    }
}

impl Participant for Described {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn enumeration(&self, port: usize) -> Option<&[EnumerationItem]> {
        self.enumerations.get(port)?.as_deref()
    }

    fn set_string(&mut self, refs: &[u32], _values: &[&str]) -> Result<(), ParticipantError> {
        self.accept(PortType::String, refs)
    }

    fn initialize(&mut self, _start: f64, _stop: Option<f64>) -> Result<(), ParticipantError> {
        Err(self.cannot_run())
    }

    fn set_real(&mut self, refs: &[u32], _values: &[f64]) -> Result<(), ParticipantError> {
        self.accept(PortType::Real, refs)
    }

    fn get_real(&mut self, _refs: &[u32], _values: &mut [f64]) -> Result<(), ParticipantError> {
        Err(self.cannot_run())
    }

    fn set_integer(&mut self, refs: &[u32], _values: &[i32]) -> Result<(), ParticipantError> {
        self.accept(PortType::Integer, refs)
    }

    fn get_integer(&mut self, _refs: &[u32], _values: &mut [i32]) -> Result<(), ParticipantError> {
        Err(self.cannot_run())
    }

    fn set_boolean(&mut self, refs: &[u32], _values: &[bool]) -> Result<(), ParticipantError> {
        self.accept(PortType::Boolean, refs)
    }

    fn get_boolean(&mut self, _refs: &[u32], _values: &mut [bool]) -> Result<(), ParticipantError> {
        Err(self.cannot_run())
    }

    fn do_step(&mut self, _time: f64, _step: f64) -> Result<StepOutcome, ParticipantError> {
        Err(self.cannot_run())
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        Ok(())
    }
}
