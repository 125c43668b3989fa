//! Mock participants for the system tests: small systems with known discrete-time solutions,
//! and a call log to check what the master did and when.
#![allow(dead_code)]

use std::cell::RefCell;
use std::rc::Rc;

use engine::algorithm::{Layout, Observer, ObserverError, RunInfo, Values};
use engine::participant::{
    Direction, EnumerationItem, Participant, ParticipantError, Port, PortType, Snapshot,
    StepOutcome,
};

/// A shared, ordered record of calls: `"name.call t=..."` strings.
pub type Log = Rc<RefCell<Vec<String>>>;

/// Output `reference` from (state, inputs).
pub type OutputFn = Box<dyn Fn(&[f64], &[f64], u32) -> f64>;

/// Advances the state over a step of the given length with the inputs held.
pub type AdvanceFn = Box<dyn Fn(&mut Vec<f64>, &[f64], f64)>;

pub fn port(
    name: &str,
    direction: Direction,
    reference: u32,
    feedthrough: Option<Vec<usize>>,
) -> Port {
    Port {
        name: name.to_owned(),
        direction,
        kind: PortType::Real,
        reference,
        feedthrough,
    }
}

/// A generic mock: Real inputs and outputs by reference; outputs are computed by `output`
/// from (state, inputs); the state moves by `advance` over a step with inputs held.
pub struct Mock {
    pub name: String,
    pub ports: Vec<Port>,
    pub state: Vec<f64>,
    pub inputs: Vec<f64>,
    pub output: OutputFn,
    pub advance: AdvanceFn,
    pub log: Option<Log>,
    pub fail_at: Option<f64>,
    pub discard_at: Option<f64>,
    /// Discards every step longer than this (s), like a solver that cannot take it.
    pub discard_above: Option<f64>,
    /// Whether `save_state`/`restore_state` work.
    pub saveable: bool,
    pub time: f64,
    pub steps: Vec<(f64, f64)>,
    /// The items of the enumeration of one port: (port index, items).
    pub enumeration: Option<(usize, Vec<EnumerationItem>)>,
    /// Every Integer, Boolean and String value set: (reference, value as text).
    pub set_values: Vec<(u32, String)>,
}

impl Mock {
    pub fn new(name: &str, ports: Vec<Port>) -> Self {
        let inputs = ports
            .iter()
            .filter(|p| p.direction == Direction::Input)
            .count();
        Self {
            name: name.to_owned(),
            ports,
            state: Vec::new(),
            inputs: vec![0.0; inputs.max(8)],
            output: Box::new(|_, _, _| 0.0),
            advance: Box::new(|_, _, _| {}),
            log: None,
            fail_at: None,
            discard_at: None,
            discard_above: None,
            saveable: false,
            time: 0.0,
            steps: Vec::new(),
            enumeration: None,
            set_values: Vec::new(),
        }
    }

    fn record(&self, call: &str, refs: &[u32]) {
        if let Some(log) = &self.log {
            log.borrow_mut()
                .push(format!("{}.{}{:?}", self.name, call, refs));
        }
    }

    fn input_index(&self, reference: u32) -> usize {
        reference as usize
    }
}

/// A first-order lag dx/dt = -a x + b u, output y = x (no feedthrough), stepped exactly with
/// u held: x+ = phi x + gamma u with phi = exp(-a h), gamma = b (1 - phi) / a.
pub fn first_order(name: &str, a: f64, b: f64, x0: f64) -> Mock {
    let mut mock = Mock::new(
        name,
        vec![
            port("u", Direction::Input, 0, None),
            port("x", Direction::Output, 100, Some(vec![])),
        ],
    );
    mock.state = vec![x0];
    mock.output = Box::new(|state, _, _| state[0]);
    mock.advance = Box::new(move |state, inputs, h| {
        let phi = (-a * h).exp();
        state[0] = phi * state[0] + b * (1.0 - phi) / a * inputs[0];
    });
    mock
}

/// A static gain y = k u: direct feedthrough, no state.
pub fn gain(name: &str, k: f64) -> Mock {
    let mut mock = Mock::new(
        name,
        vec![
            port("u", Direction::Input, 0, None),
            port("y", Direction::Output, 100, Some(vec![0])),
        ],
    );
    mock.output = Box::new(move |_, inputs, _| k * inputs[0]);
    mock
}

impl Participant for Mock {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(&mut self, start: f64, _stop: Option<f64>) -> Result<(), ParticipantError> {
        self.time = start;
        self.record("initialize", &[]);
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        self.record("set", refs);
        for (&r, &v) in refs.iter().zip(values) {
            let index = self.input_index(r);
            self.inputs[index] = v;
        }
        Ok(())
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        self.record("get", refs);
        for (&r, v) in refs.iter().zip(values.iter_mut()) {
            *v = (self.output)(&self.state, &self.inputs, r);
        }
        Ok(())
    }

    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        let set = refs.iter().zip(values).map(|(&r, v)| (r, v.to_string()));
        self.set_values.extend(set);
        Ok(())
    }

    fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<(), ParticipantError> {
        Ok(())
    }

    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        let set = refs.iter().zip(values).map(|(&r, v)| (r, v.to_string()));
        self.set_values.extend(set);
        Ok(())
    }

    fn set_string(&mut self, refs: &[u32], values: &[&str]) -> Result<(), ParticipantError> {
        let set = refs.iter().zip(values).map(|(&r, v)| (r, (*v).to_owned()));
        self.set_values.extend(set);
        Ok(())
    }

    fn enumeration(&self, port: usize) -> Option<&[EnumerationItem]> {
        match &self.enumeration {
            Some((p, items)) if *p == port => Some(items),
            _ => None,
        }
    }

    fn get_boolean(&mut self, _: &[u32], _: &mut [bool]) -> Result<(), ParticipantError> {
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.record("step", &[]);
        if self.fail_at.is_some_and(|t| (t - time).abs() < 1e-12) {
            return Err(ParticipantError::Call {
                participant: self.name.clone(),
                call: "fmi2DoStep",
                time,
                status: "fmi2Error".to_owned(),
                detail: "mock failure".to_owned(),
            });
        }
        let too_long = self.discard_above.is_some_and(|limit| step > limit);
        if too_long || self.discard_at.is_some_and(|t| (t - time).abs() < 1e-12) {
            return Ok(StepOutcome::Discarded);
        }
        self.steps.push((time, step));
        (self.advance)(&mut self.state, &self.inputs, step);
        self.time = time + step;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        self.record("terminate", &[]);
        Ok(())
    }

    fn can_save_state(&self) -> bool {
        self.saveable
    }

    /// State, inputs and time as little-endian f64s (an FMU state holds its inputs too).
    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        self.record("save", &[]);
        let numbers = self.state.iter().chain(&self.inputs).chain([&self.time]);
        Ok(Snapshot(numbers.flat_map(|v| v.to_le_bytes()).collect()))
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        self.record("restore", &[]);
        let mut numbers = snapshot
            .0
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()));
        for v in self.state.iter_mut().chain(self.inputs.iter_mut()) {
            *v = numbers.next().unwrap();
        }
        self.time = numbers.next().unwrap();
        Ok(())
    }
}

/// Collects every observed point: (step, time, reals).
#[derive(Default)]
pub struct Collect {
    pub layout: Layout,
    pub rows: Vec<(u64, f64, Vec<f64>)>,
}

impl Collect {
    /// The series of one Real output over the run.
    pub fn series(&self, name: &str) -> Vec<f64> {
        let slot = self.layout.find(name).map(|c| c.slot).unwrap_or(usize::MAX);
        self.rows.iter().map(|(_, _, reals)| reals[slot]).collect()
    }
}

impl Observer for Collect {
    fn started(&mut self, layout: &Layout, _info: &RunInfo) -> Result<(), ObserverError> {
        self.layout = layout.clone();
        Ok(())
    }

    fn observed(&mut self, step: u64, time: f64, values: &Values) -> Result<(), ObserverError> {
        self.rows.push((step, time, values.reals.clone()));
        Ok(())
    }
}
