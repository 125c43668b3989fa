//! Switching functions, events and the root finder that locates them inside a step.

use serde::{Deserialize, Serialize};

use super::mode::{Aug, AugMatrix, AugRow, Mode, static_spring_force, static_tire_force};
use super::params::Params;
use super::servo::{surface_row, surface_velocity_row};

/// Width of the final time bracket of an event, s. Far below the 1e-10 s asked for: the cost is
/// a few more bisections, and it keeps the result independent of the step size to ~1e-12.
pub const EVENT_TIME_TOL: f64 = 1e-13;

/// The functions whose sign defines the mode. Each is linear in the augmented state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Switch {
    /// Tire compression `zr - zu`, m: the wheel can touch the road only while > 0.
    Gap,
    /// Raw tire law `kt*(zr - zu) + bt*(zr' - zu')`, N: the road pushes only while > 0.
    TireLaw,
    /// Raw spring law `ks*(zu - zs)`, N: the spring pushes only while > 0.
    SpringLaw,
}

impl Switch {
    /// All switching functions, in table order.
    pub const ALL: [Switch; 3] = [Switch::Gap, Switch::TireLaw, Switch::SpringLaw];

    /// The function as a row on the augmented (deviation) vector in `mode`; the absolute
    /// geometry is the constant in the `ONE` column. The tire's functions read the surface
    /// under it: the road, or the rig's wheel pan and its velocity in that mode.
    pub fn row(self, p: &Params, mode: &Mode) -> AugRow {
        let mut c = AugRow::zeros();
        match self {
            Switch::Gap => {
                c += surface_row(p);
                c[Aug::ZU] = -1.0;
                c[Aug::ONE] += static_tire_force(p) / p.vehicle.kt;
            }
            Switch::TireLaw => {
                c += surface_row(p) * p.vehicle.kt;
                c += surface_velocity_row(p, mode) * p.vehicle.bt;
                c[Aug::ZU] = -p.vehicle.kt;
                c[Aug::VU] = -p.vehicle.bt;
                c[Aug::ONE] += static_tire_force(p);
            }
            Switch::SpringLaw => {
                c[Aug::ZU] = p.vehicle.ks;
                c[Aug::ZS] = -p.vehicle.ks;
                c[Aug::ONE] = static_spring_force(p);
            }
        }
        c
    }

    /// Whether this function can change the mode with these parameters.
    pub fn watched(self, p: &Params) -> bool {
        match self {
            Switch::Gap | Switch::TireLaw => p.tire_liftoff,
            Switch::SpringLaw => p.spring_lift && p.vehicle.ks > 0.0,
        }
    }
}

/// A switching function and its first two time derivatives in one mode, as rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchRows {
    /// The function.
    pub f: AugRow,
    /// Its time derivative in the mode.
    pub d1: AugRow,
    /// Its second time derivative in the mode.
    pub d2: AugRow,
}

impl SwitchRows {
    /// Rows of `sw` in `mode`, whose system matrix is `m`.
    pub fn new(p: &Params, sw: Switch, mode: &Mode, m: &AugMatrix) -> Self {
        Self::of(sw.row(p, mode), m)
    }

    /// The rows of the function `f` in the mode with system matrix `m`.
    pub fn of(f: AugRow, m: &AugMatrix) -> Self {
        let d1 = f * m;
        let d2 = d1 * m;
        Self { f, d1, d2 }
    }
}

/// What switched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EventKind {
    /// The wheel leaves the road.
    LiftOff,
    /// The wheel lands on the road.
    Touchdown,
    /// The spring leaves its seat.
    Unseat,
    /// The spring sits again.
    Reseat,
}

/// A mode switch, with the state (deviations from the static equilibrium at t0, as in the
/// outputs) at its instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Instant of the switch, s.
    pub time: f64,
    /// What switched.
    pub kind: EventKind,
    /// Body displacement, m.
    pub zs: f64,
    /// Wheel displacement, m.
    pub zu: f64,
    /// Body velocity, m/s.
    pub zs_dot: f64,
    /// Wheel velocity, m/s.
    pub zu_dot: f64,
}

/// The switches between two modes, tire first.
pub fn kinds_between(from: Mode, to: Mode) -> impl Iterator<Item = EventKind> {
    let tire = match (from.contact, to.contact) {
        (true, false) => Some(EventKind::LiftOff),
        (false, true) => Some(EventKind::Touchdown),
        _ => None,
    };
    let spring = match (from.seated, to.seated) {
        (true, false) => Some(EventKind::Unseat),
        (false, true) => Some(EventKind::Reseat),
        _ => None,
    };
    tire.into_iter().chain(spring)
}

/// Most root-finder iterations before giving up on the bracket's width (each costs one matrix
/// exponential; an event typically takes 3 to 5, rarely up to ~35 when bisection takes over).
const MAX_ITERATIONS: usize = 200;

/// Narrows `[lo, hi]`, on which the function `g` (returning value and time derivative) goes from
/// the side `side` (+1 or -1) to the other side or zero at `hi`, to a bracket narrower than
/// [`EVENT_TIME_TOL`]; returns its upper end, the first instant known to be past the crossing.
///
/// Newton's method (the derivative is exact: the switching function's derivative row on the same
/// exact solution), safeguarded by the bracket with bisection; once converged it straddles the
/// root by a quarter tolerance, so the bracket closes in one more evaluation.
pub fn locate_crossing(
    mut g: impl FnMut(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    side: i8,
) -> f64 {
    let s = f64::from(side);
    let quarter = 0.25 * EVENT_TIME_TOL;
    let mut t = 0.5 * (lo + hi);
    for _ in 0..MAX_ITERATIONS {
        if hi - lo <= EVENT_TIME_TOL {
            break;
        }
        let (value, slope) = g(t);
        let h = s * value;
        if h > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - h / (s * slope);
        t = if (newton - t).abs() < quarter {
            if h > 0.0 {
                newton + quarter
            } else {
                newton - quarter
            }
        } else {
            newton
        };
        if !(t > lo && t < hi) {
            t = 0.5 * (lo + hi);
        }
    }
    hi
}
