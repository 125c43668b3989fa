//! The order of the exchanges at one communication point, derived from the connections and the
//! direct-feedthrough dependencies of the outputs, never written by hand.
//!
//! Gauss-Seidel works on a graph whose nodes are connected ports: an edge goes from each output
//! to the inputs it feeds, and from each input to the outputs of the same participant that depend
//! on it at the same instant. A topological order of that graph sets every input after its source
//! was read, and reads every output after the inputs it depends on were set, so values read
//! within one communication point are current. A cycle is an algebraic loop: the master cannot
//! solve it and names its variables. Ready ports of one participant are grouped into one batch,
//! so a participant costs one call per type per phase.

use std::collections::BTreeMap;

use thiserror::Error;

use crate::participant::Direction;
use crate::system::{PortId, System};

/// One exchange with one participant: read some outputs or write some inputs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Exchange {
    Get {
        participant: usize,
        ports: Vec<usize>,
    },
    Set {
        participant: usize,
        ports: Vec<usize>,
    },
}

/// Outputs feed back into their own inputs within one instant.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("algebraic loop: {}", .variables.join(" -> "))]
pub struct AlgebraicLoop {
    /// The variables of the loop in flow order, the first repeated at the end.
    pub variables: Vec<String>,
}

/// Gauss-Seidel: exchanges in dependency order, then one last read of the outputs no one
/// consumes (they are only recorded, so they are read once, when every input is current).
pub fn gauss_seidel(system: &System) -> Result<Vec<Exchange>, AlgebraicLoop> {
    let graph = Graph::new(system);
    let mut exchanges = graph.topological_exchanges(system)?;
    exchanges.extend(unread_outputs(system, &exchanges));
    Ok(exchanges)
}

/// Jacobi: every output read first (values of time t), then every connected input set.
pub fn jacobi(system: &System) -> Vec<Exchange> {
    let mut exchanges = unread_outputs(system, &[]);
    exchanges.extend(connected_inputs(system));
    exchanges
}

/// One `Get` per participant for the outputs not read by `done`.
fn unread_outputs(system: &System, done: &[Exchange]) -> Vec<Exchange> {
    let mut exchanges = Vec::new();
    for (participant, p) in system.participants().iter().enumerate() {
        let ports: Vec<usize> = p
            .ports()
            .iter()
            .enumerate()
            .filter(|(_, port)| port.direction == Direction::Output)
            .map(|(index, _)| index)
            .filter(|&port| !is_read(done, participant, port))
            .collect();
        if !ports.is_empty() {
            exchanges.push(Exchange::Get { participant, ports });
        }
    }
    exchanges
}

fn is_read(done: &[Exchange], who: usize, port: usize) -> bool {
    done.iter().any(|e| match e {
        Exchange::Get { participant, ports } => *participant == who && ports.contains(&port),
        Exchange::Set { .. } => false,
    })
}

fn connected_inputs(system: &System) -> Vec<Exchange> {
    let mut by_participant: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for c in system.connections() {
        by_participant
            .entry(c.to.participant)
            .or_default()
            .push(c.to.port);
    }
    by_participant
        .into_iter()
        .map(|(participant, mut ports)| {
            ports.sort_unstable();
            Exchange::Set { participant, ports }
        })
        .collect()
}

/// The port graph of the connected ports.
struct Graph {
    nodes: Vec<PortId>,
    /// `predecessors[i]`: nodes that must be handled before node `i`.
    predecessors: Vec<Vec<usize>>,
    is_input: Vec<bool>,
}

impl Graph {
    fn new(system: &System) -> Self {
        let mut nodes: Vec<PortId> = system
            .connections()
            .iter()
            .flat_map(|c| [c.from, c.to])
            .collect();
        nodes.sort_unstable();
        nodes.dedup();
        let index = |id: PortId| nodes.binary_search(&id).ok();
        let mut predecessors = vec![Vec::new(); nodes.len()];
        for c in system.connections() {
            if let (Some(from), Some(to)) = (index(c.from), index(c.to)) {
                predecessors[to].push(from);
            }
        }
        let mut is_input = vec![false; nodes.len()];
        for (node, id) in nodes.iter().enumerate() {
            let Some(port) = system.port(*id) else {
                continue;
            };
            is_input[node] = port.direction == Direction::Input;
            if port.direction != Direction::Output {
                continue;
            }
            for input in feedthrough_inputs(system, *id) {
                if let Some(from) = index(input) {
                    predecessors[node].push(from);
                }
            }
        }
        Self {
            nodes,
            predecessors,
            is_input,
        }
    }

    /// Kahn's algorithm with batching: a participant's ready ports of one direction are taken
    /// only once all of its remaining ports of that direction are ready, so each participant is
    /// written and read as few times as possible; when nothing qualifies, every ready input (else
    /// every ready output) is taken so the order always progresses. Any order Kahn produces is
    /// valid; the batching only saves calls.
    fn topological_exchanges(&self, system: &System) -> Result<Vec<Exchange>, AlgebraicLoop> {
        let mut done = vec![false; self.nodes.len()];
        let mut exchanges = Vec::new();
        while done.iter().any(|d| !d) {
            let ready: Vec<usize> = (0..self.nodes.len())
                .filter(|&n| !done[n] && self.predecessors[n].iter().all(|&p| done[p]))
                .collect();
            if ready.is_empty() {
                return Err(self.find_loop(system, &done));
            }
            // Per (participant, direction): ports not done, and ports ready.
            let mut pending: BTreeMap<(usize, bool), (usize, usize)> = BTreeMap::new();
            for n in (0..self.nodes.len()).filter(|&n| !done[n]) {
                pending.entry(self.group_key(n)).or_default().0 += 1;
            }
            for &n in &ready {
                pending.entry(self.group_key(n)).or_default().1 += 1;
            }
            let complete = |n: usize| pending.get(&self.group_key(n)).is_some_and(|(a, b)| a == b);
            let inputs: Vec<usize> = ready
                .iter()
                .copied()
                .filter(|&n| self.is_input[n])
                .collect();
            let outputs: Vec<usize> = ready
                .iter()
                .copied()
                .filter(|&n| !self.is_input[n])
                .collect();
            let whole_inputs: Vec<usize> =
                inputs.iter().copied().filter(|&n| complete(n)).collect();
            let whole_outputs: Vec<usize> =
                outputs.iter().copied().filter(|&n| complete(n)).collect();
            let batch = [whole_inputs, whole_outputs, inputs, outputs]
                .into_iter()
                .find(|b| !b.is_empty())
                .unwrap_or_default();
            exchanges.extend(self.group(&batch));
            for n in batch {
                done[n] = true;
            }
        }
        Ok(exchanges)
    }

    fn group_key(&self, node: usize) -> (usize, bool) {
        (self.nodes[node].participant, self.is_input[node])
    }

    fn group(&self, batch: &[usize]) -> Vec<Exchange> {
        let mut by_participant: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for &n in batch {
            let id = self.nodes[n];
            by_participant
                .entry(id.participant)
                .or_default()
                .push(id.port);
        }
        let input = batch.first().is_some_and(|&n| self.is_input[n]);
        by_participant
            .into_iter()
            .map(|(participant, ports)| match input {
                true => Exchange::Set { participant, ports },
                false => Exchange::Get { participant, ports },
            })
            .collect()
    }

    /// Every node left has an unfinished predecessor, so walking predecessors must revisit one.
    fn find_loop(&self, system: &System, done: &[bool]) -> AlgebraicLoop {
        let mut path: Vec<usize> = Vec::new();
        let mut node = (0..self.nodes.len()).find(|&n| !done[n]).unwrap_or(0);
        while !path.contains(&node) {
            path.push(node);
            node = self.predecessors[node]
                .iter()
                .copied()
                .find(|&p| !done[p])
                .unwrap_or(node);
        }
        let start = path.iter().position(|&n| n == node).unwrap_or(0);
        let mut cycle: Vec<usize> = path[start..].to_vec();
        cycle.reverse();
        cycle.push(cycle[0]);
        AlgebraicLoop {
            variables: cycle
                .into_iter()
                .map(|n| system.qualified_name(self.nodes[n]))
                .collect(),
        }
    }
}

/// The inputs an output depends on at the same instant (all inputs when undeclared).
fn feedthrough_inputs(system: &System, output: PortId) -> Vec<PortId> {
    let Some(p) = system.participants().get(output.participant) else {
        return Vec::new();
    };
    let ports = p.ports();
    let all_inputs = || {
        ports
            .iter()
            .enumerate()
            .filter(|(_, port)| port.direction == Direction::Input)
            .map(|(index, _)| index)
            .collect::<Vec<usize>>()
    };
    let indices = match ports
        .get(output.port)
        .and_then(|port| port.feedthrough.clone())
    {
        Some(list) => list,
        None => all_inputs(),
    };
    indices
        .into_iter()
        .map(|port| PortId {
            participant: output.participant,
            port,
        })
        .collect()
}
