//! The controller's face as an FMU: its variables, declared once, and the [`Model`] that serves
//! them. The control itself lives in [`crate::controller`].

use crate::controller::{Controller, ControllerParams};
use crate::laws::{Law, Measurements};
use crate::lqr::{Vehicle, design_lqr};
use crate::pid::PidMeasurement;
use fmi_export::variables::{
    Access, Boolean, Enumeration, EnumerationItem, EnumerationType, Kind, Real, count, table,
};
use fmi_export::{
    Capabilities, DefaultExperiment, Log, Model, ModelError, ModelInfo, ModelResult, Variable,
    field,
};
use serde::{Deserialize, Serialize};

type V = Variable<SuspensionController>;

const fn item(name: &'static str, value: i32, description: &'static str) -> EnumerationItem {
    EnumerationItem {
        name,
        value,
        description,
    }
}

pub static LAW_TYPE: EnumerationType = EnumerationType {
    name: "ControlLaw",
    description: "The control law that computes the actuator force",
    items: &[
        item("passive", 1, "F = 0"),
        item(
            "full_state",
            2,
            "F = k1*(zs-zu) + k2*zs' + k3*(zu-zr) + k4*zu' (thesis eq. 2-17)",
        ),
        item("skyhook", 3, "F = kb*zs' (thesis eq. 2-18)"),
        item(
            "pid",
            4,
            "PID on pid_measurement, derivative on the measurement, anti-windup",
        ),
        item("groundhook", 5, "F = -kg*zu'"),
        item("hybrid", 6, "alpha*skyhook + (1-alpha)*groundhook"),
        item(
            "lqr",
            7,
            "full-state law with gains designed by LQR at initialisation",
        ),
    ],
};

pub static PID_MEASUREMENT_TYPE: EnumerationType = EnumerationType {
    name: "PidMeasurement",
    description: "The signal the PID regulates",
    items: &[
        item("body_displacement", 1, "zs, m"),
        item("body_velocity", 2, "zs', m/s"),
        item("body_acceleration", 3, "zs'', m/s2"),
        item("suspension_deflection", 4, "zs - zu, m"),
    ],
};

/// Every output depends on every measurement at the same instant (the force is computed at the
/// communication point).
const MEASURED: &[&str] = &[
    "susp_deflection",
    "zs_dot",
    "tire_deflection",
    "zu_dot",
    "zs",
    "zs_ddot",
];

/// The [`Access`] of a controller parameter (a path in [`ControllerParams`]): read as set,
/// changed through [`SuspensionController::tune`], which a running controller may refuse.
macro_rules! tuned {
    ($($path:ident).+) => {
        Access::read_write(
            |c| Ok(c.params.$($path).+),
            |c, value| c.tune(|p| p.$($path).+ = value),
        )
    };
}

const INF: f64 = f64::INFINITY;

/// The default design vehicle: the plant's default car.
const VEHICLE: Vehicle = Vehicle::DEFAULT;

/// Every variable of SuspensionController.fmu. Start values equal [`ControllerParams::default`]
/// (checked by a test), so the library and the FMU start from the same controller.
const PARAMETERS: &[V] = &[
    V::parameter(
        "law",
        "Control law",
        Kind::Enumeration(
            Enumeration {
                declared_type: &LAW_TYPE,
                start: Some(3),
            },
            Access::read_write(|c| Ok(c.params.law.fmi_value()), |c, law| c.set_law(law)),
        ),
    ),
    V::parameter(
        "pid_measurement",
        "The measurement the PID regulates",
        Kind::Enumeration(
            Enumeration {
                declared_type: &PID_MEASUREMENT_TYPE,
                start: Some(2),
            },
            Access::read_write(
                |c| Ok(c.params.pid.measurement.fmi_value()),
                |c, measurement| c.set_pid_measurement(measurement),
            ),
        ),
    ),
    V::parameter(
        "semi_active",
        "Only dissipate, as a controllable damper: F*(zs_dot - zu_dot) <= 0, else 0",
        Kind::Boolean(Boolean { start: Some(false) }, tuned!(semi_active)),
    ),
    V::tunable(
        "k1",
        "Full-state gain on the suspension deflection zs - zu",
        Kind::Real(Real::unit("N/m").start(9610.0), tuned!(full_state.k1)),
    ),
    V::tunable(
        "k2",
        "Full-state gain on the body velocity zs'",
        Kind::Real(Real::unit("N.s/m").start(-958.0), tuned!(full_state.k2)),
    ),
    V::tunable(
        "k3",
        "Full-state gain on the tire deflection zu - zr",
        Kind::Real(Real::unit("N/m").start(9350.0), tuned!(full_state.k3)),
    ),
    V::tunable(
        "k4",
        "Full-state gain on the wheel velocity zu'",
        Kind::Real(Real::unit("N.s/m").start(23.7), tuned!(full_state.k4)),
    ),
    V::tunable(
        "kb",
        "Skyhook gain: F = kb*zs' (< 0 damps the body)",
        Kind::Real(Real::unit("N.s/m").start(-4000.0), tuned!(kb)),
    ),
    V::tunable(
        "kg",
        "Groundhook gain: F = -kg*zu' (< 0 damps the wheel)",
        Kind::Real(Real::unit("N.s/m").start(-1000.0), tuned!(kg)),
    ),
    V::tunable(
        "alpha",
        "Hybrid blend: 1 = skyhook, 0 = groundhook",
        Kind::Real(Real::unit("").start(0.5).min(0.0).max(1.0), tuned!(alpha)),
    ),
    V::tunable(
        "kp",
        "PID proportional gain (unit depends on pid_measurement)",
        Kind::Real(Real::unit("").start(4000.0), tuned!(pid.kp)),
    ),
    V::tunable(
        "ki",
        "PID integral gain (unit depends on pid_measurement)",
        Kind::Real(Real::unit("").start(1000.0), tuned!(pid.ki)),
    ),
    V::tunable(
        "kd",
        "PID derivative gain (unit depends on pid_measurement)",
        Kind::Real(Real::unit("").start(30.0), tuned!(pid.kd)),
    ),
    V::tunable(
        "pid_setpoint",
        "PID setpoint r, in the unit of pid_measurement",
        Kind::Real(Real::unit("").start(0.0), tuned!(pid.setpoint)),
    ),
    V::parameter(
        "pid_tf",
        "Time constant of the PID derivative filter (0 = unfiltered)",
        Kind::Real(Real::unit("s").start(0.01).min(0.0), tuned!(pid.tf)),
    ),
    V::parameter(
        "ms",
        "LQR design vehicle: sprung mass",
        Kind::Real(
            Real::unit("kg").start(VEHICLE.ms).min(0.0),
            tuned!(lqr.vehicle.ms),
        ),
    ),
    V::parameter(
        "mu",
        "LQR design vehicle: unsprung mass",
        Kind::Real(
            Real::unit("kg").start(VEHICLE.mu).min(0.0),
            tuned!(lqr.vehicle.mu),
        ),
    ),
    V::parameter(
        "ks",
        "LQR design vehicle: suspension stiffness",
        Kind::Real(
            Real::unit("N/m").start(VEHICLE.ks).min(0.0),
            tuned!(lqr.vehicle.ks),
        ),
    ),
    V::parameter(
        "bs",
        "LQR design vehicle: suspension damping",
        Kind::Real(
            Real::unit("N.s/m").start(VEHICLE.bs).min(0.0),
            tuned!(lqr.vehicle.bs),
        ),
    ),
    V::parameter(
        "kt",
        "LQR design vehicle: tire stiffness",
        Kind::Real(
            Real::unit("N/m").start(VEHICLE.kt).min(0.0),
            tuned!(lqr.vehicle.kt),
        ),
    ),
    V::parameter(
        "bt",
        "LQR design vehicle: tire damping",
        Kind::Real(
            Real::unit("N.s/m").start(VEHICLE.bt).min(0.0),
            tuned!(lqr.vehicle.bt),
        ),
    ),
    V::parameter(
        "q_acc",
        "LQR weight on zs'' squared",
        Kind::Real(
            Real::unit("s4/m2").start(1.0).min(0.0),
            tuned!(lqr.weights.q_acc),
        ),
    ),
    V::parameter(
        "q_susp",
        "LQR weight on (zs - zu) squared",
        Kind::Real(
            Real::unit("1/m2").start(1.0 / (0.05 * 0.05)).min(0.0),
            tuned!(lqr.weights.q_susp),
        ),
    ),
    V::parameter(
        "q_tire",
        "LQR weight on (zu - zr) squared",
        Kind::Real(
            Real::unit("1/m2").start(1.0 / (0.005 * 0.005)).min(0.0),
            tuned!(lqr.weights.q_tire),
        ),
    ),
    V::parameter(
        "r",
        "LQR weight on F squared (> 0)",
        Kind::Real(
            Real::unit("1/N2").start(1.0 / (2000.0 * 2000.0)),
            tuned!(lqr.weights.r),
        ),
    ),
    V::parameter(
        "f_max",
        "Actuator force limit: supply pressure (2000 psi = 13.79 MPa on the rig) times piston area; INF = ideal",
        Kind::Real(Real::unit("N").start(INF), tuned!(actuator.f_max)),
    ),
    V::parameter(
        "rate_max",
        "Actuator rate limit; INF = ideal",
        Kind::Real(Real::unit("N/s").start(INF), tuned!(actuator.rate_max)),
    ),
    V::parameter(
        "tau",
        "Actuator first-order lag (servo-valve bandwidth); 0 = none",
        Kind::Real(Real::unit("s").start(0.0).min(0.0), tuned!(actuator.tau)),
    ),
];

/// The gains of the LQR design, from the running controller or designed for reading.
const LQR_GAINS: &[V] = &[
    V::calculated_parameter(
        "lqr_k1",
        "k1 designed by LQR from the vehicle and weights",
        Kind::Real(Real::unit("N/m"), Access::read(|c| c.lqr_gain(0))),
    ),
    V::calculated_parameter(
        "lqr_k2",
        "k2 designed by LQR",
        Kind::Real(Real::unit("N.s/m"), Access::read(|c| c.lqr_gain(1))),
    ),
    V::calculated_parameter(
        "lqr_k3",
        "k3 designed by LQR",
        Kind::Real(Real::unit("N/m"), Access::read(|c| c.lqr_gain(2))),
    ),
    V::calculated_parameter(
        "lqr_k4",
        "k4 designed by LQR",
        Kind::Real(Real::unit("N.s/m"), Access::read(|c| c.lqr_gain(3))),
    ),
];

/// The measurements, bound to the staged copy the controller takes once per fmi2SetReal
/// ([`SuspensionController::after_set`]).
const MEASUREMENTS: &[V] = &[
    V::input(
        "susp_deflection",
        "Suspension deflection zs - zu from equilibrium",
        Kind::Real(Real::unit("m").start(0.0), field!(inputs.susp_deflection)),
    ),
    V::input(
        "zs_dot",
        "Body velocity",
        Kind::Real(Real::unit("m/s").start(0.0), field!(inputs.zs_dot)),
    ),
    V::input(
        "tire_deflection",
        "Tire deflection zu - zr from equilibrium",
        Kind::Real(Real::unit("m").start(0.0), field!(inputs.tire_deflection)),
    ),
    V::input(
        "zu_dot",
        "Wheel velocity",
        Kind::Real(Real::unit("m/s").start(0.0), field!(inputs.zu_dot)),
    ),
    V::input(
        "zs",
        "Body displacement from equilibrium",
        Kind::Real(Real::unit("m").start(0.0), field!(inputs.zs)),
    ),
    V::input(
        "zs_ddot",
        "Body acceleration",
        Kind::Real(Real::unit("m/s2").start(0.0), field!(inputs.zs_ddot)),
    ),
];

const OUTPUTS: &[V] = &[
    V::output(
        "F",
        "Actuator force: +F on the body, -F on the wheel",
        MEASURED,
        Kind::Real(Real::unit("N"), Access::read(|c| c.with_outputs(|o| o.f))),
    ),
    V::output(
        "F_demand",
        "The law's force before the actuator model",
        MEASURED,
        Kind::Real(
            Real::unit("N"),
            Access::read(|c| c.with_outputs(|o| o.f_demand)),
        ),
    ),
    V::output(
        "saturated",
        "The actuator's force or rate limit cut the demand",
        MEASURED,
        Kind::Boolean(
            Boolean { start: None },
            Access::read(|c| c.with_outputs(|o| o.saturated)),
        ),
    ),
];

const PARTS: &[&[V]] = &[PARAMETERS, LQR_GAINS, MEASUREMENTS, OUTPUTS];

/// Every variable of SuspensionController.fmu. Start values equal [`ControllerParams::default`]
/// (checked by a test), so the library and the FMU start from the same controller.
pub const VARIABLES: [V; count(PARTS)] = table(PARTS);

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

    /// Changes a copy of the parameters and applies it whole: a running controller validates
    /// it and refuses it, leaving everything as it was, if it does not hold.
    fn tune(&mut self, change: impl FnOnce(&mut ControllerParams)) -> ModelResult<()> {
        let mut params = self.params;
        change(&mut params);
        self.apply_params(params)
    }

    fn set_law(&mut self, value: i32) -> ModelResult<()> {
        let law = Law::from_fmi(value)
            .ok_or_else(|| ModelError::invalid(format!("law = {value} is not 1..=7")))?;
        self.tune(|p| p.law = law)
    }

    fn set_pid_measurement(&mut self, value: i32) -> ModelResult<()> {
        let measurement = PidMeasurement::from_fmi(value).ok_or_else(|| {
            ModelError::invalid(format!("pid_measurement = {value} is not 1..=4"))
        })?;
        self.tune(|p| p.pid.measurement = measurement)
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
    const VARIABLES: &'static [Variable<Self>] = &VARIABLES;

    /// The measurements of one fmi2SetReal reach the running controller together, checked
    /// once; a refusal (only a non-finite value, which the export layer already refuses) keeps
    /// the measurements it had.
    fn after_set(&mut self) -> ModelResult<()> {
        let Some(running) = &mut self.running else {
            return Ok(());
        };
        if let Err(error) = running.set_measurements(self.inputs) {
            self.inputs = *running.measurements();
            return Err(ModelError::invalid(error));
        }
        Ok(())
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
