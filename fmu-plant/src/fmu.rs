//! The plant's face as an FMU: its variables, each declared once with the field it is bound to,
//! and the [`Model`] that runs them. The physics lives in [`crate::model`].

use crate::model::{Input, Outputs, Params, Plant, RealOutput, StepError, Vehicle, Wrt};
use fmi_export::logging::Category;
use fmi_export::variables::{Access, Boolean, Kind, Real, count, table};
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
        "Tire deflection zu - zr from equilibrium",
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
        "Tire law kt*(zr-zu) + bt*(zr'-zu') before lift-off detection",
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

const PARTS: &[&[V]] = &[PARAMETERS, INPUTS, OUTPUTS];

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
