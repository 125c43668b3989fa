//! The plant's outputs and their analytic partial derivatives.
//!
//! Every real output is, in the current mode, a linear function of the augmented vector
//! (state, inputs, 1). Outputs and partials come from the same rows, so the directional
//! derivatives are exact by construction and always agree with the values.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

use super::events::{Switch, SwitchRows};
use super::inputs::Input;
use super::mode::{Aug, AugMatrix, AugRow, AugVector, Mode, N_AUG};
use super::params::Params;
use super::servo::{force_row, surface_row, surface_velocity_row, unit};

/// Number of real outputs.
pub const N_OUTPUTS: usize = 18;

/// Number of the car's real outputs, the first of [`RealOutput::ALL`]; the rig's follow.
pub const N_CAR_OUTPUTS: usize = 14;

/// All real outputs of a mode as rows on the augmented vector, in [`RealOutput::ALL`] order:
/// the car's and the rig's apart, so that the car's cost (and bits) are what they were before
/// the rig existed.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputMatrix {
    /// The car's outputs.
    pub car: SMatrix<f64, N_CAR_OUTPUTS, N_AUG>,
    /// The rig's outputs.
    pub rig: SMatrix<f64, { N_OUTPUTS - N_CAR_OUTPUTS }, N_AUG>,
    /// Both cylinders are ideal: the rig's rows are unit rows (scaled, for the pressure).
    pub ideal: bool,
}

/// What the plant reports at a communication point. Displacements are relative to the static
/// equilibrium at t0 (so all are 0 at rest); forces are total forces (static load included);
/// `*_raw` are the force laws before clipping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Body displacement zs - zs0, m.
    pub zs: f64,
    /// Wheel displacement zu - zu0, m.
    pub zu: f64,
    /// Body velocity, m/s.
    pub zs_dot: f64,
    /// Wheel velocity, m/s.
    pub zu_dot: f64,
    /// Body acceleration after the current inputs, m/s^2 (direct feedthrough of F).
    pub zs_ddot: f64,
    /// Wheel acceleration after the current inputs, m/s^2 (direct feedthrough of F and zr).
    pub zu_ddot: f64,
    /// Suspension deflection zs - zu (relative), m.
    pub susp_deflection: f64,
    /// Tire deflection zu - zr (relative: zu_rel - (zr - zr0)), m.
    pub tire_deflection: f64,
    /// Road force on the wheel, N (0 when airborne).
    pub tire_force: f64,
    /// Tire law `kt*(zr - zu) + bt*(zr' - zu')` before clipping, N.
    pub tire_force_raw: f64,
    /// Spring force on the body, N (0 when unseated).
    pub spring_force: f64,
    /// Spring law `ks*(zu - zs)` before clipping, N.
    pub spring_force_raw: f64,
    /// Damper force on the body `bs*(zu' - zs')`, N.
    pub damper_force: f64,
    /// Time spent without tire contact since t0, s.
    pub airborne_time: f64,
    /// Force the actuator delivers between the masses, N: `F` when ideal, the hydraulic
    /// cylinder's force when not.
    pub actuator_force: f64,
    /// The actuator's load pressure `actuator_force / piston_area`, Pa.
    pub load_pressure: f64,
    /// Height of the surface under the tire from its initial value (the wheel pan's
    /// displacement from mid-stroke), m: `zr - zr0` when the road is ideal.
    pub pan_position: f64,
    /// Velocity of that surface, m/s (the road's `zr'` over the step when ideal: 0 for a held
    /// road; a jump is an impulse, not a velocity).
    pub pan_velocity: f64,
    /// The tire touches the road.
    pub in_contact: bool,
    /// The spring sits on its seat.
    pub spring_seated: bool,
}

/// The real-valued outputs, for partial derivatives and generic access.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RealOutput {
    /// [`Outputs::zs`].
    Zs,
    /// [`Outputs::zu`].
    Zu,
    /// [`Outputs::zs_dot`].
    ZsDot,
    /// [`Outputs::zu_dot`].
    ZuDot,
    /// [`Outputs::zs_ddot`].
    ZsDdot,
    /// [`Outputs::zu_ddot`].
    ZuDdot,
    /// [`Outputs::susp_deflection`].
    SuspDeflection,
    /// [`Outputs::tire_deflection`].
    TireDeflection,
    /// [`Outputs::tire_force`].
    TireForce,
    /// [`Outputs::tire_force_raw`].
    TireForceRaw,
    /// [`Outputs::spring_force`].
    SpringForce,
    /// [`Outputs::spring_force_raw`].
    SpringForceRaw,
    /// [`Outputs::damper_force`].
    DamperForce,
    /// [`Outputs::airborne_time`] (depends on no input or state: its partials are 0).
    AirborneTime,
    /// [`Outputs::actuator_force`].
    ActuatorForce,
    /// [`Outputs::load_pressure`].
    LoadPressure,
    /// [`Outputs::pan_position`].
    PanPosition,
    /// [`Outputs::pan_velocity`].
    PanVelocity,
}

impl RealOutput {
    /// All real outputs.
    pub const ALL: [RealOutput; N_OUTPUTS] = [
        RealOutput::Zs,
        RealOutput::Zu,
        RealOutput::ZsDot,
        RealOutput::ZuDot,
        RealOutput::ZsDdot,
        RealOutput::ZuDdot,
        RealOutput::SuspDeflection,
        RealOutput::TireDeflection,
        RealOutput::TireForce,
        RealOutput::TireForceRaw,
        RealOutput::SpringForce,
        RealOutput::SpringForceRaw,
        RealOutput::DamperForce,
        RealOutput::AirborneTime,
        RealOutput::ActuatorForce,
        RealOutput::LoadPressure,
        RealOutput::PanPosition,
        RealOutput::PanVelocity,
    ];
}

impl RealOutput {
    /// The name of the output, as the field of [`Outputs`] and the variable of the FMU.
    pub const fn name(self) -> &'static str {
        match self {
            RealOutput::Zs => "zs",
            RealOutput::Zu => "zu",
            RealOutput::ZsDot => "zs_dot",
            RealOutput::ZuDot => "zu_dot",
            RealOutput::ZsDdot => "zs_ddot",
            RealOutput::ZuDdot => "zu_ddot",
            RealOutput::SuspDeflection => "susp_deflection",
            RealOutput::TireDeflection => "tire_deflection",
            RealOutput::TireForce => "tire_force",
            RealOutput::TireForceRaw => "tire_force_raw",
            RealOutput::SpringForce => "spring_force",
            RealOutput::SpringForceRaw => "spring_force_raw",
            RealOutput::DamperForce => "damper_force",
            RealOutput::AirborneTime => "airborne_time",
            RealOutput::ActuatorForce => "actuator_force",
            RealOutput::LoadPressure => "load_pressure",
            RealOutput::PanPosition => "pan_position",
            RealOutput::PanVelocity => "pan_velocity",
        }
    }

    /// The output of this name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|output| output.name() == name)
    }
}

impl Outputs {
    /// The value of one real output.
    pub fn get(&self, output: RealOutput) -> f64 {
        match output {
            RealOutput::Zs => self.zs,
            RealOutput::Zu => self.zu,
            RealOutput::ZsDot => self.zs_dot,
            RealOutput::ZuDot => self.zu_dot,
            RealOutput::ZsDdot => self.zs_ddot,
            RealOutput::ZuDdot => self.zu_ddot,
            RealOutput::SuspDeflection => self.susp_deflection,
            RealOutput::TireDeflection => self.tire_deflection,
            RealOutput::TireForce => self.tire_force,
            RealOutput::TireForceRaw => self.tire_force_raw,
            RealOutput::SpringForce => self.spring_force,
            RealOutput::SpringForceRaw => self.spring_force_raw,
            RealOutput::DamperForce => self.damper_force,
            RealOutput::AirborneTime => self.airborne_time,
            RealOutput::ActuatorForce => self.actuator_force,
            RealOutput::LoadPressure => self.load_pressure,
            RealOutput::PanPosition => self.pan_position,
            RealOutput::PanVelocity => self.pan_velocity,
        }
    }
}

/// What a partial derivative is taken with respect to: an input or a state variable
/// (deviations from the equilibrium, as in the outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Wrt {
    /// The road height input zr.
    Road,
    /// The actuator force input F.
    Force,
    /// Body displacement.
    Zs,
    /// Wheel displacement.
    Zu,
    /// Body velocity.
    ZsDot,
    /// Wheel velocity.
    ZuDot,
}

impl From<Input> for Wrt {
    fn from(input: Input) -> Self {
        match input {
            Input::Road => Wrt::Road,
            Input::Force => Wrt::Force,
        }
    }
}

impl Wrt {
    fn index(self) -> usize {
        match self {
            Wrt::Road => Aug::ZR,
            Wrt::Force => Aug::F,
            Wrt::Zs => Aug::ZS,
            Wrt::Zu => Aug::ZU,
            Wrt::ZsDot => Aug::VS,
            Wrt::ZuDot => Aug::VU,
        }
    }
}

/// The output as a row on the augmented vector in a mode with system matrix `m`.
fn output_row(
    p: &Params,
    m: &AugMatrix,
    switches: &[SwitchRows; 3],
    mode: Mode,
    output: RealOutput,
) -> AugRow {
    let tire_law = switches[Switch::TireLaw as usize].f;
    let spring_law = switches[Switch::SpringLaw as usize].f;
    match output {
        RealOutput::Zs => unit(Aug::ZS),
        RealOutput::Zu => unit(Aug::ZU),
        RealOutput::ZsDot => unit(Aug::VS),
        RealOutput::ZuDot => unit(Aug::VU),
        RealOutput::ZsDdot => m.fixed_rows::<1>(Aug::VS).into_owned(),
        RealOutput::ZuDdot => m.fixed_rows::<1>(Aug::VU).into_owned(),
        RealOutput::SuspDeflection => unit(Aug::ZS) - unit(Aug::ZU),
        RealOutput::TireDeflection => unit(Aug::ZU) - surface_row(p),
        RealOutput::TireForce if mode.contact => tire_law,
        RealOutput::TireForceRaw => tire_law,
        RealOutput::SpringForce if mode.seated => spring_law,
        RealOutput::SpringForceRaw => spring_law,
        RealOutput::DamperForce => (unit(Aug::VU) - unit(Aug::VS)) * p.vehicle.bs,
        RealOutput::TireForce | RealOutput::SpringForce | RealOutput::AirborneTime => {
            AugRow::zeros()
        }
        RealOutput::ActuatorForce => force_row(p),
        RealOutput::LoadPressure => force_row(p) / p.rig.piston_area,
        RealOutput::PanPosition => surface_row(p),
        RealOutput::PanVelocity => surface_velocity_row(p, &mode),
    }
}

/// All output rows of a mode, stacked in [`RealOutput::ALL`] order.
pub fn output_matrix(
    p: &Params,
    m: &AugMatrix,
    switches: &[SwitchRows; 3],
    mode: Mode,
) -> OutputMatrix {
    let mut c = OutputMatrix {
        car: SMatrix::zeros(),
        rig: SMatrix::zeros(),
        ideal: p.actuator_servo().is_none() && p.pan_servo().is_none(),
    };
    for (k, o) in RealOutput::ALL.into_iter().enumerate() {
        let row = output_row(p, m, switches, mode, o);
        match k.checked_sub(N_CAR_OUTPUTS) {
            None => c.car.set_row(k, &row),
            Some(r) => c.rig.set_row(r, &row),
        }
    }
    c
}

/// `c * y` skipping the columns of entries that are zero (derivatives mostly are, and the
/// cylinders' states with ideal cylinders), which halves its cost; the columns of the car's
/// entries first, in order, then those of the cylinders.
fn product<const R: usize>(c: &SMatrix<f64, R, N_AUG>, y: &AugVector) -> SMatrix<f64, R, 1> {
    let mut v = c.column(Aug::ONE) * y[Aug::ONE];
    for (j, &yj) in y.iter().enumerate().take(Aug::ONE) {
        if yj != 0.0 {
            v += c.column(j) * yj;
        }
    }
    for j in [Aug::FA, Aug::ZP] {
        if y[j] != 0.0 {
            v += c.column(j) * y[j];
        }
    }
    v
}

/// All outputs at augmented state `y` in `mode`, whose output rows are `c`: two
/// matrix-vector products (the car's, the rig's).
pub fn evaluate(c: &OutputMatrix, mode: Mode, y: &AugVector, airborne_time: f64) -> Outputs {
    let v = product(&c.car, y);
    let w = if c.ideal {
        // Ideal cylinders: the rows are unit rows of F (F/A) and zr, zr' (see `output_row`),
        // so the product is these entries; read them without it.
        let ratio = c.rig[(1, Aug::F)];
        [y[Aug::F], ratio * y[Aug::F], y[Aug::ZR], y[Aug::ZR1]].into()
    } else {
        product(&c.rig, y)
    };
    let get = |o: RealOutput| match (o as usize).checked_sub(N_CAR_OUTPUTS) {
        None => v[o as usize],
        Some(r) => w[r],
    };
    Outputs {
        zs: get(RealOutput::Zs),
        zu: get(RealOutput::Zu),
        zs_dot: get(RealOutput::ZsDot),
        zu_dot: get(RealOutput::ZuDot),
        zs_ddot: get(RealOutput::ZsDdot),
        zu_ddot: get(RealOutput::ZuDdot),
        susp_deflection: get(RealOutput::SuspDeflection),
        tire_deflection: get(RealOutput::TireDeflection),
        tire_force: get(RealOutput::TireForce),
        tire_force_raw: get(RealOutput::TireForceRaw),
        spring_force: get(RealOutput::SpringForce),
        spring_force_raw: get(RealOutput::SpringForceRaw),
        damper_force: get(RealOutput::DamperForce),
        airborne_time,
        actuator_force: get(RealOutput::ActuatorForce),
        load_pressure: get(RealOutput::LoadPressure),
        pan_position: get(RealOutput::PanPosition),
        pan_velocity: get(RealOutput::PanVelocity),
        in_contact: mode.contact,
        spring_seated: mode.seated,
    }
}

/// `d output / d wrt` in the mode whose output rows are `c` (the mode is held: a partial
/// never crosses a switch).
pub fn partial(c: &OutputMatrix, output: RealOutput, wrt: Wrt) -> f64 {
    match (output as usize).checked_sub(N_CAR_OUTPUTS) {
        None => c.car[(output as usize, wrt.index())],
        Some(r) => c.rig[(r, wrt.index())],
    }
}
