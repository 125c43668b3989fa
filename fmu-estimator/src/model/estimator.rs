//! The Kalman filter with its fixed-lag smoother, one measurement per communication point.
//!
//! At a communication point t_n the estimator holds the prior (x̂_n|n-1, P_n|n-1) and the
//! measurement set for t_n. [`Estimator::estimate`] corrects the prior with it (the outputs at
//! t_n use the measurement at t_n: direct feedthrough); [`Estimator::step`] commits that
//! correction, refines the smoother's past samples, and predicts to t_n+1 with the exact
//! discretisation of the step. The run starts where the plant starts: at rest in the static
//! equilibrium on the road at t0, so the state starts at 0 with covariance 0 (but for the
//! sensors' biases, see [`Estimator::initial_covariance`]), and the road is relative to its
//! height at t0.

use nalgebra::Cholesky;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::discrete::Discrete;
use super::linear::Continuous;
use super::params::{EstimatorParams, ParamError};
use super::smoother::{MAX_LAG_STEPS, Sample, Smoother};
use super::state::{BIAS_DEFLECTION, BIAS_ZS_DDOT, BIAS_ZU_DDOT, ZR};
use super::{M, Matrix, MeasSquare, MeasVector, N, Vector};

/// What the car measures at a communication point, and the force it applied.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Body acceleration, m/s^2.
    pub zs_ddot: f64,
    /// Wheel acceleration, m/s^2.
    pub zu_ddot: f64,
    /// Suspension deflection zs - zu from the equilibrium, m.
    pub susp_deflection: f64,
    /// Actuator force (+F on the body), N; a known input.
    pub force: f64,
}

impl Measurement {
    fn y(&self) -> MeasVector {
        MeasVector::new(self.zs_ddot, self.zu_ddot, self.susp_deflection)
    }

    fn check(&self) -> Result<(), EstimatorError> {
        let values = [
            ("zs_ddot", self.zs_ddot),
            ("zu_ddot", self.zu_ddot),
            ("susp_deflection", self.susp_deflection),
            ("F", self.force),
        ];
        match values.iter().find(|(_, v)| !v.is_finite()) {
            Some(&(name, value)) => Err(EstimatorError::NotFinite { name, value }),
            None => Ok(()),
        }
    }
}

/// The estimate at a communication point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The corrected state, [`super::state`] order.
    pub x: Vector,
    /// Standard deviation of each state.
    pub sigma: Vector,
    /// The smoothed road: the time it is for (s), its height (m) and standard deviation (m).
    pub smoothed_time: f64,
    pub smoothed: f64,
    pub smoothed_sigma: f64,
    /// The normalized innovation squared, νᵀ S⁻¹ ν (chi-square with 3 degrees of freedom when
    /// the model holds).
    pub nis: f64,
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum EstimatorError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("input `{name}` = {value} must be finite")]
    NotFinite { name: &'static str, value: f64 },
    #[error("the step must be finite and > 0, not {0} s")]
    Step(f64),
    #[error(
        "smoother_lag = {lag} s is {steps} steps of {step} s; at most {MAX_LAG_STEPS} steps are kept"
    )]
    LagTooLong { lag: f64, step: f64, steps: f64 },
    #[error("the innovation covariance is not positive definite (the noise levels are too small?)")]
    Singular,
    #[error("restored state: {0}")]
    State(String),
}

/// The correction at the present point, shared by the outputs and the step.
struct Correction {
    x: Vector,
    p: Matrix,
    k: nalgebra::SMatrix<f64, N, M>,
    /// ν and S⁻¹, what the smoother needs.
    innovation: MeasVector,
    s_inv: MeasSquare,
    nis: f64,
}

/// The filter and smoother.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Saved", into = "Saved")]
pub struct Estimator {
    params: EstimatorParams,
    /// The present communication point, s.
    time: f64,
    prior_x: Vector,
    prior_p: Matrix,
    measurement: Measurement,
    smoother: Smoother,
    /// Derived from the parameters, rebuilt after a restore or a change of speed.
    model: Continuous,
    /// The discretisation of the last step length (its bits), rebuilt when it changes.
    discrete: Option<(u64, Discrete)>,
}

impl Estimator {
    /// An estimator starting at `start_time`, at rest on the road's height at that time.
    pub fn new(params: EstimatorParams, start_time: f64) -> Result<Self, EstimatorError> {
        params.validate()?;
        if !start_time.is_finite() {
            return Err(EstimatorError::NotFinite {
                name: "start time",
                value: start_time,
            });
        }
        Ok(Self {
            model: Continuous::new(&params),
            params,
            time: start_time,
            prior_x: Vector::zeros(),
            prior_p: Self::initial_covariance(&params),
            measurement: Measurement::default(),
            smoother: Smoother::default(),
            discrete: None,
        })
    }

    /// The covariance at the start: the car at rest in its equilibrium (0), the biases
    /// unknown (`sigma_bias_*`).
    pub fn initial_covariance(params: &EstimatorParams) -> Matrix {
        let mut p = Matrix::zeros();
        let n = &params.noise;
        p[(BIAS_ZS_DDOT, BIAS_ZS_DDOT)] = n.sigma_bias_acc.powi(2);
        p[(BIAS_ZU_DDOT, BIAS_ZU_DDOT)] = n.sigma_bias_acc.powi(2);
        p[(BIAS_DEFLECTION, BIAS_DEFLECTION)] = n.sigma_bias_deflection.powi(2);
        p
    }

    pub fn params(&self) -> &EstimatorParams {
        &self.params
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The prior of the present point (x̂_n|n-1, P_n|n-1).
    pub fn prior(&self) -> (&Vector, &Matrix) {
        (&self.prior_x, &self.prior_p)
    }

    /// The measurement of the present point.
    pub fn set_measurement(&mut self, measurement: Measurement) -> Result<(), EstimatorError> {
        measurement.check()?;
        self.measurement = measurement;
        Ok(())
    }

    pub fn measurement(&self) -> &Measurement {
        &self.measurement
    }

    /// Changes the speed while running (the road model scales with it).
    pub fn set_speed(&mut self, speed: f64) -> Result<(), EstimatorError> {
        let mut params = self.params;
        params.road.speed = speed;
        params.validate()?;
        self.params = params;
        self.model = Continuous::new(&params);
        self.discrete = None;
        Ok(())
    }

    fn r(&self) -> MeasSquare {
        let n = &self.params.noise;
        MeasSquare::from_diagonal(&MeasVector::new(
            n.sigma_zs_ddot.powi(2),
            n.sigma_zu_ddot.powi(2),
            n.sigma_susp_deflection.powi(2),
        ))
    }

    fn correction(&self) -> Result<Correction, EstimatorError> {
        let (c, d) = (&self.model.c, &self.model.d);
        let (x, p) = (&self.prior_x, &self.prior_p);
        let innovation = self.measurement.y() - c * x - d * self.measurement.force;
        let r = self.r();
        let s = c * p * c.transpose() + r;
        let s_inv = Cholesky::new(s).ok_or(EstimatorError::Singular)?.inverse();
        let nis = innovation.dot(&(s_inv * innovation));
        let k = p * c.transpose() * s_inv;
        let i_kc = Matrix::identity() - k * c;
        let p_post = i_kc * p * i_kc.transpose() + k * r * k.transpose();
        Ok(Correction {
            x: x + k * innovation,
            p: (p_post + p_post.transpose()) * 0.5,
            k,
            innovation,
            s_inv,
            nis,
        })
    }

    /// The estimate at the present point, with its measurement.
    pub fn estimate(&self) -> Result<Estimate, EstimatorError> {
        let corr = self.correction()?;
        let sigma = corr.p.diagonal().map(|v| v.max(0.0).sqrt());
        let (smoothed_time, smoothed, var) = match self.smoother.lag_steps {
            Some(0) => None,
            _ => self.smoother.report(),
        }
        .unwrap_or((self.time, corr.x[ZR], corr.p[(ZR, ZR)]));
        Ok(Estimate {
            x: corr.x,
            sigma,
            smoothed_time,
            smoothed,
            smoothed_sigma: var.max(0.0).sqrt(),
            nis: corr.nis,
        })
    }

    /// Commits the present measurement and predicts to `time + h`. On an error nothing changes.
    pub fn step(&mut self, h: f64) -> Result<(), EstimatorError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(EstimatorError::Step(h));
        }
        let lag_steps = match self.smoother.lag_steps {
            Some(steps) => steps,
            None => self.lag_steps(h)?,
        };
        let corr = self.correction()?;
        let discrete = self.discrete(h).clone();
        self.smoother.lag_steps = Some(lag_steps);
        if lag_steps > 0 {
            let present = Sample {
                time: self.time,
                zr: self.prior_x[ZR],
                filtered: (corr.x[ZR], corr.p[(ZR, ZR)]),
                p_row: self.prior_p.column(ZR).into(),
                nu: corr.innovation.into(),
                s_inv: corr.s_inv.into(),
                gain: corr.k.into(),
                transition: 0,
            };
            self.smoother.absorb(present, &discrete.ad, &self.model.c);
        }
        self.prior_x = discrete.ad * corr.x + discrete.bd * self.measurement.force;
        let p = discrete.ad * corr.p * discrete.ad.transpose() + discrete.qd;
        self.prior_p = (p + p.transpose()) * 0.5;
        self.time += h;
        Ok(())
    }

    fn lag_steps(&self, h: f64) -> Result<usize, EstimatorError> {
        let lag = self.params.smoother_lag;
        let steps = (lag / h).round();
        if steps > MAX_LAG_STEPS as f64 {
            return Err(EstimatorError::LagTooLong {
                lag,
                step: h,
                steps,
            });
        }
        Ok(steps as usize)
    }

    /// The discretisation over `h`, from the cache when `h` is the last step's length.
    pub fn discrete(&mut self, h: f64) -> &Discrete {
        let key = h.to_bits();
        if self.discrete.as_ref().is_none_or(|(k, _)| *k != key) {
            self.discrete = Some((key, Discrete::new(&self.model, h)));
        }
        match &self.discrete {
            Some((_, d)) => d,
            None => unreachable!("set above"),
        }
    }

    /// The continuous model the filter uses.
    pub fn model(&self) -> &Continuous {
        &self.model
    }

    /// The smoother's samples, oldest first.
    pub fn smoother(&self) -> &Smoother {
        &self.smoother
    }
}

/// The serialized form: plain arrays, checked on the way in.
#[derive(Serialize, Deserialize)]
struct Saved {
    params: EstimatorParams,
    time: f64,
    prior_x: [f64; N],
    prior_p: [[f64; N]; N],
    measurement: Measurement,
    smoother: Smoother,
}

impl From<Estimator> for Saved {
    fn from(e: Estimator) -> Self {
        Saved {
            params: e.params,
            time: e.time,
            prior_x: e.prior_x.into(),
            prior_p: e.prior_p.into(),
            measurement: e.measurement,
            smoother: e.smoother,
        }
    }
}

impl TryFrom<Saved> for Estimator {
    type Error = EstimatorError;

    fn try_from(s: Saved) -> Result<Self, EstimatorError> {
        let mut estimator = Estimator::new(s.params, s.time)?;
        estimator.set_measurement(s.measurement)?;
        let finite = s
            .prior_x
            .iter()
            .chain(s.prior_p.iter().flatten())
            .all(|v| v.is_finite());
        if !finite || !s.smoother.is_finite() {
            return Err(EstimatorError::State("a value is not finite".into()));
        }
        if !s.smoother.is_consistent() {
            return Err(EstimatorError::State(
                "the smoother's samples do not fit its lag".into(),
            ));
        }
        if s.smoother.held.len() > MAX_LAG_STEPS
            || s.smoother.lag_steps.is_some_and(|l| l > MAX_LAG_STEPS)
        {
            return Err(EstimatorError::State(
                "the smoother holds too many samples".into(),
            ));
        }
        estimator.prior_x = Vector::from(s.prior_x);
        estimator.prior_p = Matrix::from(s.prior_p);
        estimator.smoother = s.smoother;
        Ok(estimator)
    }
}
