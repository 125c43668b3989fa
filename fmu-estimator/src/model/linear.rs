//! The continuous model `x' = A x + B F + G w`, `y = C x + D F + v` (see [`super`]).

use nalgebra::{SMatrix, SVector};

use super::params::EstimatorParams;
use super::shaping::Shaping;
use super::state::{
    BIAS_DEFLECTION, BIAS_ZS_DDOT, BIAS_ZU_DDOT, FB, FW, ZR, ZR_DOT, ZS, ZS_DOT, ZU, ZU_DOT,
};
use super::{M, MeasMatrix, N};

/// The continuous model's matrices. `G w` has three white inputs: the road's and the two
/// model-error forces', so `Qc = G S Gᵀ` is diagonal in their rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuous {
    pub a: SMatrix<f64, N, N>,
    pub b: SVector<f64, N>,
    /// Intensity of the noise on the state derivatives, `G S Gᵀ`.
    pub qc: SMatrix<f64, N, N>,
    pub c: MeasMatrix,
    pub d: SVector<f64, M>,
}

impl Continuous {
    pub fn new(p: &EstimatorParams) -> Self {
        let fmu_plant::Vehicle {
            ms,
            mu,
            ks,
            bs,
            kt,
            bt,
        } = p.vehicle;
        let shaping = Shaping::new(&p.road);
        let mut a = SMatrix::<f64, N, N>::zeros();
        a[(ZS, ZS_DOT)] = 1.0;
        a[(ZU, ZU_DOT)] = 1.0;
        a[(ZR, ZR_DOT)] = 1.0;
        // Body: ks (zu - zs) + bs (zu' - zs').
        a[(ZS_DOT, ZS)] = -ks / ms;
        a[(ZS_DOT, ZS_DOT)] = -bs / ms;
        a[(ZS_DOT, ZU)] = ks / ms;
        a[(ZS_DOT, ZU_DOT)] = bs / ms;
        // Wheel: -ks (zu - zs) - bs (zu' - zs') + kt (zr - zu) + bt (zr' - zu').
        a[(ZU_DOT, ZS)] = ks / mu;
        a[(ZU_DOT, ZS_DOT)] = bs / mu;
        a[(ZU_DOT, ZU)] = -(ks + kt) / mu;
        a[(ZU_DOT, ZU_DOT)] = -(bs + bt) / mu;
        a[(ZU_DOT, ZR)] = kt / mu;
        a[(ZU_DOT, ZR_DOT)] = bt / mu;
        // The forces the model does not explain, and their Gauss-Markov dynamics.
        a[(ZS_DOT, FB)] = 1.0 / ms;
        a[(ZU_DOT, FW)] = 1.0 / mu;
        let tau = p.noise.tau_force;
        a[(FB, FB)] = -1.0 / tau;
        a[(FW, FW)] = -1.0 / tau;
        // Road: zr'' = -(a + b) zr' - a b zr + c w.
        a[(ZR_DOT, ZR)] = -shaping.a * shaping.b;
        a[(ZR_DOT, ZR_DOT)] = -(shaping.a + shaping.b);

        let mut b = SVector::<f64, N>::zeros();
        b[ZS_DOT] = 1.0 / ms;
        b[ZU_DOT] = -1.0 / mu;

        let mut qc = SMatrix::<f64, N, N>::zeros();
        let force_intensity = 2.0 * p.noise.sigma_force.powi(2) / tau;
        qc[(FB, FB)] = force_intensity;
        qc[(FW, FW)] = force_intensity;
        qc[(ZR_DOT, ZR_DOT)] = shaping.c * shaping.c;

        // y = [zs'', zu'', zs - zu] + biases: the acceleration rows of A and B, the deflection.
        let mut c = MeasMatrix::zeros();
        c.set_row(0, &a.row(ZS_DOT));
        c.set_row(1, &a.row(ZU_DOT));
        c[(2, ZS)] = 1.0;
        c[(2, ZU)] = -1.0;
        c[(0, BIAS_ZS_DDOT)] = 1.0;
        c[(1, BIAS_ZU_DDOT)] = 1.0;
        c[(2, BIAS_DEFLECTION)] = 1.0;
        let d = SVector::<f64, M>::new(b[ZS_DOT], b[ZU_DOT], 0.0);
        Self { a, b, qc, c, d }
    }
}
