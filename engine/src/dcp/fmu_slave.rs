//! An FMI 2.0 Co-Simulation FMU as a DCP slave: its slave description generated from the model
//! description, and the instance behind the slave's [`dcp::slave::Model`].
//!
//! DCP value references are unique across types while FMI's are per type, so a DCP value
//! reference is the FMI one for Reals and the FMI one plus `tag << 32` for the other types
//! (Integer 1, Boolean 2, String 3): the Reals keep their numbers, as DCPLib's quarter-car
//! slave has them. DCP has no Boolean: a Boolean is a Uint8 (0 or 1); enumerations are Int32.

use std::collections::HashMap;
use std::net::SocketAddr;

use dcp::DataType;
use dcp::dcpx::{Causality as DcpCausality, Resolution, SlaveDescription, Uuid, Variable};
use dcp::slave::Model;
use dcp::value::Value;
use modeldesc::{Causality, ModelDescription, VariableKind};

use crate::participant::{Participant, PortType};

/// The time resolutions offered (1/d s), besides the FMU's default step when it is one.
const DENOMINATORS: [u32; 8] = [10_000, 1000, 500, 200, 100, 50, 20, 10];

/// How one DCP variable reaches the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    pub reference: u32,
    pub kind: PortType,
}

/// The DCP value reference of an FMI variable.
pub fn dcp_reference(kind: PortType, reference: u32) -> u64 {
    let tag: u64 = match kind {
        PortType::Real => 0,
        PortType::Integer => 1,
        PortType::Boolean => 2,
        PortType::String => 3,
    };
    (tag << 32) | u64::from(reference)
}

/// The slave description of `md` served at `control`, and the bindings of its variables.
pub fn describe(
    md: &ModelDescription,
    control: SocketAddr,
) -> (SlaveDescription, HashMap<u64, Binding>) {
    let mut variables = Vec::new();
    let mut bindings = HashMap::new();
    for v in &md.model_variables {
        let causality = match v.causality {
            Some(Causality::Input) => DcpCausality::Input,
            Some(Causality::Output) => DcpCausality::Output,
            _ => continue,
        };
        let (kind, data_type, start, unit) = match &v.kind {
            VariableKind::Real(a) => (
                PortType::Real,
                DataType::Float64,
                a.start.map(|s| s.to_string()),
                a.unit.clone(),
            ),
            VariableKind::Integer(a) => (
                PortType::Integer,
                DataType::Int32,
                a.start.map(|s| s.to_string()),
                None,
            ),
            VariableKind::Enumeration(a) => (
                PortType::Integer,
                DataType::Int32,
                a.start.map(|s| s.to_string()),
                None,
            ),
            VariableKind::Boolean(a) => (
                PortType::Boolean,
                DataType::Uint8,
                a.start.map(|s| u8::from(s).to_string()),
                None,
            ),
            VariableKind::String(a) => (PortType::String, DataType::String, a.start.clone(), None),
        };
        let vr = dcp_reference(kind, v.value_reference);
        bindings.insert(
            vr,
            Binding {
                reference: v.value_reference,
                kind,
            },
        );
        variables.push(Variable {
            name: v.name.clone(),
            value_reference: vr,
            description: v.description.clone(),
            causality,
            data_type,
            start,
            unit,
        });
    }
    let mut denominators: Vec<u32> = DENOMINATORS.to_vec();
    if let Some(step) = md.default_experiment.as_ref().and_then(|d| d.step_size) {
        let d = (1.0 / step).round();
        if d >= 1.0 && d <= f64::from(u32::MAX) && ((1.0 / d - step) / step).abs() < 1e-12 {
            let d = d as u32;
            if !denominators.contains(&d) {
                denominators.push(d);
            }
        }
    }
    let resolutions = denominators
        .into_iter()
        .map(|denominator| Resolution {
            numerator: 1,
            denominator,
            fixed: false,
            recommended: denominator == 1000,
        })
        .collect();
    let desc = SlaveDescription {
        name: md.model_name.clone(),
        uuid: uuid_of(&md.guid),
        description: md.description.clone(),
        soft_real_time: true,
        hard_real_time: false,
        non_real_time: true,
        resolutions,
        heartbeat: Some((2000, 1000)),
        control: Some((control.ip().to_string(), control.port())),
        data_host: Some(control.ip().to_string()),
        can_handle_reset: true,
        can_handle_variable_steps: true,
        can_monitor_heartbeat: true,
        variables,
        ..SlaveDescription::default()
    };
    (desc, bindings)
}

/// The FMU's GUID as a UUID; a GUID that is none is hashed into one (FNV-1a, 128 bits), so
/// the same FMU always gets the same UUID.
pub fn uuid_of(guid: &str) -> Uuid {
    if let Some(uuid) = Uuid::parse(guid) {
        return uuid;
    }
    let mut hash: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in guid.bytes() {
        hash ^= u128::from(b);
        hash = hash.wrapping_mul(0x0000000001000000000000000000013B);
    }
    Uuid(hash.to_be_bytes())
}

/// An FMU instance behind a DCP slave.
pub struct FmuModel {
    participant: Box<dyn Participant>,
    bindings: HashMap<u64, Binding>,
    initialized: bool,
}

impl FmuModel {
    pub fn new(participant: Box<dyn Participant>, bindings: HashMap<u64, Binding>) -> Self {
        Self {
            participant,
            bindings,
            initialized: false,
        }
    }

    fn binding(&self, vr: u64) -> Result<Binding, String> {
        self.bindings
            .get(&vr)
            .copied()
            .ok_or_else(|| format!("no variable has the value reference {vr}"))
    }
}

impl Model for FmuModel {
    fn set_input(&mut self, vr: u64, value: &Value) -> Result<(), String> {
        let b = self.binding(vr)?;
        let r = [b.reference];
        let result = match (b.kind, value) {
            (PortType::Real, v) => match v.as_f64() {
                Some(x) => self.participant.set_real(&r, &[x]),
                None => return Err(format!("{value:?} is no Real")),
            },
            (PortType::Integer, Value::Integer(i)) => {
                let i = i32::try_from(*i).map_err(|_| format!("{i} does not fit an Integer"))?;
                self.participant.set_integer(&r, &[i])
            }
            (PortType::Boolean, Value::Integer(i)) => self.participant.set_boolean(&r, &[*i != 0]),
            (PortType::String, Value::Text(t)) => self.participant.set_string(&r, &[t.as_str()]),
            _ => return Err(format!("{value:?} does not fit a {:?}", b.kind)),
        };
        result.map_err(|e| e.to_string())
    }

    fn get_output(&mut self, vr: u64) -> Result<Value, String> {
        let b = self.binding(vr)?;
        let r = [b.reference];
        let e = |e: crate::participant::ParticipantError| e.to_string();
        Ok(match b.kind {
            PortType::Real => {
                let mut v = [0.0];
                self.participant.get_real(&r, &mut v).map_err(e)?;
                Value::Real(v[0])
            }
            PortType::Integer => {
                let mut v = [0];
                self.participant.get_integer(&r, &mut v).map_err(e)?;
                Value::Integer(i128::from(v[0]))
            }
            PortType::Boolean => {
                let mut v = [false];
                self.participant.get_boolean(&r, &mut v).map_err(e)?;
                Value::Integer(i128::from(v[0]))
            }
            PortType::String => {
                let mut v = [String::new()];
                self.participant.get_string(&r, &mut v).map_err(e)?;
                Value::Text(std::mem::take(&mut v[0]))
            }
        })
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.participant
            .initialize(0.0, None)
            .map_err(|e| e.to_string())?;
        self.initialized = true;
        Ok(())
    }

    fn step(&mut self, time: f64, step: f64) -> Result<(), String> {
        match self.participant.do_step(time, step) {
            Ok(crate::participant::StepOutcome::Completed) => Ok(()),
            Ok(other) => Err(format!("the FMU ended the run: {other:?}")),
            Err(e) => Err(e.to_string()),
        }
    }

    /// fmi2Terminate, for an instance that was initialised (freeing it is the drop's).
    fn stop(&mut self) {
        if self.initialized {
            let _ = self.participant.terminate();
        }
    }
}
