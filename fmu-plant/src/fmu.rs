//! The plant's face as an FMU: its variables, each declared once with the field it is bound to,
//! and the [`Model`] that runs them. The physics lives in [`crate::model`].

use crate::model::{
    ActuatorModel, Input, Outputs, Params, Plant, RealOutput, Rig, StepError, Vehicle, Wrt,
};
use fmi_export::logging::Category;
use fmi_export::variables::{
    Access, Boolean, Enumeration, EnumerationItem, EnumerationType, Kind, Real, count, table,
};
use fmi_export::{
    Capabilities, DefaultExperiment, Log, Model, ModelError, ModelInfo, ModelResult, Variable,
    field,
};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;

type V = Variable<QuarterCar>;

/// The default car, whose values are the parameters' start values.
const VEHICLE: Vehicle = Vehicle::DEFAULT;

const ZR: &str = Input::Road.name();
const F: &str = Input::Force.name();

/// A road jump moves zu' at once (the tire-damper impulse), so everything that reads zu'
/// depends on zr at the same instant, as do the tire laws.
const ROAD: &[&str] = &[ZR];
const ROAD_AND_FORCE: &[&str] = &[ZR, F];

const PARAMETERS: &[V] = &[
    V::parameter(
        "ms",
        "Sprung (body) mass, > 0",
        Kind::Real(
            Real::unit("kg").start(VEHICLE.ms).min(0.0),
            field!(params.vehicle.ms),
        ),
    ),
    V::parameter(
        "mu",
        "Unsprung (wheel) mass, > 0",
        Kind::Real(
            Real::unit("kg").start(VEHICLE.mu).min(0.0),
            field!(params.vehicle.mu),
        ),
    ),
    V::parameter(
        "ks",
        "Suspension spring stiffness",
        Kind::Real(
            Real::unit("N/m").start(VEHICLE.ks).min(0.0),
            field!(params.vehicle.ks),
        ),
    ),
    V::parameter(
        "bs",
        "Suspension damper coefficient",
        Kind::Real(
            Real::unit("N.s/m").start(VEHICLE.bs).min(0.0),
            field!(params.vehicle.bs),
        ),
    ),
    V::parameter(
        "kt",
        "Tire stiffness, > 0",
        Kind::Real(
            Real::unit("N/m").start(VEHICLE.kt).min(0.0),
            field!(params.vehicle.kt),
        ),
    ),
    V::parameter(
        "bt",
        "Tire damping",
        Kind::Real(
            Real::unit("N.s/m").start(VEHICLE.bt).min(0.0),
            field!(params.vehicle.bt),
        ),
    ),
    V::parameter(
        "g",
        "Gravitational acceleration (0 allowed)",
        Kind::Real(Real::unit("m/s2").start(9.81).min(0.0), field!(params.g)),
    ),
    V::parameter(
        "tire_liftoff",
        "The road can only push: the wheel may leave the road",
        Kind::Boolean(Boolean { start: Some(true) }, field!(params.tire_liftoff)),
    ),
    V::parameter(
        "spring_lift",
        "The spring can only push: it may leave its seat",
        Kind::Boolean(Boolean { start: Some(true) }, field!(params.spring_lift)),
    ),
];

const INPUTS: &[V] = &[
    V::input(
        ZR,
        "Road height (absolute; the initial value is the equilibrium's road)",
        Kind::Real(
            Real::unit("m").start(0.0),
            Access::read_write(|q| Ok(q.zr), |q, zr| q.set_input(Input::Road, zr)),
        ),
    ),
    V::input(
        F,
        "Actuator force: +F on the body, -F on the wheel",
        Kind::Real(
            Real::unit("N").start(0.0),
            Access::read_write(|q| Ok(q.force), |q, f| q.set_input(Input::Force, f)),
        ),
    ),
];

const OUTPUTS: &[V] = &[
    V::output(
        RealOutput::Zs.name(),
        "Body displacement from the static equilibrium",
        &[],
        Kind::Real(Real::unit("m"), Access::read(|q| q.output(RealOutput::Zs))),
    ),
    V::output(
        RealOutput::Zu.name(),
        "Wheel displacement from the static equilibrium",
        &[],
        Kind::Real(Real::unit("m"), Access::read(|q| q.output(RealOutput::Zu))),
    ),
    V::output(
        RealOutput::ZsDot.name(),
        "Body velocity",
        &[],
        Kind::Real(
            Real::unit("m/s"),
            Access::read(|q| q.output(RealOutput::ZsDot)),
        ),
    ),
    V::output(
        RealOutput::ZuDot.name(),
        "Wheel velocity (a road jump applies the tire-damper impulse)",
        ROAD,
        Kind::Real(
            Real::unit("m/s"),
            Access::read(|q| q.output(RealOutput::ZuDot)),
        ),
    ),
    V::output(
        RealOutput::ZsDdot.name(),
        "Body acceleration",
        ROAD_AND_FORCE,
        Kind::Real(
            Real::unit("m/s2"),
            Access::read(|q| q.output(RealOutput::ZsDdot)),
        ),
    ),
    V::output(
        RealOutput::ZuDdot.name(),
        "Wheel acceleration",
        ROAD_AND_FORCE,
        Kind::Real(
            Real::unit("m/s2"),
            Access::read(|q| q.output(RealOutput::ZuDdot)),
        ),
    ),
    V::output(
        RealOutput::SuspDeflection.name(),
        "Suspension deflection zs - zu from equilibrium",
        &[],
        Kind::Real(
            Real::unit("m"),
            Access::read(|q| q.output(RealOutput::SuspDeflection)),
        ),
    ),
    V::output(
        RealOutput::TireDeflection.name(),
        "Tire deflection zu - zr from equilibrium (zu - pan_position on the hydraulic pan)",
        ROAD,
        Kind::Real(
            Real::unit("m"),
            Access::read(|q| q.output(RealOutput::TireDeflection)),
        ),
    ),
    V::output(
        RealOutput::TireForce.name(),
        "Road force on the wheel (0 when airborne)",
        ROAD,
        Kind::Real(
            Real::unit("N"),
            Access::read(|q| q.output(RealOutput::TireForce)),
        ),
    ),
    V::output(
        RealOutput::TireForceRaw.name(),
        "Tire law kt*(zr-zu) + bt*(zr'-zu') before lift-off detection (the pan's height and \
         velocity for zr, zr' on the hydraulic pan)",
        ROAD,
        Kind::Real(
            Real::unit("N"),
            Access::read(|q| q.output(RealOutput::TireForceRaw)),
        ),
    ),
    V::output(
        RealOutput::SpringForce.name(),
        "Spring force on the body (0 when unseated)",
        &[],
        Kind::Real(
            Real::unit("N"),
            Access::read(|q| q.output(RealOutput::SpringForce)),
        ),
    ),
    V::output(
        RealOutput::SpringForceRaw.name(),
        "Spring law ks*(zu-zs) before lift detection",
        &[],
        Kind::Real(
            Real::unit("N"),
            Access::read(|q| q.output(RealOutput::SpringForceRaw)),
        ),
    ),
    V::output(
        RealOutput::DamperForce.name(),
        "Damper force on the body bs*(zu'-zs')",
        ROAD,
        Kind::Real(
            Real::unit("N"),
            Access::read(|q| q.output(RealOutput::DamperForce)),
        ),
    ),
    V::output(
        RealOutput::AirborneTime.name(),
        "Time without tire contact since the start, from the event instants",
        &[],
        Kind::Real(
            Real::unit("s"),
            Access::read(|q| q.output(RealOutput::AirborneTime)),
        ),
    ),
    V::output(
        "in_contact",
        "The tire touches the road",
        ROAD,
        Kind::Boolean(
            Boolean { start: None },
            Access::read(|q| Ok(q.outputs()?.in_contact)),
        ),
    ),
    V::output(
        "spring_seated",
        "The spring sits on its seat",
        &[],
        Kind::Boolean(
            Boolean { start: None },
            Access::read(|q| Ok(q.outputs()?.spring_seated)),
        ),
    ),
];

/// The `actuator` and `road_actuator` enumeration, one item per cylinder model.
pub const ACTUATOR_MODEL: EnumerationType = EnumerationType {
    name: "ActuatorModel",
    description: "How a cylinder of the rig is modelled",
    items: &[
        EnumerationItem {
            name: ActuatorModel::Ideal.name(),
            value: ActuatorModel::Ideal.fmi_value(),
            description: "Ideal source: the force (the pan) is the command at every instant",
        },
        EnumerationItem {
            name: ActuatorModel::Hydraulic.name(),
            value: ActuatorModel::Hydraulic.fmi_value(),
            description: "Hydraulic servo: first-order lag towards the command, clipped to \
                          the cylinder's limit, with a rate limit",
        },
    ],
};

const RIG: Rig = Rig::DEFAULT;

/// The virtual rig (`model::rig`), declared after the car's variables: within each causality
/// the rig's come last (its outputs after the car's, in [`RealOutput::ALL`] order). Its
/// parameters still shift the value references of the inputs and outputs, and so the GUID, as
/// any change of the interface does.
const RIG_VARIABLES: &[V] = &[
    V::parameter(
        "actuator",
        "Suspension actuator: ideal (the force is F) or the rig's hydraulic cylinder (lag \
         actuator_tau, force limit supply_pressure*piston_area, rate limit actuator_rate_max)",
        Kind::Enumeration(
            Enumeration {
                declared_type: &ACTUATOR_MODEL,
                start: Some(ActuatorModel::Ideal.fmi_value()),
            },
            Access::read_write(
                |q| Ok(q.params.actuator.fmi_value()),
                |q, v| set_model(&mut q.params.actuator, "actuator", v),
            ),
        ),
    ),
    V::parameter(
        "road_actuator",
        "Road: ideal (the tire stands on zr) or the rig's hydraulic wheel pan (lag road_tau, \
         stroke road_stroke about the initial road height, velocity limit road_velocity_max)",
        Kind::Enumeration(
            Enumeration {
                declared_type: &ACTUATOR_MODEL,
                start: Some(ActuatorModel::Ideal.fmi_value()),
            },
            Access::read_write(
                |q| Ok(q.params.road_actuator.fmi_value()),
                |q, v| set_model(&mut q.params.road_actuator, "road_actuator", v),
            ),
        ),
    ),
    V::parameter(
        "supply_pressure",
        "Hydraulic supply pressure of both cylinders, > 0 (2000 psi, the thesis's pump unit)",
        Kind::Real(
            Real::unit("Pa").start(RIG.supply_pressure).min(0.0),
            field!(params.rig.supply_pressure),
        ),
    ),
    V::parameter(
        "piston_area",
        "Effective piston area of the actuator, > 0; force limit = supply_pressure*piston_area \
         (3.35e-4 m2, the Alleyne-Hedrick rig's: 4.62 kN)",
        Kind::Real(
            Real::unit("m2").start(RIG.piston_area).min(0.0),
            field!(params.rig.piston_area),
        ),
    ),
    V::parameter(
        "actuator_tau",
        "Servo-valve time constant of the actuator, > 0 (1/30 s, a 4.8 Hz corner)",
        Kind::Real(
            Real::unit("s").start(RIG.actuator_tau).min(0.0),
            field!(params.rig.actuator_tau),
        ),
    ),
    V::parameter(
        "actuator_rate_max",
        "Force rate limit of the actuator (the valve's flow), > 0, inf = none (assumed 100 kN/s)",
        Kind::Real(
            Real::unit("N/s").start(RIG.actuator_rate_max).min(0.0),
            field!(params.rig.actuator_rate_max),
        ),
    ),
    V::parameter(
        "road_tau",
        "Servo time constant of the road cylinder, > 0 (assumed the actuator's 1/30 s)",
        Kind::Real(
            Real::unit("s").start(RIG.road_tau).min(0.0),
            field!(params.rig.road_tau),
        ),
    ),
    V::parameter(
        "road_stroke",
        "Half stroke of the road cylinder: the pan stays within this of the initial road \
         height, > 0, inf = none (assumed 0.15 m)",
        Kind::Real(
            Real::unit("m").start(RIG.road_stroke).min(0.0),
            field!(params.rig.road_stroke),
        ),
    ),
    V::parameter(
        "road_velocity_max",
        "Velocity limit of the wheel pan (the valve's flow), > 0, inf = none (assumed 1 m/s)",
        Kind::Real(
            Real::unit("m/s").start(RIG.road_velocity_max).min(0.0),
            field!(params.rig.road_velocity_max),
        ),
    ),
    V::output(
        RealOutput::ActuatorForce.name(),
        "Force the actuator delivers, +on the body, -on the wheel (F when ideal)",
        &[F],
        Kind::Real(
            Real::unit("N"),
            Access::read(|q| q.output(RealOutput::ActuatorForce)),
        ),
    ),
    V::output(
        RealOutput::LoadPressure.name(),
        "Load pressure of the actuator, actuator_force/piston_area",
        &[F],
        Kind::Real(
            Real::unit("Pa"),
            Access::read(|q| q.output(RealOutput::LoadPressure)),
        ),
    ),
    V::output(
        RealOutput::PanPosition.name(),
        "Wheel pan (the surface under the tire) from mid-stroke = the initial road height \
         (zr - zr0 when the road is ideal)",
        ROAD,
        Kind::Real(
            Real::unit("m"),
            Access::read(|q| q.output(RealOutput::PanPosition)),
        ),
    ),
    V::output(
        RealOutput::PanVelocity.name(),
        "Velocity of the wheel pan (the road's held zr' when ideal)",
        ROAD,
        Kind::Real(
            Real::unit("m/s"),
            Access::read(|q| q.output(RealOutput::PanVelocity)),
        ),
    ),
];

/// Sets a cylinder's model from its enumeration value.
fn set_model(slot: &mut ActuatorModel, name: &str, value: i32) -> ModelResult<()> {
    *slot = ActuatorModel::from_fmi(value).ok_or_else(|| {
        ModelError::invalid(format!(
            "{name} = {value} is not an item of ActuatorModel (1 = ideal, 2 = hydraulic)"
        ))
    })?;
    Ok(())
}

const PARTS: &[&[V]] = &[PARAMETERS, INPUTS, OUTPUTS, RIG_VARIABLES];

/// Every variable of QuarterCar.fmu; start values equal [`Params::default`] (checked by a test).
pub const VARIABLES: [V; count(PARTS)] = table(PARTS);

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

impl QuarterCar {
    /// The parameters as set so far.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The running plant, for the tests that compare the FMU with the library.
    pub fn plant(&self) -> Option<&Plant> {
        self.running.as_ref().map(|r| &r.plant)
    }

    /// Sets an input: on the running plant (whose outputs then change), and as the value
    /// initialisation starts from.
    fn set_input(&mut self, input: Input, value: f64) -> ModelResult<()> {
        if let Some(running) = &mut self.running {
            match input {
                Input::Road => running.plant.set_road(value),
                Input::Force => running.plant.set_force(value),
            }
            .map_err(ModelError::invalid)?;
            running.forget_outputs();
        }
        match input {
            Input::Road => self.zr = value,
            Input::Force => self.force = value,
        }
        Ok(())
    }

    /// One Real output: in place from the running plant's evaluation, the read a master makes
    /// at every step; inlined into each output's binding.
    #[inline]
    fn output(&self, output: RealOutput) -> ModelResult<f64> {
        match &self.running {
            Some(running) => Ok(running.outputs().get(output)),
            None => Ok(self.outputs_at_rest()?.get(output)),
        }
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
                      located inside the communication step. Optionally the thesis's hydraulic rig \
                      (actuator, road_actuator = hydraulic): servo lags with force, rate, stroke and \
                      velocity limits, integrated with the same exactness.",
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
    const VARIABLES: &'static [Variable<Self>] = &VARIABLES;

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

    fn set_input_derivative(&mut self, input: &V, order: i32, value: f64) -> ModelResult<()> {
        let running = self.running.as_mut().ok_or_else(|| {
            ModelError::invalid(
                "input derivatives are set at communication points, after initialisation",
            )
        })?;
        let input = Input::from_name(input.name)
            .ok_or_else(|| ModelError::invalid(format!("{} is not an input", input.name)))?;
        let order = u32::try_from(order).map_err(ModelError::invalid)?;
        running
            .plant
            .set_input_derivative(input, order, value)
            .map_err(ModelError::invalid)?;
        running.forget_outputs();
        Ok(())
    }

    fn partial_derivative(&self, unknown: &V, known: &V) -> ModelResult<f64> {
        let output = RealOutput::from_name(unknown.name)
            .ok_or_else(|| ModelError::invalid(format!("{} is not an output", unknown.name)))?;
        let wrt = Input::from_name(known.name)
            .map(Wrt::from)
            .ok_or_else(|| ModelError::invalid(format!("{} is not an input", known.name)))?;
        match &self.running {
            Some(running) => Ok(running.plant.partial(output, wrt)),
            None => Ok(self.at_rest()?.partial(output, wrt)),
        }
    }
}
