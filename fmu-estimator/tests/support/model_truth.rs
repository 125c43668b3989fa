//! A truth that obeys the filter's own linear model exactly: simulated from its exact
//! discretisation (x+ = Ad x + w, cov w = Qd; y = C x + v, cov v = R) with independent Gaussian
//! draws, starting where the filter believes it does (at rest, the biases drawn from P0).

use engine::sensors::standard_normal;
use fmu_estimator::model::discrete::Discrete;
use fmu_estimator::model::linear::Continuous;
use fmu_estimator::model::{Estimator, EstimatorParams, Matrix, Measurement, Vector};
use nalgebra::SymmetricEigen;

/// A square root of a symmetric positive semi-definite matrix (eigenvalues clamped at 0).
pub fn sqrt_psd(m: &Matrix) -> Matrix {
    let e = SymmetricEigen::new(*m);
    let d = e.eigenvalues.map(|v| v.max(0.0).sqrt());
    e.eigenvectors * Matrix::from_diagonal(&d) * e.eigenvectors.transpose()
}

pub struct ModelTruth {
    /// The true state.
    pub x: Vector,
    model: Continuous,
    discrete: Discrete,
    q_sqrt: Matrix,
    sigmas: [f64; 3],
    seed: u64,
    draws: u64,
}

impl ModelTruth {
    pub fn new(params: &EstimatorParams, h: f64, seed: u64) -> Self {
        let model = Continuous::new(params);
        let discrete = Discrete::new(&model, h);
        let n = &params.noise;
        let mut truth = Self {
            x: Vector::zeros(),
            q_sqrt: sqrt_psd(&discrete.qd),
            model,
            discrete,
            sigmas: [n.sigma_zs_ddot, n.sigma_zu_ddot, n.sigma_susp_deflection],
            seed,
            draws: 0,
        };
        let p0_sqrt = sqrt_psd(&Estimator::initial_covariance(params));
        truth.x = p0_sqrt * truth.normals();
        truth
    }

    fn draw(&mut self) -> f64 {
        self.draws += 1;
        standard_normal(self.seed, 0, self.draws)
    }

    fn normals(&mut self) -> Vector {
        Vector::from_fn(|_, _| self.draw())
    }

    /// What the car's sensors read now: C x plus their white noise.
    pub fn measure(&mut self) -> Measurement {
        let y = self.model.c * self.x;
        Measurement {
            zs_ddot: y[0] + self.sigmas[0] * self.draw(),
            zu_ddot: y[1] + self.sigmas[1] * self.draw(),
            susp_deflection: y[2] + self.sigmas[2] * self.draw(),
            force: 0.0,
        }
    }

    /// One step of the model.
    pub fn advance(&mut self) {
        let w = self.q_sqrt * self.normals();
        self.x = self.discrete.ad * self.x + w;
    }
}
