//! The quarter car as a stepping object: inputs in, exact step, outputs out.

use serde::{Deserialize, Serialize};

use super::clock::Clock;
use super::events::{Event, kinds_between};
use super::exact::Derived;
use super::inputs::{Input, InputError, InputPoly, MAX_INPUT_DERIVATIVE_ORDER, check_finite};
use super::mode::{Aug, AugVector, Mode, static_tire_force};
use super::outputs::{Outputs, RealOutput, Wrt, evaluate, partial};
use super::params::{ParamError, Params};
use super::rig::ServoMode;
use super::stepping::{MAX_SUBINTERVALS, Run, StepError, event_at};

/// Everything that defines the plant's future: the serialised form of [`Plant`] (FMU state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// The parameters.
    pub params: Params,
    /// Road height of the initial equilibrium, m (absolute).
    pub zr0: f64,
    /// Current time, s.
    pub time: Clock,
    /// `[zs, zu, zs', zu']`, positions relative to the equilibrium at t0.
    pub x: [f64; 4],
    /// Force the hydraulic actuator delivers, N (0 when it is ideal).
    pub actuator_force: f64,
    /// Wheel pan position from mid-stroke (the road height at t0), m (0 when the road is
    /// ideal).
    pub pan: f64,
    /// Road relative to `zr0` over the coming step.
    pub road: InputPoly,
    /// Actuator force over the coming step.
    pub force: InputPoly,
    /// Current mode.
    pub mode: Mode,
    /// Accumulated time without tire contact, s.
    pub airborne_time: Clock,
    /// Mode switches since t0.
    pub event_count: u64,
    /// The latest mode switch.
    pub last_event: Option<Event>,
}

impl PlantState {
    /// Rejects a (restored) state with a non-finite value, naming it.
    fn check_finite(&self) -> Result<(), ParamError> {
        let [zs, zu, vs, vu] = self.x;
        let (r, f) = (self.road, self.force);
        let values = [
            ("zs", zs),
            ("zu", zu),
            ("zs_dot", vs),
            ("zu_dot", vu),
            ("actuator_force", self.actuator_force),
            ("pan_position", self.pan),
            ("zr", r.value),
            ("zr_dot", r.d1),
            ("zr_ddot", r.d2),
            ("F", f.value),
            ("F_dot", f.d1),
            ("F_ddot", f.d2),
            ("airborne_time", self.airborne_time.value()),
        ];
        match values.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((name, value)) => Err(ParamError::StateNotFinite { name, value }),
            None => Ok(()),
        }
    }
}

impl PlantState {
    /// Rejects a (restored) state whose mode has an ideal cylinder in a servo's piece, or a
    /// hydraulic cylinder's state beyond its limit.
    fn check_servo_modes(&self) -> Result<(), ParamError> {
        let p = &self.params;
        let pieces = [
            (
                "actuator",
                p.actuator_servo(),
                self.mode.actuator,
                self.actuator_force,
            ),
            ("road_actuator", p.pan_servo(), self.mode.pan, self.pan),
        ];
        for (name, servo, mode, x) in pieces {
            let bad = match servo {
                None => mode != ServoMode::FOLLOW || x != 0.0,
                Some(s) => x.abs() > s.limit,
            };
            if bad {
                return Err(ParamError::ServoStateInvalid { name });
            }
        }
        Ok(())
    }
}

/// What happened during one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Mode switches inside the step (those at its end, when input derivatives expire, included).
    pub events: u32,
    /// Time without contact inside the step, s.
    pub airborne_time: f64,
}

/// The 2-DOF quarter car, linear or with tire lift-off and spring lift, integrated exactly.
///
/// Use: [`Plant::new`], then per communication point [`Plant::set_road`] / [`Plant::set_force`]
/// (and optionally [`Plant::set_input_derivative`]), [`Plant::outputs`], [`Plant::step`].
/// Clone, compare and (de)serialise it as the FMU state: the continuation is bit-identical.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "PlantState", into = "PlantState")]
pub struct Plant {
    state: PlantState,
    derived: Derived,
}

impl PartialEq for Plant {
    /// The derived tables are a function of the parameters; only the state counts.
    fn eq(&self, other: &Self) -> bool {
        self.state == other.state
    }
}

impl TryFrom<PlantState> for Plant {
    type Error = ParamError;

    fn try_from(state: PlantState) -> Result<Self, ParamError> {
        state.params.validate()?;
        if !state.zr0.is_finite() {
            return Err(ParamError::RoadNotFinite { value: state.zr0 });
        }
        let t0 = state.time.value();
        if !t0.is_finite() {
            return Err(ParamError::StartTimeNotFinite { value: t0 });
        }
        state.check_finite()?;
        state.check_servo_modes()?;
        let derived = Derived::new(&state.params);
        Ok(Self { state, derived })
    }
}

impl From<Plant> for PlantState {
    fn from(plant: Plant) -> Self {
        plant.state
    }
}

impl Plant {
    /// A plant at rest in its static equilibrium on a flat road at height `zr0`, at t = 0.
    pub fn new(params: Params, zr0: f64) -> Result<Self, ParamError> {
        Self::new_at(params, zr0, 0.0)
    }

    /// As [`Plant::new`], starting at time `t0`.
    pub fn new_at(params: Params, zr0: f64, t0: f64) -> Result<Self, ParamError> {
        let mut plant = Self::try_from(PlantState {
            params,
            zr0,
            time: Clock::at(t0),
            x: [0.0; 4],
            actuator_force: 0.0,
            pan: 0.0,
            road: InputPoly::default(),
            force: InputPoly::default(),
            mode: Mode::LINEAR,
            airborne_time: Clock::default(),
            event_count: 0,
            last_event: None,
        })?;
        plant.state.mode = plant.derived.mode_at(&plant.aug(), Mode::LINEAR);
        Ok(plant)
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.state.params
    }

    /// The serialisable state.
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.state.time.value()
    }

    /// Current mode.
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// Absolute static equilibrium `(zs0, zu0, zr0)` the outputs are relative to.
    pub fn equilibrium(&self) -> (f64, f64, f64) {
        let (zs0, zu0) = self.state.params.equilibrium(self.state.zr0);
        (zs0, zu0, self.state.zr0)
    }

    /// Current road height (absolute), m.
    pub fn road(&self) -> f64 {
        self.state.zr0 + self.state.road.value
    }

    /// Current actuator force command `F`, N.
    pub fn force(&self) -> f64 {
        self.state.force.value
    }

    /// Force the actuator delivers now, N: `F` when ideal, the cylinder's force when not.
    pub fn actuator_force(&self) -> f64 {
        match self.state.params.actuator_servo() {
            None => self.state.force.value,
            Some(_) => self.state.actuator_force,
        }
    }

    /// Height of the surface under the tire (absolute, like `zr`), m: the road when ideal, the
    /// wheel pan when not.
    pub fn pan_height(&self) -> f64 {
        match self.state.params.pan_servo() {
            None => self.road(),
            Some(_) => self.state.zr0 + self.state.pan,
        }
    }

    /// Mode switches since t0.
    pub fn event_count(&self) -> u64 {
        self.state.event_count
    }

    /// The latest mode switch.
    pub fn last_event(&self) -> Option<Event> {
        self.state.last_event
    }

    /// Sets the road height (absolute, m). A jump `dz` from the current value is a step road:
    /// the tire damper passes the impulse `bt*dz` to the wheel (`zu' += bt*dz/mu`).
    ///
    /// With tire lift-off only the part of the jump that pushes into the tire counts: the road
    /// rising above `max(old road, wheel)`. So a wheel in contact gets `bt*max(dz, 0)` (the road
    /// never pulls), an airborne wheel gets the impulse of the road overtaking it, and a falling
    /// road gives none. Clears the road's derivatives.
    pub fn set_road(&mut self, zr: f64) -> Result<(), InputError> {
        check_finite(Input::Road, 0, zr)?;
        let p = &self.state.params;
        let r_new = zr - self.state.zr0;
        if self.state.road == InputPoly::constant(r_new) {
            // The usual case of a master setting every input at every point: nothing changes.
            return Ok(());
        }
        let r_old = self.state.road.value;
        let push = if p.pan_servo().is_some() {
            // The tire stands on the pan, which follows the road through its servo: no jump.
            0.0
        } else if p.tire_liftoff {
            let wheel = self.state.x[Aug::ZU] - static_tire_force(p) / p.vehicle.kt;
            (r_new - r_old.max(wheel)).max(0.0)
        } else {
            r_new - r_old
        };
        self.state.x[Aug::VU] += p.vehicle.bt * push / p.vehicle.mu;
        self.state.road = InputPoly::constant(r_new);
        self.refresh_mode(&mut |_| {});
        Ok(())
    }

    /// Sets the actuator force (N), held over the step unless derivatives are set. Clears its
    /// derivatives.
    pub fn set_force(&mut self, f: f64) -> Result<(), InputError> {
        check_finite(Input::Force, 0, f)?;
        if self.state.force != InputPoly::constant(f) {
            self.state.force = InputPoly::constant(f);
            self.refresh_mode(&mut |_| {});
        }
        Ok(())
    }

    /// Sets the `order`-th time derivative (1 or 2) of an input for the coming step only (FMI
    /// `fmi2SetRealInputDerivatives`); the input is then a polynomial over the step.
    pub fn set_input_derivative(
        &mut self,
        input: Input,
        order: u32,
        value: f64,
    ) -> Result<(), InputError> {
        if order == 0 || order > MAX_INPUT_DERIVATIVE_ORDER {
            return Err(InputError::UnsupportedOrder { input, order });
        }
        check_finite(input, order, value)?;
        let poly = match input {
            Input::Road => &mut self.state.road,
            Input::Force => &mut self.state.force,
        };
        if order == 1 {
            poly.d1 = value;
        } else {
            poly.d2 = value;
        }
        self.refresh_mode(&mut |_| {});
        Ok(())
    }

    /// Advances by `h` seconds, exactly, locating the switches inside. On error nothing changes.
    pub fn step(&mut self, h: f64) -> Result<StepReport, StepError> {
        self.step_with(h, |_| {})
    }

    /// As [`Plant::step`], calling `on_event` for each switch in time order. If the step then
    /// fails ([`StepError::Chattering`]) the reported events are void.
    pub fn step_with(
        &mut self,
        h: f64,
        mut on_event: impl FnMut(&Event),
    ) -> Result<StepReport, StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStep { h });
        }
        let n = (h / self.derived.max_subinterval).ceil().max(1.0);
        if n > MAX_SUBINTERVALS {
            return Err(StepError::TooLong { h });
        }
        let dt = h / n;
        let t0 = self.state.time.value();
        let mut run = Run {
            y: self.aug(),
            mode: self.state.mode,
            airborne: 0.0,
            events: 0,
            crossings: 0,
            last_event: None,
        };
        let mut i = 0.0;
        while i < n {
            let t_start = t0 + i * dt;
            self.derived
                .advance_subinterval(&mut run, dt, t_start, &mut on_event)?;
            i += 1.0;
        }
        let derivatives_expire = [self.state.road, self.state.force]
            .iter()
            .any(|u| u.d1 != 0.0 || u.d2 != 0.0);
        self.commit(&run, h);
        let at_end = if derivatives_expire {
            self.refresh_mode(&mut on_event)
        } else {
            0
        };
        Ok(StepReport {
            events: run.events + at_end,
            airborne_time: run.airborne,
        })
    }

    /// The outputs at the current instant, after the current inputs.
    pub fn outputs(&self) -> Outputs {
        let mode = self.state.mode;
        evaluate(
            &self.derived.table(mode).outputs,
            mode,
            &self.aug(),
            self.state.airborne_time.value(),
        )
    }

    /// Analytic partial derivative of an output w.r.t. an input or a state variable at the
    /// current instant, in the current mode (for `fmi2GetDirectionalDerivative`). The road
    /// impulse of a jump is not part of it: partials describe the smooth response.
    pub fn partial(&self, output: RealOutput, wrt: Wrt) -> f64 {
        partial(&self.derived.table(self.state.mode).outputs, output, wrt)
    }

    /// The augmented vector of the current instant.
    fn aug(&self) -> AugVector {
        let s = &self.state;
        let mut y = AugVector::zeros();
        y.fixed_rows_mut::<4>(0).copy_from_slice(&s.x);
        y[Aug::FA] = s.actuator_force;
        y[Aug::ZP] = s.pan;
        y[Aug::ZR] = s.road.value;
        y[Aug::ZR1] = s.road.d1;
        y[Aug::ZR2] = s.road.d2;
        y[Aug::F] = s.force.value;
        y[Aug::F1] = s.force.d1;
        y[Aug::F2] = s.force.d2;
        y[Aug::ONE] = 1.0;
        y
    }

    /// Takes the end of a successful step; the inputs keep their end values, derivatives expire.
    fn commit(&mut self, run: &Run, h: f64) {
        let s = &mut self.state;
        s.x.copy_from_slice(run.y.fixed_rows::<4>(0).as_slice());
        // An ideal cylinder has no state: its entry stays exactly 0.
        if s.params.actuator_servo().is_some() {
            s.actuator_force = run.y[Aug::FA];
        }
        if s.params.pan_servo().is_some() {
            s.pan = run.y[Aug::ZP];
        }
        s.road = InputPoly::constant(run.y[Aug::ZR]);
        s.force = InputPoly::constant(run.y[Aug::F]);
        s.mode = run.mode;
        s.time.add(h);
        s.airborne_time.add(run.airborne);
        s.event_count += u64::from(run.events);
        if run.last_event.is_some() {
            s.last_event = run.last_event;
        }
    }

    /// Re-evaluates the mode after an input change at the current instant; returns the number
    /// of switches it made (recorded as events at the current time).
    fn refresh_mode(&mut self, on_event: &mut dyn FnMut(&Event)) -> u32 {
        let y = self.aug();
        let new_mode = self.derived.mode_at(&y, self.state.mode);
        let mut count = 0;
        for kind in kinds_between(self.state.mode, new_mode) {
            let event = event_at(self.state.time.value(), kind, &y);
            on_event(&event);
            self.state.last_event = Some(event);
            self.state.event_count += 1;
            count += 1;
        }
        self.state.mode = new_mode;
        count
    }
}
