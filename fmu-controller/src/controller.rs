//! The sampled controller: law, semi-active clipping, actuator, and their memory.
//!
//! The FMI layer drives it as: `set_measurements` -> `outputs` -> `step(h)` -> `set_measurements`
//! -> ... . `outputs` is a pure function of the parameters, the inputs and the memory, so repeated
//! reads give the same force, and with no actuator lag the force at a communication point is
//! computed from the inputs at that point (direct feedthrough). The memory (PID integrator and
//! derivative filter, rate limiter, lag) advances only in `step(h)`, which commits the sample
//! `outputs` shows and then holds it over `h` (zero-order hold).
//!
//! Semi-active clipping acts on the law's demand, before the actuator: with a lag the delivered
//! force follows the clipped demand with that lag, as a real damper valve does.

mod params;

use serde::{Deserialize, Serialize};

pub use crate::error::{ConfigError, StateError, StepError};
pub use params::ControllerParams;

use crate::actuator::{ActuatorSample, ActuatorState};
use crate::laws::pid::{self, PidSample, PidState};
use crate::laws::preview::design_preview;
use crate::laws::{Law, Sample};
use crate::lqr::design_lqr;
use crate::measurements::{InputError, Measurements, PREVIEW_SAMPLES, PerSample, PreviewInputs};
use crate::semi_active;

/// What the controller shows at a communication point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOutputs {
    /// Delivered actuator force, N (+F on the body, -F on the wheel).
    pub f: f64,
    /// The law's demand after semi-active clipping, before the actuator, N.
    pub f_demand: f64,
    /// The actuator's force or rate limit cut the demand, or the PID's anti-windup is holding
    /// its integrator at the force limit.
    pub saturated: bool,
}

/// The controller with its full memory; clone or serialize it to save and restore the FMU state.
/// Deserializing checks the state (parameters and memory), so a corrupt blob is refused rather
/// than run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Snapshot")]
pub struct Controller {
    params: ControllerParams,
    lqr_gains: Option<[f64; 4]>,
    preview_gains: Option<PerSample>,
    inputs: Measurements,
    preview_inputs: PreviewInputs,
    pid: PidState,
    actuator: ActuatorState,
    h_prev: Option<f64>,
}

/// The serialized form of [`Controller`], checked before it becomes one.
#[derive(Deserialize)]
struct Snapshot {
    params: ControllerParams,
    lqr_gains: Option<[f64; 4]>,
    preview_gains: Option<PerSample>,
    inputs: Measurements,
    preview_inputs: PreviewInputs,
    pid: PidState,
    actuator: ActuatorState,
    h_prev: Option<f64>,
}

impl TryFrom<Snapshot> for Controller {
    type Error = StateError;

    fn try_from(s: Snapshot) -> Result<Self, StateError> {
        s.params.validate()?;
        s.inputs.check().map_err(|e| StateError::Memory {
            name: e.name,
            value: e.value,
        })?;
        let gains = s.lqr_gains.unwrap_or_default();
        let memory = [
            ("lqr_gains.k1", gains[0]),
            ("lqr_gains.k2", gains[1]),
            ("lqr_gains.k3", gains[2]),
            ("lqr_gains.k4", gains[3]),
            ("pid.integral", s.pid.integral),
            ("pid.derivative", s.pid.derivative),
            ("pid.y_prev", s.pid.y_prev.unwrap_or_default()),
            ("actuator.limited", s.actuator.limited),
            ("actuator.lag", s.actuator.lag),
        ];
        if let Some((name, value)) = memory.into_iter().find(|(_, v)| !v.is_finite()) {
            return Err(StateError::Memory { name, value });
        }
        if let Some(h) = s.h_prev.filter(|h| !(h.is_finite() && *h > 0.0)) {
            return Err(StateError::Memory {
                name: "h_prev",
                value: h,
            });
        }
        let designed = matches!(s.params.law, Law::Lqr | Law::Preview);
        if designed != s.lqr_gains.is_some() {
            return Err(StateError::Memory {
                name: "lqr_gains",
                value: f64::NAN,
            });
        }
        check_preview_memory(&s)?;
        Ok(Self {
            params: s.params,
            lqr_gains: s.lqr_gains,
            preview_gains: s.preview_gains,
            inputs: s.inputs,
            preview_inputs: s.preview_inputs,
            pid: s.pid,
            actuator: s.actuator,
            h_prev: s.h_prev,
        })
    }
}

/// The preview law's part of a restored state: gains exactly when the law runs, all finite,
/// finite inputs.
fn check_preview_memory(s: &Snapshot) -> Result<(), StateError> {
    s.preview_inputs.check().map_err(|e| StateError::Memory {
        name: e.name,
        value: e.value,
    })?;
    if (s.params.law == Law::Preview) != s.preview_gains.is_some() {
        return Err(StateError::Memory {
            name: "preview_gains",
            value: f64::NAN,
        });
    }
    let gains = s.preview_gains.unwrap_or_default();
    if let Some(value) = gains.0.iter().copied().find(|v| !v.is_finite()) {
        return Err(StateError::Memory {
            name: "preview_gains",
            value,
        });
    }
    Ok(())
}

/// The gains a parameter set runs with: the LQR's (the lqr and preview laws) and the preview's.
type Designed = (Option<[f64; 4]>, Option<PerSample>);

/// One sample evaluated, with the memory to commit.
struct Evaluation {
    outputs: ControllerOutputs,
    pid: Option<PidSample>,
    actuator: ActuatorSample,
}

impl Controller {
    /// A controller at rest with the given parameters (runs the LQR design if selected).
    pub fn new(params: ControllerParams) -> Result<Self, ConfigError> {
        let (lqr_gains, preview_gains) = Self::configure(&params)?;
        Ok(Self {
            params,
            lqr_gains,
            preview_gains,
            inputs: Measurements::default(),
            preview_inputs: PreviewInputs::default(),
            pid: PidState::default(),
            actuator: ActuatorState::default(),
            h_prev: None,
        })
    }

    fn configure(params: &ControllerParams) -> Result<Designed, ConfigError> {
        params.validate()?;
        let lqr = &params.laws.lqr;
        match params.law {
            Law::Lqr => Ok((Some(design_lqr(&lqr.vehicle, &lqr.weights)?.k), None)),
            Law::Preview => {
                let dt = params.laws.preview.preview_dt;
                let design = design_preview(&lqr.vehicle, &lqr.weights, PREVIEW_SAMPLES, dt)?;
                let mut gains = PerSample::default();
                gains.0.copy_from_slice(&design.gains);
                Ok((Some(design.lqr.k), Some(gains)))
            }
            _ => Ok((None, None)),
        }
    }

    /// Changes parameters mid-run (tunable parameters), keeping the memory. The PID memory is
    /// reset when the PID is (re)entered or its measurement changes, so the derivative never
    /// differentiates across two different signals. On error nothing changes.
    pub fn set_params(&mut self, params: ControllerParams) -> Result<(), ConfigError> {
        let (lqr_gains, preview_gains) = Self::configure(&params)?;
        let pid_entered = params.law == Law::Pid && self.params.law != Law::Pid;
        if pid_entered || params.laws.pid.measurement != self.params.laws.pid.measurement {
            self.pid = PidState::default();
        }
        self.params = params;
        self.lqr_gains = lqr_gains;
        self.preview_gains = preview_gains;
        Ok(())
    }

    /// The current parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Sets the inputs for the current communication point; non-finite inputs are refused and
    /// the previous inputs kept.
    pub fn set_measurements(&mut self, inputs: Measurements) -> Result<(), InputError> {
        inputs.check()?;
        self.inputs = inputs;
        Ok(())
    }

    /// Sets the road ahead and the confidence in it for the current communication point (read
    /// by the preview law); non-finite values are refused and the previous ones kept.
    pub fn set_preview_inputs(&mut self, inputs: PreviewInputs) -> Result<(), InputError> {
        inputs.check()?;
        self.preview_inputs = inputs;
        Ok(())
    }

    /// The current road ahead and confidence.
    pub fn preview_inputs(&self) -> &PreviewInputs {
        &self.preview_inputs
    }

    /// The preview gains designed, N/m per road sample, when the law is [`Law::Preview`].
    pub fn preview_gains(&self) -> Option<&[f64; PREVIEW_SAMPLES]> {
        self.preview_gains.as_ref().map(|g| &g.0)
    }

    /// The current inputs.
    pub fn measurements(&self) -> &Measurements {
        &self.inputs
    }

    /// The gains the LQR design produced, when the law is [`Law::Lqr`] or [`Law::Preview`]
    /// (its state feedback).
    pub fn designed_gains(&self) -> Option<[f64; 4]> {
        self.lqr_gains
    }

    /// The PID memory (integral and filtered derivative terms).
    pub fn pid_state(&self) -> &PidState {
        &self.pid
    }

    /// The outputs at the current communication point.
    pub fn outputs(&self) -> ControllerOutputs {
        self.evaluate().outputs
    }

    /// Commits the current sample and holds it over a step of `h` seconds.
    pub fn step(&mut self, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize(h));
        }
        let eval = self.evaluate();
        if let Some(pid) = eval.pid {
            self.pid = pid.state;
        }
        self.actuator = self
            .params
            .actuator
            .advance(&self.actuator, &eval.actuator, h);
        self.h_prev = Some(h);
        Ok(())
    }

    /// Back to rest (fmi2Reset): memory and inputs cleared, parameters kept.
    pub fn reset(&mut self) {
        self.inputs = Measurements::default();
        self.preview_inputs = PreviewInputs::default();
        self.pid = PidState::default();
        self.actuator = ActuatorState::default();
        self.h_prev = None;
    }

    fn evaluate(&self) -> Evaluation {
        let p = &self.params;
        let m = &self.inputs;
        let pid = (p.law == Law::Pid).then(|| {
            let y = p.laws.pid.measurement.select(m);
            pid::sample(&p.laws.pid, p.actuator.f_max, &self.pid, y, self.h_prev)
        });
        let law_force = p.law.force(&Sample {
            laws: &p.laws,
            measurements: m,
            pid_output: pid.map(|s| s.unclamped),
            lqr_gains: self.lqr_gains,
            preview: &self.preview_inputs,
            preview_gains: self.preview_gains(),
        });
        let f_demand = if p.semi_active {
            semi_active::clip(law_force, m)
        } else {
            law_force
        };
        let actuator = p.actuator.sample(&self.actuator, f_demand, self.h_prev);
        Evaluation {
            outputs: ControllerOutputs {
                f: actuator.force,
                f_demand,
                saturated: actuator.saturated || pid.is_some_and(|s| s.saturated),
            },
            pid,
            actuator,
        }
    }
}
