//! A hydraulic servo ([`super::rig`]) on the augmented vector: the rows of its rate, of the
//! surfaces it drives and of its switching functions, and the piece of its law in use.

use super::mode::{Aug, AugMatrix, AugRow, AugVector, Mode};
use super::params::Params;
use super::rig::{Clip, Servo, ServoMode, Slew};

/// Which cylinder: where its command and its state sit in the augmented vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cylinder {
    /// The suspension actuator: command `F`, state the delivered force.
    Actuator,
    /// The road cylinder: command `zr` (from its initial value), state the pan position.
    Pan,
}

impl Cylinder {
    /// Both cylinders.
    pub const ALL: [Cylinder; 2] = [Cylinder::Actuator, Cylinder::Pan];

    /// Column of the command.
    pub fn command(self) -> usize {
        match self {
            Cylinder::Actuator => Aug::F,
            Cylinder::Pan => Aug::ZR,
        }
    }

    /// Column of the state.
    pub fn state(self) -> usize {
        match self {
            Cylinder::Actuator => Aug::FA,
            Cylinder::Pan => Aug::ZP,
        }
    }

    /// The servo of this cylinder, `None` when it is ideal.
    pub fn servo(self, p: &Params) -> Option<Servo> {
        match self {
            Cylinder::Actuator => p.actuator_servo(),
            Cylinder::Pan => p.pan_servo(),
        }
    }

    /// This cylinder's piece of its law in `mode`.
    pub fn mode_of(self, mode: &Mode) -> ServoMode {
        match self {
            Cylinder::Actuator => mode.actuator,
            Cylinder::Pan => mode.pan,
        }
    }
}

/// The row with a single 1 at `i`.
pub fn unit(i: usize) -> AugRow {
    let mut r = AugRow::zeros();
    r[i] = 1.0;
    r
}

/// The row of the constant `c`.
fn constant(c: f64) -> AugRow {
    let mut r = AugRow::zeros();
    r[Aug::ONE] = c;
    r
}

/// The servo's target: the command, or the limit it is clipped to.
fn target(s: &Servo, cyl: Cylinder, clip: Clip) -> AugRow {
    match clip {
        Clip::Inside => unit(cyl.command()),
        Clip::Above => constant(s.limit),
        Clip::Below => constant(-s.limit),
    }
}

/// The lag's own rate `(target - x)/tau` with the target of `clip`.
fn lag_rate(s: &Servo, cyl: Cylinder, clip: Clip) -> AugRow {
    (target(s, cyl, clip) - unit(cyl.state())) / s.tau
}

/// The state's rate in `mode`: the lag's, or the rate limit.
pub fn rate_row(s: &Servo, cyl: Cylinder, mode: ServoMode) -> AugRow {
    match mode.slew {
        Slew::Free => lag_rate(s, cyl, mode.clip),
        Slew::Up => constant(s.rate),
        Slew::Down => constant(-s.rate),
    }
}

/// The force on the masses: the command `F` (ideal) or the cylinder's force state.
pub fn force_row(p: &Params) -> AugRow {
    match p.actuator_servo() {
        None => unit(Aug::F),
        Some(_) => unit(Aug::FA),
    }
}

/// The height of the surface under the tire from its initial value: the road (ideal) or the pan.
pub fn surface_row(p: &Params) -> AugRow {
    match p.pan_servo() {
        None => unit(Aug::ZR),
        Some(_) => unit(Aug::ZP),
    }
}

/// The surface's velocity in `mode`: the road's (ideal) or the pan's.
pub fn surface_velocity_row(p: &Params, mode: &Mode) -> AugRow {
    match p.pan_servo() {
        None => unit(Aug::ZR1),
        Some(s) => rate_row(&s, Cylinder::Pan, mode.pan),
    }
}

/// A servo's switching functions, in table order; each is linear in the augmented vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServoSwitch {
    /// `u - limit`: the command goes above the limit while > 0.
    ClipHigh,
    /// `u + limit`: the command goes below the negative limit while < 0.
    ClipLow,
    /// `(target - x)/tau - rate`: the lag asks for more than the rate limit while > 0.
    SlewUp,
    /// `(target - x)/tau + rate`: the lag asks for less than the negative limit while < 0.
    SlewDown,
}

impl ServoSwitch {
    /// All four, in table order.
    pub const ALL: [ServoSwitch; 4] = [
        ServoSwitch::ClipHigh,
        ServoSwitch::ClipLow,
        ServoSwitch::SlewUp,
        ServoSwitch::SlewDown,
    ];

    /// The function in a mode whose command is on side `clip` (the lag's rate depends on it;
    /// the value does not jump when the side changes, since the target is continuous).
    pub fn row(self, s: &Servo, cyl: Cylinder, clip: Clip) -> AugRow {
        match self {
            ServoSwitch::ClipHigh => unit(cyl.command()) - constant(s.limit),
            ServoSwitch::ClipLow => unit(cyl.command()) + constant(s.limit),
            ServoSwitch::SlewUp => lag_rate(s, cyl, clip) - constant(s.rate),
            ServoSwitch::SlewDown => lag_rate(s, cyl, clip) + constant(s.rate),
        }
    }

    /// Whether the function can switch: its limit is finite (an infinite one is no limit).
    pub fn watched(self, s: &Servo) -> bool {
        match self {
            ServoSwitch::ClipHigh | ServoSwitch::ClipLow => s.limit.is_finite(),
            ServoSwitch::SlewUp | ServoSwitch::SlewDown => s.rate.is_finite(),
        }
    }
}

/// The piece of the servo's law in use just after the instant of `y`, given the system matrix
/// `m` of the current mode (for the derivatives that settle a function at exactly zero: the
/// state's rate is continuous across the pieces, so they are the same in every adjacent mode).
pub fn servo_mode_at(s: &Servo, cyl: Cylinder, y: &AugVector, m: &AugMatrix) -> ServoMode {
    let side = |row: AugRow| {
        let d1 = row * m;
        super::stepping::sign_of((row * y)[0], (d1 * y)[0], || (d1 * m * y)[0])
    };
    let f = |sw: ServoSwitch, clip| side(sw.row(s, cyl, clip));
    let clip = if !ServoSwitch::ClipHigh.watched(s) {
        Clip::Inside
    } else if f(ServoSwitch::ClipHigh, Clip::Inside) > 0 {
        Clip::Above
    } else if f(ServoSwitch::ClipLow, Clip::Inside) < 0 {
        Clip::Below
    } else {
        Clip::Inside
    };
    let slew = if !ServoSwitch::SlewUp.watched(s) {
        Slew::Free
    } else if f(ServoSwitch::SlewUp, clip) > 0 {
        Slew::Up
    } else if f(ServoSwitch::SlewDown, clip) < 0 {
        Slew::Down
    } else {
        Slew::Free
    };
    ServoMode { clip, slew }
}
