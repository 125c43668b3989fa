//! The transfer plan: the exchanges of a schedule compiled into batched reference arrays with
//! their buffers, once before the run, so a communication point allocates nothing and costs one
//! call per participant, type and phase.
//!
//! Output slots in `Values` are laid out in the order of the reads, so each read writes straight
//! into a contiguous slice of the store; each write gathers its values from the source slots into
//! a buffer owned by the plan.

use std::collections::{HashMap, HashSet};

use crate::participant::{Participant, ParticipantError, PortType};
use crate::system::{PortId, System};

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
}

impl<T: Copy + Default> SetBatch<T> {
    fn push(&mut self, reference: u32, source: usize) {
        self.refs.push(reference);
        self.sources.push(source);
        self.buffer.push(T::default());
    }

    fn gather(&mut self, store: &[T]) {
        for (value, &source) in self.buffer.iter_mut().zip(&self.sources) {
            *value = store[source];
        }
    }
}

#[derive(Debug, Clone)]
enum Batches {
    Get {
        real: GetBatch,
        integer: GetBatch,
        boolean: GetBatch,
    },
    Set {
        real: SetBatch<f64>,
        integer: SetBatch<i32>,
        boolean: SetBatch<bool>,
    },
}

/// One compiled exchange with one participant.
#[derive(Debug, Clone)]
pub struct Stage {
    pub participant: usize,
    batches: Batches,
}

/// The compiled schedule and the layout of the values it fills.
#[derive(Debug, Clone)]
pub struct Plan {
    pub stages: Vec<Stage>,
    pub layout: Layout,
}

impl Plan {
    /// Compiles `exchanges`; every output must be read by exactly one `Get` (as the schedules
    /// guarantee), so every output has a slot. With `needed`, only those outputs are read (they
    /// must include every connected one); the others get no slot and no column.
    pub fn compile(
        system: &System,
        exchanges: &[Exchange],
        needed: Option<&HashSet<PortId>>,
    ) -> Self {
        let mut slots: HashMap<PortId, (PortType, usize)> = HashMap::new();
        let mut counts = [0usize; 3];
        let mut stages: Vec<Stage> = exchanges
            .iter()
            .map(|exchange| match exchange {
                Exchange::Get { participant, ports } => {
                    let wanted: Vec<usize> = ports
                        .iter()
                        .copied()
                        .filter(|&port| {
                            needed.is_none_or(|n| {
                                n.contains(&PortId {
                                    participant: *participant,
                                    port,
                                })
                            })
                        })
                        .collect();
                    compile_get(system, *participant, &wanted, &mut slots, &mut counts)
                }
                Exchange::Set { participant, .. } => Stage {
                    participant: *participant,
                    batches: Batches::Set {
                        real: SetBatch::default(),
                        integer: SetBatch::default(),
                        boolean: SetBatch::default(),
                    },
                },
            })
            .collect();
        for (stage, exchange) in stages.iter_mut().zip(exchanges) {
            if let Exchange::Set { participant, ports } = exchange {
                fill_set(system, *participant, ports, &slots, stage);
            }
        }
        // A stage that moves nothing (an input left unconnected, an output nobody needs) would
        // still cost a call per point.
        stages.retain(|stage| !stage.is_empty());
        let layout = layout(system, &slots);
        Self { stages, layout }
    }
}

fn kind_index(kind: PortType) -> usize {
    match kind {
        PortType::Real => 0,
        PortType::Integer => 1,
        PortType::Boolean => 2,
    }
}

fn compile_get(
    system: &System,
    participant: usize,
    ports: &[usize],
    slots: &mut HashMap<PortId, (PortType, usize)>,
    counts: &mut [usize; 3],
) -> Stage {
    let mut batches = [
        GetBatch::default(),
        GetBatch::default(),
        GetBatch::default(),
    ];
    for (k, batch) in batches.iter_mut().enumerate() {
        batch.start = counts[k];
    }
    for &port in ports {
        let id = PortId { participant, port };
        let Some(desc) = system.port(id) else {
            continue;
        };
        let k = kind_index(desc.kind);
        batches[k].refs.push(desc.reference);
        slots.insert(id, (desc.kind, counts[k]));
        counts[k] += 1;
    }
    let [real, integer, boolean] = batches;
    Stage {
        participant,
        batches: Batches::Get {
            real,
            integer,
            boolean,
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
        match desc.kind {
            PortType::Real => real.push(desc.reference, slot),
            PortType::Integer => integer.push(desc.reference, slot),
            PortType::Boolean => boolean.push(desc.reference, slot),
        }
    }
}

fn layout(system: &System, slots: &HashMap<PortId, (PortType, usize)>) -> Layout {
    let columns = system
        .outputs()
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
    fn is_empty(&self) -> bool {
        match &self.batches {
            Batches::Get {
                real,
                integer,
                boolean,
            } => real.refs.is_empty() && integer.refs.is_empty() && boolean.refs.is_empty(),
            Batches::Set {
                real,
                integer,
                boolean,
            } => real.refs.is_empty() && integer.refs.is_empty() && boolean.refs.is_empty(),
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
            }
            Batches::Set {
                real,
                integer,
                boolean,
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
            }
        }
        Ok(())
    }
}
