//! One FMU instance: the FMI semantics of every call, in safe Rust.
//!
//! `exports` converts C arguments into slices and strings and calls these methods; everything a
//! call means (state checks, value-reference checks, start values, time bookkeeping, FMU states)
//! happens here, so it can be tested without a C caller.

use crate::guid::guid;
use crate::logging::{Category, Log};
use crate::model::{Model, ModelError, ModelResult};
use crate::resource::resource_path;
use crate::snapshot;
use crate::state_machine::{Api, Call, State};
use crate::variables::{Access, BaseType, Causality, Kind, SetPhase, Variable};
use fmi_abi::fmi2::fmi2Status;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Why a call failed, and what that does to the instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub status: fmi2Status,
    pub message: String,
    /// Whether the instance moves to the Error/Fatal/StepFailed state (a failed computation), or
    /// stays where it was (a refused argument or call sequence).
    pub changes_state: bool,
}

impl Failure {
    /// A refused call: fmi2Error, the instance is left as it was.
    pub fn refused(message: impl Into<String>) -> Self {
        Failure {
            status: fmi2Status::ERROR,
            message: message.into(),
            changes_state: false,
        }
    }
}

impl From<ModelError> for Failure {
    fn from(error: ModelError) -> Self {
        let status = match error {
            ModelError::Invalid(_) => fmi2Status::ERROR,
            ModelError::Discard(_) => fmi2Status::DISCARD,
            ModelError::Fatal(_) => fmi2Status::FATAL,
        };
        Failure {
            status,
            message: error.to_string(),
            changes_state: true,
        }
    }
}

pub type CallResult<T> = Result<T, Failure>;

/// Everything that an FMU state captures: the model and where the instance is in its run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Core<M> {
    pub model: M,
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl<M: Model> Core<M> {
    fn new() -> CallResult<Self> {
        let mut model = M::default();
        for variable in M::VARIABLES {
            apply_start(&mut model, variable)?;
        }
        model
            .after_set()
            .map_err(|e| Failure::refused(format!("start values: {e}")))?;
        Ok(Core {
            model,
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
        })
    }
}

/// Sets a declared start value through the variable's binding, so the table is the one source.
fn apply_start<M: Model>(model: &mut M, v: &Variable<M>) -> CallResult<()> {
    let result = match v.kind {
        Kind::Real(real, access) => start(model, real.start, access),
        Kind::Integer(integer, access) => start(model, integer.start, access),
        Kind::Enumeration(enumeration, access) => start(model, enumeration.start, access),
        Kind::Boolean(boolean, access) => start(model, boolean.start, access),
        Kind::String(text, access) => start(model, text.start.map(str::to_owned), access),
    };
    result.map_err(|e| Failure::refused(format!("start value of {}: {e}", v.name)))
}

fn start<M, T>(model: &mut M, value: Option<T>, access: Access<M, T>) -> ModelResult<()> {
    match (value, access.set) {
        (Some(value), Some(set)) => set(model, value),
        _ => Ok(()),
    }
}

/// What a get or set of one value reference needs, worked out once from its declaration, so
/// the check per value is a load, a bit test and two comparisons.
struct Slot<M: 'static> {
    /// The declaration, with its binding.
    variable: &'static Variable<M>,
    /// One bit per [`SetPhase`] in which fmi2Set* may change the variable.
    settable: u8,
    /// A Real value is accepted when `lower <= value <= upper` (so NaN never is): the declared
    /// bounds, and for inputs the finite range, since an input must be finite.
    lower: f64,
    upper: f64,
}

// By hand: derived impls would demand `M: Clone`.
impl<M> Clone for Slot<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Slot<M> {}

impl<M> Slot<M> {
    fn new(v: &'static Variable<M>) -> Self {
        let settable = [
            SetPhase::Instantiated,
            SetPhase::Initialization,
            SetPhase::Stepping,
        ]
        .into_iter()
        .filter(|phase| v.settable_in(*phase))
        .fold(0, |bits, phase| bits | phase_bit(phase));
        let unbounded = if v.causality == Causality::Input {
            f64::MAX
        } else {
            f64::INFINITY
        };
        let (min, max) = match v.kind {
            Kind::Real(real, _) => (real.min, real.max),
            _ => (None, None),
        };
        Slot {
            variable: v,
            settable,
            lower: min.unwrap_or(-unbounded).max(-unbounded),
            upper: max.unwrap_or(unbounded).min(unbounded),
        }
    }

    fn accepts_real(&self, value: f64) -> bool {
        self.lower <= value && value <= self.upper
    }
}

fn phase_bit(phase: SetPhase) -> u8 {
    1 << phase as u8
}

/// Value reference -> [`Slot`], per base type, built once per instance so a get/set costs an
/// array look-up, not a search.
struct Index<M: 'static> {
    by_type: [Vec<Option<Slot<M>>>; 4],
}

impl<M> Index<M> {
    fn new(variables: &'static [Variable<M>]) -> Self {
        let mut index = Index {
            by_type: [Vec::new(), Vec::new(), Vec::new(), Vec::new()],
        };
        for v in variables {
            let table = &mut index.by_type[v.kind.base_type() as usize];
            let vr = v.vr as usize;
            if table.len() <= vr {
                table.resize(vr + 1, None);
            }
            table[vr] = Some(Slot::new(v));
        }
        index
    }

    fn find(&self, base: BaseType, vr: u32) -> Option<&Slot<M>> {
        self.by_type[base as usize].get(vr as usize)?.as_ref()
    }
}

/// An FMU instance of model `M`.
pub struct Instance<M: Model> {
    pub name: String,
    pub resource_dir: Option<PathBuf>,
    pub log: Log,
    pub core: Core<M>,
    /// The C API the instance is driven through (the names in its messages).
    pub api: Api,
    index: Index<M>,
}

impl<M: Model> Instance<M> {
    /// fmi2Instantiate, after the C strings were copied. Errors are logged by the caller.
    pub fn new(
        name: &str,
        kind_is_co_simulation: bool,
        guid_given: &str,
        resource_location: Option<&str>,
        log: Log,
    ) -> Result<Self, (Log, String)> {
        if !kind_is_co_simulation {
            return Err((log, format!("{name}: only fmi2CoSimulation is supported")));
        }
        let expected = guid::<M>();
        if guid_given != expected {
            return Err((
                log,
                format!(
                    "{name}: GUID {guid_given} does not match this binary's {expected}: \
                     the modelDescription.xml belongs to another build of {}",
                    M::INFO.model_name
                ),
            ));
        }
        let resource_dir = resource_location.and_then(resource_path);
        match Core::new() {
            Ok(core) => Ok(Instance {
                name: name.to_owned(),
                resource_dir,
                log,
                core,
                api: Api::Fmi2,
                index: Index::new(M::VARIABLES),
            }),
            Err(failure) => Err((log, failure.message)),
        }
    }

    /// Runs `body` if `call` is legal now, then turns its outcome into a status, a log message and
    /// the next state. This is the one place where failures become statuses. Inlined into
    /// each exported function: it runs on every call.
    #[inline]
    pub fn run(
        &mut self,
        call: Call,
        body: impl FnOnce(&mut Self) -> CallResult<()>,
    ) -> fmi2Status {
        self.log.call(call.name_in(self.api));
        if !self.core.state.allows(call) {
            let message = format!(
                "{}: {} is not allowed in state {}",
                self.name,
                call.name_in(self.api),
                self.core.state.name()
            );
            self.log.status(fmi2Status::ERROR, &message);
            return fmi2Status::ERROR;
        }
        match body(self) {
            Ok(()) => fmi2Status::OK,
            Err(failure) => self.fail(call, failure),
        }
    }

    /// Logs a failure and applies its state change.
    #[cold]
    pub fn fail(&mut self, call: Call, failure: Failure) -> fmi2Status {
        let message = format!(
            "{}: {}: {}",
            self.name,
            call.name_in(self.api),
            failure.message
        );
        self.log.status(failure.status, &message);
        if failure.changes_state {
            self.core.state = match failure.status {
                fmi2Status::FATAL => State::Fatal,
                fmi2Status::ERROR => State::Error,
                fmi2Status::DISCARD if call == Call::DoStep => State::StepFailed,
                _ => self.core.state,
            };
        }
        failure.status
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult<()> {
        if !start_time.is_finite() {
            return Err(Failure::refused(format!(
                "start time {start_time} is not finite"
            )));
        }
        if let Some(stop) = stop_time.filter(|stop| stop.is_nan() || *stop < start_time) {
            return Err(Failure::refused(format!(
                "stop time {stop} s is before the start time {start_time} s"
            )));
        }
        self.core.start_time = start_time;
        self.core.time = start_time;
        self.core.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult<()> {
        self.core.state = State::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult<()> {
        let start = self.core.start_time;
        self.core.model.initialize(start, &self.log)?;
        self.core.time = start;
        self.core.state = State::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> CallResult<()> {
        self.core.state = State::Terminated;
        Ok(())
    }

    /// fmi2Reset: back to the state right after fmi2Instantiate, parameters included.
    pub fn reset(&mut self) -> CallResult<()> {
        self.core = Core::new()?;
        Ok(())
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> CallResult<()> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(Failure::refused(format!(
                "communication step size {step} s must be positive and finite"
            )));
        }
        let expected = self.core.time;
        let tolerance = 1e-9 * expected.abs().max(step).max(1.0);
        if !time.is_finite() || (time - expected).abs() > tolerance {
            return Err(Failure::refused(format!(
                "currentCommunicationPoint = {time} s, but the FMU is at t = {expected} s"
            )));
        }
        if let Some(stop) = self.core.stop_time {
            let end = time + step;
            if end > stop + tolerance {
                return Err(Failure::refused(format!(
                    "the step to t = {end} s goes past the stop time {stop} s of fmi2SetupExperiment"
                )));
            }
        }
        self.core.model.do_step(time, step, &self.log)?;
        self.core.time = time + step;
        Ok(())
    }

    /// The declaration of `vr`, or a refusal naming the reference and the type.
    pub fn declaration(&self, base: BaseType, vr: u32) -> CallResult<&'static Variable<M>> {
        Ok(self.slot(base, vr)?.variable)
    }

    fn slot(&self, base: BaseType, vr: u32) -> CallResult<&Slot<M>> {
        self.index.find(base, vr).ok_or_else(|| unknown(base, vr))
    }

    /// Refuses a set of `vr` that the state machine or the variable's causality does not allow.
    fn check_settable(&self, base: BaseType, vr: u32) -> CallResult<&Slot<M>> {
        let slot = self.slot(base, vr)?;
        let phase = match self.core.state {
            State::Instantiated => SetPhase::Instantiated,
            State::InitializationMode => SetPhase::Initialization,
            _ => SetPhase::Stepping,
        };
        if slot.settable & phase_bit(phase) == 0 {
            return Err(self.not_settable(base, vr));
        }
        Ok(slot)
    }

    #[cold]
    fn not_settable(&self, base: BaseType, vr: u32) -> Failure {
        match self.declaration(base, vr) {
            Ok(variable) => Failure::refused(format!(
                "variable {} ({:?}, {:?}) cannot be set in state {}",
                variable.name,
                variable.causality,
                variable.variability,
                self.core.state.name()
            )),
            Err(failure) => failure,
        }
    }

    /// fmi2GetReal: each value through its binding.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> CallResult<()> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let Kind::Real(_, access) = self.declaration(BaseType::Real, *vr)?.kind else {
                return Err(unknown(BaseType::Real, *vr));
            };
            *slot = (access.get)(&self.core.model).map_err(refused)?;
        }
        Ok(())
    }

    /// fmi2SetReal: every value checked first, so a refused call changes nothing, then each
    /// through its binding.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult<()> {
        for (vr, value) in vrs.iter().zip(values) {
            let slot = self.check_settable(BaseType::Real, *vr)?;
            if !slot.accepts_real(*value) {
                check_real_value(slot.variable, *value)?;
            }
        }
        self.set_each(BaseType::Real, vrs, values, |kind| match kind {
            Kind::Real(_, access) => access.set,
            _ => None,
        })
    }

    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> CallResult<()> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let access = match self.declaration(BaseType::Integer, *vr)?.kind {
                Kind::Integer(_, access) | Kind::Enumeration(_, access) => access,
                _ => return Err(unknown(BaseType::Integer, *vr)),
            };
            *slot = (access.get)(&self.core.model).map_err(refused)?;
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult<()> {
        for (vr, value) in vrs.iter().zip(values) {
            let slot = self.check_settable(BaseType::Integer, *vr)?;
            check_integer_value(slot.variable, *value)?;
        }
        self.set_each(BaseType::Integer, vrs, values, |kind| match kind {
            Kind::Integer(_, access) | Kind::Enumeration(_, access) => access.set,
            _ => None,
        })
    }

    pub fn get_boolean(&self, vrs: &[u32], out: &mut [bool]) -> CallResult<()> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let Kind::Boolean(_, access) = self.declaration(BaseType::Boolean, *vr)?.kind else {
                return Err(unknown(BaseType::Boolean, *vr));
            };
            *slot = (access.get)(&self.core.model).map_err(refused)?;
        }
        Ok(())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult<()> {
        for vr in vrs {
            self.check_settable(BaseType::Boolean, *vr)?;
        }
        self.set_each(BaseType::Boolean, vrs, values, |kind| match kind {
            Kind::Boolean(_, access) => access.set,
            _ => None,
        })
    }

    pub fn get_string(&self, vr: u32) -> CallResult<String> {
        let Kind::String(_, access) = self.declaration(BaseType::String, vr)?.kind else {
            return Err(unknown(BaseType::String, vr));
        };
        (access.get)(&self.core.model).map_err(refused)
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[String]) -> CallResult<()> {
        for vr in vrs {
            self.check_settable(BaseType::String, *vr)?;
        }
        self.set_each(BaseType::String, vrs, values, |kind| match kind {
            Kind::String(_, access) => access.set,
            _ => None,
        })
    }

    /// Hands checked values to their bindings (`setter` picks the binding of the base type),
    /// then lets the model see the call as a whole ([`Model::after_set`]), even when a binding
    /// refused a value, so the model is never left with half a set applied unseen.
    fn set_each<T: Clone>(
        &mut self,
        base: BaseType,
        vrs: &[u32],
        values: &[T],
        setter: impl Fn(Kind<M>) -> Option<fn(&mut M, T) -> ModelResult<()>>,
    ) -> CallResult<()> {
        let mut result = Ok(());
        for (vr, value) in vrs.iter().zip(values) {
            let variable = self.declaration(base, *vr)?;
            let Some(set) = setter(variable.kind) else {
                let name = variable.name;
                result = Err(Failure::refused(format!(
                    "{name} is declared without a setter"
                )));
                break;
            };
            if let Err(error) = set(&mut self.core.model, value.clone()) {
                result = Err(refused(error));
                break;
            }
        }
        let after = self.core.model.after_set().map_err(refused);
        result.and(after)
    }

    pub fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> CallResult<()> {
        if !M::INFO.capabilities.can_interpolate_inputs {
            return Err(Failure::refused("canInterpolateInputs is false"));
        }
        for ((vr, order), value) in vrs.iter().zip(orders).zip(values) {
            let variable = self.declaration(BaseType::Real, *vr)?;
            if variable.causality != Causality::Input {
                return Err(Failure::refused(format!(
                    "{} is not an input",
                    variable.name
                )));
            }
            if *order < 1 || !value.is_finite() {
                return Err(Failure::refused(format!(
                    "derivative of order {order} = {value} of {} is invalid",
                    variable.name
                )));
            }
        }
        for ((vr, order), value) in vrs.iter().zip(orders).zip(values) {
            let input = self.declaration(BaseType::Real, *vr)?;
            self.core
                .model
                .set_input_derivative(input, *order, *value)
                .map_err(refused)?;
        }
        Ok(())
    }

    pub fn output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> CallResult<()> {
        let max = M::INFO.capabilities.max_output_derivative_order;
        for ((vr, order), slot) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let variable = self.declaration(BaseType::Real, *vr)?;
            if *order < 1 || *order as u32 > max {
                return Err(Failure::refused(format!(
                    "derivative order {order} of {} is not in 1..={max}",
                    variable.name
                )));
            }
            *slot = self
                .core
                .model
                .output_derivative(variable, *order)
                .map_err(refused)?;
        }
        Ok(())
    }

    /// fmi2GetDirectionalDerivative: dv_unknown = J * dv_known, from the model's partials.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> CallResult<()> {
        if !M::INFO.capabilities.provides_directional_derivative {
            return Err(Failure::refused("providesDirectionalDerivative is false"));
        }
        for (unknown, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            let unknown = self.declaration(BaseType::Real, *unknown)?;
            let mut sum = 0.0;
            for (known, seed) in knowns.iter().zip(dv_known) {
                let known = self.declaration(BaseType::Real, *known)?;
                sum += self
                    .core
                    .model
                    .partial_derivative(unknown, known)
                    .map_err(refused)?
                    * seed;
            }
            *out = sum;
        }
        Ok(())
    }

    pub fn serialize_state(&self, core: &Core<M>) -> CallResult<Vec<u8>> {
        snapshot::encode(&guid::<M>(), core).map_err(|e| Failure::refused(e.to_string()))
    }

    pub fn deserialize_state(&self, bytes: &[u8]) -> CallResult<Core<M>> {
        snapshot::decode(&guid::<M>(), bytes).map_err(|e| Failure::refused(e.to_string()))
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> CallResult<()> {
        if categories.is_empty() {
            self.log.set_all(on);
            return Ok(());
        }
        let parsed: Vec<Category> = categories
            .iter()
            .map(|name| {
                Category::from_name(name)
                    .ok_or_else(|| Failure::refused(format!("unknown log category \"{name}\"")))
            })
            .collect::<CallResult<_>>()?;
        for category in parsed {
            self.log.set(category, on);
        }
        Ok(())
    }
}

#[cold]
fn unknown(base: BaseType, vr: u32) -> Failure {
    Failure::refused(format!("unknown {base:?} value reference {vr}"))
}

/// A model's refusal of a value: fmi2Error without a state change.
fn refused(error: ModelError) -> Failure {
    let mut failure = Failure::from(error);
    failure.changes_state = false;
    failure
}

/// NaN is never a value; an input must be finite (a sensor's inf is a fault, not a reading);
/// declared bounds are enforced.
fn check_real_value<M>(v: &Variable<M>, value: f64) -> CallResult<()> {
    if value.is_nan() || (v.causality == Causality::Input && !value.is_finite()) {
        return Err(Failure::refused(format!(
            "{} = {value} is not a finite number",
            v.name
        )));
    }
    if let Kind::Real(real, _) = v.kind {
        let below = real.min.is_some_and(|m| value < m);
        let above = real.max.is_some_and(|m| value > m);
        if below || above {
            return Err(Failure::refused(format!(
                "{} = {value} {} is outside [{}, {}]",
                v.name,
                real.unit,
                real.min.unwrap_or(f64::NEG_INFINITY),
                real.max.unwrap_or(f64::INFINITY)
            )));
        }
    }
    Ok(())
}

/// Declared bounds of an Integer; an enumeration takes only its items' values.
fn check_integer_value<M>(v: &Variable<M>, value: i32) -> CallResult<()> {
    let (min, max) = match v.kind {
        Kind::Integer(integer, _) => (integer.min, integer.max),
        Kind::Enumeration(enumeration, _) => {
            let items = enumeration.declared_type;
            if items.has_value(value) {
                return Ok(());
            }
            let values: Vec<String> = items.items.iter().map(|i| i.value.to_string()).collect();
            return Err(Failure::refused(format!(
                "{} = {value} is not one of the values of {} ({})",
                v.name,
                items.name,
                values.join(", ")
            )));
        }
        _ => (None, None),
    };
    if min.is_some_and(|m| value < m) || max.is_some_and(|m| value > m) {
        return Err(Failure::refused(format!(
            "{} = {value} is outside [{}, {}]",
            v.name,
            min.unwrap_or(i32::MIN),
            max.unwrap_or(i32::MAX)
        )));
    }
    Ok(())
}
