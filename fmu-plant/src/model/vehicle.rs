//! The quarter car's mechanical constants: the one vehicle of the project.
//!
//! The plant simulates it ([`super::Params`] holds one) and the controller's LQR design is made
//! for one (`fmu_controller::lqr`), possibly another car than the plant it drives. Both start
//! from [`Vehicle::DEFAULT`], so the defaults are written once.

use serde::{Deserialize, Serialize};

/// Masses, stiffnesses and damping of a 2-DOF quarter car (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Sprung (body) mass, kg.
    pub ms: f64,
    /// Unsprung (wheel) mass, kg.
    pub mu: f64,
    /// Suspension spring stiffness, N/m.
    pub ks: f64,
    /// Suspension damper coefficient, N s/m.
    pub bs: f64,
    /// Tire stiffness, N/m.
    pub kt: f64,
    /// Tire damping, N s/m.
    pub bt: f64,
}

impl Vehicle {
    /// The default car (`physics.md`): the MathWorks "Active Suspension Control Design" corner,
    /// the closest public set to the thesis's sedan. A `const`, so that the FMUs' variable
    /// tables take their start values from it.
    pub const DEFAULT: Vehicle = Vehicle {
        ms: 300.0,
        mu: 60.0,
        ks: 16_000.0,
        bs: 1_000.0,
        kt: 190_000.0,
        bt: 10.0,
    };
}

impl Default for Vehicle {
    fn default() -> Self {
        Self::DEFAULT
    }
}
