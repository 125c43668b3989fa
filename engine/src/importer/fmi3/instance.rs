//! One instantiated FMI 3.0 Co-Simulation FMU behind the same [`Participant`] interface as an
//! FMI 2.0 one, so the algorithms, connections and recording do not know which it is.
//!
//! Ports are the lowered scalars of [`modeldesc::fmi3`]: each maps to its FMI 3 variable, type
//! and array position ([`ElementRef`]). Values travel as the port types (Float32 as f64,
//! the integer types as i32 with a range check either way, Binary as hexadecimal text).
//! Every status is checked as for FMI 2: a warning is logged, an error names the call, the
//! time and what the FMU logged; after fmi3Error only what the standard still allows, after
//! fmi3Fatal only fmi3FreeInstance. With `hasEventMode`, events are handled in Event Mode:
//! after initialisation and after any step that reports `eventHandlingNeeded`, the
//! fmi3UpdateDiscreteStates loop runs and fmi3EnterStepMode returns to stepping.

use std::any::Any;
use std::collections::HashMap;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

use super::super::deferred::{DeferredInputs, unzip};
use super::super::error::ImportError;
use super::super::instance::InstanceOptions;
use super::super::logger::LogEnvironment;
use super::super::process_slot::ProcessSlot;
use super::library::Fmi3Library;
use super::number::{Number, from_hex, to_hex};
use crate::participant::{
    EnumerationItem, Participant, ParticipantError, Port, PortType, Snapshot, StepOutcome,
};
use fmi_abi::fmi2::fmi2Status;
use fmi_abi::fmi3::*;
use modeldesc::fmi3::{ElementRef, Fmi3Type};

/// What instantiation needs from the description and the unpacked archive.
pub struct Fmi3Spec {
    /// The model identifier, for messages about the FMU as a whole.
    pub fmu_name: String,
    pub instantiation_token: String,
    /// The resources folder as an absolute path with a trailing separator (FMI 3's form).
    pub resource_path: String,
    pub ports: Vec<Port>,
    pub enumerations: Vec<Option<Arc<[EnumerationItem]>>>,
    /// Per (port type, port reference): where the value lives.
    pub elements: HashMap<(PortType, u32), ElementRef>,
    /// Per array variable (FMI 3 value reference): its start values, the basis for setting
    /// one element (FMI 3 sets arrays whole).
    pub array_starts: HashMap<u32, Vec<f64>>,
    /// Whether to instantiate with eventModeUsed (the FMU declares hasEventMode).
    pub event_mode: bool,
    pub keep_alive: Arc<dyn Any + Send + Sync>,
    pub slot: Option<ProcessSlot>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Health {
    Fine,
    /// After fmi3Error: only fmi3SetFMUState, fmi3Reset, fmi3FreeInstance.
    Failed,
    /// After fmi3Fatal: only fmi3FreeInstance.
    Dead,
}

/// An instantiated FMI 3.0 Co-Simulation FMU.
pub struct Fmi3Instance {
    instance: fmi3Instance,
    health: Health,
    time: f64,
    mark: u64,
    may_restore: bool,
    tolerance: Option<f64>,
    initialized: bool,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode, where fmi3Terminate
    /// is not allowed (a failed initialisation is only freed).
    initializing: bool,
    event_mode: bool,
    deferred: DeferredInputs,
    ports: Vec<Port>,
    enumerations: Vec<Option<Arc<[EnumerationItem]>>>,
    elements: HashMap<(PortType, u32), ElementRef>,
    /// The current values of array variables the master sets, element by element.
    arrays: HashMap<u32, Vec<f64>>,
    fmu_name: String,
    api: Fmi3Library,
    log: Arc<LogEnvironment>,
    _strings: [CString; 3],
    _keep_alive: Arc<dyn Any + Send + Sync>,
    _slot: Option<ProcessSlot>,
}

impl std::fmt::Debug for Fmi3Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmi3Instance")
            .field("name", &self.log.instance())
            .field("fmu", &self.fmu_name)
            .field("health", &self.health)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

// SAFETY: the instance pointer is used only through `&mut self` (or in Drop), one call at a
// time, which FMI 3 allows from any thread; everything else is owned data or `Send + Sync`.
unsafe impl Send for Fmi3Instance {}

/// fmi3LogMessageCallback: the environment is the instance's LogEnvironment.
unsafe extern "C" fn log_message(
    environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the only environment handed to fmi3InstantiateCoSimulation is a LogEnvironment,
    // kept alive by the instance until after fmi3FreeInstance; only shared access is made.
    let environment = unsafe { &*environment.cast::<LogEnvironment>() };
    // SAFETY: NULL or NUL-terminated strings valid for this call (FMI 3 logger rules).
    let (category, message) = unsafe { (text(category), text(message)) };
    // Nothing may unwind into the FMU's C code.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        environment.record_foreign(fmi2Status(status.0), &category, &message);
    }));
}

/// # Safety
/// `pointer` is NULL or a NUL-terminated string valid for the returned borrow.
unsafe fn text<'a>(pointer: *const c_char) -> std::borrow::Cow<'a, str> {
    if pointer.is_null() {
        std::borrow::Cow::Borrowed("")
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(pointer) }.to_string_lossy()
    }
}

fn c_string(text: &str) -> Result<CString, ImportError> {
    CString::new(text).map_err(|_| ImportError::NulInString {
        name: text.to_owned(),
    })
}

impl Fmi3Instance {
    /// Calls fmi3InstantiateCoSimulation (early return not allowed, no intermediate update).
    pub fn instantiate(
        api: Fmi3Library,
        spec: Fmi3Spec,
        instance_name: &str,
        options: &InstanceOptions,
    ) -> Result<Self, ImportError> {
        let strings = [
            c_string(instance_name)?,
            c_string(&spec.instantiation_token)?,
            c_string(&spec.resource_path)?,
        ];
        let log = LogEnvironment::new(instance_name, options.sink.clone());
        // SAFETY: every string is live and NUL-terminated and stays alive (owned by the
        // returned instance) until after fmi3FreeInstance; no intermediate variables (NULL,
        // 0); the environment is the LogEnvironment `log_message` expects, kept alive as long.
        let instance = unsafe {
            (api.instantiate)(
                strings[0].as_ptr(),
                strings[1].as_ptr(),
                strings[2].as_ptr(),
                options.visible,
                options.logging_on,
                spec.event_mode,
                false,
                std::ptr::null(),
                0,
                log.as_environment(),
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            return Err(ImportError::Instantiate {
                fmu: spec.fmu_name,
                instance: instance_name.to_owned(),
                messages: log.take_recent(),
            });
        }
        let mut this = Self {
            instance,
            health: Health::Fine,
            time: 0.0,
            mark: 0,
            may_restore: false,
            tolerance: options.tolerance,
            initialized: false,
            initializing: false,
            event_mode: spec.event_mode,
            deferred: DeferredInputs::new(&spec.ports),
            ports: spec.ports,
            enumerations: spec.enumerations,
            elements: spec.elements,
            arrays: spec.array_starts,
            fmu_name: spec.fmu_name,
            api,
            log,
            _strings: strings,
            _keep_alive: spec.keep_alive,
            _slot: spec.slot,
        };
        if options.logging_on {
            this.enable_debug_logging();
        }
        Ok(this)
    }

    fn enable_debug_logging(&mut self) {
        self.mark = self.log.mark();
        // SAFETY: the instance is alive; no categories (0, NULL) means all of them.
        let status =
            unsafe { (self.api.set_debug_logging)(self.instance, true, 0, std::ptr::null()) };
        if status != fmi3Status::OK {
            let message = format!("fmi3SetDebugLogging returned {status}; logging stays as it is");
            self.log.note(fmi2Status::WARNING, &message);
        }
    }

    /// The model identifier of the FMU this is an instance of.
    pub fn fmu_name(&self) -> &str {
        &self.fmu_name
    }

    fn guard(&mut self, call: &'static str, after_error: bool) -> Result<(), ParticipantError> {
        match self.health {
            Health::Fine => {}
            Health::Failed if after_error => {}
            Health::Failed => {
                return Err(self.other(format!(
                    "{call} not called: the instance failed earlier (fmi3Error)"
                )));
            }
            Health::Dead => {
                return Err(self.other(format!(
                    "{call} not called: the instance is unusable after fmi3Fatal"
                )));
            }
        }
        self.mark = self.log.mark();
        Ok(())
    }

    #[inline]
    fn check(&mut self, status: fmi3Status, call: &'static str) -> Result<(), ParticipantError> {
        match status {
            fmi3Status::OK => Ok(()),
            fmi3Status::WARNING => {
                let message = format!("{call} returned fmi3Warning at t = {} s", self.time);
                self.log.note(fmi2Status::WARNING, &message);
                Ok(())
            }
            _ => Err(self.failure(status, call)),
        }
    }

    #[cold]
    fn failure(&mut self, status: fmi3Status, call: &'static str) -> ParticipantError {
        match status {
            fmi3Status::FATAL => self.health = Health::Dead,
            fmi3Status::DISCARD => {}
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

    fn other(&self, message: String) -> ParticipantError {
        ParticipantError::Other {
            participant: self.log.instance().to_owned(),
            message: format!("{} (FMU {}, t = {} s)", message, self.fmu_name, self.time),
        }
    }

    /// Where the port `reference` of type `kind` lives, or the error naming it.
    fn element(&self, kind: PortType, reference: u32) -> Result<ElementRef, ParticipantError> {
        self.elements
            .get(&(kind, reference))
            .copied()
            .ok_or_else(|| ParticipantError::UnknownReference {
                participant: self.log.instance().to_owned(),
                kind,
                reference,
            })
    }

    fn lengths(&self, call: &str, refs: usize, values: usize) -> Result<(), ParticipantError> {
        if refs == values {
            Ok(())
        } else {
            Err(self.other(format!(
                "{call}: {refs} value references but {values} values"
            )))
        }
    }

    /// One value of a numeric (or Boolean) variable, as f64.
    fn read<T: Number>(
        &mut self,
        get: fmi3GetTYPE<T>,
        call: &'static str,
        e: ElementRef,
    ) -> Result<f64, ParticipantError> {
        self.guard(call, false)?;
        let vr = e.value_reference;
        let (status, value) = if e.count == 1 {
            let mut value = T::default();
            // SAFETY: one reference, room for one value; the instance is alive and usable.
            let status = unsafe { get(self.instance, &raw const vr, 1, &raw mut value, 1) };
            (status, value)
        } else {
            let mut values = vec![T::default(); e.count];
            // SAFETY: one array reference, room for all `count` values it holds.
            let status = unsafe {
                get(
                    self.instance,
                    &raw const vr,
                    1,
                    values.as_mut_ptr(),
                    e.count,
                )
            };
            (status, values.get(e.offset).copied().unwrap_or_default())
        };
        self.check(status, call)?;
        Ok(value.to_f64())
    }

    /// Sets one value of a numeric (or Boolean) variable; an array element is set by setting
    /// the array whole with the other elements as last set (or started).
    fn write<T: Number>(
        &mut self,
        set: fmi3SetTYPE<T>,
        call: &'static str,
        e: ElementRef,
        value: f64,
    ) -> Result<(), ParticipantError> {
        self.guard(call, false)?;
        let vr = e.value_reference;
        let convert = |x: f64| T::from_f64(x);
        let Some(converted) = convert(value) else {
            return Err(self.other(format!(
                "{call}: {value} does not fit the variable's type {}",
                e.kind
            )));
        };
        let status = if e.count == 1 {
            // SAFETY: one reference, one value; the instance is alive and usable.
            unsafe { set(self.instance, &raw const vr, 1, &raw const converted, 1) }
        } else {
            let current = self.arrays.entry(vr).or_insert_with(|| vec![0.0; e.count]);
            current.resize(e.count, 0.0);
            if let Some(slot) = current.get_mut(e.offset) {
                *slot = value;
            }
            let values: Option<Vec<T>> = current.iter().map(|&x| convert(x)).collect();
            let Some(values) = values else {
                return Err(self.other(format!("{call}: a start value does not fit {}", e.kind)));
            };
            // SAFETY: one array reference with all `count` of its values.
            unsafe { set(self.instance, &raw const vr, 1, values.as_ptr(), e.count) }
        };
        self.check(status, call)
    }

    fn read_number(&mut self, e: ElementRef) -> Result<f64, ParticipantError> {
        let a = &self.api;
        match e.kind {
            Fmi3Type::Float64 => self.read(a.get_float64, "fmi3GetFloat64", e),
            Fmi3Type::Float32 => self.read(a.get_float32, "fmi3GetFloat32", e),
            Fmi3Type::Int8 => self.read(a.get_int8, "fmi3GetInt8", e),
            Fmi3Type::UInt8 => self.read(a.get_uint8, "fmi3GetUInt8", e),
            Fmi3Type::Int16 => self.read(a.get_int16, "fmi3GetInt16", e),
            Fmi3Type::UInt16 => self.read(a.get_uint16, "fmi3GetUInt16", e),
            Fmi3Type::Int32 => self.read(a.get_int32, "fmi3GetInt32", e),
            Fmi3Type::UInt32 => self.read(a.get_uint32, "fmi3GetUInt32", e),
            Fmi3Type::Int64 | Fmi3Type::Enumeration => self.read(a.get_int64, "fmi3GetInt64", e),
            Fmi3Type::UInt64 => self.read(a.get_uint64, "fmi3GetUInt64", e),
            Fmi3Type::Boolean => self.read(a.get_boolean, "fmi3GetBoolean", e),
            other => Err(self.other(format!("a {other} variable has no numeric value"))),
        }
    }

    fn write_number(&mut self, e: ElementRef, value: f64) -> Result<(), ParticipantError> {
        let a = &self.api;
        match e.kind {
            Fmi3Type::Float64 => self.write(a.set_float64, "fmi3SetFloat64", e, value),
            Fmi3Type::Float32 => self.write(a.set_float32, "fmi3SetFloat32", e, value),
            Fmi3Type::Int8 => self.write(a.set_int8, "fmi3SetInt8", e, value),
            Fmi3Type::UInt8 => self.write(a.set_uint8, "fmi3SetUInt8", e, value),
            Fmi3Type::Int16 => self.write(a.set_int16, "fmi3SetInt16", e, value),
            Fmi3Type::UInt16 => self.write(a.set_uint16, "fmi3SetUInt16", e, value),
            Fmi3Type::Int32 => self.write(a.set_int32, "fmi3SetInt32", e, value),
            Fmi3Type::UInt32 => self.write(a.set_uint32, "fmi3SetUInt32", e, value),
            Fmi3Type::Int64 | Fmi3Type::Enumeration => {
                self.write(a.set_int64, "fmi3SetInt64", e, value)
            }
            Fmi3Type::UInt64 => self.write(a.set_uint64, "fmi3SetUInt64", e, value),
            Fmi3Type::Boolean => self.write(a.set_boolean, "fmi3SetBoolean", e, value),
            other => Err(self.other(format!("a {other} variable takes no numeric value"))),
        }
    }

    fn get_numbers(
        &mut self,
        kind: PortType,
        refs: &[u32],
        mut store: impl FnMut(usize, f64) -> Result<(), String>,
    ) -> Result<(), ParticipantError> {
        for (i, &reference) in refs.iter().enumerate() {
            let e = self.element(kind, reference)?;
            let value = self.read_number(e)?;
            store(i, value).map_err(|m| self.other(m))?;
        }
        Ok(())
    }

    fn set_numbers(
        &mut self,
        kind: PortType,
        refs: &[u32],
        values: impl Iterator<Item = f64>,
    ) -> Result<(), ParticipantError> {
        for (&reference, value) in refs.iter().zip(values) {
            let e = self.element(kind, reference)?;
            self.write_number(e, value)?;
        }
        Ok(())
    }

    /// Checks every reference before anything is held or set.
    fn known(&self, kind: PortType, refs: &[u32]) -> Result<(), ParticipantError> {
        refs.iter()
            .try_for_each(|&r| self.element(kind, r).map(|_| ()))
    }

    fn set_deferred_inputs(&mut self) -> Result<(), ParticipantError> {
        let (refs, values) = unzip(std::mem::take(&mut self.deferred.real));
        self.set_numbers(PortType::Real, &refs, values.into_iter())?;
        let (refs, values) = unzip(std::mem::take(&mut self.deferred.integer));
        self.set_numbers(PortType::Integer, &refs, values.into_iter().map(f64::from))?;
        let (refs, values) = unzip(std::mem::take(&mut self.deferred.boolean));
        self.set_numbers(
            PortType::Boolean,
            &refs,
            values.into_iter().map(bool::to_f64),
        )
    }

    /// In Event Mode: fmi3UpdateDiscreteStates until the FMU needs no more, then
    /// fmi3EnterStepMode. Returns whether the FMU asked to end the simulation.
    fn update_discrete_states(&mut self) -> Result<bool, ParticipantError> {
        let Some(events) = self.api.events else {
            return Ok(false);
        };
        // An FMU that never settles must not hang the run.
        for _ in 0..10_000 {
            self.guard("fmi3UpdateDiscreteStates", false)?;
            let (mut again, mut terminate) = (false, false);
            let (mut nominals, mut values, mut next_defined) = (false, false, false);
            let mut next = 0.0;
            // SAFETY: every pointer is to a live local the FMU writes once.
            let status = unsafe {
                (events.update_discrete_states)(
                    self.instance,
                    &raw mut again,
                    &raw mut terminate,
                    &raw mut nominals,
                    &raw mut values,
                    &raw mut next_defined,
                    &raw mut next,
                )
            };
            self.check(status, "fmi3UpdateDiscreteStates")?;
            if terminate {
                return Ok(true);
            }
            if !again {
                self.guard("fmi3EnterStepMode", false)?;
                // SAFETY: the instance is alive and in Event Mode.
                let status = unsafe { (events.enter_step_mode)(self.instance) };
                self.check(status, "fmi3EnterStepMode")?;
                return Ok(false);
            }
        }
        Err(self.other("fmi3UpdateDiscreteStates asked for more updates 10000 times".to_owned()))
    }

    fn enter_event_mode(&mut self) -> Result<bool, ParticipantError> {
        let Some(events) = self.api.events else {
            return Ok(false);
        };
        self.guard("fmi3EnterEventMode", false)?;
        // SAFETY: the instance is alive and in Step Mode.
        let status = unsafe { (events.enter_event_mode)(self.instance) };
        self.check(status, "fmi3EnterEventMode")?;
        self.update_discrete_states()
    }

    fn free_state(&mut self, mut state: fmi3FMUState) -> Result<(), ParticipantError> {
        let Some(functions) = self.api.state else {
            return Ok(());
        };
        // SAFETY: `state` came from this instance's fmi3GetFMUState/fmi3DeserializeFMUState and
        // is freed once.
        let status = unsafe { (functions.free)(self.instance, &raw mut state) };
        self.check(status, "fmi3FreeFMUState")
    }

    fn no_state(&self) -> ParticipantError {
        self.other(
            "the FMU does not declare canGetAndSetFMUState and canSerializeFMUState".to_owned(),
        )
    }

    fn read_text(&mut self, e: ElementRef) -> Result<String, ParticipantError> {
        let vr = e.value_reference;
        match e.kind {
            Fmi3Type::String => {
                self.guard("fmi3GetString", false)?;
                let mut pointers: Vec<fmi3String> = vec![std::ptr::null(); e.count];
                // SAFETY: one reference, room for its `count` string pointers.
                let status = unsafe {
                    (self.api.get_string)(
                        self.instance,
                        &raw const vr,
                        1,
                        pointers.as_mut_ptr(),
                        e.count,
                    )
                };
                self.check(status, "fmi3GetString")?;
                let pointer = pointers.get(e.offset).copied().unwrap_or(std::ptr::null());
                // SAFETY: a string from fmi3GetString stays valid until the next call into the
                // FMU; it is copied now.
                Ok(unsafe { text(pointer) }.into_owned())
            }
            Fmi3Type::Binary => {
                self.guard("fmi3GetBinary", false)?;
                let mut sizes = vec![0usize; e.count];
                let mut pointers: Vec<fmi3Binary> = vec![std::ptr::null(); e.count];
                // SAFETY: one reference, room for its `count` sizes and pointers.
                let status = unsafe {
                    (self.api.get_binary)(
                        self.instance,
                        &raw const vr,
                        1,
                        sizes.as_mut_ptr(),
                        pointers.as_mut_ptr(),
                        e.count,
                    )
                };
                self.check(status, "fmi3GetBinary")?;
                let (pointer, size) = (
                    pointers.get(e.offset).copied().unwrap_or(std::ptr::null()),
                    sizes.get(e.offset).copied().unwrap_or(0),
                );
                if pointer.is_null() || size == 0 {
                    return Ok(String::new());
                }
                // SAFETY: fmi3GetBinary gave `size` readable bytes at `pointer`, valid until the
                // next call into the FMU; they are copied now.
                let bytes = unsafe { std::slice::from_raw_parts(pointer, size) };
                Ok(to_hex(bytes))
            }
            other => Err(self.other(format!("a {other} variable has no text value"))),
        }
    }

    fn write_text(&mut self, e: ElementRef, value: &str) -> Result<(), ParticipantError> {
        if e.count != 1 {
            return Err(self.other(format!(
                "setting one element of a {} array is not supported",
                e.kind
            )));
        }
        let vr = e.value_reference;
        match e.kind {
            Fmi3Type::String => {
                self.guard("fmi3SetString", false)?;
                let owned = CString::new(value)
                    .map_err(|_| self.other(format!("{value:?} contains a NUL")))?;
                let pointer = owned.as_ptr();
                // SAFETY: one reference, one live NUL-terminated string.
                let status = unsafe {
                    (self.api.set_string)(self.instance, &raw const vr, 1, &raw const pointer, 1)
                };
                self.check(status, "fmi3SetString")
            }
            Fmi3Type::Binary => {
                self.guard("fmi3SetBinary", false)?;
                let bytes = from_hex(value).ok_or_else(|| {
                    self.other(format!("{value:?} is not hexadecimal (a Binary value is)"))
                })?;
                let (size, pointer) = (bytes.len(), bytes.as_ptr());
                // SAFETY: one reference, one value of `size` bytes, alive during the call.
                let status = unsafe {
                    (self.api.set_binary)(
                        self.instance,
                        &raw const vr,
                        1,
                        &raw const size,
                        &raw const pointer,
                        1,
                    )
                };
                self.check(status, "fmi3SetBinary")
            }
            other => Err(self.other(format!("a {other} variable takes no text value"))),
        }
    }
}

impl Participant for Fmi3Instance {
    fn name(&self) -> &str {
        self.log.instance()
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn enumeration(&self, port: usize) -> Option<&[EnumerationItem]> {
        self.enumerations.get(port)?.as_deref()
    }

    fn initialize(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ParticipantError> {
        self.guard("fmi3EnterInitializationMode", false)?;
        self.time = start_time;
        let tolerance = self.tolerance;
        // SAFETY: the instance is alive and usable; plain values.
        let status = unsafe {
            (self.api.enter_initialization_mode)(
                self.instance,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start_time,
                stop_time.is_some(),
                stop_time.unwrap_or(0.0),
            )
        };
        self.check(status, "fmi3EnterInitializationMode")?;
        self.initialized = true;
        self.initializing = true;
        self.set_deferred_inputs()?;
        self.guard("fmi3ExitInitializationMode", false)?;
        // SAFETY: as above.
        let status = unsafe { (self.api.exit_initialization_mode)(self.instance) };
        self.check(status, "fmi3ExitInitializationMode")?;
        self.initializing = false;
        // With eventModeUsed the FMU is now in Event Mode.
        if self.event_mode && self.update_discrete_states()? {
            return Err(self.other("the FMU asked to terminate during initialisation".to_owned()));
        }
        Ok(())
    }

    fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Result<(), ParticipantError> {
        self.lengths("set_real", refs.len(), values.len())?;
        self.known(PortType::Real, refs)?;
        if !self.initialized {
            let (refs, values) = self.deferred.hold_real(refs, values);
            return self.set_numbers(PortType::Real, &refs, values.into_iter());
        }
        self.set_numbers(PortType::Real, refs, values.iter().copied())
    }

    fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        self.lengths("get_real", refs.len(), values.len())?;
        self.get_numbers(PortType::Real, refs, |i, v| {
            values[i] = v;
            Ok(())
        })
    }

    fn set_integer(&mut self, refs: &[u32], values: &[i32]) -> Result<(), ParticipantError> {
        self.lengths("set_integer", refs.len(), values.len())?;
        self.known(PortType::Integer, refs)?;
        if !self.initialized {
            let (refs, values) = self.deferred.hold_integer(refs, values);
            return self.set_numbers(PortType::Integer, &refs, values.into_iter().map(f64::from));
        }
        self.set_numbers(
            PortType::Integer,
            refs,
            values.iter().map(|&v| f64::from(v)),
        )
    }

    fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        self.lengths("get_integer", refs.len(), values.len())?;
        self.get_numbers(PortType::Integer, refs, |i, v| {
            values[i] = i32::from_f64(v)
                .ok_or_else(|| format!("the value {v} does not fit the 32-bit Integer port"))?;
            Ok(())
        })
    }

    fn set_boolean(&mut self, refs: &[u32], values: &[bool]) -> Result<(), ParticipantError> {
        self.lengths("set_boolean", refs.len(), values.len())?;
        self.known(PortType::Boolean, refs)?;
        if !self.initialized {
            let (refs, values) = self.deferred.hold_boolean(refs, values);
            return self.set_numbers(
                PortType::Boolean,
                &refs,
                values.into_iter().map(bool::to_f64),
            );
        }
        self.set_numbers(PortType::Boolean, refs, values.iter().map(|&v| v.to_f64()))
    }

    fn get_boolean(&mut self, refs: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        self.lengths("get_boolean", refs.len(), values.len())?;
        self.get_numbers(PortType::Boolean, refs, |i, v| {
            values[i] = v != 0.0;
            Ok(())
        })
    }

    fn get_string(&mut self, refs: &[u32], values: &mut [String]) -> Result<(), ParticipantError> {
        self.lengths("get_string", refs.len(), values.len())?;
        for (&reference, value) in refs.iter().zip(values.iter_mut()) {
            let e = self.element(PortType::String, reference)?;
            *value = self.read_text(e)?;
        }
        Ok(())
    }

    fn set_string(&mut self, refs: &[u32], values: &[&str]) -> Result<(), ParticipantError> {
        self.lengths("set_string", refs.len(), values.len())?;
        for (&reference, value) in refs.iter().zip(values) {
            let e = self.element(PortType::String, reference)?;
            self.write_text(e, value)?;
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<StepOutcome, ParticipantError> {
        self.guard("fmi3DoStep", false)?;
        self.time = time;
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last = time;
        // SAFETY: the instance is alive and usable; the four outputs are live locals.
        let status = unsafe {
            (self.api.do_step)(
                self.instance,
                time,
                step,
                !self.may_restore,
                &raw mut event,
                &raw mut terminate,
                &raw mut early,
                &raw mut last,
            )
        };
        let end = time + step;
        match status {
            fmi3Status::OK | fmi3Status::WARNING => self.check(status, "fmi3DoStep")?,
            fmi3Status::DISCARD if terminate => {
                let at = if last.is_finite() { last } else { time };
                return Ok(self.terminated(at));
            }
            fmi3Status::DISCARD => {
                let message = format!("fmi3DoStep discarded the step from t = {time} s");
                self.log.note(fmi2Status::DISCARD, &message);
                return Ok(StepOutcome::Discarded);
            }
            _ => return Err(self.failure(status, "fmi3DoStep")),
        }
        if early && last < end {
            return Err(self.other(format!(
                "fmi3DoStep returned early at t = {last} s though early return was not allowed"
            )));
        }
        self.time = end;
        if terminate {
            return Ok(self.terminated(end));
        }
        if event && self.event_mode && self.enter_event_mode()? {
            return Ok(self.terminated(end));
        }
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<(), ParticipantError> {
        if self.health != Health::Fine || self.initializing {
            return Ok(());
        }
        self.mark = self.log.mark();
        // SAFETY: the instance is alive and usable.
        let status = unsafe { (self.api.terminate)(self.instance) };
        self.check(status, "fmi3Terminate")
    }

    fn can_save_state(&self) -> bool {
        self.api.state.is_some() && self.api.serialize.is_some()
    }

    fn save_state(&mut self) -> Result<Snapshot, ParticipantError> {
        let (Some(state_fns), Some(serial)) = (self.api.state, self.api.serialize) else {
            return Err(self.no_state());
        };
        self.guard("fmi3GetFMUState", false)?;
        self.may_restore = true;
        let mut state: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: the FMU writes a state handle into `state`.
        let status = unsafe { (state_fns.get)(self.instance, &raw mut state) };
        self.check(status, "fmi3GetFMUState")?;
        let mut size = 0usize;
        // SAFETY: `state` is a live handle of this instance; the FMU writes the size.
        let status = unsafe { (serial.size)(self.instance, state, &raw mut size) };
        let bytes = self
            .check(status, "fmi3SerializedFMUStateSize")
            .and_then(|()| {
                let mut bytes = vec![0u8; size];
                // SAFETY: `bytes` has room for exactly the `size` bytes the FMU asked for.
                let status = unsafe {
                    (serial.serialize)(self.instance, state, bytes.as_mut_ptr(), bytes.len())
                };
                self.check(status, "fmi3SerializeFMUState").map(|()| bytes)
            });
        let freed = self.free_state(state);
        let bytes = bytes?;
        freed?;
        Ok(Snapshot(bytes))
    }

    fn restore_state(&mut self, snapshot: &Snapshot) -> Result<(), ParticipantError> {
        let (Some(state_fns), Some(serial)) = (self.api.state, self.api.serialize) else {
            return Err(self.no_state());
        };
        self.guard("fmi3SetFMUState", true)?;
        let mut state: fmi3FMUState = std::ptr::null_mut();
        let bytes = &snapshot.0;
        // SAFETY: `bytes` is readable for its length; the FMU writes a new state handle.
        let status = unsafe {
            (serial.deserialize)(self.instance, bytes.as_ptr(), bytes.len(), &raw mut state)
        };
        self.check(status, "fmi3DeserializeFMUState")?;
        // SAFETY: `state` is the handle just created for this instance.
        let status = unsafe { (state_fns.set)(self.instance, state) };
        if status == fmi3Status::OK || status == fmi3Status::WARNING {
            self.health = Health::Fine;
        }
        let set = self.check(status, "fmi3SetFMUState");
        let freed = self.free_state(state);
        set?;
        freed
    }
}

impl Fmi3Instance {
    fn terminated(&mut self, at: f64) -> StepOutcome {
        self.time = at;
        let message = format!("the FMU ended the simulation at t = {at} s");
        self.log.note(fmi2Status::OK, &message);
        StepOutcome::Terminated { at }
    }
}

impl Drop for Fmi3Instance {
    fn drop(&mut self) {
        // SAFETY: the instance came from fmi3InstantiateCoSimulation and is freed exactly once,
        // here, while the library, environment and strings (dropped after) still live;
        // fmi3FreeInstance is allowed in every state.
        unsafe { (self.api.free_instance)(self.instance) };
    }
}
