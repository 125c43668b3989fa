//! Semi-active clipping: what a controllable damper, which can only dissipate, makes of a
//! law's force.

use crate::measurements::Measurements;

/// A force that would push along the relative velocity (`F*(zs' - zu') > 0`) becomes 0. A
/// passive damper's body force `bs*(zu' - zs')` always satisfies `F*(zs' - zu') <= 0`.
pub fn clip(f: f64, m: &Measurements) -> f64 {
    if f * m.relative_velocity() > 0.0 {
        0.0
    } else {
        f
    }
}
