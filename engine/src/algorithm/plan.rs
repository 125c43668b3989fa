//! The transfer plan: the exchanges of a schedule compiled into batched reference arrays with
//! their buffers, once before the run, so a communication point allocates nothing and costs one
//! call per participant, type and phase.
//!
//! Output slots in `Values` are laid out in the order of the reads, so each read writes straight
//! into a contiguous slice of the store; each write gathers its values from the source slots into
//! a buffer owned by the plan.

use std::collections::{HashMap, HashSet};

use crate::participant::{Direction, Participant, ParticipantError, PortType};
use crate::system::{PortId, System};
use crate::transform::{Transform, Transformable};

use super::schedule::Exchange;
use super::values::{Column, Layout, Values};

/// Outputs read with one call: references and the first slot of their contiguous run.
#[derive(Debug, Clone, Default)]
struct GetBatch {
    refs: Vec<u32>,
    start: usize,
}

/// Inputs written with one call: references, the slots of their sources, and a buffer.
#[derive(Debug, Clone, Default)]
struct SetBatch<T> {
    refs: Vec<u32>,
    sources: Vec<usize>,
    buffer: Vec<T>,
    /// The entries whose connection transforms the value (SSP), by index into `buffer`.
    transforms: Vec<(usize, Transform)>,
}

impl<T: Clone + Default + Transformable> SetBatch<T> {
    fn push(&mut self, reference: u32, source: usize, transform: &Transform) {
        if !transform.is_identity() {
            self.transforms.push((self.refs.len(), transform.clone()));
        }
        self.refs.push(reference);
        self.sources.push(source);
        self.buffer.push(T::default());
    }

    /// `clone_from`, so a String buffer keeps its allocation from one point to the next.
    fn gather(&mut self, store: &[T]) {
        for (value, &source) in self.buffer.iter_mut().zip(&self.sources) {
            value.clone_from(&store[source]);
        }
        for (index, transform) in &self.transforms {
            if let Some(value) = self.buffer.get_mut(*index) {
                value.transform(transform);
            }
        }
    }
}

/// Strings go to `Participant::set_string` as `&str`.
fn as_strs(buffer: &[String]) -> Vec<&str> {
    buffer.iter().map(String::as_str).collect()
}

// The Set variant is the larger by its transformation lists; a plan has a few stages, built
// once, so boxing it would only add an indirection to every exchange.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum Batches {
    Get {
        real: GetBatch,
        integer: GetBatch,
        boolean: GetBatch,
        string: GetBatch,
    },
    Set {
        real: SetBatch<f64>,
        integer: SetBatch<i32>,
        boolean: SetBatch<bool>,
        string: SetBatch<String>,
    },
}

/// One compiled exchange with one participant.
#[derive(Debug, Clone)]
pub struct Stage {
    pub participant: usize,
    /// Reads only what observers record (nothing is connected to it): skipped at points no
    /// observer looks at.
    pub record_only: bool,
    batches: Batches,
}

/// The compiled schedule and the layout of the values it fills.
#[derive(Debug, Clone)]
pub struct Plan {
    pub stages: Vec<Stage>,
    pub layout: Layout,
}

/// The ports observers read besides the connected outputs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Recorded {
    /// Every output of every participant.
    Outputs,
    /// These ports: outputs, or parameters and inputs read after every exchange of a point.
    Only(HashSet<PortId>),
}

impl Plan {
    /// Compiles `exchanges`; every output must be read by exactly one `Get` (as the schedules
    /// guarantee). Connected outputs are always read; the others only if `recorded` names them,
    /// in stages of their own that run only at points an observer looks at. Recorded ports that
    /// are not outputs are read in one last stage per participant.
    pub fn compile(system: &System, exchanges: &[Exchange], recorded: &Recorded) -> Self {
        let connected: HashSet<PortId> = system.connections().iter().map(|c| c.from).collect();
        let wanted = |id: PortId| match recorded {
            Recorded::Outputs => true,
            Recorded::Only(ports) => ports.contains(&id),
        };
        let mut slots: HashMap<PortId, (PortType, usize)> = HashMap::new();
        let mut counts = [0usize; 4];
        let mut stages = Vec::new();
        for exchange in exchanges {
            match exchange {
                Exchange::Get { participant, ports } => {
                    let ids = ports.iter().map(|&port| PortId {
                        participant: *participant,
                        port,
                    });
                    let (always, record): (Vec<PortId>, Vec<PortId>) =
                        ids.partition(|id| connected.contains(id));
                    let record: Vec<PortId> = record.into_iter().filter(|&id| wanted(id)).collect();
                    stages.push(compile_get(system, &always, false, &mut slots, &mut counts));
                    stages.push(compile_get(system, &record, true, &mut slots, &mut counts));
                }
                Exchange::Set { participant, .. } => stages.push(Stage {
                    participant: *participant,
                    record_only: false,
                    batches: Batches::Set {
                        real: SetBatch::default(),
                        integer: SetBatch::default(),
                        boolean: SetBatch::default(),
                        string: SetBatch::default(),
                    },
                }),
            }
        }
        let mut s = 0;
        for exchange in exchanges {
            match exchange {
                Exchange::Get { .. } => s += 2,
                Exchange::Set { participant, ports } => {
                    fill_set(system, *participant, ports, &slots, &mut stages[s]);
                    s += 1;
                }
            }
        }
        if let Recorded::Only(ports) = recorded {
            stages.extend(record_non_outputs(system, ports, &mut slots, &mut counts));
        }
        // A stage that moves nothing (an input left unconnected, an output nobody needs) would
        // still cost a call per point.
        stages.retain(|stage| !stage.is_empty());
        let layout = layout(system, &slots);
        Self { stages, layout }
    }
}

/// One last read per participant of the recorded ports that are no outputs (parameters,
/// inputs), after every value of the point is set.
fn record_non_outputs(
    system: &System,
    ports: &HashSet<PortId>,
    slots: &mut HashMap<PortId, (PortType, usize)>,
    counts: &mut [usize; 4],
) -> Vec<Stage> {
    let mut others: Vec<PortId> = ports
        .iter()
        .copied()
        .filter(|&id| {
            system
                .port(id)
                .is_some_and(|p| p.direction != Direction::Output)
        })
        .collect();
    others.sort_unstable();
    let mut stages = Vec::new();
    for participant in 0..system.participants().len() {
        let mine: Vec<PortId> = others
            .iter()
            .copied()
            .filter(|id| id.participant == participant)
            .collect();
        stages.push(compile_get(system, &mine, true, slots, counts));
    }
    stages
}

/// The value array of a type in [`Values`].
fn kind_index(kind: PortType) -> usize {
    match kind {
        PortType::Real => 0,
        PortType::Integer => 1,
        PortType::Boolean => 2,
        PortType::String => 3,
    }
}

/// A read of `ports`, all of one participant (the stage's participant is the first's; an empty
/// stage is dropped later).
fn compile_get(
    system: &System,
    ports: &[PortId],
    record_only: bool,
    slots: &mut HashMap<PortId, (PortType, usize)>,
    counts: &mut [usize; 4],
) -> Stage {
    let participant = ports.first().map_or(0, |id| id.participant);
    let mut batches = [
        GetBatch::default(),
        GetBatch::default(),
        GetBatch::default(),
        GetBatch::default(),
    ];
    for (k, batch) in batches.iter_mut().enumerate() {
        batch.start = counts[k];
    }
    for &id in ports {
        let Some(desc) = system.port(id) else {
            continue;
        };
        let k = kind_index(desc.kind);
        batches[k].refs.push(desc.reference);
        slots.insert(id, (desc.kind, counts[k]));
        counts[k] += 1;
    }
    let [real, integer, boolean, string] = batches;
    Stage {
        participant,
        record_only,
        batches: Batches::Get {
            real,
            integer,
            boolean,
            string,
        },
    }
}

fn fill_set(
    system: &System,
    participant: usize,
    ports: &[usize],
    slots: &HashMap<PortId, (PortType, usize)>,
    stage: &mut Stage,
) {
    let Batches::Set {
        real,
        integer,
        boolean,
        string,
    } = &mut stage.batches
    else {
        return;
    };
    for &port in ports {
        let to = PortId { participant, port };
        let source = system.connections().iter().find(|c| c.to == to);
        let (Some(desc), Some(c)) = (system.port(to), source) else {
            continue;
        };
        let Some(&(_, slot)) = slots.get(&c.from) else {
            continue;
        };
        let t = &c.transform;
        match desc.kind {
            PortType::Real => real.push(desc.reference, slot, t),
            PortType::Integer => integer.push(desc.reference, slot, t),
            PortType::Boolean => boolean.push(desc.reference, slot, t),
            PortType::String => string.push(desc.reference, slot, t),
        }
    }
}

/// Every port with a slot, in participant then port order.
fn layout(system: &System, slots: &HashMap<PortId, (PortType, usize)>) -> Layout {
    let mut ids: Vec<PortId> = slots.keys().copied().collect();
    ids.sort_unstable();
    let columns = ids
        .into_iter()
        .filter_map(|id| {
            let &(kind, slot) = slots.get(&id)?;
            Some(Column {
                name: system.qualified_name(id),
                id,
                kind,
                slot,
            })
        })
        .collect();
    Layout { columns }
}

impl Stage {
    /// Whether the stage reads outputs (rather than setting inputs).
    pub fn is_get(&self) -> bool {
        matches!(self.batches, Batches::Get { .. })
    }

    fn is_empty(&self) -> bool {
        match &self.batches {
            Batches::Get {
                real,
                integer,
                boolean,
                string,
            } => [&real.refs, &integer.refs, &boolean.refs, &string.refs]
                .iter()
                .all(|refs| refs.is_empty()),
            Batches::Set {
                real,
                integer,
                boolean,
                string,
            } => [&real.refs, &integer.refs, &boolean.refs, &string.refs]
                .iter()
                .all(|refs| refs.is_empty()),
        }
    }

    /// Performs the exchange with `participant`, naming the failing call in the error.
    pub fn execute(
        &mut self,
        participant: &mut dyn Participant,
        values: &mut Values,
    ) -> Result<(), (&'static str, ParticipantError)> {
        match &mut self.batches {
            Batches::Get {
                real,
                integer,
                boolean,
                string,
            } => {
                if !real.refs.is_empty() {
                    let out = &mut values.reals[real.start..real.start + real.refs.len()];
                    participant
                        .get_real(&real.refs, out)
                        .map_err(|e| ("get_real", e))?;
                }
                if !integer.refs.is_empty() {
                    let range = integer.start..integer.start + integer.refs.len();
                    let out = &mut values.integers[range];
                    participant
                        .get_integer(&integer.refs, out)
                        .map_err(|e| ("get_integer", e))?;
                }
                if !boolean.refs.is_empty() {
                    let range = boolean.start..boolean.start + boolean.refs.len();
                    let out = &mut values.booleans[range];
                    participant
                        .get_boolean(&boolean.refs, out)
                        .map_err(|e| ("get_boolean", e))?;
                }
                if !string.refs.is_empty() {
                    let range = string.start..string.start + string.refs.len();
                    let out = &mut values.strings[range];
                    participant
                        .get_string(&string.refs, out)
                        .map_err(|e| ("get_string", e))?;
                }
            }
            Batches::Set {
                real,
                integer,
                boolean,
                string,
            } => {
                if !real.refs.is_empty() {
                    real.gather(&values.reals);
                    participant
                        .set_real(&real.refs, &real.buffer)
                        .map_err(|e| ("set_real", e))?;
                }
                if !integer.refs.is_empty() {
                    integer.gather(&values.integers);
                    let r = participant.set_integer(&integer.refs, &integer.buffer);
                    r.map_err(|e| ("set_integer", e))?;
                }
                if !boolean.refs.is_empty() {
                    boolean.gather(&values.booleans);
                    let r = participant.set_boolean(&boolean.refs, &boolean.buffer);
                    r.map_err(|e| ("set_boolean", e))?;
                }
                if !string.refs.is_empty() {
                    string.gather(&values.strings);
                    let r = participant.set_string(&string.refs, &as_strs(&string.buffer));
                    r.map_err(|e| ("set_string", e))?;
                }
            }
        }
        Ok(())
    }
}
