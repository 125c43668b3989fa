//! Exact propagation between events: matrix exponentials of the augmented mode matrices, cached
//! per (mode, step length) so a fixed step costs one 4x11 matrix-vector product (6x13 with a
//! hydraulic cylinder).

use std::cell::OnceCell;

use nalgebra::SMatrix;

use super::events::{Switch, SwitchRows};
use super::mode::{
    Aug, AugMatrix, AugVector, Mode, N_AUG, servo_rate_bound, spectral_bound, system_matrix,
};
use super::outputs::{OutputMatrix, output_matrix};
use super::params::Params;
use super::rig::ServoMode;
use super::servo::{Cylinder, ServoSwitch};

/// The three switching functions (or their derivatives) as one matrix, for one product.
pub type SwitchMatrix = SMatrix<f64, 3, N_AUG>;

/// Number of the servos' switching functions: four per cylinder.
pub const N_SERVO_SWITCHES: usize = 8;

/// The servos' switching functions (or their derivatives) as one matrix.
pub type ServoSwitchMatrix = SMatrix<f64, N_SERVO_SWITCHES, N_AUG>;

/// Entries of the augmented vector before the cylinders' states: the car, its inputs and 1.
pub const N_CAR: usize = Aug::ONE + 1;

/// The state rows of `exp(M*tau)`: the inputs' rows are plain polynomials, advanced in closed
/// form by [`advance`], so only these are needed.
// Both sizes are wanted inline: a propagator lives in a boxed cache slot or briefly on the
// stack of the root finder, and boxing the larger one would allocate at every evaluation.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Propagator {
    /// Both cylinders ideal: their rows and columns of `M` are zero, so `exp(M*tau)` is the
    /// car's 11x11 exponential and the identity; this keeps the car's 4 rows on its 11 entries,
    /// computed exactly as before the rig existed (the same bits, at the same cost).
    Car(SMatrix<f64, 4, N_CAR>),
    /// A hydraulic cylinder: the rows of `[zs, zu, zs', zu', FA, zp]` on all 13 entries.
    Rig(SMatrix<f64, 6, N_AUG>),
}

/// Sub-interval length for the event search, in radians of the fastest mode: a switching
/// function, a sum of modes no faster than that, cannot cross zero twice in 0.1 rad unless it
/// grazes, which the extremum test of the step catches.
const SUBINTERVAL_RADIANS: f64 = 0.1;

/// The servos' switching functions in one mode; only built when a cylinder is hydraulic.
#[derive(Debug, Clone, PartialEq)]
pub struct ServoTable {
    /// Functions and derivatives, cylinder by cylinder ([`Cylinder::ALL`]), each in
    /// [`ServoSwitch::ALL`] order.
    pub switches: [SwitchRows; N_SERVO_SWITCHES],
    /// The functions stacked.
    pub switch_f: ServoSwitchMatrix,
    /// Their time derivatives in this mode, stacked.
    pub switch_d1: ServoSwitchMatrix,
}

impl ServoTable {
    fn new(p: &Params, mode: Mode, m: &AugMatrix) -> Self {
        let zero = SwitchRows::of(super::mode::AugRow::zeros(), m);
        let mut switches = [zero; N_SERVO_SWITCHES];
        for (c, cyl) in Cylinder::ALL.into_iter().enumerate() {
            let Some(s) = cyl.servo(p) else { continue };
            let clip = cyl.mode_of(&mode).clip;
            for (k, sw) in ServoSwitch::ALL.into_iter().enumerate() {
                switches[4 * c + k] = SwitchRows::of(sw.row(&s, cyl, clip), m);
            }
        }
        let mut switch_f = ServoSwitchMatrix::zeros();
        let mut switch_d1 = ServoSwitchMatrix::zeros();
        for (k, rows) in switches.iter().enumerate() {
            switch_f.set_row(k, &rows.f);
            switch_d1.set_row(k, &rows.d1);
        }
        Self {
            switches,
            switch_f,
            switch_d1,
        }
    }
}

/// Everything about one mode that depends only on the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeTable {
    /// `y' = M y`.
    pub m: AugMatrix,
    /// Switching functions and derivatives, in [`Switch::ALL`] order.
    pub switches: [SwitchRows; 3],
    /// The switching functions stacked, [`Switch::ALL`] order.
    pub switch_f: SwitchMatrix,
    /// Their time derivatives in this mode, stacked.
    pub switch_d1: SwitchMatrix,
    /// The outputs, in [`super::outputs::RealOutput::ALL`] order.
    pub outputs: OutputMatrix,
    /// The servos' switching functions, `None` with ideal cylinders.
    pub servo: Option<Box<ServoTable>>,
}

impl ModeTable {
    fn new(p: &Params, mode: Mode) -> Self {
        let m = system_matrix(p, mode);
        let switches = Switch::ALL.map(|sw| SwitchRows::new(p, sw, &mode, &m));
        let mut switch_f = SwitchMatrix::zeros();
        let mut switch_d1 = SwitchMatrix::zeros();
        for (k, rows) in switches.iter().enumerate() {
            switch_f.set_row(k, &rows.f);
            switch_d1.set_row(k, &rows.d1);
        }
        let outputs = output_matrix(p, &m, &switches, mode);
        let hydraulic = Cylinder::ALL.iter().any(|cyl| cyl.servo(p).is_some());
        let servo = hydraulic.then(|| Box::new(ServoTable::new(p, mode, &m)));
        Self {
            m,
            switches,
            switch_f,
            switch_d1,
            outputs,
            servo,
        }
    }
}

/// Tables derived from the parameters, plus the propagator cache; rebuilt identically from the
/// parameters, so never serialised.
///
/// A table is built at the first use of its mode: with ideal cylinders there are the car's four
/// modes, with hydraulic ones up to 324, of which a run visits a few.
#[derive(Debug, Clone)]
pub struct Derived {
    /// The parameters the tables are built from.
    params: Params,
    /// Per mode slot ([`Derived::slot`]).
    modes: Vec<OnceCell<Box<ModeTable>>>,
    /// Which switching functions can switch with these parameters.
    pub watched: [bool; 3],
    /// Which of the servos' switching functions can switch, in [`ServoTable`] order.
    pub servo_watched: [bool; N_SERVO_SWITCHES],
    /// Longest sub-interval of the event search, s.
    pub max_subinterval: f64,
    /// Per mode slot: the bits of the cached length and its propagator.
    cache: Vec<Option<Box<(u64, Propagator)>>>,
    /// Modes of the actuator a slot distinguishes (1 when it is ideal, else 9).
    actuator_modes: usize,
    /// Both cylinders are ideal: propagate the car alone ([`Propagator::Car`]).
    ideal: bool,
}

impl Derived {
    /// Builds the tables; the parameters must be valid.
    pub fn new(p: &Params) -> Self {
        let rho = Mode::ALL
            .iter()
            .map(|&mode| spectral_bound(p, mode))
            .fold(0.0, f64::max);
        let rho = rho.max(servo_rate_bound(p));
        let modes_of = |cyl: Cylinder| match cyl.servo(p) {
            Some(_) => ServoMode::COUNT,
            None => 1,
        };
        let slots = 4 * modes_of(Cylinder::Actuator) * modes_of(Cylinder::Pan);
        let mut servo_watched = [false; N_SERVO_SWITCHES];
        for (c, cyl) in Cylinder::ALL.into_iter().enumerate() {
            if let Some(s) = cyl.servo(p) {
                for (k, sw) in ServoSwitch::ALL.into_iter().enumerate() {
                    servo_watched[4 * c + k] = sw.watched(&s);
                }
            }
        }
        Self {
            params: p.clone(),
            modes: vec![OnceCell::new(); slots],
            watched: Switch::ALL.map(|sw| sw.watched(p)),
            servo_watched,
            max_subinterval: SUBINTERVAL_RADIANS / rho,
            cache: vec![None; slots],
            actuator_modes: modes_of(Cylinder::Actuator),
            ideal: Cylinder::ALL.iter().all(|cyl| cyl.servo(p).is_none()),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Where `mode`'s table and cache sit: the car's four modes first (the only ones with
    /// ideal cylinders), an ideal cylinder's piece always [`ServoMode::FOLLOW`].
    fn slot(&self, mode: Mode) -> usize {
        let car = usize::from(!mode.contact) * 2 + usize::from(!mode.seated);
        let servos = mode.actuator.index() + self.actuator_modes * mode.pan.index();
        car + 4 * servos
    }

    /// The tables of `mode`, built at first use.
    pub fn table(&self, mode: Mode) -> &ModeTable {
        table_in(&self.modes, &self.params, self.slot(mode), mode)
    }

    /// The propagator of `mode` over `tau`, from the cache when `tau` is the cached length.
    #[inline]
    pub fn cached(&mut self, mode: Mode, tau: f64) -> &Propagator {
        let key = tau.to_bits();
        let i = self.slot(mode);
        let ideal = self.ideal;
        let entry = self.cache[i]
            .get_or_insert_with(|| Box::new((EMPTY, Propagator::Car(SMatrix::zeros()))));
        if entry.0 != key {
            let m = &table_in(&self.modes, &self.params, i, mode).m;
            **entry = (key, propagator(m, tau, ideal));
        }
        &entry.1
    }

    /// The propagator of `mode` over an arbitrary `tau` (not cached).
    pub fn fresh(&self, mode: Mode, tau: f64) -> Propagator {
        propagator(&self.table(mode).m, tau, self.ideal)
    }
}

/// Cache key of an empty slot: a NaN bit pattern, which matches no step length (those are
/// finite).
const EMPTY: u64 = u64::MAX;

/// The table in slot `i` of `modes`, built from `params` for `mode` at first use.
fn table_in<'a>(
    modes: &'a [OnceCell<Box<ModeTable>>],
    params: &Params,
    i: usize,
    mode: Mode,
) -> &'a ModeTable {
    modes[i].get_or_init(|| Box::new(ModeTable::new(params, mode)))
}

/// The state rows of `exp(M*tau)`, of the car alone when both cylinders are `ideal`. `tau` is
/// at most one sub-interval, so `M*tau` is small and finite and the Pade approximant behind
/// `exp` is well conditioned.
pub fn propagator(m: &AugMatrix, tau: f64, ideal: bool) -> Propagator {
    if ideal {
        let car = (m.fixed_view::<N_CAR, N_CAR>(0, 0) * tau).exp();
        return Propagator::Car(car.fixed_rows::<4>(0).into_owned());
    }
    let e = (m * tau).exp();
    let mut phi = SMatrix::<f64, 6, N_AUG>::zeros();
    phi.fixed_rows_mut::<4>(0).copy_from(&e.fixed_rows::<4>(0));
    phi.set_row(4, &e.row(Aug::FA));
    phi.set_row(5, &e.row(Aug::ZP));
    Propagator::Rig(phi)
}

/// `y(tau)` from `y(0)`: the states by the propagator, the inputs by their polynomials.
pub fn advance(phi: &Propagator, y: &AugVector, tau: f64) -> AugVector {
    let mut out = *y;
    match phi {
        Propagator::Car(phi) => {
            let x = phi * y.fixed_rows::<N_CAR>(0);
            out.fixed_rows_mut::<4>(0).copy_from(&x);
        }
        Propagator::Rig(phi) => {
            let x = phi * y;
            out.fixed_rows_mut::<4>(0).copy_from(&x.fixed_rows::<4>(0));
            out[Aug::FA] = x[4];
            out[Aug::ZP] = x[5];
        }
    }
    for (v, d1, d2) in [(Aug::ZR, Aug::ZR1, Aug::ZR2), (Aug::F, Aug::F1, Aug::F2)] {
        out[v] = y[v] + tau * (y[d1] + 0.5 * tau * y[d2]);
        out[d1] = y[d1] + tau * y[d2];
    }
    out
}
