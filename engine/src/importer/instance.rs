//! One instantiated FMU behind a safe interface: the [`Participant`] the algorithms drive.
//!
//! The instance owns everything the component's pointers may refer to (the library, the callback
//! struct, the logging environment, the strings given to fmi2Instantiate and the unpacked FMU
//! folder), and frees the component before any of them goes. Every status is checked: a warning
//! is logged, a discarded step ends the run cleanly, an error or a fatal error becomes a
//! [`ParticipantError::Call`] carrying what the FMU logged just before. After fmi2Fatal nothing
//! but fmi2FreeInstance is called, and after fmi2Error only what the standard still allows.
//! The hot calls (get, set, step) allocate nothing.

use std::any::Any;
use std::ffi::{CString, c_void};
use std::sync::Arc;

use super::deferred::{DeferredInputs, unzip};
use super::error::ImportError;
use super::foreign_box::ForeignBox;
use super::library::Fmi2Library;
use super::logger::{LogEnvironment, MessageSink, StderrSink, logger_callback};
use super::process_slot::ProcessSlot;
use crate::participant::{
    EnumerationItem, Participant, ParticipantError, Port, PortType, Snapshot, StepOutcome,
};
use fmi_abi::fmi2::*;

/// How to instantiate.
#[derive(Clone)]
pub struct InstanceOptions {
    /// fmi2Instantiate's loggingOn: whether the FMU should log its debug categories.
    pub logging_on: bool,
    /// fmi2Instantiate's visible.
    pub visible: bool,
    /// The tolerance passed to fmi2SetupExperiment, if any.
    pub tolerance: Option<f64>,
    /// Where the instance's messages go.
    pub sink: Arc<dyn MessageSink>,
    /// FMI 3: instantiate with eventModeUsed when the FMU has hasEventMode, and handle its
    /// events in Event Mode; otherwise the FMU handles them inside fmi3DoStep.
    pub event_mode: bool,
}

impl Default for InstanceOptions {
    fn default() -> Self {
        Self {
            logging_on: false,
            visible: false,
            tolerance: None,
            sink: Arc::new(StderrSink),
            event_mode: false,
        }
    }
}

impl std::fmt::Debug for InstanceOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InstanceOptions")
            .field("logging_on", &self.logging_on)
            .field("visible", &self.visible)
            .field("tolerance", &self.tolerance)
            .field("event_mode", &self.event_mode)
            .finish_non_exhaustive()
    }
}

/// The value references the model description declares, per base type, sorted, so a call with a
/// reference the FMU does not know is refused before it reaches foreign code.
#[derive(Debug, Clone, Default)]
pub struct KnownReferences {
    pub real: Vec<u32>,
    pub integer: Vec<u32>,
    pub boolean: Vec<u32>,
    pub string: Vec<u32>,
    /// Bitmaps of the same sets for references below [`DENSE_LIMIT`] (FMUs number their
    /// variables densely), so the check on every get/set is a load, not a search.
    dense: [Vec<u64>; 4],
}

/// References from this value on are checked by binary search (a bitmap would be too large).
const DENSE_LIMIT: u32 = 1 << 16;

impl KnownReferences {
    /// Sorts and deduplicates each list (aliases share a reference) and builds the bitmaps.
    pub fn finish(mut self) -> Self {
        let lists = [
            &mut self.real,
            &mut self.integer,
            &mut self.boolean,
            &mut self.string,
        ];
        for (list, dense) in lists.into_iter().zip(self.dense.iter_mut()) {
            list.sort_unstable();
            list.dedup();
            *dense = vec![0; (DENSE_LIMIT / 64) as usize];
            for &vr in list.iter().filter(|vr| **vr < DENSE_LIMIT) {
                dense[(vr / 64) as usize] |= 1 << (vr % 64);
            }
        }
        self
    }

    /// Whether the FMU declares `vr` for the base type `kind` (0 Real, 1 Integer, 2 Boolean,
    /// 3 String).
    #[inline]
    fn contains(&self, kind: usize, vr: u32) -> bool {
        if vr < DENSE_LIMIT {
            return self.dense[kind]
                .get((vr / 64) as usize)
                .is_some_and(|word| word >> (vr % 64) & 1 == 1);
        }
        let sorted = [&self.real, &self.integer, &self.boolean, &self.string][kind];
        sorted.binary_search(&vr).is_ok()
    }
}

/// What instantiation needs from the model description and the unpacked archive.
pub struct InstanceSpec {
    /// The FMU's model identifier, for messages about the FMU as a whole.
    pub fmu_name: String,
    pub guid: String,
    pub resource_uri: String,
    pub ports: Vec<Port>,
    /// Per port: the items of its enumeration type, if any.
    pub enumerations: Vec<Option<Arc<[EnumerationItem]>>>,
    pub known: KnownReferences,
    /// Kept alive as long as the instance: the unpacked folder holding library and resources.
    pub keep_alive: Arc<dyn Any + Send + Sync>,
    /// For FMUs instantiable only once per process: the slot, given back when the instance goes.
    pub slot: Option<ProcessSlot>,
}

/// How far the standard still lets us talk to the component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Health {
    Fine,
    /// After fmi2Error: only fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance.
    Failed,
    /// After fmi2Fatal: only fmi2FreeInstance.
    Dead,
}

/// An instantiated FMI 2.0 Co-Simulation FMU.
pub struct FmuInstance {
    component: fmi2Component,
    health: Health,
    /// The current communication point, for error messages.
    time: f64,
    /// The log mark taken before the current FMI call.
    mark: u64,
    /// Set once a state has been saved: from then on fmi2DoStep is told a rollback may come.
    may_restore: bool,
    tolerance: Option<f64>,
    /// Whether fmi2EnterInitializationMode has been reached; until then inputs are held back.
    initialized: bool,
    deferred: DeferredInputs,
    booleans: Vec<fmi2Boolean>,
    ports: Vec<Port>,
    enumerations: Vec<Option<Arc<[EnumerationItem]>>>,
    known: KnownReferences,
    fmu_name: String,
    api: Fmi2Library,
    log: Arc<LogEnvironment>,
    /// Shared with the FMU, which may keep the pointer.
    _callbacks: ForeignBox<fmi2CallbackFunctions>,
    _strings: [CString; 3],
    _keep_alive: Arc<dyn Any + Send + Sync>,
    _slot: Option<ProcessSlot>,
}

impl std::fmt::Debug for FmuInstance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuInstance")
            .field("name", &self.log.instance())
            .field("fmu", &self.fmu_name)
            .field("health", &self.health)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

// SAFETY: the component pointer and the callback struct are only used through `&mut self` (or in
// Drop), so one thread at a time; FMI 2.0 instances may be driven from any thread as long as calls
// do not overlap, which `&mut self` ensures (not `Sync`). Everything else is owned data, and the
// logging environment is `Send + Sync` (a mutex and an `Arc<dyn MessageSink + Send + Sync>`).
unsafe impl Send for FmuInstance {}

unsafe extern "C" {
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

fn c_string(text: &str) -> Result<CString, ImportError> {
    CString::new(text).map_err(|_| ImportError::NulInString {
        name: text.to_owned(),
    })
}

impl FmuInstance {
    /// Calls fmi2Instantiate for Co-Simulation.
    pub fn instantiate(
        api: Fmi2Library,
        spec: InstanceSpec,
        instance_name: &str,
        options: &InstanceOptions,
    ) -> Result<Self, ImportError> {
        let strings = [
            c_string(instance_name)?,
            c_string(&spec.guid)?,
            c_string(&spec.resource_uri)?,
        ];
        let log = LogEnvironment::new(instance_name, options.sink.clone());
        let callbacks = ForeignBox::new(fmi2CallbackFunctions {
            logger: Some(logger_callback()),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: log.as_environment(),
        });
        // SAFETY: every pointer argument is a live NUL-terminated string or the shared callback
        // struct; all of them stay alive (owned by the returned instance) until after
        // fmi2FreeInstance, for FMUs that keep the pointers instead of copying.
        let component = unsafe {
            (api.instantiate)(
                strings[0].as_ptr(),
                fmi2Type::CO_SIMULATION,
                strings[1].as_ptr(),
                strings[2].as_ptr(),
                callbacks.as_ptr(),
                fmi2Boolean::from(options.visible),
                fmi2Boolean::from(options.logging_on),
            )
        };
        if component.is_null() {
            return Err(ImportError::Instantiate {
                fmu: spec.fmu_name,
                instance: instance_name.to_owned(),
                messages: log.take_recent(),
            });
        }
        let mut instance = Self {
            component,
            health: Health::Fine,
            time: 0.0,
            mark: 0,
            may_restore: false,
            tolerance: options.tolerance,
            initialized: false,
            deferred: DeferredInputs::new(&spec.ports),
            booleans: Vec::new(),
            ports: spec.ports,
            enumerations: spec.enumerations,
            known: spec.known,
            fmu_name: spec.fmu_name,
            api,
            log,
            _callbacks: callbacks,
            _strings: strings,
            _keep_alive: spec.keep_alive,
            _slot: spec.slot,
        };
        if options.logging_on {
            instance.enable_debug_logging();
        }
        Ok(instance)
    }

    /// fmi2SetDebugLogging(all categories), as fmpy does for --debug-logging: some FMUs log
    /// their categories only when asked this way, not by fmi2Instantiate's loggingOn alone. A
    /// refusal is logged, not fatal: logging is a convenience.
    fn enable_debug_logging(&mut self) {
        self.mark = self.log.mark();
        // SAFETY: the component is alive; no categories means all of them (nCategories = 0,
        // categories may then be NULL).
        let status =
            unsafe { (self.api.set_debug_logging)(self.component, fmi2True, 0, std::ptr::null()) };
        if status != fmi2Status::OK {
            let message = format!("fmi2SetDebugLogging returned {status}; logging stays as it is");
            self.log.note(fmi2Status::WARNING, &message);
            if status == fmi2Status::FATAL {
                self.health = Health::Dead;
            }
        }
    }

    /// The model identifier of the FMU this is an instance of.
    pub fn fmu_name(&self) -> &str {
        &self.fmu_name
    }

    /// The time of the last communication point reached (or of initialisation).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// fmi2Reset: back to the state right after fmi2Instantiate (allowed after fmi2Error).
    pub fn reset(&mut self) -> Result<(), ParticipantError> {
        self.guard("fmi2Reset", true)?;
        // SAFETY: the component is alive and not dead.
        let status = unsafe { (self.api.reset)(self.component) };
        self.health = Health::Fine;
        self.initialized = false;
        self.check(status, "fmi2Reset")
    }

    /// Checks that `call` may go to the FMU in its current health (after fmi2Error only if
    /// `after_error`), and marks the log so an error reports what the FMU said during the call.
    #[inline]
    fn guard(&mut self, call: &'static str, after_error: bool) -> Result<(), ParticipantError> {
        match self.health {
            Health::Fine => {}
            Health::Failed if after_error => {}
            _ => return Err(self.unusable(call)),
        }
        self.mark = self.log.mark();
        Ok(())
    }

    /// Checks that a get/set may go to the FMU. Inlined: it runs on every exchange, and
    /// everything but the checks themselves (the error messages) is out of line.
    #[inline(always)]
    fn ready(
        &mut self,
        call: &'static str,
        refs: &[u32],
        values: usize,
        kind: ValueKind,
    ) -> Result<(), ParticipantError> {
        self.guard(call, false)?;
        if refs.len() != values {
            return Err(self.length_mismatch(call, refs.len(), values));
        }
        let index = kind as usize;
        match refs.iter().find(|r| !self.known.contains(index, **r)) {
            None => Ok(()),
            Some(&reference) => Err(self.unknown_reference(kind, reference)),
        }
    }

    #[cold]
    fn length_mismatch(&self, call: &'static str, refs: usize, values: usize) -> ParticipantError {
        self.other(format!(
            "{call}: {refs} value references but {values} values"
        ))
    }

    #[cold]
    fn unknown_reference(&self, kind: ValueKind, reference: u32) -> ParticipantError {
        ParticipantError::UnknownReference {
            participant: self.log.instance().to_owned(),
            kind: kind.port_type(),
            reference,
        }
    }

    /// Turns a status into a result, logging warnings.
    #[inline]
    fn check(&mut self, status: fmi2Status, call: &'static str) -> Result<(), ParticipantError> {
        if status == fmi2Status::OK {
            return Ok(());
        }
        self.check_not_ok(status, call)
    }

    #[cold]
    fn check_not_ok(
        &mut self,
        status: fmi2Status,
        call: &'static str,
    ) -> Result<(), ParticipantError> {
        match status {
            fmi2Status::WARNING => {
                self.log.note(
                    status,
                    &format!("{call} returned fmi2Warning at t = {} s", self.time),
                );
                Ok(())
            }
            _ => Err(self.failure(status, call)),
        }
    }

    #[cold]
    fn failure(&mut self, status: fmi2Status, call: &'static str) -> ParticipantError {
        match status {
            fmi2Status::FATAL => self.health = Health::Dead,
            fmi2Status::DISCARD => {}
            _ => self.health = Health::Failed,
        }
        ParticipantError::Call {
            participant: self.log.instance().to_owned(),
            call,
            time: self.time,
            status: status.to_string(),
            detail: self.log.take_since(self.mark),
        }
    }

    #[cold]
    fn unusable(&self, call: &'static str) -> ParticipantError {
        match self.health {
            Health::Dead => self.dead(call),
            _ => self.other(format!(
                "{call} not called: the instance failed earlier (fmi2Error)"
            )),
        }
    }

    fn dead(&self, call: &'static str) -> ParticipantError {
        self.other(format!(
            "{call} not called: the instance is unusable after fmi2Fatal"
        ))
    }

    fn other(&self, message: String) -> ParticipantError {
        ParticipantError::Other {
            participant: self.log.instance().to_owned(),
            message,
        }
    }

    /// fmi2GetBooleanStatus(fmi2Terminated) after a discarded step: whether the FMU wants the
    /// simulation to end. An FMU that cannot say does not.
    fn terminated(&mut self) -> bool {
        let mut value = fmi2False;
        // SAFETY: the component is alive (a discard leaves it usable); the FMU writes one
        // fmi2Boolean into `value`.
        let status = unsafe {
            (self.api.get_boolean_status)(
                self.component,
                fmi2StatusKind::TERMINATED,
                &raw mut value,
            )
        };
        status == fmi2Status::OK && value != fmi2False
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime): how far the FMU got, if it says.
    fn last_successful_time(&mut self) -> Option<f64> {
        let mut value = f64::NAN;
        // SAFETY: as in `terminated`; the FMU writes one fmi2Real into `value`.
        let status = unsafe {
            (self.api.get_real_status)(
                self.component,
                fmi2StatusKind::LAST_SUCCESSFUL_TIME,
                &raw mut value,
            )
        };
        (status == fmi2Status::OK && value.is_finite()).then_some(value)
    }

    /// Frees an FMU state the FMU allocated for us.
    fn free_state(&mut self, mut state: fmi2FMUstate) -> Result<(), ParticipantError> {
        let Some(functions) = self.api.state else {
            return Ok(());
        };
        // SAFETY: `state` came from this component's fmi2GetFMUstate/fmi2DeSerializeFMUstate and
        // is freed once.
        let status = unsafe { (functions.free)(self.component, &raw mut state) };
        self.check(status, "fmi2FreeFMUstate")
    }
}

/// The four FMI base types as far as value references go (enumerations are Integers).
/// The discriminant is the index of the type's list in [`KnownReferences`].
#[derive(Debug, Clone, Copy)]
enum ValueKind {
    Real = 0,
    Integer = 1,
    Boolean = 2,
    String = 3,
}

impl ValueKind {
    fn port_type(self) -> PortType {
        match self {
            Self::Real => PortType::Real,
            Self::Integer => PortType::Integer,
            Self::Boolean => PortType::Boolean,
            Self::String => PortType::String,
        }
    }
}

impl Participant for FmuInstance {
    fn name(&self) -> &str {
        self.log.instance()
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn enumeration(&self, port: usize) -> Option<&[EnumerationItem]> {
        self.enumerations.get(port)?.as_deref()
    }

    /// Reads String variables: the FMU's strings are valid only until its next call, so each is
    /// copied at once (invalid UTF-8 is replaced, not refused: it is text to show).
    fn get_string(&mut self, refs: &[u32], values: &mut [String]) -> Result<(), ParticipantError> {
        self.ready("fmi2GetString", refs, values.len(), ValueKind::String)?;
        if refs.is_empty() {
            return Ok(());
        }
        let mut pointers: Vec<fmi2String> = vec![std::ptr::null(); refs.len()];
        // SAFETY: `pointers` has `refs.len()` elements for the FMU to write.
        let status = unsafe {
            (self.api.get_string)(
                self.component,
                refs.as_ptr(),
                refs.len(),
                pointers.as_mut_ptr(),
            )
        };
        self.check(status, "fmi2GetString")?;
        for (value, &pointer) in values.iter_mut().zip(&pointers) {
            value.clear();
            if !pointer.is_null() {
                // SAFETY: a non-NULL fmi2String from fmi2GetString is a NUL-terminated string
                // that stays valid until the next call into the FMU, and is read before it.
                let text = unsafe { std::ffi::CStr::from_ptr(pointer) };
                value.push_str(&text.to_string_lossy());
            }
        }
        Ok(())
    }

    /// Sets String variables (start values; rare, so this one may allocate).
    fn set_string(&mut self, refs: &[u32], values: &[&str]) -> Result<(), ParticipantError> {
        self.ready("fmi2SetString", refs, values.len(), ValueKind::String)?;
        let owned = values
            .iter()
            .map(|v| CString::new(*v).map_err(|_| self.other(format!("{v:?} contains a NUL"))))
            .collect::<Result<Vec<_>, _>>()?;
        let pointers: Vec<fmi2String> = owned.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: `refs` and `pointers` have the same length (checked by `ready`); the strings
        // live until after the call; the component is alive and usable.
        let status = unsafe {
            (self.api.set_string)(self.component, refs.as_ptr(), refs.len(), pointers.as_ptr())
        };
        self.check(status, "fmi2SetString")
    }

    fn initialize(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ParticipantError> {
        self.guard("fmi2SetupExperiment", false)?;
        self.time = start_time;
        let tolerance = self.tolerance;
        // SAFETY: the component is alive and usable; the arguments are plain values.
        let status = unsafe {
            (self.api.setup_experiment)(
                self.component,
                fmi2Boolean::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                fmi2Boolean::from(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            )
        };
        self.check(status, "fmi2SetupExperiment")?;
        // SAFETY: as above.
        let status = unsafe { (self.api.enter_initialization_mode)(self.component) };
        self.check(status, "fmi2EnterInitializationMode")?;
        self.initialized = true;
        self.set_deferred_inputs()?;
        // SAFETY: as above.
        let status = unsafe { (self.api.exit_initialization_mode)(self.component) };
        self.check(status, "fmi2ExitInitializationMode")
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        self.ready("fmi2SetReal", refs, values.len(), ValueKind::Real)?;
        if !self.initialized {
            let (refs, values) = self.deferred.hold_real(refs, values);
            return self.set_real_now(&refs, &values);
        }
        self.set_real_now(refs, values)
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        self.ready("fmi2GetReal", refs, values.len(), ValueKind::Real)?;
        if refs.is_empty() {
            return Ok(());
        }
        // SAFETY: both slices have `refs.len()` elements (checked); the FMU writes that many.
        let status = unsafe {
            (self.api.get_real)(
                self.component,
                refs.as_ptr(),
                refs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check(status, "fmi2GetReal")
    }

    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        self.ready("fmi2SetInteger", refs, values.len(), ValueKind::Integer)?;
        if !self.initialized {
            let (refs, values) = self.deferred.hold_integer(refs, values);
            return self.set_integer_now(&refs, &values);
        }
        self.set_integer_now(refs, values)
    }

    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        self.ready("fmi2SetBoolean", refs, values.len(), ValueKind::Boolean)?;
        if !self.initialized {
            let (refs, values) = self.deferred.hold_boolean(refs, values);
            return self.set_boolean_now(&refs, &values);
        }
        self.set_boolean_now(refs, values)
    }

    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        self.ready("fmi2GetInteger", refs, values.len(), ValueKind::Integer)?;
        if refs.is_empty() {
            return Ok(());
        }
        // SAFETY: both slices have `refs.len()` elements (checked); i32 is fmi2Integer.
        let status = unsafe {
            (self.api.get_integer)(
                self.component,
                refs.as_ptr(),
                refs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check(status, "fmi2GetInteger")
    }

    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        self.ready("fmi2GetBoolean", refs, values.len(), ValueKind::Boolean)?;
        if refs.is_empty() {
            return Ok(());
        }
        self.booleans.clear();
        self.booleans.resize(refs.len(), fmi2False);
        // SAFETY: `booleans` has `refs.len()` elements for the FMU to write.
        let status = unsafe {
            (self.api.get_boolean)(
                self.component,
                refs.as_ptr(),
                refs.len(),
                self.booleans.as_mut_ptr(),
            )
        };
        self.check(status, "fmi2GetBoolean")?;
        for (value, &raw) in values.iter_mut().zip(&self.booleans) {
            *value = raw != fmi2False;
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.guard("fmi2DoStep", false)?;
        self.time = time;
        let no_rollback = fmi2Boolean::from(!self.may_restore);
        // SAFETY: the component is alive and usable; the arguments are plain values.
        let status = unsafe { (self.api.do_step)(self.component, time, step, no_rollback) };
        match status {
            fmi2Status::OK | fmi2Status::WARNING => {
                self.check(status, "fmi2DoStep")?;
                self.time = time + step;
                Ok(StepOutcome::Completed)
            }
            fmi2Status::DISCARD => {
                if self.terminated() {
                    let at = self.last_successful_time().unwrap_or(time);
                    self.time = at;
                    let message = format!("the FMU ended the simulation at t = {at} s");
                    self.log.note(status, &message);
                    return Ok(StepOutcome::Terminated { at });
                }
                let message = format!("fmi2DoStep discarded the step from t = {time} s");
                self.log.note(status, &message);
                Ok(StepOutcome::Discarded)
            }
            _ => Err(self.failure(status, "fmi2DoStep")),
        }
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        if self.health != Health::Fine {
            // fmi2Terminate is not allowed after fmi2Error or fmi2Fatal; freeing is all that is left.
            return Ok(());
        }
        self.mark = self.log.mark();
        // SAFETY: the component is alive and usable.
        let status = unsafe { (self.api.terminate)(self.component) };
        self.check(status, "fmi2Terminate")
    }

    fn can_save_state(&self) -> bool {
        self.api.state.is_some() && self.api.serialize.is_some()
    }

    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        let (Some(state_fns), Some(serial)) = (self.api.state, self.api.serialize) else {
            return Err(self.other(
                "the FMU does not declare canGetAndSetFMUstate and canSerializeFMUstate".to_owned(),
            ));
        };
        self.guard("fmi2GetFMUstate", false)?;
        self.may_restore = true;
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: the FMU writes a state handle into `state`.
        let status = unsafe { (state_fns.get)(self.component, &raw mut state) };
        self.check(status, "fmi2GetFMUstate")?;
        let bytes = self.serialize(serial, state);
        let freed = self.free_state(state);
        let bytes = bytes?;
        freed?;
        Ok(Snapshot(bytes))
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        let (Some(state_fns), Some(serial)) = (self.api.state, self.api.serialize) else {
            return Err(self.other(
                "the FMU does not declare canGetAndSetFMUstate and canSerializeFMUstate".to_owned(),
            ));
        };
        self.guard("fmi2SetFMUstate", true)?;
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let bytes = &snapshot.0;
        // SAFETY: `bytes` is readable for its length; the FMU writes a new state handle.
        let status = unsafe {
            (serial.deserialize)(
                self.component,
                bytes.as_ptr().cast(),
                bytes.len(),
                &raw mut state,
            )
        };
        self.check(status, "fmi2DeSerializeFMUstate")?;
        // SAFETY: `state` is the handle just created for this component.
        let status = unsafe { (state_fns.set)(self.component, state) };
        if status == fmi2Status::OK || status == fmi2Status::WARNING {
            // fmi2SetFMUstate is the way out of the error state.
            self.health = Health::Fine;
        }
        let set = self.check(status, "fmi2SetFMUstate");
        let freed = self.free_state(state);
        set?;
        freed
    }
}

impl FmuInstance {
    /// The inputs held back before initialisation, set now that initialization mode is on.
    fn set_deferred_inputs(&mut self) -> Result<(), ParticipantError> {
        let (refs, values) = unzip(std::mem::take(&mut self.deferred.real));
        self.set_real_now(&refs, &values)?;
        let (refs, values) = unzip(std::mem::take(&mut self.deferred.integer));
        self.set_integer_now(&refs, &values)?;
        let (refs, values) = unzip(std::mem::take(&mut self.deferred.boolean));
        self.set_boolean_now(&refs, &values)
    }

    /// fmi2SetReal, arguments already checked.
    fn set_real_now(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        // SAFETY: both slices have `refs.len()` elements (checked by the caller); the component
        // is usable.
        let status = unsafe {
            (self.api.set_real)(self.component, refs.as_ptr(), refs.len(), values.as_ptr())
        };
        self.check(status, "fmi2SetReal")
    }

    /// fmi2SetInteger, arguments already checked.
    fn set_integer_now(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        // SAFETY: both slices have `refs.len()` elements (checked by the caller); i32 is
        // fmi2Integer.
        let status = unsafe {
            (self.api.set_integer)(self.component, refs.as_ptr(), refs.len(), values.as_ptr())
        };
        self.check(status, "fmi2SetInteger")
    }

    /// fmi2SetBoolean, arguments already checked; converted through a reused buffer.
    fn set_boolean_now(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        if refs.is_empty() {
            return Ok(());
        }
        self.booleans.clear();
        self.booleans
            .extend(values.iter().map(|&v| fmi2Boolean::from(v)));
        // SAFETY: `booleans` now has `refs.len()` elements; the component is usable.
        let status = unsafe {
            (self.api.set_boolean)(
                self.component,
                refs.as_ptr(),
                refs.len(),
                self.booleans.as_ptr(),
            )
        };
        self.check(status, "fmi2SetBoolean")
    }

    fn serialize(
        &mut self,
        serial: super::library::SerializeFunctions,
        state: fmi2FMUstate,
    ) -> Result<Vec<u8>, ParticipantError> {
        let mut size = 0usize;
        // SAFETY: `state` is a live handle of this component; the FMU writes the size.
        let status = unsafe { (serial.size)(self.component, state, &raw mut size) };
        self.check(status, "fmi2SerializedFMUstateSize")?;
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` has room for exactly `size` bytes, as the FMU asked.
        let status = unsafe {
            (serial.serialize)(
                self.component,
                state,
                bytes.as_mut_ptr().cast(),
                bytes.len(),
            )
        };
        self.check(status, "fmi2SerializeFMUstate")?;
        Ok(bytes)
    }
}

impl Drop for FmuInstance {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate and is freed exactly once, here, while
        // the library, callbacks, environment and strings (fields dropped after this) still live.
        // fmi2FreeInstance is allowed in every state, also after fmi2Fatal.
        unsafe { (self.api.free_instance)(self.component) };
    }
}
