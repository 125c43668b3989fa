//! The driver of the random call sequences: one instance, its FMU states, and what the test
//! expects of each call, from the state table written out in [`super::state_table`].
//!
//! Each call is either *legal* (right state, arguments a correct importer would pass: the
//! expected status is fmi2OK, or fmi2Discard for a step) or *illegal* (wrong state, unknown value
//! reference, NULL array, implausible length, NaN, wrong time, foreign or damaged FMU state: the
//! expected status is fmi2Error with a fresh fmi2Error log message, and nothing changes).

use super::rng::Rng;
use super::run::instantiate;
use super::state_table::{S, Shadow, allowed};
use super::table::{Table, good_real};
use crate::abi::*;
use crate::exports as x;
use crate::state_machine::Call;
use crate::{BaseType, Causality, Enumeration, Integer, Kind, Model, Real, Variable};
use std::marker::PhantomData;

/// A parameter value initialization must refuse (e.g. a negative mass), per FMU.
#[derive(Debug, Clone, Copy)]
pub struct Poison {
    pub vr: u32,
    pub value: f64,
}

impl Poison {
    /// `value` for the Real parameter `name` of `M`.
    pub fn named<M: Model>(name: &str, value: f64) -> Self {
        let variable = M::VARIABLES
            .iter()
            .find(|v| v.name == name && v.kind.base_type() == BaseType::Real)
            .unwrap_or_else(|| panic!("{name} is no Real variable"));
        Poison {
            vr: variable.vr,
            value,
        }
    }
}

/// Counts of what was exercised, to show the test covered what it claims.
#[derive(Debug, Default, Clone)]
pub struct Tally {
    pub calls: u64,
    pub illegal: u64,
    pub steps: u64,
    pub discards: u64,
    pub restores: u64,
    pub resets: u64,
    pub error_states: u64,
}

/// The driver: one instance of `M`, its FMU states, and what the test expects of both.
pub struct Driver<M: Model> {
    c: fmi2Component,
    pub shadow: Shadow,
    states: Vec<(fmi2FMUstate, Shadow)>,
    serialized: Vec<(Vec<u8>, Shadow)>,
    freed_states: Vec<fmi2FMUstate>,
    foreign: Vec<Vec<u8>>,
    table: Table<M>,
    poisons: Vec<Poison>,
    pub tally: Tally,
    rng: Rng,
    trace: Vec<String>,
    _model: PhantomData<M>,
}

const OK: fmi2Status = fmi2Status::OK;
const DISCARD: fmi2Status = fmi2Status::DISCARD;
const ERROR: fmi2Status = fmi2Status::ERROR;

impl<M: Model> Driver<M> {
    /// `foreign` are serialized states of another FMU, to be refused.
    pub fn new(seed: u64, poisons: &[Poison], foreign: Vec<Vec<u8>>) -> Self {
        Driver {
            c: instantiate::<M>("fuzzed"),
            shadow: Shadow::new(),
            states: Vec::new(),
            serialized: Vec::new(),
            freed_states: Vec::new(),
            foreign,
            table: Table::of(),
            poisons: poisons.to_vec(),
            tally: Tally::default(),
            rng: Rng::new(seed),
            trace: Vec::new(),
            _model: PhantomData,
        }
    }

    pub fn component(&self) -> fmi2Component {
        self.c
    }

    fn emitted(&self) -> (u64, Option<String>) {
        // SAFETY: `c` is our live component; the reference is dropped at once.
        let log = unsafe { x::log::<M>(self.c) }.unwrap();
        (log.emitted(), log.recent().last().cloned())
    }

    /// Runs one call and checks its status against `expect`; an fmi2Error must come with a
    /// fresh fmi2Error message (naming the state, if `wrong_state`).
    fn check(
        &mut self,
        what: String,
        expect: &[fmi2Status],
        wrong_state: bool,
        call: impl FnOnce() -> fmi2Status,
    ) -> fmi2Status {
        let (before, _) = self.emitted();
        let status = call();
        self.tally.calls += 1;
        self.trace.push(format!("{what} -> {status}"));
        if self.trace.len() > 40 {
            self.trace.remove(0);
        }
        let (after, last) = self.emitted();
        if !expect.contains(&status) {
            panic!(
                "{what}: status {status}, expected one of {expect:?} in {:?}\nlast message: \
                 {last:?}\nlast calls:\n{}",
                self.shadow,
                self.trace.join("\n")
            );
        }
        if status == ERROR {
            let last = last.unwrap_or_default();
            assert!(
                after > before && last.starts_with("[fmi2Error]"),
                "{what}: fmi2Error without a message (last: {last:?})"
            );
            if wrong_state {
                assert!(last.contains("is not allowed in state"), "{what}: {last}");
            }
        }
        status
    }

    /// What a getter may answer: with a parameter initialization refuses (during initialization
    /// or in the Error state it led to), computed values cannot be had, and saying so
    /// (fmi2Error) is right.
    fn computable(&self) -> &'static [fmi2Status] {
        let init_or_error = matches!(self.shadow.state, S::Init | S::Error);
        if init_or_error && !self.shadow.poisoned.is_empty() {
            &[OK, ERROR]
        } else {
            &[OK]
        }
    }

    /// A call that must be refused: fmi2Error, a message, and no change of state.
    fn refused(&mut self, what: String, wrong_state: bool, call: impl FnOnce() -> fmi2Status) {
        self.tally.illegal += 1;
        self.check(what, &[ERROR], wrong_state, call);
    }

    /// A call that is legal if the state allows it; refused (and nothing changes) otherwise.
    fn legal(
        &mut self,
        call: Call,
        what: String,
        ok: &[fmi2Status],
        body: impl FnOnce() -> fmi2Status,
    ) -> Option<fmi2Status> {
        if allowed(self.shadow.state, call) {
            Some(self.check(what, ok, false, body))
        } else {
            self.refused(format!("{what} in {:?}", self.shadow.state), true, body);
            None
        }
    }

    /// One random call.
    pub fn step_random(&mut self) {
        match self.rng.below(20) {
            0 => self.setup_experiment(),
            1 => self.enter_init(),
            2 => self.exit_init(),
            3..=5 => self.do_step(),
            6 => self.terminate(),
            7 if self.rng.chance(0.2) => self.reset(),
            7 => self.debug_logging(),
            8 | 9 => self.set(),
            10 | 11 => self.get(),
            12 => self.get_state(),
            13 => self.set_state(),
            14 => self.free_state(),
            15 => self.serialize(),
            16 => self.deserialize(),
            17 => self.directional_derivative(),
            18 => self.status_and_cancel(),
            _ => self.null_arguments(),
        }
    }

    fn setup_experiment(&mut self) {
        let c = self.c;
        if self.rng.chance(0.2) {
            let start = [f64::NAN, f64::INFINITY][self.rng.below(2)];
            // SAFETY: live component.
            self.refused(
                format!("fmi2SetupExperiment(start {start})"),
                false,
                || unsafe { x::setup_experiment::<M>(c, 0, 0.0, start, 0, 0.0) },
            );
            return;
        }
        let start = [0.0, 0.25, -1.0][self.rng.below(3)];
        // SAFETY: live component.
        let status = self.legal(
            Call::SetupExperiment,
            format!("fmi2SetupExperiment({start})"),
            &[OK],
            || unsafe { x::setup_experiment::<M>(c, 0, 0.0, start, 0, 0.0) },
        );
        if status.is_some() {
            self.shadow.time = start;
        }
    }

    fn enter_init(&mut self) {
        let c = self.c;
        // SAFETY: live component.
        let status = self.legal(
            Call::EnterInitializationMode,
            "fmi2EnterInitializationMode".into(),
            &[OK],
            || unsafe { x::simple::<M>(c, Call::EnterInitializationMode) },
        );
        if status.is_some() {
            self.shadow.state = S::Init;
        }
    }

    fn exit_init(&mut self) {
        let c = self.c;
        let poisoned = !self.shadow.poisoned.is_empty();
        let expect: &[fmi2Status] = if poisoned { &[ERROR] } else { &[OK] };
        // SAFETY: live component.
        let status = self.legal(
            Call::ExitInitializationMode,
            "fmi2ExitInitializationMode".into(),
            expect,
            || unsafe { x::simple::<M>(c, Call::ExitInitializationMode) },
        );
        match status {
            Some(OK) => self.shadow.state = S::StepComplete,
            Some(_) => {
                self.shadow.state = S::Error;
                self.tally.error_states += 1;
            }
            None => {}
        }
    }

    fn do_step(&mut self) {
        let c = self.c;
        let t = self.shadow.time;
        if self.shadow.state == S::StepComplete && self.rng.chance(0.15) {
            let (time, h) = match self.rng.below(4) {
                0 => (t + 1.0, 1e-3),
                1 => (t, 0.0),
                2 => (t, -1e-3),
                _ => (f64::NAN, 1e-3),
            };
            // SAFETY: live component.
            self.refused(format!("fmi2DoStep({time}, {h})"), false, || unsafe {
                x::do_step::<M>(c, time, h, 0)
            });
            return;
        }
        let h = [1e-4, 1e-3, 1e-3, 5e-3, 0.02][self.rng.below(5)];
        // SAFETY: live component.
        let status = self.legal(
            Call::DoStep,
            format!("fmi2DoStep({t}, {h})"),
            &[OK, DISCARD],
            || unsafe { x::do_step::<M>(c, t, h, 0) },
        );
        match status {
            Some(OK) => {
                self.shadow.time = t + h;
                self.tally.steps += 1;
            }
            Some(_) => {
                self.shadow.state = S::StepFailed;
                self.tally.discards += 1;
            }
            None => {}
        }
    }

    fn terminate(&mut self) {
        let c = self.c;
        // SAFETY: live component.
        if self
            .legal(Call::Terminate, "fmi2Terminate".into(), &[OK], || unsafe {
                x::simple::<M>(c, Call::Terminate)
            })
            .is_some()
        {
            self.shadow.state = S::Terminated;
        }
    }

    pub fn reset(&mut self) {
        let c = self.c;
        // SAFETY: live component.
        if self
            .legal(Call::Reset, "fmi2Reset".into(), &[OK], || unsafe {
                x::reset::<M>(c)
            })
            .is_some()
        {
            self.shadow = Shadow::new();
            self.tally.resets += 1;
        }
    }

    fn debug_logging(&mut self) {
        let c = self.c;
        let on = fmi2Boolean::from(self.rng.chance(0.3));
        if self.rng.chance(0.3) {
            let bogus = [c"noSuchCategory".as_ptr()];
            // SAFETY: one valid C string.
            self.refused(
                "fmi2SetDebugLogging(noSuchCategory)".into(),
                false,
                || unsafe { x::set_debug_logging::<M>(c, on, 1, bogus.as_ptr()) },
            );
            return;
        }
        let names = [c"logEvents".as_ptr(), c"logCalls".as_ptr()];
        let n = self.rng.below(3);
        // SAFETY: `n` <= 2 valid C strings.
        self.legal(
            Call::SetDebugLogging,
            format!("fmi2SetDebugLogging({on}, {n})"),
            &[OK],
            || unsafe { x::set_debug_logging::<M>(c, on, n, names.as_ptr()) },
        );
    }

    fn set(&mut self) {
        let state = self.shadow.state;
        let settable = match state {
            S::Instantiated | S::Init => &self.table.initial,
            _ => &self.table.running,
        };
        let roll = self.rng.below(10);
        let Some(&v) = self.rng.pick(settable) else {
            return;
        };
        if roll == 0 {
            self.set_unsettable(state);
        } else if roll == 1 {
            self.set_bad_value(v);
        } else if roll == 2 && matches!(state, S::Instantiated | S::Init) {
            self.set_poison();
        } else {
            self.set_good(v);
        }
    }

    fn set_good(&mut self, v: &'static Variable<M>) {
        let c = self.c;
        let vr = v.vr;
        let status = match v.kind {
            Kind::Real(..) => {
                let value = good_real(v, &mut self.rng);
                // SAFETY: one reference, one value.
                self.legal(
                    Call::Set,
                    format!("fmi2SetReal({} = {value})", v.name),
                    &[OK],
                    || unsafe { x::set_real::<M>(c, &vr, 1, &value) },
                )
            }
            Kind::Integer(Integer { start, .. }, _)
            | Kind::Enumeration(Enumeration { start, .. }, _) => {
                let value = start.unwrap_or(1);
                // SAFETY: one reference, one value.
                self.legal(
                    Call::Set,
                    format!("fmi2SetInteger({} = {value})", v.name),
                    &[OK],
                    || unsafe { x::set_integer::<M>(c, &vr, 1, &value) },
                )
            }
            Kind::Boolean(..) => {
                let value = fmi2Boolean::from(self.rng.chance(0.5));
                // SAFETY: one reference, one value.
                self.legal(
                    Call::Set,
                    format!("fmi2SetBoolean({} = {value})", v.name),
                    &[OK],
                    || unsafe { x::set_boolean::<M>(c, &vr, 1, &value) },
                )
            }
            Kind::String(..) => {
                let value = c"text".as_ptr();
                // SAFETY: one reference, one valid C string.
                self.legal(
                    Call::Set,
                    format!("fmi2SetString({})", v.name),
                    &[OK],
                    || unsafe { x::set_string::<M>(c, &vr, 1, &value) },
                )
            }
        };
        if status.is_some() {
            self.shadow.poisoned.retain(|p| *p != vr);
        }
    }

    /// An output, a local or (while stepping) a fixed parameter: never settable now.
    fn set_unsettable(&mut self, state: S) {
        let c = self.c;
        let mut candidates: Vec<&'static Variable<M>> = self.table.never.clone();
        if state == S::StepComplete {
            candidates.extend(
                self.table
                    .initial
                    .iter()
                    .filter(|v| !self.table.running.iter().any(|r| std::ptr::eq(*r, **v))),
            );
        }
        let candidates: Vec<_> = candidates
            .into_iter()
            .filter(|v| v.kind.base_type() == BaseType::Real)
            .collect();
        let Some(&v) = self.rng.pick(&candidates) else {
            return;
        };
        let (vr, value) = (v.vr, 1.0);
        // SAFETY: one reference, one value.
        self.refused(
            format!("fmi2SetReal({}, not settable in {state:?})", v.name),
            !allowed(state, Call::Set),
            || unsafe { x::set_real::<M>(c, &vr, 1, &value) },
        );
    }

    /// NaN, an infinite input, a value outside the declared range, an unknown reference.
    fn set_bad_value(&mut self, v: &'static Variable<M>) {
        let c = self.c;
        let wrong_state = !allowed(self.shadow.state, Call::Set);
        match v.kind {
            Kind::Real(Real { min, max, .. }, _) => {
                let mut bad = vec![f64::NAN];
                if v.causality == Causality::Input {
                    bad.extend([f64::INFINITY, f64::NEG_INFINITY]);
                }
                bad.extend(min.map(|m| m - 1.0 - m.abs()));
                bad.extend(max.map(|m| m + 1.0 + m.abs()));
                let value = *self.rng.pick(&bad).unwrap();
                let vrs = [v.vr, self.table.unknown_vr(BaseType::Real, &mut self.rng)];
                let values = [good_real(v, &mut self.rng), value];
                // A good first element, then a bad value or an unknown reference.
                let (vrs, values) = if self.rng.chance(0.5) {
                    ([v.vr, v.vr], [values[0], value])
                } else {
                    (vrs, [values[0], 1.0])
                };
                // SAFETY: two references, two values.
                self.refused(
                    format!("fmi2SetReal({:?} = {values:?})", vrs),
                    wrong_state,
                    || unsafe { x::set_real::<M>(c, vrs.as_ptr(), 2, values.as_ptr()) },
                );
            }
            Kind::Integer(..) | Kind::Enumeration(..) => {
                let value = match v.kind {
                    Kind::Integer(Integer { max: Some(m), .. }, _) if m < i32::MAX => m + 1,
                    Kind::Integer(Integer { min: Some(m), .. }, _) if m > i32::MIN => m - 1,
                    Kind::Enumeration(..) => [0, -7, i32::MAX][self.rng.below(3)],
                    _ => return,
                };
                let vr = v.vr;
                // SAFETY: one reference, one value.
                self.refused(
                    format!("fmi2SetInteger({} = {value})", v.name),
                    wrong_state,
                    || unsafe { x::set_integer::<M>(c, &vr, 1, &value) },
                );
            }
            _ => {
                let vr = self.table.unknown_vr(v.kind.base_type(), &mut self.rng);
                let value = fmi2True;
                // SAFETY: one reference, one value.
                self.refused(
                    format!("fmi2SetBoolean(unknown {vr})"),
                    wrong_state,
                    || unsafe { x::set_boolean::<M>(c, &vr, 1, &value) },
                );
            }
        }
    }

    /// A parameter value that initialization must refuse; refusing it already at fmi2Set is
    /// as good.
    fn set_poison(&mut self) {
        let c = self.c;
        let Some(&Poison { vr, value }) = self.rng.pick(&self.poisons) else {
            return;
        };
        // SAFETY: one reference, one value.
        let status = self.check(
            format!("fmi2SetReal(poison {vr} = {value})"),
            &[OK, ERROR],
            false,
            || unsafe { x::set_real::<M>(c, &vr, 1, &value) },
        );
        if status == OK && !self.shadow.poisoned.contains(&vr) {
            self.shadow.poisoned.push(vr);
        }
    }

    fn get(&mut self) {
        let c = self.c;
        let base = [
            BaseType::Real,
            BaseType::Real,
            BaseType::Integer,
            BaseType::Boolean,
            BaseType::String,
        ][self.rng.below(5)];
        let all = self.table.vrs(base);
        if all.is_empty() {
            return;
        }
        let mut vrs: Vec<u32> = (0..1 + self.rng.below(4))
            .map(|_| *self.rng.pick(&all).unwrap())
            .collect();
        let bad = self.rng.chance(0.15);
        if bad {
            let at = self.rng.below(vrs.len());
            vrs[at] = self.table.unknown_vr(base, &mut self.rng);
        }
        let n = vrs.len();
        let what = format!("fmi2Get{base:?}({vrs:?})");
        let ptr = vrs.as_ptr();
        let run = |d: &mut Self, body: &mut dyn FnMut() -> fmi2Status| {
            if bad {
                let wrong = !allowed(d.shadow.state, Call::Get);
                d.refused(what.clone(), wrong, body);
            } else {
                let expect = d.computable();
                d.legal(Call::Get, what.clone(), expect, body);
            }
        };
        // SAFETY (all four): `n` references and room for `n` values.
        match base {
            BaseType::Real => {
                let mut out = vec![0.0; n];
                run(self, &mut || unsafe {
                    x::get_real::<M>(c, ptr, n, out.as_mut_ptr())
                });
                if !bad && allowed(self.shadow.state, Call::Get) && self.shadow.state != S::Error {
                    assert!(out.iter().all(|v| !v.is_nan()), "{what}: NaN in {out:?}");
                }
            }
            BaseType::Integer => {
                let mut out = vec![0; n];
                run(self, &mut || unsafe {
                    x::get_integer::<M>(c, ptr, n, out.as_mut_ptr())
                });
            }
            BaseType::Boolean => {
                let mut out = vec![0; n];
                run(self, &mut || unsafe {
                    x::get_boolean::<M>(c, ptr, n, out.as_mut_ptr())
                });
            }
            BaseType::String => {
                let mut out = vec![std::ptr::null(); n];
                run(self, &mut || unsafe {
                    x::get_string::<M>(c, ptr, n, out.as_mut_ptr())
                });
            }
        }
    }

    fn get_state(&mut self) {
        let c = self.c;
        let update = !self.states.is_empty() && self.rng.chance(0.3);
        let at = self.rng.below(self.states.len());
        let mut slot: fmi2FMUstate = if update {
            self.states[at].0
        } else {
            std::ptr::null_mut()
        };
        // SAFETY: a valid out-pointer.
        let status = self.legal(Call::FmuState, "fmi2GetFMUstate".into(), &[OK], || unsafe {
            x::get_fmu_state::<M>(c, &mut slot)
        });
        if status.is_some() {
            if update {
                assert_eq!(slot, self.states[at].0, "an update keeps the pointer");
                self.states[at].1 = self.shadow.clone();
            } else {
                assert!(!slot.is_null());
                self.states.push((slot, self.shadow.clone()));
            }
        }
    }

    /// A pointer that is not a live state of this instance: a freed one (unless its address
    /// was reused by a newer state), else an address no allocation returns.
    fn stale_state(&self) -> fmi2FMUstate {
        let live = |p: &fmi2FMUstate| self.states.iter().any(|(s, _)| s == p);
        let stale = self.freed_states.iter().rev().find(|p| !live(p));
        stale.copied().unwrap_or(0x40usize as fmi2FMUstate)
    }

    fn set_state(&mut self) {
        let c = self.c;
        if self.rng.chance(0.2) || self.states.is_empty() {
            let stale = self.stale_state();
            // SAFETY: the pointer is only compared with the states handed out, never read.
            self.refused("fmi2SetFMUstate(not ours)".into(), false, || unsafe {
                x::set_fmu_state::<M>(c, stale)
            });
            return;
        }
        let (state, shadow) = self.states[self.rng.below(self.states.len())].clone();
        // SAFETY: a state this instance handed out.
        if self
            .legal(Call::FmuState, "fmi2SetFMUstate".into(), &[OK], || unsafe {
                x::set_fmu_state::<M>(c, state)
            })
            .is_some()
        {
            self.shadow = shadow;
            self.tally.restores += 1;
        }
    }

    fn free_state(&mut self) {
        let c = self.c;
        if self.states.is_empty() || self.rng.chance(0.2) {
            let mut stale = self.stale_state();
            // SAFETY: the pointer is only compared with the states handed out, never read.
            self.refused("fmi2FreeFMUstate(not ours)".into(), false, || unsafe {
                x::free_fmu_state::<M>(c, &mut stale)
            });
            return;
        }
        let at = self.rng.below(self.states.len());
        let mut state = self.states[at].0;
        // SAFETY: a state this instance handed out.
        if self
            .legal(
                Call::FmuState,
                "fmi2FreeFMUstate".into(),
                &[OK],
                || unsafe { x::free_fmu_state::<M>(c, &mut state) },
            )
            .is_some()
        {
            assert!(state.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
            let (freed, _) = self.states.swap_remove(at);
            self.freed_states.push(freed);
        }
    }

    fn serialize(&mut self) {
        let c = self.c;
        let Some((state, shadow)) = self.rng.pick(&self.states).cloned() else {
            return;
        };
        let mut size = 0usize;
        // SAFETY: a state of ours and a valid out-pointer.
        if self
            .legal(
                Call::FmuState,
                "fmi2SerializedFMUstateSize".into(),
                &[OK],
                || unsafe { x::serialized_fmu_state_size::<M>(c, state, &mut size) },
            )
            .is_none()
        {
            return;
        }
        let mut bytes = vec![0 as fmi2Byte; size];
        if self.rng.chance(0.2) && size > 1 {
            // SAFETY: the buffer holds `size` bytes; the FMU is told one byte fewer.
            self.refused(
                "fmi2SerializeFMUstate(short buffer)".into(),
                false,
                || unsafe { x::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr(), size - 1) },
            );
            return;
        }
        // SAFETY: the buffer holds `size` bytes.
        self.legal(
            Call::FmuState,
            "fmi2SerializeFMUstate".into(),
            &[OK],
            || unsafe { x::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr(), size) },
        );
        let bytes: Vec<u8> = bytes.into_iter().map(|b| b as u8).collect();
        if self.serialized.len() < 16 {
            self.serialized.push((bytes, shadow));
        } else {
            let at = self.rng.below(16);
            self.serialized[at] = (bytes, shadow);
        }
    }

    fn deserialize(&mut self) {
        let c = self.c;
        let Some((bytes, shadow)) = self.rng.pick(&self.serialized).cloned() else {
            return;
        };
        if self.rng.chance(0.5) {
            let damaged = damage(&bytes, &self.foreign, &mut self.rng);
            let mut out: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: `damaged.len()` readable bytes and a valid out-pointer.
            self.refused(
                format!("fmi2DeSerializeFMUstate({} damaged bytes)", damaged.len()),
                false,
                || unsafe {
                    x::deserialize_fmu_state::<M>(
                        c,
                        damaged.as_ptr().cast(),
                        damaged.len(),
                        &mut out,
                    )
                },
            );
            assert!(out.is_null(), "a refused state is not handed out");
            return;
        }
        let mut out: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `bytes.len()` readable bytes and a valid out-pointer.
        if self
            .legal(
                Call::FmuState,
                "fmi2DeSerializeFMUstate".into(),
                &[OK],
                || unsafe {
                    x::deserialize_fmu_state::<M>(c, bytes.as_ptr().cast(), bytes.len(), &mut out)
                },
            )
            .is_some()
        {
            self.states.push((out, shadow));
        }
    }

    fn directional_derivative(&mut self) {
        let c = self.c;
        let (Some(&u), Some(&k)) = (
            self.rng.pick(&self.table.outputs),
            self.rng.pick(&self.table.inputs),
        ) else {
            return;
        };
        let (unknown, known) = (vec![u], vec![k]);
        let seed = vec![1.0; known.len()];
        let mut out = vec![0.0; unknown.len()];
        let what = "fmi2GetDirectionalDerivative".to_owned();
        // SAFETY: arrays of the announced lengths.
        let body = || unsafe {
            x::get_directional_derivative::<M>(
                c,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        if M::INFO.capabilities.provides_directional_derivative {
            let expect = self.computable();
            self.legal(Call::GetDirectionalDerivative, what, expect, body);
        } else {
            let wrong = !allowed(self.shadow.state, Call::GetDirectionalDerivative);
            self.refused(what, wrong, body);
        }
    }

    fn status_and_cancel(&mut self) {
        let c = self.c;
        if self.rng.chance(0.3) {
            // SAFETY: live component.
            self.refused("fmi2CancelStep".into(), true, || unsafe {
                x::cancel_step::<M>(c)
            });
            return;
        }
        let mut time = f64::NAN;
        let kind = fmi2StatusKind::LAST_SUCCESSFUL_TIME;
        // SAFETY: a valid out-pointer.
        let status = self.legal(
            Call::GetStatus,
            "fmi2GetRealStatus(lastSuccessfulTime)".into(),
            &[OK],
            || unsafe { x::get_status::<M, f64>(c, kind, &mut time, x::last_successful_time::<M>) },
        );
        if status.is_some() && self.shadow.state == S::StepComplete {
            assert_eq!(
                time.to_bits(),
                self.shadow.time.to_bits(),
                "lastSuccessfulTime"
            );
        }
    }

    /// NULL arrays with a non-zero length, an implausible length, a NULL out-pointer, NULL
    /// component: refused, never dereferenced.
    fn null_arguments(&mut self) {
        let c = self.c;
        let vr = self.table.vrs(BaseType::Real)[0];
        let mut one = [0.0];
        let wrong_get = !allowed(self.shadow.state, Call::Get);
        let wrong_set = !allowed(self.shadow.state, Call::Set);
        match self.rng.below(6) {
            // SAFETY: NULL with n = 1 must be refused before any read.
            0 => self.refused("fmi2GetReal(NULL vr)".into(), wrong_get, || unsafe {
                x::get_real::<M>(c, std::ptr::null(), 1, one.as_mut_ptr())
            }),
            // SAFETY: as above.
            1 => self.refused("fmi2SetReal(NULL value)".into(), wrong_set, || unsafe {
                x::set_real::<M>(c, &vr, 1, std::ptr::null())
            }),
            // SAFETY: a length beyond any model is refused before any read.
            2 => self.refused("fmi2GetReal(n = usize::MAX)".into(), wrong_get, || unsafe {
                x::get_real::<M>(c, &vr, usize::MAX, one.as_mut_ptr())
            }),
            // SAFETY: as above.
            3 => self.refused("fmi2GetFMUstate(NULL)".into(), false, || unsafe {
                x::get_fmu_state::<M>(c, std::ptr::null_mut())
            }),
            4 => {
                // SAFETY: a NULL component is refused before any read; there is no log to check.
                let status = unsafe { x::do_step::<M>(std::ptr::null_mut(), 0.0, 1e-3, 0) };
                assert_eq!(status, ERROR, "fmi2DoStep(NULL)");
                self.tally.calls += 1;
                self.tally.illegal += 1;
            }
            _ => {
                // n = 0 with NULL arrays is an empty request: fine wherever Get is allowed.
                // SAFETY: nothing is read for n = 0.
                self.legal(
                    Call::Get,
                    "fmi2GetReal(n = 0, NULL)".into(),
                    &[OK],
                    || unsafe { x::get_real::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()) },
                );
            }
        }
    }

    /// Frees the instance, with whatever FMU states are still held (they go with it).
    pub fn free(self) {
        // SAFETY: our live component, not used afterwards.
        unsafe { x::free_instance::<M>(self.c) };
    }
}

/// `bytes` truncated, with a flipped bit, with a trailing byte, empty, or another FMU's state.
fn damage(bytes: &[u8], foreign: &[Vec<u8>], rng: &mut Rng) -> Vec<u8> {
    let mut out = bytes.to_vec();
    match rng.below(6) {
        0 => out.truncate(rng.below(bytes.len())),
        1 => {
            let at = rng.below(out.len());
            out[at] ^= 1 << rng.below(8);
        }
        2 => out.push(0),
        3 => out = (0..rng.below(200) + 1).map(|_| rng.next() as u8).collect(),
        4 if !foreign.is_empty() => out = rng.pick(foreign).unwrap().clone(),
        _ => out.clear(),
    }
    if out.is_empty() {
        out.push(0);
    }
    out
}
