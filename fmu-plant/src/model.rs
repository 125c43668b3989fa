//! The quarter-car physics (`physics.md`), plain safe Rust, no FFI: exact between events.
//!
//! Two masses, z up, forces positive when they push the body they act on upward:
//!
//! ```text
//! ms*zs'' = Fs + Fd + F - ms*g          Fs = ks*(zu - zs)        (clipped at 0 with spring lift)
//! mu*zu'' = -Fs - Fd - F + Ft - mu*g    Fd = bs*(zu' - zs')
//!                                       Ft = kt*(zr - zu) + bt*(zr' - zu')  (0 when airborne)
//! ```
//!
//! Heights are absolute (springs at free length when zs = zu = zr); the plant starts at rest in
//! the static equilibrium on the road at t0, and reports displacements relative to it.
//!
//! Each of the four modes (contact x seated) is linear, so a step is a matrix exponential of the
//! mode's augmented 11x11 matrix ([`mode`], [`exact`]); switches are located inside the step by
//! root finding on the switching functions evaluated on that exact solution ([`events`],
//! [`stepping`]). The result does not depend on the communication step size.
//!
//! Modelling choices where the specification is silent:
//! - Contact is a function of the state: in contact iff `zr - zu > 0` and the raw tire law
//!   `> 0` (ties resolved by the first non-zero time derivative). A wheel that left the road
//!   because the tire law went negative while still compressed lands again as soon as both are
//!   positive (with the defaults bt/kt = 53 us, so this is a detail).
//! - The spring is seated iff its raw law `ks*(zu - zs) >= 0`; without a spring (ks = 0) it is
//!   always "seated" and carries nothing, and the body rests on the wheel's height at t0.
//! - A road jump applies the tire-damper impulse; see [`Plant::set_road`] for the airborne case.
//! - Inputs are held over a step, or polynomial when derivatives are set; after the step an input
//!   keeps its end value and the derivatives expire (a switch that this causes is an event at the
//!   end of the step).
//!
//! The API, for the FMI layer on top:
//! - [`Params`] (a [`Vehicle`], gravity, the two switches; + [`Params::validate`],
//!   [`ParamError`]), [`Plant::new`] / [`Plant::new_at`];
//! - per communication point: [`Plant::set_road`], [`Plant::set_force`],
//!   [`Plant::set_input_derivative`] ([`Input`], orders 1 and 2), [`Plant::outputs`]
//!   ([`Outputs`]), [`Plant::step`] / [`Plant::step_with`] ([`StepReport`], [`Event`],
//!   [`StepError`]);
//! - `fmi2GetDirectionalDerivative`: [`Plant::partial`] ([`RealOutput`] w.r.t. [`Wrt`]);
//! - FMU state: `Plant` is `Clone + PartialEq + Serialize + Deserialize` (through
//!   [`PlantState`], validated on the way in); the continuation is bit-identical.

pub mod clock;
pub mod events;
pub mod exact;
pub mod inputs;
pub mod mode;
pub mod outputs;
pub mod params;
pub mod plant;
pub mod rig;
pub mod servo;
pub mod stepping;
pub mod vehicle;

pub use events::{Event, EventKind};
pub use inputs::{Input, InputError};
pub use mode::Mode;
pub use outputs::{Outputs, RealOutput, Wrt};
pub use params::{ParamError, Params};
pub use plant::{Plant, PlantState, StepReport};
pub use rig::{ActuatorModel, Clip, Rig, Servo, ServoMode, Slew};
pub use stepping::StepError;
pub use vehicle::Vehicle;
