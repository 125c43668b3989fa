//! The plant's face as an FMU: its variables, declared once, and the [`Model`] that serves
//! them. The physics lives in [`crate::model`].

use crate::model::{Input, Outputs, Params, Plant, RealOutput, StepError, Vehicle, Wrt};
use fmi_export::logging::Category;
use fmi_export::variables::Kind;
use fmi_export::{
    Capabilities, Causality, DefaultExperiment, Log, Model, ModelError, ModelInfo, ModelResult,
    Variability, Variable,
};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;

/// Value references, one namespace per base type.
pub mod vr {
    pub const MS: u32 = 0;
    pub const MU: u32 = 1;
    pub const KS: u32 = 2;
    pub const BS: u32 = 3;
    pub const KT: u32 = 4;
    pub const BT: u32 = 5;
    pub const G: u32 = 6;
    pub const ZR: u32 = 7;
    pub const F: u32 = 8;
    /// The first Real output; outputs follow in the order of `RealOutput::ALL`.
    pub const FIRST_OUTPUT: u32 = 9;
    /// Boolean references.
    pub const TIRE_LIFTOFF: u32 = 0;
    pub const SPRING_LIFT: u32 = 1;
    pub const IN_CONTACT: u32 = 2;
    pub const SPRING_SEATED: u32 = 3;
}

const fn parameter(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    start: f64,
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
            min: Some(0.0),
            max: None,
            nominal: None,
            start: Some(start),
        },
        depends_on: &[],
    }
}

const fn input(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        kind: Kind::Real {
            unit,
            min: None,
            max: None,
            nominal: None,
            start: Some(0.0),
        },
        depends_on: &[],
    }
}

/// The Real output `n` of `RealOutput::ALL`, with its direct feedthrough.
const fn output(
    n: u32,
    name: &'static str,
    unit: &'static str,
    depends_on: &'static [&'static str],
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr: vr::FIRST_OUTPUT + n,
        description,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: None,
        kind: Kind::Real {
            unit,
            min: None,
            max: None,
            nominal: None,
            start: None,
        },
        depends_on,
    }
}

const fn boolean(
    name: &'static str,
    vr: u32,
    causality: Causality,
    start: Option<bool>,
    depends_on: &'static [&'static str],
    description: &'static str,
) -> Variable {
    let variability = match causality {
        Causality::Output => Variability::Discrete,
        _ => Variability::Fixed,
    };
    Variable {
        name,
        vr,
        description,
        causality,
        variability,
        initial: None,
        kind: Kind::Boolean { start },
        depends_on,
    }
}

/// A road jump moves zu' at once (the tire-damper impulse), so everything that reads zu'
/// depends on zr at the same instant, as do the tire laws.
const ROAD: &[&str] = &["zr"];
const ROAD_AND_FORCE: &[&str] = &["zr", "F"];

/// The default car, whose values are the parameters' start values.
const VEHICLE: Vehicle = Vehicle::DEFAULT;

/// Every variable of QuarterCar.fmu; start values equal [`Params::default`] (checked by a test).
pub const VARIABLES: &[Variable] = &[
    parameter("ms", vr::MS, "kg", VEHICLE.ms, "Sprung (body) mass, > 0"),
    parameter("mu", vr::MU, "kg", VEHICLE.mu, "Unsprung (wheel) mass, > 0"),
    parameter(
        "ks",
        vr::KS,
        "N/m",
        VEHICLE.ks,
        "Suspension spring stiffness",
    ),
    parameter(
        "bs",
        vr::BS,
        "N.s/m",
        VEHICLE.bs,
        "Suspension damper coefficient",
    ),
    parameter("kt", vr::KT, "N/m", VEHICLE.kt, "Tire stiffness, > 0"),
    parameter("bt", vr::BT, "N.s/m", VEHICLE.bt, "Tire damping"),
    parameter(
        "g",
        vr::G,
        "m/s2",
        9.81,
        "Gravitational acceleration (0 allowed)",
    ),
    input(
        "zr",
        vr::ZR,
        "m",
        "Road height (absolute; the initial value is the equilibrium's road)",
    ),
    input(
        "F",
        vr::F,
        "N",
        "Actuator force: +F on the body, -F on the wheel",
    ),
    output(
        0,
        "zs",
        "m",
        &[],
        "Body displacement from the static equilibrium",
    ),
    output(
        1,
        "zu",
        "m",
        &[],
        "Wheel displacement from the static equilibrium",
    ),
    output(2, "zs_dot", "m/s", &[], "Body velocity"),
    output(
        3,
        "zu_dot",
        "m/s",
        ROAD,
        "Wheel velocity (a road jump applies the tire-damper impulse)",
    ),
    output(4, "zs_ddot", "m/s2", ROAD_AND_FORCE, "Body acceleration"),
    output(5, "zu_ddot", "m/s2", ROAD_AND_FORCE, "Wheel acceleration"),
    output(
        6,
        "susp_deflection",
        "m",
        &[],
        "Suspension deflection zs - zu from equilibrium",
    ),
    output(
        7,
        "tire_deflection",
        "m",
        ROAD,
        "Tire deflection zu - zr from equilibrium",
    ),
    output(
        8,
        "tire_force",
        "N",
        ROAD,
        "Road force on the wheel (0 when airborne)",
    ),
    output(
        9,
        "tire_force_raw",
        "N",
        ROAD,
        "Tire law kt*(zr-zu) + bt*(zr'-zu') before lift-off detection",
    ),
    output(
        10,
        "spring_force",
        "N",
        &[],
        "Spring force on the body (0 when unseated)",
    ),
    output(
        11,
        "spring_force_raw",
        "N",
        &[],
        "Spring law ks*(zu-zs) before lift detection",
    ),
    output(
        12,
        "damper_force",
        "N",
        ROAD,
        "Damper force on the body bs*(zu'-zs')",
    ),
    output(
        13,
        "airborne_time",
        "s",
        &[],
        "Time without tire contact since the start, from the event instants",
    ),
    boolean(
        "tire_liftoff",
        vr::TIRE_LIFTOFF,
        Causality::Parameter,
        Some(true),
        &[],
        "The road can only push: the wheel may leave the road",
    ),
    boolean(
        "spring_lift",
        vr::SPRING_LIFT,
        Causality::Parameter,
        Some(true),
        &[],
        "The spring can only push: it may leave its seat",
    ),
    boolean(
        "in_contact",
        vr::IN_CONTACT,
        Causality::Output,
        None,
        ROAD,
        "The tire touches the road",
    ),
    boolean(
        "spring_seated",
        vr::SPRING_SEATED,
        Causality::Output,
        None,
        &[],
        "The spring sits on its seat",
    ),
];

/// QuarterCar.fmu: parameters and inputs until initialisation, then the running plant.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct QuarterCar {
    params: Params,
    zr: f64,
    force: f64,
    running: Option<Running>,
}

/// The plant with its outputs at the current instant, evaluated at the first read after a
/// change and kept until the next one: a master reads many outputs per point and sets the
/// inputs one call at a time, so evaluating after every change would be wasted.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Running {
    plant: Plant,
    /// A cache, not state: a restored FMU state evaluates it again.
    #[serde(skip)]
    outputs: OnceCell<Outputs>,
}

impl Running {
    fn new(plant: Plant) -> Self {
        Running {
            plant,
            outputs: OnceCell::new(),
        }
    }

    fn outputs(&self) -> &Outputs {
        self.outputs.get_or_init(|| self.plant.outputs())
    }

    /// After any change of the plant.
    fn forget_outputs(&mut self) {
        self.outputs.take();
    }
}

fn real_output(r: u32) -> Option<RealOutput> {
    let n = r.checked_sub(vr::FIRST_OUTPUT)?;
    RealOutput::ALL.get(n as usize).copied()
}

impl QuarterCar {
    /// The parameters as set so far.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The running plant, for the tests that compare the FMU with the library.
    pub fn plant(&self) -> Option<&Plant> {
        self.running.as_ref().map(|r| &r.plant)
    }

    fn param_mut(p: &mut Params, r: u32) -> Option<&mut f64> {
        Some(match r {
            vr::MS => &mut p.vehicle.ms,
            vr::MU => &mut p.vehicle.mu,
            vr::KS => &mut p.vehicle.ks,
            vr::BS => &mut p.vehicle.bs,
            vr::KT => &mut p.vehicle.kt,
            vr::BT => &mut p.vehicle.bt,
            vr::G => &mut p.g,
            _ => return None,
        })
    }

    /// A plant at rest on the current road, for outputs read during initialisation.
    fn at_rest(&self) -> ModelResult<Plant> {
        let mut plant = Plant::new(self.params.clone(), self.zr).map_err(ModelError::invalid)?;
        plant.set_force(self.force).map_err(ModelError::invalid)?;
        Ok(plant)
    }

    fn outputs(&self) -> ModelResult<Outputs> {
        match &self.running {
            Some(running) => Ok(*running.outputs()),
            None => self.outputs_at_rest(),
        }
    }

    /// Out of line: a plant is large (its propagator tables), and a caller that inlined this
    /// would reserve its stack frame, and touch it page by page, on every read.
    #[cold]
    #[inline(never)]
    fn outputs_at_rest(&self) -> ModelResult<Outputs> {
        Ok(self.at_rest()?.outputs())
    }
}

impl Model for QuarterCar {
    const INFO: ModelInfo = ModelInfo {
        model_name: "QuarterCar",
        model_identifier: "QuarterCar",
        description: "2-DOF quarter car (sprung mass ms, unsprung mass mu, spring ks, damper bs, tire kt, bt) \
                      with an actuator force F between the masses, z upward. Linear, or with tire lift-off \
                      and spring lift (tire_liftoff, spring_lift). Integrated exactly between events \
                      (matrix exponential per contact mode); lift-off, touchdown, unseat and re-seat are \
                      located inside the communication step.",
        author: "qcar project",
        version: env!("CARGO_PKG_VERSION"),
        copyright: "",
        license: "MIT OR Apache-2.0",
        capabilities: Capabilities {
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: true,
            max_output_derivative_order: 0,
            provides_directional_derivative: true,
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
        // Outputs first, read in place: they are what a master reads at every step.
        if let (Some(output), Some(running)) = (real_output(r), &self.running) {
            return Ok(running.outputs().get(output));
        }
        let mut params = self.params.clone();
        if let Some(value) = Self::param_mut(&mut params, r) {
            return Ok(*value);
        }
        match r {
            vr::ZR => Ok(self.zr),
            vr::F => Ok(self.force),
            _ => {
                let output = real_output(r)
                    .ok_or_else(|| ModelError::invalid(format!("no Real variable {r}")))?;
                Ok(self.outputs()?.get(output))
            }
        }
    }

    /// A master's read of a running plant's outputs, all from one evaluation.
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> ModelResult<()> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            *slot = match (real_output(*vr), &self.running) {
                (Some(output), Some(running)) => running.outputs().get(output),
                _ => self.get_real(*vr)?,
            };
        }
        Ok(())
    }

    fn set_real(&mut self, r: u32, value: f64) -> ModelResult<()> {
        if let Some(slot) = Self::param_mut(&mut self.params, r) {
            *slot = value;
            return Ok(());
        }
        if let Some(running) = &mut self.running {
            match r {
                vr::ZR => running.plant.set_road(value).map_err(ModelError::invalid)?,
                vr::F => running
                    .plant
                    .set_force(value)
                    .map_err(ModelError::invalid)?,
                _ => return Err(ModelError::invalid(format!("no Real input {r}"))),
            }
            running.forget_outputs();
        }
        match r {
            vr::ZR => self.zr = value,
            vr::F => self.force = value,
            _ => return Err(ModelError::invalid(format!("no Real input {r}"))),
        }
        Ok(())
    }

    fn get_boolean(&self, r: u32) -> ModelResult<bool> {
        match r {
            vr::TIRE_LIFTOFF => Ok(self.params.tire_liftoff),
            vr::SPRING_LIFT => Ok(self.params.spring_lift),
            vr::IN_CONTACT => Ok(self.outputs()?.in_contact),
            vr::SPRING_SEATED => Ok(self.outputs()?.spring_seated),
            _ => Err(ModelError::invalid(format!("no Boolean variable {r}"))),
        }
    }

    fn set_boolean(&mut self, r: u32, value: bool) -> ModelResult<()> {
        match r {
            vr::TIRE_LIFTOFF => self.params.tire_liftoff = value,
            vr::SPRING_LIFT => self.params.spring_lift = value,
            _ => return Err(ModelError::invalid(format!("no Boolean parameter {r}"))),
        }
        Ok(())
    }

    fn initialize(&mut self, start_time: f64, log: &Log) -> ModelResult<()> {
        let mut plant =
            Plant::new_at(self.params.clone(), self.zr, start_time).map_err(ModelError::invalid)?;
        plant.set_force(self.force).map_err(ModelError::invalid)?;
        let (zs0, zu0, zr0) = plant.equilibrium();
        log.event(&format!(
            "static equilibrium: zs0 = {zs0} m, zu0 = {zu0} m on zr0 = {zr0} m"
        ));
        self.running = Some(Running::new(plant));
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64, log: &Log) -> ModelResult<()> {
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| ModelError::invalid("the plant is not initialised"))?;
        // On an error the plant is left as it was, so nothing needs undoing here.
        let result = if log.is_enabled(Category::Events) {
            running
                .plant
                .step_with(step, |event| log.event(&format!("{event:?}")))
        } else {
            running.plant.step(step)
        };
        match result {
            Ok(_) => {
                running.forget_outputs();
                Ok(())
            }
            Err(error @ StepError::Chattering { .. }) => {
                Err(ModelError::Discard(error.to_string()))
            }
            Err(error) => Err(ModelError::invalid(error)),
        }
    }

    fn set_input_derivative(&mut self, r: u32, order: i32, value: f64) -> ModelResult<()> {
        let running = self.running.as_mut().ok_or_else(|| {
            ModelError::invalid(
                "input derivatives are set at communication points, after initialisation",
            )
        })?;
        let input = match r {
            vr::ZR => Input::Road,
            vr::F => Input::Force,
            _ => return Err(ModelError::invalid(format!("no Real input {r}"))),
        };
        let order = u32::try_from(order).map_err(ModelError::invalid)?;
        running
            .plant
            .set_input_derivative(input, order, value)
            .map_err(ModelError::invalid)?;
        running.forget_outputs();
        Ok(())
    }

    fn partial_derivative(&self, unknown: u32, known: u32) -> ModelResult<f64> {
        let output = real_output(unknown)
            .ok_or_else(|| ModelError::invalid(format!("variable {unknown} is not an output")))?;
        let wrt = match known {
            vr::ZR => Wrt::Road,
            vr::F => Wrt::Force,
            _ => {
                return Err(ModelError::invalid(format!(
                    "variable {known} is not an input"
                )));
            }
        };
        match &self.running {
            Some(running) => Ok(running.plant.partial(output, wrt)),
            None => Ok(self.at_rest()?.partial(output, wrt)),
        }
    }
}
