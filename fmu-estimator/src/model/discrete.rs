//! The exact discretisation of [`Continuous`] over a step h, with F held over the step:
//!
//! - `Ad = exp(A h)` and `Bd = ∫0^h exp(A s) ds B`, from one exponential of the augmented
//!   matrix `[[A, B], [0, 0]] h`;
//! - `Qd = ∫0^h exp(A s) Qc exp(Aᵀ s) ds`, the covariance the noise adds over a step, by Van
//!   Loan's method (1978): `exp([[-A, Qc], [0, Aᵀ]] h) = [[., F12], [0, F22]]`, `Qd = F22ᵀ F12`.
//!
//! No truncated series, no Euler step: the filter's model of a step is the continuous model's.

use nalgebra::SMatrix;

use super::linear::Continuous;
use super::{Matrix, N, Vector};

/// One step of the model: `x+ = Ad x + Bd F + w`, `cov(w) = Qd`.
#[derive(Debug, Clone, PartialEq)]
pub struct Discrete {
    pub ad: Matrix,
    pub bd: Vector,
    pub qd: Matrix,
}

impl Discrete {
    pub fn new(model: &Continuous, h: f64) -> Self {
        let mut augmented = SMatrix::<f64, { N + 1 }, { N + 1 }>::zeros();
        augmented.fixed_view_mut::<N, N>(0, 0).copy_from(&model.a);
        augmented.fixed_view_mut::<N, 1>(0, N).copy_from(&model.b);
        let exp = (augmented * h).exp();
        let ad: Matrix = exp.fixed_view::<N, N>(0, 0).into_owned();
        let bd: Vector = exp.fixed_view::<N, 1>(0, N).into_owned();

        let mut van_loan = SMatrix::<f64, { 2 * N }, { 2 * N }>::zeros();
        van_loan.fixed_view_mut::<N, N>(0, 0).copy_from(&(-model.a));
        van_loan.fixed_view_mut::<N, N>(0, N).copy_from(&model.qc);
        van_loan
            .fixed_view_mut::<N, N>(N, N)
            .copy_from(&model.a.transpose());
        let exp = (van_loan * h).exp();
        let f12: Matrix = exp.fixed_view::<N, N>(0, N).into_owned();
        let f22: Matrix = exp.fixed_view::<N, N>(N, N).into_owned();
        let qd = f22.transpose() * f12;
        Self {
            ad,
            bd,
            qd: (qd + qd.transpose()) * 0.5,
        }
    }
}
