//! The controller's face as an FMU: its variables, declared once, and the [`Model`] that serves
//! them. The control itself lives in [`crate::controller`].

use crate::controller::{Controller, ControllerParams};
use crate::laws::{Law, Measurements};
use crate::lqr::{Vehicle, design_lqr};
use crate::pid::PidMeasurement;
use fmi_export::variables::{EnumerationType, Kind};
use fmi_export::{
    Capabilities, Causality, DefaultExperiment, Log, Model, ModelError, ModelInfo, ModelResult,
    Variability, Variable,
};
use serde::{Deserialize, Serialize};

/// Value references, one namespace per base type.
pub mod vr {
    pub const K1: u32 = 0;
    pub const K2: u32 = 1;
    pub const K3: u32 = 2;
    pub const K4: u32 = 3;
    pub const KB: u32 = 4;
    pub const KG: u32 = 5;
    pub const ALPHA: u32 = 6;
    pub const KP: u32 = 7;
    pub const KI: u32 = 8;
    pub const KD: u32 = 9;
    pub const PID_SETPOINT: u32 = 10;
    pub const PID_TF: u32 = 11;
    pub const MS: u32 = 12;
    pub const MU: u32 = 13;
    pub const KS: u32 = 14;
    pub const BS: u32 = 15;
    pub const KT: u32 = 16;
    pub const BT: u32 = 17;
    pub const Q_ACC: u32 = 18;
    pub const Q_SUSP: u32 = 19;
    pub const Q_TIRE: u32 = 20;
    pub const R: u32 = 21;
    pub const F_MAX: u32 = 22;
    pub const RATE_MAX: u32 = 23;
    pub const TAU: u32 = 24;
    pub const LQR_K1: u32 = 25;
    pub const LQR_K4: u32 = 28;
    pub const SUSP_DEFLECTION: u32 = 29;
    pub const ZS_DOT: u32 = 30;
    pub const TIRE_DEFLECTION: u32 = 31;
    pub const ZU_DOT: u32 = 32;
    pub const ZS: u32 = 33;
    pub const ZS_DDOT: u32 = 34;
    pub const F: u32 = 35;
    pub const F_DEMAND: u32 = 36;
    /// Integer (Enumeration) references.
    pub const LAW: u32 = 0;
    pub const PID_MEASUREMENT: u32 = 1;
    /// Boolean references.
    pub const SEMI_ACTIVE: u32 = 0;
    pub const SATURATED: u32 = 1;
}

pub static LAW_TYPE: EnumerationType = EnumerationType {
    name: "ControlLaw",
    description: "The control law that computes the actuator force",
    items: &[
        ("passive", "F = 0"),
        (
            "full_state",
            "F = k1*(zs-zu) + k2*zs' + k3*(zu-zr) + k4*zu' (thesis eq. 2-17)",
        ),
        ("skyhook", "F = kb*zs' (thesis eq. 2-18)"),
        (
            "pid",
            "PID on pid_measurement, derivative on the measurement, anti-windup",
        ),
        ("groundhook", "F = -kg*zu'"),
        ("hybrid", "alpha*skyhook + (1-alpha)*groundhook"),
        (
            "lqr",
            "full-state law with gains designed by LQR at initialisation",
        ),
    ],
};

pub static PID_MEASUREMENT_TYPE: EnumerationType = EnumerationType {
    name: "PidMeasurement",
    description: "The signal the PID regulates",
    items: &[
        ("body_displacement", "zs, m"),
        ("body_velocity", "zs', m/s"),
        ("body_acceleration", "zs'', m/s2"),
        ("suspension_deflection", "zs - zu, m"),
    ],
};

const INPUTS: &[&str] = &[
    "susp_deflection",
    "zs_dot",
    "tire_deflection",
    "zu_dot",
    "zs",
    "zs_ddot",
];

const fn real(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: Kind::Real {
            unit,
            min: None,
            max: None,
            nominal: None,
            start: None,
        },
        depends_on: &[],
    }
}

/// A parameter with a start value and optional bounds.
const fn param(
    v: Variable,
    start: f64,
    min: Option<f64>,
    max: Option<f64>,
    tunable: bool,
) -> Variable {
    let Kind::Real { unit, nominal, .. } = v.kind else {
        return v;
    };
    Variable {
        variability: if tunable {
            Variability::Tunable
        } else {
            Variability::Fixed
        },
        kind: Kind::Real {
            unit,
            min,
            max,
            nominal,
            start: Some(start),
        },
        ..v
    }
}

const fn input(v: Variable) -> Variable {
    let Kind::Real { unit, .. } = v.kind else {
        return v;
    };
    Variable {
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: Kind::Real {
            unit,
            min: None,
            max: None,
            nominal: None,
            start: Some(0.0),
        },
        ..v
    }
}

const fn output(
    v: Variable,
    variability: Variability,
    depends_on: &'static [&'static str],
) -> Variable {
    Variable {
        causality: Causality::Output,
        variability,
        depends_on,
        ..v
    }
}

const fn calculated(v: Variable) -> Variable {
    Variable {
        causality: Causality::CalculatedParameter,
        ..v
    }
}

const INF: f64 = f64::INFINITY;

/// The default design vehicle: the plant's default car.
const VEHICLE: Vehicle = Vehicle::DEFAULT;

/// Every variable of SuspensionController.fmu. Start values equal [`ControllerParams::default`]
/// (checked by a test), so the library and the FMU start from the same controller.
pub const VARIABLES: &[Variable] = &[
    param(
        real(
            "k1",
            vr::K1,
            "N/m",
            "Full-state gain on the suspension deflection zs - zu",
        ),
        9610.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "k2",
            vr::K2,
            "N.s/m",
            "Full-state gain on the body velocity zs'",
        ),
        -958.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "k3",
            vr::K3,
            "N/m",
            "Full-state gain on the tire deflection zu - zr",
        ),
        9350.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "k4",
            vr::K4,
            "N.s/m",
            "Full-state gain on the wheel velocity zu'",
        ),
        23.7,
        None,
        None,
        true,
    ),
    param(
        real(
            "kb",
            vr::KB,
            "N.s/m",
            "Skyhook gain: F = kb*zs' (< 0 damps the body)",
        ),
        -4000.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "kg",
            vr::KG,
            "N.s/m",
            "Groundhook gain: F = -kg*zu' (< 0 damps the wheel)",
        ),
        -1000.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "alpha",
            vr::ALPHA,
            "",
            "Hybrid blend: 1 = skyhook, 0 = groundhook",
        ),
        0.5,
        Some(0.0),
        Some(1.0),
        true,
    ),
    param(
        real(
            "kp",
            vr::KP,
            "",
            "PID proportional gain (unit depends on pid_measurement)",
        ),
        4000.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "ki",
            vr::KI,
            "",
            "PID integral gain (unit depends on pid_measurement)",
        ),
        1000.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "kd",
            vr::KD,
            "",
            "PID derivative gain (unit depends on pid_measurement)",
        ),
        30.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "pid_setpoint",
            vr::PID_SETPOINT,
            "",
            "PID setpoint r, in the unit of pid_measurement",
        ),
        0.0,
        None,
        None,
        true,
    ),
    param(
        real(
            "pid_tf",
            vr::PID_TF,
            "s",
            "Time constant of the PID derivative filter (0 = unfiltered)",
        ),
        0.01,
        Some(0.0),
        None,
        false,
    ),
    param(
        real("ms", vr::MS, "kg", "LQR design vehicle: sprung mass"),
        VEHICLE.ms,
        Some(0.0),
        None,
        false,
    ),
    param(
        real("mu", vr::MU, "kg", "LQR design vehicle: unsprung mass"),
        VEHICLE.mu,
        Some(0.0),
        None,
        false,
    ),
    param(
        real(
            "ks",
            vr::KS,
            "N/m",
            "LQR design vehicle: suspension stiffness",
        ),
        VEHICLE.ks,
        Some(0.0),
        None,
        false,
    ),
    param(
        real(
            "bs",
            vr::BS,
            "N.s/m",
            "LQR design vehicle: suspension damping",
        ),
        VEHICLE.bs,
        Some(0.0),
        None,
        false,
    ),
    param(
        real("kt", vr::KT, "N/m", "LQR design vehicle: tire stiffness"),
        VEHICLE.kt,
        Some(0.0),
        None,
        false,
    ),
    param(
        real("bt", vr::BT, "N.s/m", "LQR design vehicle: tire damping"),
        VEHICLE.bt,
        Some(0.0),
        None,
        false,
    ),
    param(
        real("q_acc", vr::Q_ACC, "s4/m2", "LQR weight on zs'' squared"),
        1.0,
        Some(0.0),
        None,
        false,
    ),
    param(
        real(
            "q_susp",
            vr::Q_SUSP,
            "1/m2",
            "LQR weight on (zs - zu) squared",
        ),
        1.0 / (0.05 * 0.05),
        Some(0.0),
        None,
        false,
    ),
    param(
        real(
            "q_tire",
            vr::Q_TIRE,
            "1/m2",
            "LQR weight on (zu - zr) squared",
        ),
        1.0 / (0.005 * 0.005),
        Some(0.0),
        None,
        false,
    ),
    param(
        real("r", vr::R, "1/N2", "LQR weight on F squared (> 0)"),
        1.0 / (2000.0 * 2000.0),
        None,
        None,
        false,
    ),
    param(
        real(
            "f_max",
            vr::F_MAX,
            "N",
            "Actuator force limit: supply pressure (2000 psi = 13.79 MPa on the rig) times piston area; INF = ideal",
        ),
        INF,
        None,
        None,
        false,
    ),
    param(
        real(
            "rate_max",
            vr::RATE_MAX,
            "N/s",
            "Actuator rate limit; INF = ideal",
        ),
        INF,
        None,
        None,
        false,
    ),
    param(
        real(
            "tau",
            vr::TAU,
            "s",
            "Actuator first-order lag (servo-valve bandwidth); 0 = none",
        ),
        0.0,
        Some(0.0),
        None,
        false,
    ),
    calculated(real(
        "lqr_k1",
        vr::LQR_K1,
        "N/m",
        "k1 designed by LQR from the vehicle and weights",
    )),
    calculated(real(
        "lqr_k2",
        vr::LQR_K1 + 1,
        "N.s/m",
        "k2 designed by LQR",
    )),
    calculated(real("lqr_k3", vr::LQR_K1 + 2, "N/m", "k3 designed by LQR")),
    calculated(real("lqr_k4", vr::LQR_K4, "N.s/m", "k4 designed by LQR")),
    input(real(
        "susp_deflection",
        vr::SUSP_DEFLECTION,
        "m",
        "Suspension deflection zs - zu from equilibrium",
    )),
    input(real("zs_dot", vr::ZS_DOT, "m/s", "Body velocity")),
    input(real(
        "tire_deflection",
        vr::TIRE_DEFLECTION,
        "m",
        "Tire deflection zu - zr from equilibrium",
    )),
    input(real("zu_dot", vr::ZU_DOT, "m/s", "Wheel velocity")),
    input(real(
        "zs",
        vr::ZS,
        "m",
        "Body displacement from equilibrium",
    )),
    input(real("zs_ddot", vr::ZS_DDOT, "m/s2", "Body acceleration")),
    output(
        real(
            "F",
            vr::F,
            "N",
            "Actuator force: +F on the body, -F on the wheel",
        ),
        Variability::Continuous,
        INPUTS,
    ),
    output(
        real(
            "F_demand",
            vr::F_DEMAND,
            "N",
            "The law's force before the actuator model",
        ),
        Variability::Continuous,
        INPUTS,
    ),
    Variable {
        name: "law",
        vr: vr::LAW,
        description: "Control law",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: Kind::Enumeration {
            declared_type: &LAW_TYPE,
            start: Some(3),
        },
        depends_on: &[],
    },
    Variable {
        name: "pid_measurement",
        vr: vr::PID_MEASUREMENT,
        description: "The measurement the PID regulates",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: Kind::Enumeration {
            declared_type: &PID_MEASUREMENT_TYPE,
            start: Some(2),
        },
        depends_on: &[],
    },
    Variable {
        name: "semi_active",
        vr: vr::SEMI_ACTIVE,
        description: "Only dissipate, as a controllable damper: F*(zs_dot - zu_dot) <= 0, else 0",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: Kind::Boolean { start: Some(false) },
        depends_on: &[],
    },
    Variable {
        name: "saturated",
        vr: vr::SATURATED,
        description: "The actuator's force or rate limit cut the demand",
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: None,
        kind: Kind::Boolean { start: None },
        depends_on: INPUTS,
    },
];

/// SuspensionController.fmu: parameters until initialisation, then the running controller.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct SuspensionController {
    params: ControllerParams,
    inputs: Measurements,
    running: Option<Controller>,
}

impl SuspensionController {
    /// The parameters as set so far.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The parameter behind a Real value reference.
    fn param_mut(p: &mut ControllerParams, vr: u32) -> Option<&mut f64> {
        Some(match vr {
            vr::K1 => &mut p.full_state.k1,
            vr::K2 => &mut p.full_state.k2,
            vr::K3 => &mut p.full_state.k3,
            vr::K4 => &mut p.full_state.k4,
            vr::KB => &mut p.kb,
            vr::KG => &mut p.kg,
            vr::ALPHA => &mut p.alpha,
            vr::KP => &mut p.pid.kp,
            vr::KI => &mut p.pid.ki,
            vr::KD => &mut p.pid.kd,
            vr::PID_SETPOINT => &mut p.pid.setpoint,
            vr::PID_TF => &mut p.pid.tf,
            vr::MS => &mut p.lqr.vehicle.ms,
            vr::MU => &mut p.lqr.vehicle.mu,
            vr::KS => &mut p.lqr.vehicle.ks,
            vr::BS => &mut p.lqr.vehicle.bs,
            vr::KT => &mut p.lqr.vehicle.kt,
            vr::BT => &mut p.lqr.vehicle.bt,
            vr::Q_ACC => &mut p.lqr.weights.q_acc,
            vr::Q_SUSP => &mut p.lqr.weights.q_susp,
            vr::Q_TIRE => &mut p.lqr.weights.q_tire,
            vr::R => &mut p.lqr.weights.r,
            vr::F_MAX => &mut p.actuator.f_max,
            vr::RATE_MAX => &mut p.actuator.rate_max,
            vr::TAU => &mut p.actuator.tau,
            _ => return None,
        })
    }

    fn input_mut(m: &mut Measurements, vr: u32) -> Option<&mut f64> {
        Some(match vr {
            vr::SUSP_DEFLECTION => &mut m.susp_deflection,
            vr::ZS_DOT => &mut m.zs_dot,
            vr::TIRE_DEFLECTION => &mut m.tire_deflection,
            vr::ZU_DOT => &mut m.zu_dot,
            vr::ZS => &mut m.zs,
            vr::ZS_DDOT => &mut m.zs_ddot,
            _ => return None,
        })
    }

    /// The running controller, or one built from the current parameters for reads during
    /// initialisation.
    fn controller(&self) -> ModelResult<Controller> {
        if let Some(running) = &self.running {
            return Ok(running.clone());
        }
        let mut controller = Controller::new(self.params).map_err(ModelError::invalid)?;
        controller
            .set_measurements(self.inputs)
            .map_err(ModelError::invalid)?;
        Ok(controller)
    }

    fn with_outputs<T>(
        &self,
        read: impl FnOnce(&crate::controller::ControllerOutputs) -> T,
    ) -> ModelResult<T> {
        match &self.running {
            Some(running) => Ok(read(&running.outputs())),
            None => Ok(read(&self.controller()?.outputs())),
        }
    }

    /// The LQR gains: the running design, or a design made now for reading.
    fn lqr_gain(&self, index: usize) -> ModelResult<f64> {
        if let Some(gains) = self.running.as_ref().and_then(Controller::designed_gains) {
            return Ok(gains[index]);
        }
        let design = design_lqr(&self.params.lqr.vehicle, &self.params.lqr.weights)
            .map_err(ModelError::invalid)?;
        Ok(design.k[index])
    }

    /// Applies changed parameters to the running controller (tunable parameters mid-run).
    fn apply_params(&mut self, params: ControllerParams) -> ModelResult<()> {
        if let Some(running) = &mut self.running {
            running.set_params(params).map_err(ModelError::invalid)?;
        }
        self.params = params;
        Ok(())
    }
}

impl Model for SuspensionController {
    const INFO: ModelInfo = ModelInfo {
        model_name: "SuspensionController",
        model_identifier: "SuspensionController",
        description: "Active-suspension controller for a quarter car: passive, full-state (thesis eq. 2-17), \
                      skyhook (eq. 2-18), PID, groundhook, hybrid and LQR laws, with semi-active clipping \
                      and an actuator model (force limit, rate limit, lag). Sampled: F is computed at each \
                      communication point and held over the step.",
        author: "qcar project",
        version: env!("CARGO_PKG_VERSION"),
        copyright: "",
        license: "MIT OR Apache-2.0",
        capabilities: Capabilities {
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            provides_directional_derivative: false,
        },
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 50.0,
            step_size: 0.001,
            tolerance: None,
        },
    };
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn get_real(&self, r: u32) -> ModelResult<f64> {
        // The outputs and inputs first: they are what a master reads and writes at every step,
        // and the parameters are a large copy.
        match r {
            vr::F => return self.with_outputs(|o| o.f),
            vr::F_DEMAND => return self.with_outputs(|o| o.f_demand),
            vr::LQR_K1..=vr::LQR_K4 => return self.lqr_gain((r - vr::LQR_K1) as usize),
            _ => {}
        }
        let mut inputs = self.inputs;
        if let Some(value) = Self::input_mut(&mut inputs, r) {
            return Ok(*value);
        }
        let mut params = self.params;
        Self::param_mut(&mut params, r)
            .map(|value| *value)
            .ok_or_else(|| ModelError::invalid(format!("no Real variable {r}")))
    }

    fn set_real(&mut self, r: u32, value: f64) -> ModelResult<()> {
        let mut inputs = self.inputs;
        if let Some(slot) = Self::input_mut(&mut inputs, r) {
            *slot = value;
            if let Some(running) = &mut self.running {
                running
                    .set_measurements(inputs)
                    .map_err(ModelError::invalid)?;
            }
            self.inputs = inputs;
            return Ok(());
        }
        let mut params = self.params;
        let slot = Self::param_mut(&mut params, r)
            .ok_or_else(|| ModelError::invalid(format!("no Real variable {r}")))?;
        *slot = value;
        self.apply_params(params)
    }

    /// A master's set of the measurements: applied together, checked once.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> ModelResult<()> {
        let mut inputs = self.inputs;
        for (vr, value) in vrs.iter().zip(values) {
            match Self::input_mut(&mut inputs, *vr) {
                Some(slot) => *slot = *value,
                // Parameters among them: one at a time, as fmi2SetReal of each would.
                None => {
                    return vrs
                        .iter()
                        .zip(values)
                        .try_for_each(|(vr, value)| self.set_real(*vr, *value));
                }
            }
        }
        if let Some(running) = &mut self.running {
            running
                .set_measurements(inputs)
                .map_err(ModelError::invalid)?;
        }
        self.inputs = inputs;
        Ok(())
    }

    fn get_integer(&self, r: u32) -> ModelResult<i32> {
        match r {
            vr::LAW => Ok(self.params.law.fmi_value()),
            vr::PID_MEASUREMENT => Ok(self.params.pid.measurement.fmi_value()),
            _ => Err(ModelError::invalid(format!("no Integer variable {r}"))),
        }
    }

    fn set_integer(&mut self, r: u32, value: i32) -> ModelResult<()> {
        let mut params = self.params;
        match r {
            vr::LAW => {
                params.law = Law::from_fmi(value)
                    .ok_or_else(|| ModelError::invalid(format!("law = {value} is not 1..=7")))?
            }
            vr::PID_MEASUREMENT => {
                params.pid.measurement = PidMeasurement::from_fmi(value).ok_or_else(|| {
                    ModelError::invalid(format!("pid_measurement = {value} is not 1..=4"))
                })?
            }
            _ => return Err(ModelError::invalid(format!("no Integer variable {r}"))),
        }
        self.apply_params(params)
    }

    fn get_boolean(&self, r: u32) -> ModelResult<bool> {
        match r {
            vr::SEMI_ACTIVE => Ok(self.params.semi_active),
            vr::SATURATED => self.with_outputs(|o| o.saturated),
            _ => Err(ModelError::invalid(format!("no Boolean variable {r}"))),
        }
    }

    fn set_boolean(&mut self, r: u32, value: bool) -> ModelResult<()> {
        if r != vr::SEMI_ACTIVE {
            return Err(ModelError::invalid(format!("no Boolean parameter {r}")));
        }
        let mut params = self.params;
        params.semi_active = value;
        self.apply_params(params)
    }

    fn initialize(&mut self, _start_time: f64, log: &Log) -> ModelResult<()> {
        let controller = self.controller()?;
        if let Some(gains) = controller.designed_gains() {
            log.event(&format!(
                "LQR design: k1 = {} N/m, k2 = {} N.s/m, k3 = {} N/m, k4 = {} N.s/m",
                gains[0], gains[1], gains[2], gains[3]
            ));
        }
        self.running = Some(controller);
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64, _log: &Log) -> ModelResult<()> {
        match &mut self.running {
            Some(running) => running.step(step).map_err(ModelError::invalid),
            None => Err(ModelError::invalid("the controller is not initialised")),
        }
    }
}
