//! A system: participants and the connections between their ports.
//!
//! The system only checks that a connection makes sense (output to input, same type, each input
//! fed once); how values move and in which order is the algorithm's business. Participants are
//! trait objects so an FMU, a road source and, later, a remote rig sit side by side.

use thiserror::Error;

use crate::participant::{Direction, Participant, Port, PortType};
use crate::transform::Transform;

/// One port of one participant, by index (participant in the system, port in its `ports()`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PortId {
    pub participant: usize,
    pub port: usize,
}

/// An output feeding an input of the same type, through a transformation (the identity but for
/// SSP systems that declare one).
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from: PortId,
    pub to: PortId,
    pub transform: Transform,
}

/// Why a participant or a connection was refused. Names are `instance.variable`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SystemError {
    #[error("two participants are named `{0}`")]
    DuplicateName(String),
    #[error("`{0}` is not of the form instance.variable")]
    BadName(String),
    #[error("unknown instance `{0}`")]
    UnknownInstance(String),
    #[error("instance `{instance}` has no variable `{variable}`")]
    UnknownVariable { instance: String, variable: String },
    #[error("`{0}` is not an output, so it cannot be the source of a connection")]
    NotAnOutput(String),
    #[error("`{0}` is not an input, so it cannot be the destination of a connection")]
    NotAnInput(String),
    #[error("`{from}` is {from_kind:?} but `{to}` is {to_kind:?}")]
    TypeMismatch {
        from: String,
        from_kind: PortType,
        to: String,
        to_kind: PortType,
    },
    #[error("input `{0}` is connected twice")]
    InputConnectedTwice(String),
    #[error(
        "the connection `{from}` -> `{to}` is {kind:?} but its transformation works on {transform:?}"
    )]
    TransformMismatch {
        from: String,
        to: String,
        kind: PortType,
        transform: PortType,
    },
}

/// Participants and connections, ready for an algorithm.
#[derive(Default)]
pub struct System {
    participants: Vec<Box<dyn Participant>>,
    connections: Vec<Connection>,
}

impl System {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a participant and returns its index; names must be unique because connections and
    /// result columns are addressed by name.
    pub fn add(&mut self, participant: Box<dyn Participant>) -> Result<usize, SystemError> {
        if self.index_of(participant.name()).is_some() {
            return Err(SystemError::DuplicateName(participant.name().to_owned()));
        }
        self.participants.push(participant);
        Ok(self.participants.len() - 1)
    }

    pub fn participants(&self) -> &[Box<dyn Participant>] {
        &self.participants
    }

    pub fn participants_mut(&mut self) -> &mut [Box<dyn Participant>] {
        &mut self.participants
    }

    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }

    pub fn index_of(&self, instance: &str) -> Option<usize> {
        self.participants.iter().position(|p| p.name() == instance)
    }

    pub fn port(&self, id: PortId) -> Option<&Port> {
        self.participants.get(id.participant)?.ports().get(id.port)
    }

    /// `instance.variable` of a port, for messages and result headers.
    pub fn qualified_name(&self, id: PortId) -> String {
        match (self.participants.get(id.participant), self.port(id)) {
            (Some(p), Some(port)) => format!("{}.{}", p.name(), port.name),
            _ => format!("<{}:{}>", id.participant, id.port),
        }
    }

    /// Finds `instance.variable`. Both may contain dots (`sub.plant`, an SSP component in a
    /// nested system; `body.v`, a Modelica-style variable): the instance is the longest
    /// participant name the text starts with, else the text before the first dot.
    pub fn find(&self, name: &str) -> Result<PortId, SystemError> {
        let (first, _) = name
            .split_once('.')
            .ok_or_else(|| SystemError::BadName(name.to_owned()))?;
        let longest = self
            .participants
            .iter()
            .enumerate()
            .filter(|(_, p)| {
                name.strip_prefix(p.name())
                    .is_some_and(|rest| rest.starts_with('.'))
            })
            .max_by_key(|(_, p)| p.name().len());
        let (participant, instance) = match longest {
            Some((i, p)) => (i, p.name()),
            None => return Err(SystemError::UnknownInstance(first.to_owned())),
        };
        let variable = &name[instance.len() + 1..];
        let port = self.participants[participant]
            .ports()
            .iter()
            .position(|p| p.name == variable)
            .ok_or_else(|| SystemError::UnknownVariable {
                instance: instance.to_owned(),
                variable: variable.to_owned(),
            })?;
        Ok(PortId { participant, port })
    }

    /// Connects an output to an input of the same type; an input takes one source only.
    pub fn connect(&mut self, from: PortId, to: PortId) -> Result<(), SystemError> {
        self.connect_with(from, to, Transform::Identity)
    }

    /// [`System::connect`] through a transformation of the connection's type.
    pub fn connect_with(
        &mut self,
        from: PortId,
        to: PortId,
        transform: Transform,
    ) -> Result<(), SystemError> {
        let (from_port, to_port) = match (self.port(from), self.port(to)) {
            (Some(f), Some(t)) => (f, t),
            (None, _) => return Err(SystemError::BadName(self.qualified_name(from))),
            (_, None) => return Err(SystemError::BadName(self.qualified_name(to))),
        };
        if from_port.direction != Direction::Output {
            return Err(SystemError::NotAnOutput(self.qualified_name(from)));
        }
        if to_port.direction != Direction::Input {
            return Err(SystemError::NotAnInput(self.qualified_name(to)));
        }
        if from_port.kind != to_port.kind {
            return Err(SystemError::TypeMismatch {
                from: self.qualified_name(from),
                from_kind: from_port.kind,
                to: self.qualified_name(to),
                to_kind: to_port.kind,
            });
        }
        if let Some(kind) = transform.kind()
            && kind != from_port.kind
        {
            return Err(SystemError::TransformMismatch {
                from: self.qualified_name(from),
                to: self.qualified_name(to),
                kind: from_port.kind,
                transform: kind,
            });
        }
        if self.connections.iter().any(|c| c.to == to) {
            return Err(SystemError::InputConnectedTwice(self.qualified_name(to)));
        }
        self.connections.push(Connection {
            from,
            to,
            transform,
        });
        Ok(())
    }

    /// Connects by names, `connect_names("plant.zs_dot", "controller.zs_dot")`.
    pub fn connect_names(&mut self, from: &str, to: &str) -> Result<(), SystemError> {
        self.connect_names_with(from, to, Transform::Identity)
    }

    /// [`System::connect_names`] through a transformation.
    pub fn connect_names_with(
        &mut self,
        from: &str,
        to: &str,
        transform: Transform,
    ) -> Result<(), SystemError> {
        let from = self.find(from)?;
        let to = self.find(to)?;
        self.connect_with(from, to, transform)
    }

    /// Every output of every participant, in participant then port order.
    pub fn outputs(&self) -> Vec<PortId> {
        let mut outputs = Vec::new();
        for (participant, p) in self.participants.iter().enumerate() {
            for (port, desc) in p.ports().iter().enumerate() {
                if desc.direction == Direction::Output {
                    outputs.push(PortId { participant, port });
                }
            }
        }
        outputs
    }
}
