//! Sensors: a participant that turns exact signals into what a real sensor reports.
//!
//! Each signal has an input (the true value, from another participant) and an output (the
//! measurement). At every sample instant t_k = t0 + k / rate, the measurement is
//!
//! ```text
//! y_k = quantize(clip(x(t_k) + bias + sigma * n_k))
//! ```
//!
//! with `n_k` standard normal, white, and held until the next sample (a sensor's sample and
//! hold). `quantize` rounds to a multiple of `resolution` (the LSB; 0 = none) and `clip` keeps
//! the value in the sensor's `range`. Without a rate, every communication point is a sample.
//!
//! Reproducible: `n_k` is a pure function of the seed, the signal's position and k (a
//! counter-based generator: SplitMix64 of the three, then Box-Muller), so the same experiment
//! gives the same bits whatever the algorithm, the order of calls or a restored state.
//! A sample is taken at the first communication point at or after its instant, from the input
//! as set there; a rate that divides the communication rate samples exactly on the grid.
//!
//! The engine knows nothing of what is measured: the signals, their noise and their rates are
//! the experiment's (see `experiments/estimate_iso_c.toml` for the sensors of a car).

use serde::Deserialize;
use thiserror::Error;

use crate::participant::{
    Direction, Participant, ParticipantError, Port, PortType, Snapshot, StepOutcome,
};

/// One measured signal, as an experiment file names it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalSpec {
    /// The input: the true value.
    pub name: String,
    /// The output: the measurement (default `<name>_measured`).
    pub output: Option<String>,
    /// Standard deviation of the white noise of one sample, in the signal's unit.
    #[serde(default)]
    pub sigma: f64,
    /// A constant offset, in the signal's unit.
    #[serde(default)]
    pub bias: f64,
    /// The quantization step (LSB) in the signal's unit; 0 = none.
    #[serde(default)]
    pub resolution: f64,
    /// Samples per second; default: the participant's `rate`.
    pub rate: Option<f64>,
    /// The sensor's range `[min, max]`: a measurement outside is clipped to it.
    pub range: Option<[f64; 2]>,
}

impl SignalSpec {
    /// The output's name.
    pub fn output_name(&self) -> String {
        self.output
            .clone()
            .unwrap_or_else(|| format!("{}_measured", self.name))
    }
}

/// A sensors participant as an experiment file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsSpec {
    /// The noise seed.
    pub seed: u64,
    /// Samples per second of every signal without its own rate; default: every communication
    /// point.
    pub rate: Option<f64>,
    pub signals: Vec<SignalSpec>,
}

/// A sensor description that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensorError {
    #[error("signal `{signal}`: {message}")]
    Signal { signal: String, message: String },
    #[error("a sensors participant needs at least one signal")]
    Empty,
    #[error("`{0}` is named twice among the sensors' inputs and outputs")]
    Duplicate(String),
}

impl SensorsSpec {
    /// Checks every signal, so sampling never fails.
    pub fn validate(&self) -> Result<(), SensorError> {
        if self.signals.is_empty() {
            return Err(SensorError::Empty);
        }
        let mut names: Vec<String> = Vec::new();
        for signal in &self.signals {
            check_signal(signal, self.rate)?;
            for name in [signal.name.clone(), signal.output_name()] {
                if names.contains(&name) {
                    return Err(SensorError::Duplicate(name));
                }
                names.push(name);
            }
        }
        Ok(())
    }
}

fn check_signal(signal: &SignalSpec, default_rate: Option<f64>) -> Result<(), SensorError> {
    let bad = |message: String| SensorError::Signal {
        signal: signal.name.clone(),
        message,
    };
    for (key, value) in [("sigma", signal.sigma), ("resolution", signal.resolution)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(bad(format!("{key} must be finite and >= 0, not {value}")));
        }
    }
    if !signal.bias.is_finite() {
        return Err(bad(format!("bias must be finite, not {}", signal.bias)));
    }
    if let Some(rate) = signal.rate.or(default_rate)
        && !(rate.is_finite() && rate > 0.0)
    {
        return Err(bad(format!("the rate must be > 0, not {rate} Hz")));
    }
    if let Some([low, high]) = signal.range
        && !(low.is_finite() && high.is_finite() && low < high)
    {
        return Err(bad(format!(
            "the range must be [min, max] with min < max, not [{low}, {high}]"
        )));
    }
    Ok(())
}

/// What one signal holds between samples.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Held {
    /// The true value last set.
    input: f64,
    /// The measurement held.
    value: f64,
    /// The sample it is (k), and the communication point it was taken at.
    sample: u64,
    point: u64,
}

/// The sensors participant: inputs 0..n are the true values, outputs n..2n the measurements.
#[derive(Debug, Clone)]
pub struct Sensors {
    name: String,
    spec: SensorsSpec,
    ports: Vec<Port>,
    held: Vec<Option<Held>>,
    inputs: Vec<f64>,
    start: f64,
    time: f64,
    /// Communication points passed since the start.
    point: u64,
}

impl Sensors {
    pub fn new(name: &str, spec: SensorsSpec) -> Result<Self, SensorError> {
        spec.validate()?;
        let n = spec.signals.len();
        let mut ports: Vec<Port> = Vec::with_capacity(2 * n);
        for (i, signal) in (0u32..).zip(&spec.signals) {
            ports.push(Port {
                name: signal.name.clone(),
                direction: Direction::Input,
                kind: PortType::Real,
                reference: i,
                feedthrough: None,
            });
        }
        for (i, signal) in (0u32..).zip(&spec.signals) {
            ports.push(Port {
                name: signal.output_name(),
                direction: Direction::Output,
                kind: PortType::Real,
                reference: n as u32 + i,
                // A measurement at t is of the true value at t.
                feedthrough: Some(vec![i as usize]),
            });
        }
        Ok(Self {
            name: name.to_owned(),
            ports,
            held: vec![None; n],
            inputs: vec![0.0; n],
            spec,
            start: 0.0,
            time: 0.0,
            point: 0,
        })
    }

    /// The sample index whose instant is the latest at or before now, for signal `i`.
    fn sample_now(&self, i: usize) -> u64 {
        match self.spec.signals[i].rate.or(self.spec.rate) {
            // Within 1e-9 of an instant counts as at it: t = t0 + n h is exact only to an ulp.
            Some(rate) => ((self.time - self.start) * rate + 1e-9).floor().max(0.0) as u64,
            None => self.point,
        }
    }

    /// The measurement of signal `i` now: a new sample, the same sample again from a changed
    /// input at the point it was taken, or the held value.
    fn measure(&mut self, i: usize) -> f64 {
        let sample = self.sample_now(i);
        let input = self.inputs[i];
        if let Some(held) = self.held[i]
            && held.sample == sample
            && (held.point != self.point || held.input == input)
        {
            return held.value;
        }
        let signal = &self.spec.signals[i];
        let noise = signal.sigma * standard_normal(self.spec.seed, i as u64, sample);
        let mut value = input + signal.bias + noise;
        if let Some([low, high]) = signal.range {
            value = value.clamp(low, high);
        }
        if signal.resolution > 0.0 {
            value = (value / signal.resolution).round() * signal.resolution;
        }
        self.held[i] = Some(Held {
            input,
            value,
            sample,
            point: self.point,
        });
        value
    }

    fn unknown(&self, kind: PortType, reference: u32) -> ParticipantError {
        ParticipantError::UnknownReference {
            participant: self.name.clone(),
            kind,
            reference,
        }
    }

    fn refuse(&self, kind: PortType, refs: &[u32]) -> Result<(), ParticipantError> {
        match refs.first() {
            None => Ok(()),
            Some(&r) => Err(self.unknown(kind, r)),
        }
    }

    fn state_error(&self, message: &str) -> ParticipantError {
        ParticipantError::Other {
            participant: self.name.clone(),
            message: format!("a sensors snapshot {message}"),
        }
    }
}

impl Participant for Sensors {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn initialize(&mut self, start: f64, _stop: Option<f64>) -> Result<(), ParticipantError> {
        self.start = start;
        self.time = start;
        self.point = 0;
        self.held.iter_mut().for_each(|h| *h = None);
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        for (&r, &value) in refs.iter().zip(values) {
            match self.inputs.get_mut(r as usize) {
                Some(input) => *input = value,
                None => return Err(self.unknown(PortType::Real, r)),
            }
        }
        Ok(())
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        let n = self.inputs.len();
        for (&r, value) in refs.iter().zip(values.iter_mut()) {
            let r = r as usize;
            *value = if r < n {
                self.inputs[r]
            } else if r < 2 * n {
                self.measure(r - n)
            } else {
                return Err(self.unknown(PortType::Real, r as u32));
            };
        }
        Ok(())
    }

    fn set_integer(&mut self, refs: &[u32], _: &[i32]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Integer, refs)
    }

    fn get_integer(&mut self, refs: &[u32], _: &mut [i32]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Integer, refs)
    }

    fn set_boolean(&mut self, refs: &[u32], _: &[bool]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Boolean, refs)
    }

    fn get_boolean(&mut self, refs: &[u32], _: &mut [bool]) -> Result<(), ParticipantError> {
        self.refuse(PortType::Boolean, refs)
    }

    fn communication_point(&mut self, time: f64) {
        self.time = time;
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.time = time + step;
        self.point += 1;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        Ok(())
    }

    fn can_save_state(&self) -> bool {
        true
    }

    /// Little-endian: start, time, point, then per signal its input and, if it holds a
    /// sample, that sample.
    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        let mut bytes = Vec::new();
        bytes.extend(self.start.to_le_bytes());
        bytes.extend(self.time.to_le_bytes());
        bytes.extend(self.point.to_le_bytes());
        for (input, held) in self.inputs.iter().zip(&self.held) {
            bytes.extend(input.to_le_bytes());
            match held {
                None => bytes.push(0),
                Some(h) => {
                    bytes.push(1);
                    bytes.extend(h.input.to_le_bytes());
                    bytes.extend(h.value.to_le_bytes());
                    bytes.extend(h.sample.to_le_bytes());
                    bytes.extend(h.point.to_le_bytes());
                }
            }
        }
        Ok(Snapshot(bytes))
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        let mut reader = Bytes(&snapshot.0);
        let truncated = || self.state_error("is truncated");
        let start = reader.f64().ok_or_else(truncated)?;
        let time = reader.f64().ok_or_else(truncated)?;
        let point = reader.u64().ok_or_else(truncated)?;
        let mut inputs = Vec::with_capacity(self.inputs.len());
        let mut held = Vec::with_capacity(self.inputs.len());
        for _ in 0..self.inputs.len() {
            inputs.push(reader.f64().ok_or_else(truncated)?);
            held.push(match reader.byte().ok_or_else(truncated)? {
                0 => None,
                1 => Some(Held {
                    input: reader.f64().ok_or_else(truncated)?,
                    value: reader.f64().ok_or_else(truncated)?,
                    sample: reader.u64().ok_or_else(truncated)?,
                    point: reader.u64().ok_or_else(truncated)?,
                }),
                _ => return Err(self.state_error("is damaged")),
            });
        }
        if !reader.0.is_empty() {
            return Err(self.state_error("has bytes left over (another participant's?)"));
        }
        (self.start, self.time, self.point) = (start, time, point);
        self.inputs = inputs;
        self.held = held;
        Ok(())
    }
}

/// Reads a snapshot front to back.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn take<const K: usize>(&mut self) -> Option<[u8; K]> {
        let (head, rest) = self.0.split_first_chunk::<K>()?;
        self.0 = rest;
        Some(*head)
    }

    fn f64(&mut self) -> Option<f64> {
        self.take::<8>().map(f64::from_le_bytes)
    }

    fn u64(&mut self) -> Option<u64> {
        self.take::<8>().map(u64::from_le_bytes)
    }

    fn byte(&mut self) -> Option<u8> {
        self.take::<1>().map(|[b]| b)
    }
}

/// SplitMix64's finaliser (Steele, Lea, Flood 2014): a well-mixed 64-bit hash.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Uniform in (0, 1) from 53 bits of `bits`, never 0 (Box-Muller takes its logarithm).
fn open_unit(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// A standard normal number, a pure function of (seed, stream, index): Box-Muller on two
/// uniforms hashed from them.
pub fn standard_normal(seed: u64, stream: u64, index: u64) -> f64 {
    const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;
    let key = mix(seed.wrapping_add(GOLDEN.wrapping_mul(stream.wrapping_add(1))));
    let base = key.wrapping_add(index.wrapping_mul(2).wrapping_mul(GOLDEN));
    let u1 = open_unit(mix(base.wrapping_add(GOLDEN)));
    let u2 = open_unit(mix(base.wrapping_add(GOLDEN.wrapping_mul(2))));
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}
