//! The controller's face as an FMU: its variables, each declared once with the field it is bound
//! to, and the [`Model`] that runs them. Each law declares its own parameters in its module
//! ([`crate::laws`]); the control itself lives in [`crate::controller`].

use crate::actuator::Actuator;
use crate::controller::{Controller, ControllerParams};
use crate::laws::{Has, Law, LawParams, LawVariables, Tunes};
use crate::lqr::design_lqr;
use crate::measurements::{Measurements, PreviewInputs, ZR_AHEAD_NAMES};
use fmi_export::variables::{
    Access, Boolean, Enumeration, EnumerationType, Kind, Real, concat, count, table,
};
use fmi_export::{
    Capabilities, DefaultExperiment, Log, Model, ModelError, ModelInfo, ModelResult, Variable,
    field,
};
use serde::{Deserialize, Serialize};

type V = Variable<SuspensionController>;

/// The `law` parameter's type: one item per registered law ([`Law::ITEMS`]).
pub const LAW_TYPE: EnumerationType = EnumerationType {
    name: "ControlLaw",
    description: "The control law that computes the actuator force",
    items: Law::ITEMS,
};

/// Declares the preview law's inputs, `zr_ahead_0 .. zr_ahead_49` and `preview_confidence`,
/// bound to the staged copy the controller takes with the measurements
/// ([`SuspensionController::after_set`]), and the list of every input the outputs depend on.
macro_rules! preview_inputs {
    ($($j:literal)+) => {
        /// The road ahead and the confidence in it, read by the preview law.
        const PREVIEW_INPUTS: &[V] = &[
            $(V::input(
                ZR_AHEAD_NAMES[$j],
                concat!("Preview law: road height ", stringify!($j), "*preview_dt s ahead"),
                Kind::Real(
                    Real::unit("m").start(0.0),
                    Access::read_write(
                        |c| Ok(c.preview_inputs.zr_ahead.0[$j]),
                        |c, zr| {
                            c.preview_inputs.zr_ahead.0[$j] = zr;
                            Ok(())
                        },
                    ),
                ),
            ),)+
            V::input(
                "preview_confidence",
                "Preview law: trust in the road ahead, 0..1 (clamped); scales the feedforward, 0 = lqr",
                Kind::Real(Real::unit("").start(0.0), field!(preview_inputs.confidence)),
            ),
        ];

        /// Every output depends on every input at the same instant (the force is computed at
        /// the communication point).
        const MEASURED: &[&str] = &[
            "susp_deflection",
            "zs_dot",
            "tire_deflection",
            "zu_dot",
            "zs",
            "zs_ddot",
            $(ZR_AHEAD_NAMES[$j],)+
            "preview_confidence",
        ];
    };
}

preview_inputs!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29
    30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49);

/// The controller's own parameters; each law declares its own in its module.
const PARAMETERS: &[V] = &[
    V::parameter(
        "law",
        "Control law",
        Kind::Enumeration(
            Enumeration {
                declared_type: &LAW_TYPE,
                start: Some(Law::DEFAULT.fmi_value()),
            },
            Access::read_write(|c| Ok(c.params.law.fmi_value()), |c, law| c.set_law(law)),
        ),
    ),
    V::parameter(
        "semi_active",
        "Only dissipate, as a controllable damper: F*(zs_dot - zu_dot) <= 0, else 0",
        Kind::Boolean(
            Boolean { start: Some(false) },
            Access::read_write(
                |c| Ok(c.params.semi_active),
                |c, on| c.tune_params(|p| p.semi_active = on),
            ),
        ),
    ),
];

/// The laws' parameters, law by law.
const LAW_PARAMETERS: [V; count(LawVariables::<SuspensionController>::PARTS)] =
    concat(LawVariables::<SuspensionController>::PARTS);

const ACTUATOR: &[V] = &[
    V::parameter(
        "f_max",
        "Actuator force limit: supply pressure (2000 psi = 13.79 MPa on the rig) times piston area; INF = ideal",
        Kind::Real(
            Real::unit("N").start(Actuator::DEFAULT.f_max),
            Access::read_write(
                |c| Ok(c.params.actuator.f_max),
                |c, f_max| c.tune_params(|p| p.actuator.f_max = f_max),
            ),
        ),
    ),
    V::parameter(
        "rate_max",
        "Actuator rate limit; INF = ideal",
        Kind::Real(
            Real::unit("N/s").start(Actuator::DEFAULT.rate_max),
            Access::read_write(
                |c| Ok(c.params.actuator.rate_max),
                |c, rate_max| c.tune_params(|p| p.actuator.rate_max = rate_max),
            ),
        ),
    ),
    V::parameter(
        "tau",
        "Actuator first-order lag (servo-valve bandwidth); 0 = none",
        Kind::Real(
            Real::unit("s").start(Actuator::DEFAULT.tau).min(0.0),
            Access::read_write(
                |c| Ok(c.params.actuator.tau),
                |c, tau| c.tune_params(|p| p.actuator.tau = tau),
            ),
        ),
    ),
];

/// The LQR law's calculated parameters: the gains the running controller designed, or a design
/// made for reading before. They read the controller's state rather than the law's parameters,
/// so they are declared with the controller's variables.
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

const PARTS: &[&[V]] = &[
    PARAMETERS,
    &LAW_PARAMETERS,
    ACTUATOR,
    LQR_GAINS,
    MEASUREMENTS,
    OUTPUTS,
    PREVIEW_INPUTS,
];

/// Every variable of SuspensionController.fmu. Start values equal [`ControllerParams::default`]
/// (checked by a test), so the library and the FMU start from the same controller.
pub const VARIABLES: [V; count(PARTS)] = table(PARTS);

/// SuspensionController.fmu: parameters until initialisation, then the running controller.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct SuspensionController {
    params: ControllerParams,
    inputs: Measurements,
    /// The preview law's inputs, staged as the measurements are.
    preview_inputs: PreviewInputs,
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
        controller
            .set_preview_inputs(self.preview_inputs)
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
        let lqr = &self.params.laws.lqr;
        let design = design_lqr(&lqr.vehicle, &lqr.weights).map_err(ModelError::invalid)?;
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
    fn tune_params(&mut self, change: impl FnOnce(&mut ControllerParams)) -> ModelResult<()> {
        let mut params = self.params;
        change(&mut params);
        self.apply_params(params)
    }

    fn set_law(&mut self, value: i32) -> ModelResult<()> {
        let law = Law::from_fmi(value)
            .ok_or_else(|| ModelError::invalid(format!("law = {value} is no law's value")))?;
        self.tune_params(|p| p.law = law)
    }
}

/// Each law's FMU variables read and change its parameters here.
impl<L> Tunes<L> for SuspensionController
where
    LawParams: Has<L>,
{
    fn law(&self) -> &L {
        self.params.laws.get()
    }

    fn tune(&mut self, change: impl FnOnce(&mut L)) -> ModelResult<()> {
        self.tune_params(|p| change(p.laws.get_mut()))
    }
}

impl Model for SuspensionController {
    const INFO: ModelInfo = ModelInfo {
        model_name: "SuspensionController",
        model_identifier: "SuspensionController",
        description: "Active-suspension controller for a quarter car: passive, full-state (thesis eq. 2-17), \
                      skyhook (eq. 2-18), PID, groundhook, hybrid, LQR and preview (LQR plus the road ahead) laws, with semi-active clipping \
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
        if let Err(error) = running.set_preview_inputs(self.preview_inputs) {
            self.preview_inputs = *running.preview_inputs();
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
