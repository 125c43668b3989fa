//! The estimator's face as an FMU: its variables, each declared once with the field it is bound
//! to, and the [`Model`] that runs them. The estimation lives in [`crate::model`].

use std::cell::OnceCell;

use crate::model::state::{
    BIAS_DEFLECTION, BIAS_ZS_DDOT, BIAS_ZU_DDOT, ZR, ZR_DOT, ZS, ZS_DOT, ZU, ZU_DOT,
};
use crate::model::{Estimate, Estimator, EstimatorParams, Measurement, RoadClass};
use fmi_export::variables::{
    Access, Enumeration, EnumerationItem, EnumerationType, Kind, Real, count, table,
};
use fmi_export::{
    Capabilities, DefaultExperiment, Log, Model, ModelError, ModelInfo, ModelResult, Variable,
    field,
};
use serde::{Deserialize, Serialize};

type V = Variable<RoadEstimator>;

const DEFAULT: EstimatorParams = EstimatorParams::DEFAULT;

/// Every output depends on every input at the same instant: the estimate at t uses the
/// measurement at t.
const MEASURED: &[&str] = &["zs_ddot", "zu_ddot", "susp_deflection", "F"];

const fn class_item(class: RoadClass, description: &'static str) -> EnumerationItem {
    EnumerationItem {
        name: class.letter(),
        value: class as i32 + 1,
        description,
    }
}

/// The `road_class` parameter's type: ISO 8608 classes A = 1 ... H = 8.
pub const ROAD_CLASS_TYPE: EnumerationType = EnumerationType {
    name: "RoadClass",
    description: "ISO 8608 road class the filter's road model assumes",
    items: &[
        class_item(RoadClass::A, "Gd(n0) = 16e-6 m^3"),
        class_item(RoadClass::B, "Gd(n0) = 64e-6 m^3"),
        class_item(RoadClass::C, "Gd(n0) = 256e-6 m^3"),
        class_item(RoadClass::D, "Gd(n0) = 1024e-6 m^3"),
        class_item(RoadClass::E, "Gd(n0) = 4096e-6 m^3"),
        class_item(RoadClass::F, "Gd(n0) = 16384e-6 m^3"),
        class_item(RoadClass::G, "Gd(n0) = 65536e-6 m^3"),
        class_item(RoadClass::H, "Gd(n0) = 262144e-6 m^3"),
    ],
};

const VEHICLE: &[V] = &[
    V::parameter(
        "ms",
        "Sprung (body) mass the filter assumes, > 0",
        Kind::Real(
            Real::unit("kg").start(DEFAULT.vehicle.ms).min(0.0),
            field!(params.vehicle.ms),
        ),
    ),
    V::parameter(
        "mu",
        "Unsprung (wheel) mass, > 0",
        Kind::Real(
            Real::unit("kg").start(DEFAULT.vehicle.mu).min(0.0),
            field!(params.vehicle.mu),
        ),
    ),
    V::parameter(
        "ks",
        "Suspension spring stiffness",
        Kind::Real(
            Real::unit("N/m").start(DEFAULT.vehicle.ks).min(0.0),
            field!(params.vehicle.ks),
        ),
    ),
    V::parameter(
        "bs",
        "Suspension damper coefficient",
        Kind::Real(
            Real::unit("N.s/m").start(DEFAULT.vehicle.bs).min(0.0),
            field!(params.vehicle.bs),
        ),
    ),
    V::parameter(
        "kt",
        "Tire stiffness, > 0",
        Kind::Real(
            Real::unit("N/m").start(DEFAULT.vehicle.kt).min(0.0),
            field!(params.vehicle.kt),
        ),
    ),
    V::parameter(
        "bt",
        "Tire damping",
        Kind::Real(
            Real::unit("N.s/m").start(DEFAULT.vehicle.bt).min(0.0),
            field!(params.vehicle.bt),
        ),
    ),
];

const ROAD: &[V] = &[
    V::parameter(
        "road_class",
        "ISO 8608 class of the road model (its roughness Gd(n0))",
        Kind::Enumeration(
            Enumeration {
                declared_type: &ROAD_CLASS_TYPE,
                start: Some(RoadClass::C as i32 + 1),
            },
            Access::read_write(
                |e| Ok(e.params.road.class.fmi_value()),
                |e, value| {
                    e.params.road.class = RoadClass::from_fmi(value).ok_or_else(|| {
                        ModelError::invalid(format!("road_class = {value} is not 1 (A) to 8 (H)"))
                    })?;
                    Ok(())
                },
            ),
        ),
    ),
    V::tunable(
        "speed",
        "Driving speed, > 0: the road model's time scale (tunable while running)",
        Kind::Real(
            Real::unit("m/s").start(DEFAULT.road.speed).min(0.0),
            Access::read_write(|e| Ok(e.params.road.speed), RoadEstimator::set_speed),
        ),
    ),
    V::parameter(
        "n_min",
        "Lower end of the road model's band (ISO 8608: 0.011), cycles/m",
        Kind::Real(
            Real::unit("1/m").start(DEFAULT.road.n_min).min(0.0),
            field!(params.road.n_min),
        ),
    ),
    V::parameter(
        "n_max",
        "Upper end of the road model's band (ISO 8608: 2.83), cycles/m",
        Kind::Real(
            Real::unit("1/m").start(DEFAULT.road.n_max).min(0.0),
            field!(params.road.n_max),
        ),
    ),
];

const NOISE: &[V] = &[
    V::parameter(
        "sigma_zs_ddot",
        "Noise of one body-acceleration sample (standard deviation), > 0",
        Kind::Real(
            Real::unit("m/s2")
                .start(DEFAULT.noise.sigma_zs_ddot)
                .min(0.0),
            field!(params.noise.sigma_zs_ddot),
        ),
    ),
    V::parameter(
        "sigma_zu_ddot",
        "Noise of one wheel-acceleration sample (standard deviation), > 0",
        Kind::Real(
            Real::unit("m/s2")
                .start(DEFAULT.noise.sigma_zu_ddot)
                .min(0.0),
            field!(params.noise.sigma_zu_ddot),
        ),
    ),
    V::parameter(
        "sigma_susp_deflection",
        "Noise of one suspension-deflection sample (standard deviation), > 0",
        Kind::Real(
            Real::unit("m")
                .start(DEFAULT.noise.sigma_susp_deflection)
                .min(0.0),
            field!(params.noise.sigma_susp_deflection),
        ),
    ),
    V::parameter(
        "sigma_force",
        "Standard deviation of the unexplained force on the body (and on the wheel): model error",
        Kind::Real(
            Real::unit("N").start(DEFAULT.noise.sigma_force).min(0.0),
            field!(params.noise.sigma_force),
        ),
    ),
    V::parameter(
        "tau_force",
        "Correlation time of the unexplained forces, > 0",
        Kind::Real(
            Real::unit("s").start(DEFAULT.noise.tau_force).min(0.0),
            field!(params.noise.tau_force),
        ),
    ),
    V::parameter(
        "sigma_bias_acc",
        "Standard deviation of each accelerometer's bias before the run (estimated as a state)",
        Kind::Real(
            Real::unit("m/s2")
                .start(DEFAULT.noise.sigma_bias_acc)
                .min(0.0),
            field!(params.noise.sigma_bias_acc),
        ),
    ),
    V::parameter(
        "sigma_bias_deflection",
        "Standard deviation of the ride-height sensor's bias before the run (estimated as a state)",
        Kind::Real(
            Real::unit("m")
                .start(DEFAULT.noise.sigma_bias_deflection)
                .min(0.0),
            field!(params.noise.sigma_bias_deflection),
        ),
    ),
    V::parameter(
        "smoother_lag",
        "How far behind the present zr_smoothed is (rounded to whole steps of the first step)",
        Kind::Real(
            Real::unit("s").start(DEFAULT.smoother_lag).min(0.0),
            field!(params.smoother_lag),
        ),
    ),
];

const INPUTS: &[V] = &[
    V::input(
        "zs_ddot",
        "Measured body acceleration",
        Kind::Real(Real::unit("m/s2").start(0.0), field!(inputs.zs_ddot)),
    ),
    V::input(
        "zu_ddot",
        "Measured wheel acceleration",
        Kind::Real(Real::unit("m/s2").start(0.0), field!(inputs.zu_ddot)),
    ),
    V::input(
        "susp_deflection",
        "Measured suspension deflection zs - zu from the equilibrium",
        Kind::Real(Real::unit("m").start(0.0), field!(inputs.susp_deflection)),
    ),
    V::input(
        "F",
        "Actuator force (+F on the body, -F on the wheel); 0 for a passive car",
        Kind::Real(Real::unit("N").start(0.0), field!(inputs.force)),
    ),
];

const OUTPUTS: &[V] = &[
    V::output(
        "zr_hat",
        "Estimated road height under the wheel, relative to the road at the start",
        MEASURED,
        Kind::Real(Real::unit("m"), Access::read(|e| e.with(|o| o.x[ZR]))),
    ),
    V::output(
        "zr_sigma",
        "Standard deviation of zr_hat",
        MEASURED,
        Kind::Real(Real::unit("m"), Access::read(|e| e.with(|o| o.sigma[ZR]))),
    ),
    V::output(
        "zr_dot_hat",
        "Estimated rate of the road height under the wheel",
        MEASURED,
        Kind::Real(Real::unit("m/s"), Access::read(|e| e.with(|o| o.x[ZR_DOT]))),
    ),
    V::output(
        "zs_hat",
        "Estimated body displacement from the equilibrium",
        MEASURED,
        Kind::Real(Real::unit("m"), Access::read(|e| e.with(|o| o.x[ZS]))),
    ),
    V::output(
        "zs_dot_hat",
        "Estimated body velocity",
        MEASURED,
        Kind::Real(Real::unit("m/s"), Access::read(|e| e.with(|o| o.x[ZS_DOT]))),
    ),
    V::output(
        "zu_hat",
        "Estimated wheel displacement from the equilibrium",
        MEASURED,
        Kind::Real(Real::unit("m"), Access::read(|e| e.with(|o| o.x[ZU]))),
    ),
    V::output(
        "zu_dot_hat",
        "Estimated wheel velocity",
        MEASURED,
        Kind::Real(Real::unit("m/s"), Access::read(|e| e.with(|o| o.x[ZU_DOT]))),
    ),
    V::output(
        "bias_zs_ddot_hat",
        "Estimated bias of the body accelerometer",
        MEASURED,
        Kind::Real(
            Real::unit("m/s2"),
            Access::read(|e| e.with(|o| o.x[BIAS_ZS_DDOT])),
        ),
    ),
    V::output(
        "bias_zu_ddot_hat",
        "Estimated bias of the wheel accelerometer",
        MEASURED,
        Kind::Real(
            Real::unit("m/s2"),
            Access::read(|e| e.with(|o| o.x[BIAS_ZU_DDOT])),
        ),
    ),
    V::output(
        "bias_susp_deflection_hat",
        "Estimated bias of the ride-height sensor",
        MEASURED,
        Kind::Real(
            Real::unit("m"),
            Access::read(|e| e.with(|o| o.x[BIAS_DEFLECTION])),
        ),
    ),
    V::output(
        "zr_smoothed",
        "Fixed-lag smoothed road height at zr_smoothed_time (smoother_lag before now)",
        MEASURED,
        Kind::Real(Real::unit("m"), Access::read(|e| e.with(|o| o.smoothed))),
    ),
    V::output(
        "zr_smoothed_sigma",
        "Standard deviation of zr_smoothed",
        MEASURED,
        Kind::Real(
            Real::unit("m"),
            Access::read(|e| e.with(|o| o.smoothed_sigma)),
        ),
    ),
    V::output(
        "zr_smoothed_time",
        "The time zr_smoothed is for: now - smoother_lag (the start time until then)",
        MEASURED,
        Kind::Real(
            Real::unit("s"),
            Access::read(|e| e.with(|o| o.smoothed_time)),
        ),
    ),
    V::output(
        "nis",
        "Normalized innovation squared (chi-square, 3 degrees of freedom, when the model holds)",
        MEASURED,
        Kind::Real(Real::unit(""), Access::read(|e| e.with(|o| o.nis))),
    ),
];

const PARTS: &[&[V]] = &[VEHICLE, ROAD, NOISE, INPUTS, OUTPUTS];

/// Every variable of RoadEstimator.fmu; start values equal [`EstimatorParams::DEFAULT`].
pub const VARIABLES: [V; count(PARTS)] = table(PARTS);

/// RoadEstimator.fmu: parameters and inputs until initialisation, then the running estimator.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RoadEstimator {
    params: EstimatorParams,
    inputs: Measurement,
    running: Option<Running>,
}

/// The estimator with its estimate at the present point, evaluated at the first read after a
/// change and kept until the next one.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Running {
    estimator: Estimator,
    /// A cache, not state.
    #[serde(skip)]
    estimate: OnceCell<Estimate>,
}

impl RoadEstimator {
    pub fn params(&self) -> &EstimatorParams {
        &self.params
    }

    pub fn estimator(&self) -> Option<&Estimator> {
        self.running.as_ref().map(|r| &r.estimator)
    }

    fn set_speed(&mut self, speed: f64) -> ModelResult<()> {
        if let Some(running) = &mut self.running {
            running
                .estimator
                .set_speed(speed)
                .map_err(ModelError::invalid)?;
            running.estimate.take();
        }
        self.params.road.speed = speed;
        Ok(())
    }

    /// One value of the estimate at the present point.
    fn with(&self, read: fn(&Estimate) -> f64) -> ModelResult<f64> {
        match &self.running {
            Some(running) => {
                if let Some(estimate) = running.estimate.get() {
                    return Ok(read(estimate));
                }
                let estimate = running.estimator.estimate().map_err(ModelError::invalid)?;
                Ok(read(running.estimate.get_or_init(|| estimate)))
            }
            None => Ok(read(&self.before_start()?)),
        }
    }

    /// The estimate a new estimator would give now, for outputs read before initialisation.
    #[cold]
    fn before_start(&self) -> ModelResult<Estimate> {
        let mut estimator = Estimator::new(self.params, 0.0).map_err(ModelError::invalid)?;
        estimator
            .set_measurement(self.inputs)
            .map_err(ModelError::invalid)?;
        estimator.estimate().map_err(ModelError::invalid)
    }
}

impl Model for RoadEstimator {
    const INFO: ModelInfo = ModelInfo {
        model_name: "RoadEstimator",
        model_identifier: "RoadEstimator",
        description: "Estimates the road height under the wheel from body and wheel acceleration and \
                      suspension deflection: a Kalman filter on the linear quarter car with the road as \
                      an augmented state (an ISO 8608 shaping filter at the driving speed), discretised \
                      exactly, and a fixed-lag smoother for the profile a car uploads.",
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

    fn after_set(&mut self) -> ModelResult<()> {
        let Some(running) = &mut self.running else {
            return Ok(());
        };
        if let Err(error) = running.estimator.set_measurement(self.inputs) {
            self.inputs = *running.estimator.measurement();
            return Err(ModelError::invalid(error));
        }
        running.estimate.take();
        Ok(())
    }

    fn initialize(&mut self, start_time: f64, log: &Log) -> ModelResult<()> {
        let mut estimator = Estimator::new(self.params, start_time).map_err(ModelError::invalid)?;
        estimator
            .set_measurement(self.inputs)
            .map_err(ModelError::invalid)?;
        let shaping = crate::model::shaping::Shaping::new(&self.params.road);
        log.event(&format!(
            "road model: class {}, {} m/s, corners {:.3} and {:.3} rad/s",
            self.params.road.class.letter(),
            self.params.road.speed,
            shaping.a,
            shaping.b
        ));
        self.running = Some(Running {
            estimator,
            estimate: OnceCell::new(),
        });
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64, _log: &Log) -> ModelResult<()> {
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| ModelError::invalid("the estimator is not initialised"))?;
        // On an error the estimator is left as it was.
        running.estimator.step(step).map_err(ModelError::invalid)?;
        running.estimate.take();
        Ok(())
    }
}
