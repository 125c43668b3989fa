//! LQR design of the full-state gains k1..k4 on the linear quarter car.
//!
//! The design vehicle is the plant crate's [`Vehicle`], with the same defaults; the controller
//! carries its own value of it, so that it can be designed for a car that differs from the plant
//! it drives (robustness studies).
//!
//! Design model (deviations from static equilibrium, linear plant, thesis eq. 2-15/2-16):
//!
//! ```text
//! x = [zs - zu, zs', zu - zr, zu'],  u = F (+F on the body, -F on the wheel),  w = zr'
//! x' = A x + B u + E w
//! ```
//!
//! The road velocity `w` (including the tire damper's `bt*zr'`) is a disturbance and plays no role
//! in the gains. The cost is
//! `J = integral of q_acc*zs''^2 + q_susp*(zs-zu)^2 + q_tire*(zu-zr)^2 + r*F^2`.
//! Because `zs'' = (-ks*(zs-zu) - bs*(zs'-zu') + F)/ms` depends on `F`, the cost has a cross term:
//! with the performance output `z = C x + D u` and `W = diag(q_acc, q_susp, q_tire)`,
//! `Q = C'WC`, `N = C'WD`, `R = r + D'WD`. The cross term is removed by the usual change of input
//! `u = v - R^-1 N' x`, giving `Ab = A - B R^-1 N'`, `Qb = Q - N R^-1 N'`, and the CARE
//! `Ab'P + P Ab - P B R^-1 B' P + Qb = 0`, `K = R^-1 (B'P + N')`, `F = -K x`.
//!
//! The CARE is solved through the stable invariant subspace of the Hamiltonian matrix, found with
//! the matrix sign function (Newton iteration with determinant scaling). The method needs no
//! ordered Schur form (which nalgebra lacks), and it fails loudly (no convergence, singular
//! iterate) exactly when the Hamiltonian has eigenvalues on the imaginary axis, i.e. when no
//! stabilising solution exists. Near the cheap-control limit the sign function loses digits;
//! iterative refinement with the same tool restores them (see `solve_care`). Every design is
//! then verified: Riccati residual, closed-loop poles strictly in the left half plane.

use nalgebra::{Complex, Matrix3x4, Matrix4, RowVector4, SMatrix, Vector3, Vector4};
use serde::{Deserialize, Serialize};

pub use fmu_plant::model::Vehicle;

/// Weights of the quadratic cost, in SI units (1/(m/s^2)^2, 1/m^2, 1/m^2, 1/N^2).
///
/// Defaults follow Bryson's rule, each weight = 1 / (largest acceptable value)^2, for a comfort
/// oriented design that keeps the wheel on the road:
/// body acceleration 1 m/s^2, suspension travel 0.05 m, tire deflection 0.005 m (about 950 N of
/// dynamic tire load, a quarter of the static load of the default car), actuator force 2000 N.
/// On the default vehicle this gives k = [9609, -958.0, 9349, 23.70] (N/m, N s/m, N/m, N s/m),
/// closed-loop poles -3.06 +- 3.31i (body, slowed and better damped than passive's) and
/// -8.82 +- 56.97i (wheel hop), and on the thesis's 0.1 m step a peak |zs''| 13 % below passive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LqrWeights {
    /// Weight on the body acceleration zs''.
    pub q_acc: f64,
    /// Weight on the suspension deflection zs - zu.
    pub q_susp: f64,
    /// Weight on the tire deflection zu - zr.
    pub q_tire: f64,
    /// Weight on the actuator force F; must be positive.
    pub r: f64,
}

impl LqrWeights {
    pub const DEFAULT: LqrWeights = LqrWeights {
        q_acc: 1.0,
        q_susp: 1.0 / (0.05 * 0.05),
        q_tire: 1.0 / (0.005 * 0.005),
        r: 1.0 / (2000.0 * 2000.0),
    };
}

impl Default for LqrWeights {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A verified LQR design.
#[derive(Debug, Clone, PartialEq)]
pub struct LqrDesign {
    /// Gains in the full-state convention `F = k1*(zs-zu) + k2*zs' + k3*(zu-zr) + k4*zu'`
    /// (`k = -K` for `F = -K x`).
    pub k: [f64; 4],
    /// Eigenvalues of `A - B K`, all with negative real part.
    pub closed_loop_poles: [Complex<f64>; 4],
    /// Relative Frobenius residual of the CARE: `|Res| / (|Ab'P| + |P Ab| + |P G P| + |Qb|)`.
    pub riccati_residual: f64,
    /// The stabilising solution P of the CARE.
    pub riccati_solution: Matrix4<f64>,
}

/// Why no LQR design could be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// A vehicle parameter or weight is NaN or infinite.
    #[error("LQR parameter `{name}` is not finite ({value})")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter is outside its admissible range.
    #[error("LQR parameter `{name}` = {value} must be {requirement}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// The Hamiltonian has (numerically) eigenvalues on the imaginary axis: the sign iteration
    /// met a singular matrix or did not converge.
    #[error("no stabilising Riccati solution: {0}")]
    NoStabilisingSolution(&'static str),
    /// A solution was found but fails verification.
    #[error("Riccati solution rejected: {reason} (value {value:e})")]
    Rejected {
        /// Which check failed.
        reason: &'static str,
        /// The measured value of that check.
        value: f64,
    },
}

/// The linear design model: `x' = A x + B u`, performance output `z = C x + D u`,
/// `z = [zs'', zs - zu, zu - zr]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignModel {
    /// System matrix.
    pub a: Matrix4<f64>,
    /// Input (actuator force) column.
    pub b: Vector4<f64>,
    /// Performance output matrix.
    pub c: Matrix3x4<f64>,
    /// Performance feedthrough of the force.
    pub d: Vector3<f64>,
}

impl DesignModel {
    /// Builds the model from the vehicle parameters (see the module docs for the state).
    pub fn new(v: &Vehicle) -> Self {
        let (ms, mu, ks, bs, kt, bt) = (v.ms, v.mu, v.ks, v.bs, v.kt, v.bt);
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0,      1.0,      0.0,      -1.0,
            -ks / ms, -bs / ms, 0.0,      bs / ms,
            0.0,      0.0,      0.0,      1.0,
            ks / mu,  bs / mu,  -kt / mu, -(bs + bt) / mu,
        );
        let b = Vector4::new(0.0, 1.0 / ms, 0.0, -1.0 / mu);
        #[rustfmt::skip]
        let c = Matrix3x4::new(
            -ks / ms, -bs / ms, 0.0, bs / ms,
            1.0,      0.0,      0.0, 0.0,
            0.0,      0.0,      1.0, 0.0,
        );
        let d = Vector3::new(1.0 / ms, 0.0, 0.0);
        Self { a, b, c, d }
    }
}

type Mat8 = SMatrix<f64, 8, 8>;

const SIGN_MAX_ITER: usize = 100;
const SIGN_TOL: f64 = 1e-13;
const RESIDUAL_MAX: f64 = 1e-10;
const REFINEMENTS: usize = 4;

/// Designs the full-state gains by LQR; see the module docs for the model, cost and method.
pub fn design_lqr(vehicle: &Vehicle, weights: &LqrWeights) -> Result<LqrDesign, LqrError> {
    validate(vehicle, weights)?;
    let model = DesignModel::new(vehicle);
    // W is diagonal: W C scales the rows of C.
    let wd = Vector3::new(weights.q_acc, weights.q_susp, weights.q_tire);
    let wc = Matrix3x4::from_fn(|i, j| wd[i] * model.c[(i, j)]);
    let q = model.c.transpose() * wc;
    let n: Vector4<f64> = wc.transpose() * model.d;
    let r = weights.r + model.d.dot(&model.d.component_mul(&wd));
    let a_bar = model.a - model.b * n.transpose() / r;
    let q_bar = q - n * n.transpose() / r;
    let g = model.b * model.b.transpose() / r;
    let p = solve_care(&a_bar, &g, &q_bar)?;
    let residual = relative_residual(&a_bar, &g, &q_bar, &p);
    if residual.is_nan() || residual > RESIDUAL_MAX {
        return Err(LqrError::Rejected {
            reason: "Riccati residual too large",
            value: residual,
        });
    }
    let k_row: RowVector4<f64> = (model.b.transpose() * p + n.transpose()) / r;
    let poles = eigenvalues(&(model.a - model.b * k_row))?;
    let max_re = poles.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if max_re.is_nan() || max_re >= 0.0 {
        return Err(LqrError::Rejected {
            reason: "closed loop not stable",
            value: max_re,
        });
    }
    Ok(LqrDesign {
        k: [-k_row[0], -k_row[1], -k_row[2], -k_row[3]],
        closed_loop_poles: poles,
        riccati_residual: residual,
        riccati_solution: p,
    })
}

fn validate(v: &Vehicle, w: &LqrWeights) -> Result<(), LqrError> {
    let positive = "> 0";
    let non_negative = ">= 0";
    let checks: [(&'static str, f64, &'static str); 10] = [
        ("vehicle.ms", v.ms, positive),
        ("vehicle.mu", v.mu, positive),
        ("vehicle.ks", v.ks, non_negative),
        ("vehicle.bs", v.bs, non_negative),
        ("vehicle.kt", v.kt, positive),
        ("vehicle.bt", v.bt, non_negative),
        ("weights.q_acc", w.q_acc, non_negative),
        ("weights.q_susp", w.q_susp, non_negative),
        ("weights.q_tire", w.q_tire, non_negative),
        ("weights.r", w.r, positive),
    ];
    for (name, value, requirement) in checks {
        if !value.is_finite() {
            return Err(LqrError::NonFinite { name, value });
        }
        let ok = if requirement == positive {
            value > 0.0
        } else {
            value >= 0.0
        };
        if !ok {
            return Err(LqrError::OutOfRange {
                name,
                value,
                requirement,
            });
        }
    }
    Ok(())
}

/// Stabilising solution of `A'P + PA - PGP + Q = 0` via the sign of the Hamiltonian, refined.
///
/// Near the cheap-control limit (tiny `r`) closed-loop poles approach the imaginary axis and the
/// sign function alone loses digits. The error is then removed by iterative refinement with the
/// same tool: `P + D` solves the CARE exactly when `D` solves the CARE of
/// `(A - G P, G, Res(P))`, whose Hamiltonian is similar to the original one; each pass gains
/// the digits the first pass had, and passes stop when the residual no longer drops.
fn solve_care(
    a: &Matrix4<f64>,
    g: &Matrix4<f64>,
    q: &Matrix4<f64>,
) -> Result<Matrix4<f64>, LqrError> {
    let mut p = stable_subspace_solution(a, g, q)?;
    let mut best = relative_residual(a, g, q, &p);
    for _ in 0..REFINEMENTS {
        if best <= f64::EPSILON {
            break;
        }
        let closed = a - g * p;
        let Ok(delta) = stable_subspace_solution(&closed, g, &care_residual(a, g, q, &p)) else {
            break;
        };
        let candidate = p + delta;
        let residual = relative_residual(a, g, q, &candidate);
        if residual.is_nan() || residual >= best {
            break;
        }
        p = candidate;
        best = residual;
    }
    Ok(p)
}

/// The graph [I; P] of the Hamiltonian's stable invariant subspace, from its sign.
fn stable_subspace_solution(
    a: &Matrix4<f64>,
    g: &Matrix4<f64>,
    q: &Matrix4<f64>,
) -> Result<Matrix4<f64>, LqrError> {
    let mut h = Mat8::zeros();
    h.fixed_view_mut::<4, 4>(0, 0).copy_from(a);
    h.fixed_view_mut::<4, 4>(0, 4).copy_from(&(-g));
    h.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-q));
    h.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-a.transpose()));
    let s = matrix_sign(h)?;
    // The stable subspace is range [I; P] and lies in the kernel of S + I:
    // [S12; S22 + I] P = -[S11 + I; S21], solved in the least-squares sense.
    let id = Matrix4::<f64>::identity();
    let mut lhs = SMatrix::<f64, 8, 4>::zeros();
    lhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&s.fixed_view::<4, 4>(0, 4));
    lhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(s.fixed_view::<4, 4>(4, 4) + id));
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    rhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&(-(s.fixed_view::<4, 4>(0, 0) + id)));
    rhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(-s.fixed_view::<4, 4>(4, 0)));
    let svd = lhs.svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if smin.is_nan() || smin <= 1e-12 * smax {
        return Err(LqrError::NoStabilisingSolution(
            "stable subspace is not a graph [I; P]",
        ));
    }
    let p = svd
        .solve(&rhs, 0.0)
        .map_err(|_| LqrError::NoStabilisingSolution("least-squares solve failed"))?;
    Ok((p + p.transpose()) * 0.5)
}

/// Matrix sign function by the Newton iteration `Z <- (cZ + (cZ)^-1)/2`, with determinant scaling
/// `c = |det Z|^(-1/n)` while far from convergence (it cuts the iteration count on stiff
/// spectra such as the quarter car's, whose wheel-hop and body modes are a decade apart).
fn matrix_sign(mut z: Mat8) -> Result<Mat8, LqrError> {
    let mut scale = true;
    for _ in 0..SIGN_MAX_ITER {
        let inv = z.try_inverse().ok_or(LqrError::NoStabilisingSolution(
            "Hamiltonian has imaginary-axis eigenvalues",
        ))?;
        let c = if scale {
            z.determinant().abs().powf(-1.0 / 8.0)
        } else {
            1.0
        };
        let c = if c.is_finite() && c > 0.0 { c } else { 1.0 };
        let next = (z * c + inv / c) * 0.5;
        let change = (next - z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            break;
        }
        if change < 1e-2 {
            scale = false;
        }
        if change <= SIGN_TOL {
            return Ok(z);
        }
    }
    // Quadratic convergence stalls at rounding level; accept if Z^2 = I to working accuracy.
    let defect = (z * z - Mat8::identity()).norm();
    if defect <= 1e-9 {
        Ok(z)
    } else {
        Err(LqrError::NoStabilisingSolution(
            "sign iteration did not converge",
        ))
    }
}

/// `A'P + PA - PGP + Q`.
fn care_residual(
    a: &Matrix4<f64>,
    g: &Matrix4<f64>,
    q: &Matrix4<f64>,
    p: &Matrix4<f64>,
) -> Matrix4<f64> {
    a.transpose() * p + p * a - p * g * p + q
}

/// Relative Frobenius residual of the CARE for a candidate P.
pub fn relative_residual(
    a: &Matrix4<f64>,
    g: &Matrix4<f64>,
    q: &Matrix4<f64>,
    p: &Matrix4<f64>,
) -> f64 {
    let atp = a.transpose() * p;
    let pa = p * a;
    let pgp = p * g * p;
    let res = atp + pa - pgp + q;
    let scale = atp.norm() + pa.norm() + pgp.norm() + q.norm();
    if scale == 0.0 {
        res.norm()
    } else {
        res.norm() / scale
    }
}

fn eigenvalues(m: &Matrix4<f64>) -> Result<[Complex<f64>; 4], LqrError> {
    let schur = m.try_schur(1e-15, 10_000).ok_or(LqrError::Rejected {
        reason: "closed-loop eigenvalues did not converge",
        value: f64::NAN,
    })?;
    let ev = schur.complex_eigenvalues();
    Ok([ev[0], ev[1], ev[2], ev[3]])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// sign(V diag(d) V^-1) = V diag(sign d) V^-1 for a diagonalisable matrix.
    #[test]
    fn matrix_sign_of_a_known_spectrum() {
        let d = [-3000.0, -50.0, -2.0, -0.1, 0.3, 7.0, 60.0, 2500.0];
        let v = Mat8::from_fn(|i, j| {
            if i == j {
                2.0
            } else {
                1.0 / (1.0 + (i + 2 * j) as f64)
            }
        });
        let v_inv = v.try_inverse().expect("regular");
        let m = v * Mat8::from_diagonal(&SMatrix::<f64, 8, 1>::from_column_slice(&d)) * v_inv;
        let signs = d.map(f64::signum);
        let expected =
            v * Mat8::from_diagonal(&SMatrix::<f64, 8, 1>::from_column_slice(&signs)) * v_inv;
        let s = matrix_sign(m).expect("no imaginary-axis eigenvalue");
        assert!((s - expected).norm() <= 1e-10 * expected.norm());
    }

    #[test]
    fn matrix_sign_refuses_imaginary_axis_eigenvalues() {
        // A rotation block (eigenvalues +-i) and a zero eigenvalue.
        let mut m = Mat8::identity();
        m[(0, 0)] = 0.0;
        m[(0, 1)] = 1.0;
        m[(1, 0)] = -1.0;
        m[(1, 1)] = 0.0;
        assert!(matrix_sign(m).is_err());
        let mut z = Mat8::identity();
        z[(3, 3)] = 0.0;
        assert!(matrix_sign(z).is_err());
    }

    #[test]
    fn scalar_riccati_has_the_closed_form_solution() {
        // 2a p - g p^2 + q = 0 => p = (a + sqrt(a^2 + g q))/g, embedded as four decoupled copies.
        let (a, g, q) = (1.5, 0.4, 3.0);
        let p = solve_care(
            &Matrix4::from_diagonal_element(a),
            &Matrix4::from_diagonal_element(g),
            &Matrix4::from_diagonal_element(q),
        )
        .expect("stabilisable");
        let expected = (a + (a * a + g * q).sqrt()) / g;
        assert!((p - Matrix4::from_diagonal_element(expected)).norm() <= 1e-12 * expected);
    }
}
