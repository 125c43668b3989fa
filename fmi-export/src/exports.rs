//! The FMI 2.0 Co-Simulation C functions, generic over the model.
//!
//! Each function turns its C arguments into Rust values (checking every pointer the caller may
//! get wrong), runs the call on the [`Instance`] inside `catch_unwind`, and returns a status. The
//! [`export_fmu!`](crate::export_fmu) macro gives each one its `fmi2*` symbol in the FMU crate.

use crate::instance::{CallResult, Core, Failure, Instance};
use crate::logging::Log;
use crate::model::Model;
use crate::state_machine::{Call, State};
use fmi_abi::fmi2::*;
use std::any::Any;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Marks a live component, to refuse a pointer that is not one of ours (or was freed).
pub(crate) const MAGIC: u64 = 0x5143_4152_464d_5532; // "QCARFMU2"
const FREED: u64 = 0xdead_dead_dead_dead;
/// More values than any model has: a length beyond this is a caller's mistake, not a request.
const MAX_VALUES: usize = 1 << 24;

/// What `fmi2Component` points to.
pub(crate) struct Component<M: Model> {
    pub(crate) magic: u64,
    pub(crate) instance: Instance<M>,
    /// FMU states handed out and not yet freed: only these may be set, serialized or freed.
    pub(crate) states: Vec<*mut Core<M>>,
    /// Strings returned by fmi2GetString, valid until the next call, as the standard says.
    pub(crate) strings: Vec<CString>,
    pub(crate) string_ptrs: Vec<*const c_char>,
}

impl<M: Model> Drop for Component<M> {
    fn drop(&mut self) {
        for state in self.states.drain(..) {
            // SAFETY: every pointer in `states` came from Box::into_raw and is removed when freed.
            drop(unsafe { Box::from_raw(state) });
        }
        self.magic = FREED;
    }
}

/// The component behind `c`, or `None` for NULL or a pointer that is not a live component.
///
/// # Safety
/// `c` must be NULL or a pointer returned by [`instantiate`] for the same `M`.
pub(crate) unsafe fn component<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Component<M>> {
    let component = c.cast::<Component<M>>();
    // SAFETY: per the caller's contract `c` is NULL or one of our live components.
    let component = unsafe { component.as_mut() }?;
    (component.magic == MAGIC).then_some(component)
}

/// The log of the live component behind `c`: lets a test or a tool that drives these functions
/// without a logger callback (a variadic C function, not writable in stable Rust) read what the
/// instance said.
///
/// # Safety
/// `c` must be NULL or a pointer returned by [`instantiate`] for the same `M`, and the reference
/// must not outlive the component nor be held across another call on it.
pub unsafe fn log<'a, M: Model>(c: fmi2Component) -> Option<&'a Log> {
    // SAFETY: forwarded contract.
    unsafe { component::<M>(c) }.map(|component| &component.instance.log)
}

fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_owned()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "unknown panic".to_owned()
    }
}

/// Runs `body` on the component behind `c`; a panic becomes fmi2Error, the Error state and a
/// log message, and never unwinds into the caller.
///
/// # Safety
/// As [`component`].
pub(crate) unsafe fn with_component<M: Model>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Component<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(component) = (unsafe { component::<M>(c) }) else {
        return fmi2Status::ERROR;
    };
    match catch_unwind(AssertUnwindSafe(|| body(component))) {
        Ok(status) => status,
        Err(payload) => {
            let instance = &mut component.instance;
            instance.core.state = State::Error;
            let message = format!(
                "{}: {}: internal error: {}",
                instance.name,
                call.name_in(instance.api),
                panic_text(payload.as_ref())
            );
            instance.log.status(fmi2Status::ERROR, &message);
            fmi2Status::ERROR
        }
    }
}

/// A call whose body needs only the instance.
///
/// # Safety
/// As [`component`].
pub(crate) unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult<()>,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with_component::<M>(c, call, |component| component.instance.run(call, body)) }
}

/// A slice of `n` caller values; NULL with `n == 0` is an empty slice.
///
/// # Safety
/// `ptr` must be NULL or point to `n` valid values.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Failure::refused(format!(
            "{what} is NULL but {n} values were announced"
        )));
    }
    if n > MAX_VALUES {
        return Err(Failure::refused(format!(
            "{n} values in one call is not plausible"
        )));
    }
    // SAFETY: non-NULL, and per the caller's contract it points to `n` values.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice of `n` caller values, as [`slice`].
///
/// # Safety
/// `ptr` must be NULL or point to `n` writable values.
pub(crate) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> CallResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Failure::refused(format!(
            "{what} is NULL but {n} values were announced"
        )));
    }
    if n > MAX_VALUES {
        return Err(Failure::refused(format!(
            "{n} values in one call is not plausible"
        )));
    }
    // SAFETY: non-NULL, and per the caller's contract it points to `n` writable values.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A copy of a caller's C string.
///
/// # Safety
/// `ptr` must be NULL or a NUL-terminated string.
pub(crate) unsafe fn string(ptr: fmi2String) -> Option<String> {
    if ptr.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated per the caller's contract.
    Some(
        unsafe { CStr::from_ptr(ptr) }
            .to_string_lossy()
            .into_owned(),
    )
}

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr()
}

/// fmi2Instantiate.
///
/// # Safety
/// The string arguments must be NULL or NUL-terminated; `functions` NULL or a valid struct.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is NULL or valid per the contract; the struct is copied.
        let callbacks = unsafe { functions.as_ref() }.copied()?;
        // SAFETY: NULL or NUL-terminated per the contract (for all three strings).
        let (name, guid, resource) = unsafe {
            (
                string(instance_name),
                string(guid),
                string(resource_location),
            )
        };
        let name = name.unwrap_or_default();
        let log = Log::new(&callbacks, &name, logging_on != fmi2False);
        if name.is_empty() {
            log.status(
                fmi2Status::ERROR,
                "fmi2Instantiate: instanceName is NULL or empty",
            );
            return None;
        }
        let Some(guid) = guid else {
            log.status(
                fmi2Status::ERROR,
                &format!("{name}: fmi2Instantiate: fmuGUID is NULL"),
            );
            return None;
        };
        let co_simulation = fmu_type == fmi2Type::CO_SIMULATION;
        match Instance::<M>::new(&name, co_simulation, &guid, resource.as_deref(), log) {
            Ok(instance) => Some(Box::new(Component {
                magic: MAGIC,
                instance,
                states: Vec::new(),
                strings: Vec::new(),
                string_ptrs: Vec::new(),
            })),
            Err((log, message)) => {
                log.status(fmi2Status::ERROR, &format!("fmi2Instantiate: {message}"));
                None
            }
        }
    }));
    match result {
        Ok(Some(component)) => Box::into_raw(component).cast::<c_void>(),
        _ => std::ptr::null_mut(),
    }
}

/// fmi2FreeInstance.
///
/// # Safety
/// `c` must be NULL or a live component of `M`; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: per the contract.
    if unsafe { component::<M>(c) }.is_none() {
        return;
    }
    // SAFETY: `c` is a live component created by Box::into_raw in `instantiate`.
    let boxed = unsafe { Box::from_raw(c.cast::<Component<M>>()) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// `c` as [`free_instance`]; `categories` NULL or `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |instance| {
            let names = slice(categories, n, "categories")?
                .iter()
                .map(|p| string(*p).ok_or_else(|| Failure::refused("a category name is NULL")))
                .collect::<CallResult<Vec<_>>>()?;
            instance.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
}

/// fmi2SetupExperiment.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: fmi2Boolean,
    stop_time: f64,
) -> fmi2Status {
    let stop = (stop_time_defined != fmi2False).then_some(stop_time);
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::SetupExperiment, |i| {
            i.setup_experiment(start_time, stop)
        })
    }
}

/// A call without arguments beyond the component.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn simple<M: Model>(c: fmi2Component, call: Call) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, call, |instance| match call {
            Call::EnterInitializationMode => instance.enter_initialization_mode(),
            Call::ExitInitializationMode => instance.exit_initialization_mode(),
            Call::Terminate => instance.terminate(),
            Call::Reset => instance.reset(),
            _ => Err(Failure::refused("unsupported call")),
        })
    }
}

/// fmi2Reset also forgets nothing the caller holds: FMU states stay valid, as the standard asks.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { simple::<M>(c, Call::Reset) }
}

/// fmi2GetReal.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            i.get_real(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)
        })
    }
}

/// fmi2SetReal.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            i.set_real(slice(vr, n, "vr")?, slice(value, n, "value")?)
        })
    }
}

/// fmi2GetInteger.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            i.get_integer(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)
        })
    }
}

/// fmi2SetInteger.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            i.set_integer(slice(vr, n, "vr")?, slice(value, n, "value")?)
        })
    }
}

/// fmi2GetBoolean.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            let vrs = slice(vr, n, "vr")?;
            let out = slice_mut(value, n, "value")?;
            for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
                let mut one = [false];
                i.get_boolean(std::slice::from_ref(vr), &mut one)?;
                *slot = if one[0] { fmi2True } else { fmi2False };
            }
            Ok(())
        })
    }
}

/// fmi2SetBoolean.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            let values: Vec<bool> = slice(value, n, "value")?
                .iter()
                .map(|v| *v != fmi2False)
                .collect();
            i.set_boolean(slice(vr, n, "vr")?, &values)
        })
    }
}

/// fmi2GetString: the returned pointers stay valid until the next call on this instance.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::Get, |component| {
            let Component {
                instance,
                strings,
                string_ptrs,
                ..
            } = component;
            instance.run(Call::Get, |i| {
                let vrs = slice(vr, n, "vr")?;
                let out = slice_mut(value, n, "value")?;
                strings.clear();
                for vr in vrs {
                    let text = i.get_string(*vr)?;
                    strings.push(CString::new(text.replace('\0', "")).unwrap_or_default());
                }
                string_ptrs.clear();
                string_ptrs.extend(strings.iter().map(|s| s.as_ptr()));
                out.copy_from_slice(string_ptrs);
                Ok(())
            })
        })
    }
}

/// fmi2SetString: the strings are copied.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` and `value` NULL or `n` elements, each string NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            let values = slice(value, n, "value")?
                .iter()
                .map(|p| string(*p).ok_or_else(|| Failure::refused("a string value is NULL")))
                .collect::<CallResult<Vec<_>>>()?;
            i.set_string(slice(vr, n, "vr")?, &values)
        })
    }
}

/// fmi2GetFMUstate: a new state, or an update of one this instance handed out before.
///
/// # Safety
/// `c` as [`free_instance`]; `state` NULL or a valid pointer.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::FmuState, |component| {
            let Component {
                instance, states, ..
            } = component;
            instance.run(Call::FmuState, |i| {
                let slot = state
                    .as_mut()
                    .ok_or_else(|| Failure::refused("FMUstate pointer is NULL"))?;
                let existing = slot.cast::<Core<M>>();
                if existing.is_null() {
                    let raw = Box::into_raw(Box::new(i.core.clone()));
                    states.push(raw);
                    *slot = raw.cast();
                } else if states.contains(&existing) {
                    *existing = i.core.clone();
                } else {
                    return Err(Failure::refused(
                        "FMUstate was not created by this instance",
                    ));
                }
                Ok(())
            })
        })
    }
}

/// The state behind `state`, if this instance handed it out and has not freed it.
fn issued<'a, M: Model>(states: &[*mut Core<M>], state: fmi2FMUstate) -> CallResult<&'a Core<M>> {
    let wanted = state.cast::<Core<M>>();
    if !states.contains(&wanted) {
        return Err(Failure::refused(
            "FMUstate was not created by this instance or was freed",
        ));
    }
    // SAFETY: the pointer is one of ours (from Box::into_raw) and has not been freed.
    Ok(unsafe { &*wanted })
}

/// fmi2SetFMUstate.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::FmuState, |component| {
            let Component {
                instance, states, ..
            } = component;
            instance.run(Call::FmuState, |i| {
                i.core = issued(states, state)?.clone();
                Ok(())
            })
        })
    }
}

/// fmi2FreeFMUstate: frees the state and sets the caller's pointer to NULL.
///
/// # Safety
/// `c` as [`free_instance`]; `state` NULL or a valid pointer.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::FmuState, |component| {
            let Component {
                instance, states, ..
            } = component;
            instance.run(Call::FmuState, |_| {
                let Some(slot) = state.as_mut() else {
                    return Ok(());
                };
                if slot.is_null() {
                    return Ok(());
                }
                issued(states, *slot)?;
                let wanted = slot.cast::<Core<M>>();
                states.retain(|s| *s != wanted);
                drop(Box::from_raw(wanted));
                *slot = std::ptr::null_mut();
                Ok(())
            })
        })
    }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// `c` as [`free_instance`]; `size` NULL or valid.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::FmuState, |component| {
            let Component {
                instance, states, ..
            } = component;
            instance.run(Call::FmuState, |i| {
                let out = size
                    .as_mut()
                    .ok_or_else(|| Failure::refused("size pointer is NULL"))?;
                *out = i.serialize_state(issued(states, state)?)?.len();
                Ok(())
            })
        })
    }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// `c` as [`free_instance`]; `bytes` NULL or `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::FmuState, |component| {
            let Component {
                instance, states, ..
            } = component;
            instance.run(Call::FmuState, |i| {
                let encoded = i.serialize_state(issued(states, state)?)?;
                if encoded.len() != size {
                    return Err(Failure::refused(format!(
                        "buffer of {size} bytes given for a state of {} bytes",
                        encoded.len()
                    )));
                }
                let out = slice_mut(bytes.cast::<u8>(), size, "serializedState")?;
                out.copy_from_slice(&encoded);
                Ok(())
            })
        })
    }
}

/// fmi2DeSerializeFMUstate: bytes are checked completely before anything is created.
///
/// # Safety
/// `c` as [`free_instance`]; `bytes` NULL or `size` readable bytes; `state` NULL or valid.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::FmuState, |component| {
            let Component {
                instance, states, ..
            } = component;
            instance.run(Call::FmuState, |i| {
                let slot = state
                    .as_mut()
                    .ok_or_else(|| Failure::refused("FMUstate pointer is NULL"))?;
                let core =
                    i.deserialize_state(slice(bytes.cast::<u8>(), size, "serializedState")?)?;
                let existing = slot.cast::<Core<M>>();
                if !existing.is_null() && states.contains(&existing) {
                    *existing = core;
                } else {
                    let raw = Box::into_raw(Box::new(core));
                    states.push(raw);
                    *slot = raw.cast();
                }
                Ok(())
            })
        })
    }
}

/// fmi2GetDirectionalDerivative.
///
/// # Safety
/// `c` as [`free_instance`]; arrays NULL or of the announced lengths.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::GetDirectionalDerivative, |i| {
            i.directional_derivative(
                slice(unknown, n_unknown, "vUnknown_ref")?,
                slice(known, n_known, "vKnown_ref")?,
                slice(dv_known, n_known, "dvKnown")?,
                slice_mut(dv_unknown, n_unknown, "dvUnknown")?,
            )
        })
    }
}

/// fmi2SetRealInputDerivatives.
///
/// # Safety
/// `c` as [`free_instance`]; arrays NULL or `n` elements.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::SetRealInputDerivatives, |i| {
            i.set_input_derivatives(
                slice(vr, n, "vr")?,
                slice(order, n, "order")?,
                slice(value, n, "value")?,
            )
        })
    }
}

/// fmi2GetRealOutputDerivatives.
///
/// # Safety
/// `c` as [`free_instance`]; arrays NULL or `n` elements.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, Call::GetRealOutputDerivatives, |i| {
            i.output_derivatives(
                slice(vr, n, "vr")?,
                slice(order, n, "order")?,
                slice_mut(value, n, "value")?,
            )
        })
    }
}

/// fmi2DoStep: always synchronous.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    time: f64,
    step: f64,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { with_instance::<M>(c, Call::DoStep, |i| i.do_step(time, step)) }
}

/// fmi2CancelStep: steps are never pending, so there is nothing to cancel.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { with_instance::<M>(c, Call::CancelStep, |_| Ok(())) }
}

/// Every `fmi2StatusKind` the standard defines; a caller may pass any integer.
const STATUS_KINDS: [fmi2StatusKind; 4] = [
    fmi2StatusKind::DO_STEP_STATUS,
    fmi2StatusKind::PENDING_STATUS,
    fmi2StatusKind::LAST_SUCCESSFUL_TIME,
    fmi2StatusKind::TERMINATED,
];

/// The fmi2Get*Status family: `read` answers for the one kind it knows, others are fmi2Discard.
///
/// # Safety
/// `c` as [`free_instance`]; `value` NULL or valid.
pub unsafe fn get_status<M: Model, T>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut T,
    read: impl FnOnce(&Instance<M>, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_component::<M>(c, Call::GetStatus, |component| {
            let instance = &mut component.instance;
            if !instance.core.state.allows(Call::GetStatus) {
                return instance.run(Call::GetStatus, |_| Ok(()));
            }
            if !STATUS_KINDS.contains(&kind) {
                return instance.fail(
                    Call::GetStatus,
                    Failure::refused(format!("unknown fmi2StatusKind {}", kind.0)),
                );
            }
            let Some(out) = value.as_mut() else {
                return instance.fail(Call::GetStatus, Failure::refused("value pointer is NULL"));
            };
            match read(instance, kind) {
                Some(answer) => {
                    *out = answer;
                    fmi2Status::OK
                }
                None => fmi2Status::DISCARD,
            }
        })
    }
}

/// fmi2GetStatus: the status of the last (synchronous) step.
pub fn status_of_last_step<M: Model>(i: &Instance<M>, kind: fmi2StatusKind) -> Option<fmi2Status> {
    let status = match i.core.state {
        State::StepFailed => fmi2Status::DISCARD,
        _ => fmi2Status::OK,
    };
    (kind == fmi2StatusKind::DO_STEP_STATUS).then_some(status)
}

/// fmi2GetRealStatus: the last successful time.
pub fn last_successful_time<M: Model>(i: &Instance<M>, kind: fmi2StatusKind) -> Option<f64> {
    (kind == fmi2StatusKind::LAST_SUCCESSFUL_TIME).then_some(i.core.time)
}

/// fmi2GetBooleanStatus: the model never ends a simulation by itself.
pub fn terminated<M: Model>(_: &Instance<M>, kind: fmi2StatusKind) -> Option<fmi2Boolean> {
    (kind == fmi2StatusKind::TERMINATED).then_some(fmi2False)
}

/// Gives every FMI 2.0 Co-Simulation function its `fmi2*` symbol for the model type `$model`.
/// Only these symbols are exported by the cdylib.
///
/// Each function is checked at compile time against its type in `fmi-abi` (`fmi2GetRealTYPE`
/// and so on), the same types the importer calls through, so a signature that strays from
/// the standard does not build.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::abi::*;
            use $crate::exports as e;
            use $crate::state_machine::Call;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                e::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                e::get_version()
            }

            // SAFETY (every function below): the arguments are forwarded unchanged, so the
            // caller's obligations are exactly those the FMI 2.0 standard states for the call.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging: fmi2Boolean,
            ) -> fmi2Component {
                unsafe {
                    e::instantiate::<M>(name, kind, guid, resources, functions, visible, logging)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { e::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { e::set_debug_logging::<M>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe { e::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { e::simple::<M>(c, Call::EnterInitializationMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { e::simple::<M>(c, Call::ExitInitializationMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { e::simple::<M>(c, Call::Terminate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { e::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { e::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { e::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { e::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { e::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { e::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { e::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { e::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { e::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { e::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { e::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { e::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { e::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { e::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { e::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                unknown: *const fmi2ValueReference,
                n_unknown: usize,
                known: *const fmi2ValueReference,
                n_known: usize,
                dv_known: *const fmi2Real,
                dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    e::get_directional_derivative::<M>(
                        c, unknown, n_unknown, known, n_known, dv_known, dv_unknown,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                order: *const fmi2Integer,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { e::set_real_input_derivatives::<M>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                order: *const fmi2Integer,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { e::get_real_output_derivatives::<M>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { e::do_step::<M>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { e::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { e::get_status::<M, fmi2Status>(c, kind, v, e::status_of_last_step::<M>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { e::get_status::<M, fmi2Real>(c, kind, v, e::last_successful_time::<M>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { e::get_status::<M, fmi2Integer>(c, kind, v, |_, _| None) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { e::get_status::<M, fmi2Boolean>(c, kind, v, e::terminated::<M>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { e::get_status::<M, fmi2String>(c, kind, v, |_, _| None) }
            }

            /// Every function above has the type the standard gives it.
            const _: () = {
                let _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
                let _: fmi2GetVersionTYPE = fmi2GetVersion;
                let _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
                let _: fmi2InstantiateTYPE = fmi2Instantiate;
                let _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
                let _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
                let _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
                let _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
                let _: fmi2TerminateTYPE = fmi2Terminate;
                let _: fmi2ResetTYPE = fmi2Reset;
                let _: fmi2GetRealTYPE = fmi2GetReal;
                let _: fmi2GetIntegerTYPE = fmi2GetInteger;
                let _: fmi2GetBooleanTYPE = fmi2GetBoolean;
                let _: fmi2GetStringTYPE = fmi2GetString;
                let _: fmi2SetRealTYPE = fmi2SetReal;
                let _: fmi2SetIntegerTYPE = fmi2SetInteger;
                let _: fmi2SetBooleanTYPE = fmi2SetBoolean;
                let _: fmi2SetStringTYPE = fmi2SetString;
                let _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
                let _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
                let _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
                let _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
                let _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
                let _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
                let _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
                let _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
                let _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
                let _: fmi2DoStepTYPE = fmi2DoStep;
                let _: fmi2CancelStepTYPE = fmi2CancelStep;
                let _: fmi2GetStatusTYPE = fmi2GetStatus;
                let _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
                let _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
                let _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
                let _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
            };
        }
    };
}

#[cfg(test)]
mod tests {
    //! The C functions driven as an importer would, on a model whose exact solution is known.

    use super::*;
    use crate::model::{ModelInfo, ModelResult};
    use crate::variables::{Access, Kind, Real, Variable, table};
    use serde::{Deserialize, Serialize};

    /// x' = -k (x - u): exact over a step with u held; panics on request, to test the guard.
    #[derive(Debug, Default, Clone, Serialize, Deserialize)]
    struct Decay {
        k: f64,
        x0: f64,
        u: f64,
        x: f64,
        panic_after: f64,
        /// fmi2Set* calls seen whole, by `after_set`.
        set_calls: u32,
    }

    type V = Variable<Decay>;
    const PARAMETER: Real = Real::unit("");

    const VARIABLES: [V; 5] = table(&[&[
        V::parameter("k", "", Kind::Real(PARAMETER.start(2.0), crate::field!(k))),
        V::parameter(
            "x0",
            "",
            Kind::Real(PARAMETER.start(1.0), crate::field!(x0)),
        ),
        V::input("u", "", Kind::Real(PARAMETER.start(0.0), crate::field!(u))),
        V::output(
            "x",
            "",
            &[],
            Kind::Real(Real::unit(""), Access::read(|d| Ok(d.x))),
        ),
        V::parameter(
            "panic_after",
            "",
            Kind::Real(PARAMETER.start(1e9), crate::field!(panic_after)),
        ),
    ]]);

    /// The value reference the table gave `name`.
    fn vr(name: &str) -> u32 {
        VARIABLES.iter().find(|v| v.name == name).unwrap().vr
    }

    impl Model for Decay {
        const INFO: ModelInfo = crate::test_decay::DECAY_INFO;
        const VARIABLES: &'static [Variable<Self>] = &VARIABLES;

        fn after_set(&mut self) -> ModelResult<()> {
            self.set_calls += 1;
            Ok(())
        }
        fn initialize(&mut self, _start: f64, _log: &Log) -> ModelResult<()> {
            self.x = self.x0;
            Ok(())
        }
        fn do_step(&mut self, time: f64, step: f64, _log: &Log) -> ModelResult<()> {
            if time + step > self.panic_after {
                panic!("provoked at t = {time}");
            }
            let decay = (-self.k * step).exp();
            self.x = self.u + (self.x - self.u) * decay;
            Ok(())
        }
    }

    type C = fmi2Component;

    fn new_instance(name: &str) -> C {
        let callbacks = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let name = CString::new(name).unwrap();
        let guid = CString::new(crate::guid::<Decay>()).unwrap();
        // SAFETY: valid strings and struct, as an importer passes them.
        let c = unsafe {
            instantiate::<Decay>(
                name.as_ptr(),
                fmi2Type::CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        c
    }

    fn ok(status: fmi2Status) {
        assert_eq!(status, fmi2Status::OK);
    }

    fn init(c: C) {
        // SAFETY: `c` is a live component.
        unsafe {
            ok(setup_experiment::<Decay>(c, 0, 0.0, 0.0, 0, 0.0));
            ok(simple::<Decay>(c, Call::EnterInitializationMode));
            ok(simple::<Decay>(c, Call::ExitInitializationMode));
        }
    }

    fn get(c: C, vr: u32) -> f64 {
        let mut value = [f64::NAN];
        // SAFETY: one reference, one value.
        ok(unsafe { get_real::<Decay>(c, &vr, 1, value.as_mut_ptr()) });
        value[0]
    }

    fn set(c: C, vr: u32, value: f64) -> fmi2Status {
        // SAFETY: one reference, one value.
        unsafe { set_real::<Decay>(c, &vr, 1, &value) }
    }

    fn step(c: C, time: f64, h: f64) -> fmi2Status {
        // SAFETY: `c` is a live component.
        unsafe { do_step::<Decay>(c, time, h, 0) }
    }

    fn messages(c: C) -> Vec<String> {
        // SAFETY: `c` is a live component.
        unsafe { component::<Decay>(c) }
            .unwrap()
            .instance
            .log
            .recent()
    }

    fn free(c: C) {
        // SAFETY: `c` is a live component, not used afterwards.
        unsafe { free_instance::<Decay>(c) }
    }

    #[test]
    fn two_instances_are_independent_and_exact() {
        let (a, b) = (new_instance("a"), new_instance("b"));
        ok(set(b, vr("k"), 5.0));
        init(a);
        init(b);
        for n in 0..10 {
            ok(step(a, n as f64 * 0.1, 0.1));
            ok(step(b, n as f64 * 0.1, 0.1));
        }
        assert!((get(a, vr("x")) - (-2.0f64).exp()).abs() < 1e-14);
        assert!((get(b, vr("x")) - (-5.0f64).exp()).abs() < 1e-14);
        free(a);
        free(b);
    }

    /// The model sees each fmi2SetReal once, after all its values went through their bindings,
    /// and a call refused by the checks never reaches it.
    #[test]
    fn after_set_runs_once_per_set_call() {
        let c = new_instance("batch");
        let calls = |c: C| {
            unsafe { component::<Decay>(c) }
                .unwrap()
                .instance
                .core
                .model
                .set_calls
        };
        let at_start = calls(c);
        let vrs = [vr("k"), vr("u")];
        let values = [3.0, 0.5];
        // SAFETY: two references, two values.
        ok(unsafe { set_real::<Decay>(c, vrs.as_ptr(), 2, values.as_ptr()) });
        assert_eq!(calls(c), at_start + 1);
        assert_eq!(set(c, 99, 1.0), fmi2Status::ERROR);
        assert_eq!(calls(c), at_start + 1);
        free(c);
    }

    #[test]
    fn a_call_in_the_wrong_state_is_an_error_with_a_message_and_changes_nothing() {
        let c = new_instance("early");
        assert_eq!(step(c, 0.0, 0.1), fmi2Status::ERROR);
        assert!(
            messages(c)
                .iter()
                .any(|m| m.contains("fmi2DoStep is not allowed in state Instantiated"))
        );
        init(c);
        ok(step(c, 0.0, 0.1));
        free(c);
    }

    #[test]
    fn a_panic_in_the_model_becomes_fmi2error_and_reset_recovers() {
        let c = new_instance("panicky");
        ok(set(c, vr("panic_after"), 0.15));
        init(c);
        ok(step(c, 0.0, 0.1));
        assert_eq!(step(c, 0.1, 0.1), fmi2Status::ERROR);
        assert!(
            messages(c)
                .iter()
                .any(|m| m.contains("internal error: provoked at t = 0.1"))
        );
        assert_eq!(
            step(c, 0.1, 0.1),
            fmi2Status::ERROR,
            "Error state refuses steps"
        );
        // SAFETY: live component.
        ok(unsafe { reset::<Decay>(c) });
        init(c);
        ok(step(c, 0.0, 0.1));
        assert!((get(c, vr("x")) - (-0.2f64).exp()).abs() < 1e-15);
        free(c);
    }

    #[test]
    fn bad_values_and_references_are_refused_without_a_trace() {
        let c = new_instance("strict");
        init(c);
        ok(step(c, 0.0, 0.1));
        let before = get(c, vr("x"));
        assert_eq!(set(c, vr("u"), f64::NAN), fmi2Status::ERROR);
        assert_eq!(set(c, vr("u"), f64::INFINITY), fmi2Status::ERROR);
        assert_eq!(set(c, 99, 1.0), fmi2Status::ERROR);
        assert_eq!(
            set(c, vr("k"), 3.0),
            fmi2Status::ERROR,
            "fixed parameter after init"
        );
        assert_eq!(set(c, vr("x"), 3.0), fmi2Status::ERROR, "an output");
        assert!(
            messages(c)
                .iter()
                .any(|m| m.contains("u = NaN is not a finite number"))
        );
        ok(step(c, 0.1, 0.1));
        assert_eq!(get(c, vr("x")), before * (-0.2f64).exp());
        assert_eq!(
            step(c, 0.5, 0.1),
            fmi2Status::ERROR,
            "wrong communication point"
        );
        // SAFETY: NULL arrays with a non-zero length are refused, not dereferenced.
        assert_eq!(
            unsafe { get_real::<Decay>(c, std::ptr::null(), 1, std::ptr::null_mut()) },
            fmi2Status::ERROR
        );
        free(c);
    }

    #[test]
    fn fmu_state_and_serialization_continue_bit_identically() {
        let c = new_instance("rollback");
        init(c);
        ok(set(c, vr("u"), 0.5));
        ok(step(c, 0.0, 0.1));
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: live component and a valid out-pointer (for all calls below).
        unsafe {
            ok(get_fmu_state::<Decay>(c, &mut state));
            ok(step(c, 0.1, 0.1));
            let reference = get(c, vr("x"));
            let mut size = 0usize;
            ok(serialized_fmu_state_size::<Decay>(c, state, &mut size));
            let mut bytes = vec![0 as fmi2Byte; size];
            ok(serialize_fmu_state::<Decay>(
                c,
                state,
                bytes.as_mut_ptr(),
                size,
            ));
            ok(set_fmu_state::<Decay>(c, state));
            ok(step(c, 0.1, 0.1));
            assert_eq!(get(c, vr("x")).to_bits(), reference.to_bits());

            let other = new_instance("resumed");
            let mut restored: fmi2FMUstate = std::ptr::null_mut();
            ok(deserialize_fmu_state::<Decay>(
                other,
                bytes.as_ptr(),
                size,
                &mut restored,
            ));
            ok(set_fmu_state::<Decay>(other, restored));
            ok(step(other, 0.1, 0.1));
            assert_eq!(get(other, vr("x")).to_bits(), reference.to_bits());

            bytes[size / 2] ^= 0x10;
            let mut bad: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                deserialize_fmu_state::<Decay>(other, bytes.as_ptr(), size, &mut bad),
                fmi2Status::ERROR
            );
            assert!(bad.is_null());
            assert_eq!(
                set_fmu_state::<Decay>(other, state),
                fmi2Status::ERROR,
                "a state of another instance"
            );
            ok(free_fmu_state::<Decay>(c, &mut state));
            assert!(state.is_null());
            free(other);
        }
        free(c);
    }

    #[test]
    fn a_wrong_guid_gives_null() {
        let callbacks = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        // SAFETY: valid strings and struct.
        let c = unsafe {
            instantiate::<Decay>(
                c"x".as_ptr(),
                fmi2Type::CO_SIMULATION,
                c"{wrong}".as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(c.is_null());
        // SAFETY: NULL callbacks are refused, not dereferenced.
        let c = unsafe {
            instantiate::<Decay>(
                c"x".as_ptr(),
                fmi2Type::CO_SIMULATION,
                c"{wrong}".as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null());
    }
}
