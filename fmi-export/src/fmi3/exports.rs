//! The FMI 3.0 Co-Simulation C functions, generic over the model, on the FMI 2 layer's
//! component: the same pointer checks, `catch_unwind`, state machine and FMU states
//! ([`crate::exports`]), with FMI 3's arguments translated. The
//! [`export_fmu3!`](crate::export_fmu3) macro gives each one its `fmi3*` symbol.

use super::references::{Target, target};
use crate::exports::{
    self as fmi2, Component, MAGIC, slice, slice_mut, string, with_component, with_instance,
};
use crate::guid::guid;
use crate::instance::{CallResult, Failure, Instance};
use crate::logging::Log;
use crate::model::Model;
use crate::state_machine::{Api, Call};
use crate::variables::{Kind, Variable};
use fmi_abi::fmi2::{fmi2False, fmi2Status, fmi2True};
use fmi_abi::fmi3::*;
use std::ffi::{CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// The statuses have the same values in both versions.
fn status(status: fmi2Status) -> fmi3Status {
    fmi3Status(status.0)
}

fn boolean(value: fmi3Boolean) -> i32 {
    if value { fmi2True } else { fmi2False }
}

pub fn get_version() -> *const c_char {
    fmi3Version.as_ptr()
}

/// fmi3InstantiateCoSimulation. Refused (NULL, with a message) without a name or with a token
/// of another build, and when asked for Event Mode, which the FMU does not have
/// (`hasEventMode="false"`). Early return is never needed (the FMU never returns early) and no
/// intermediate update is ever made, so `earlyReturnAllowed` and
/// `requiredIntermediateVariables` change nothing.
///
/// # Safety
/// The strings must be NULL or NUL-terminated; `log_message` NULL or a valid callback.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    _n_required_intermediate: usize,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or NUL-terminated per the contract (all three strings).
        let (name, token, resources) =
            unsafe { (string(instance_name), string(token), string(resource_path)) };
        let name = name.unwrap_or_default();
        let log = Log::new_fmi3(log_message, environment, &name, logging_on);
        let refuse = |message: String| {
            log.status(
                fmi2Status::ERROR,
                &format!("fmi3InstantiateCoSimulation: {message}"),
            );
            None
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".to_owned());
        }
        let Some(token) = token else {
            return refuse(format!("{name}: instantiationToken is NULL"));
        };
        let expected = guid::<M>();
        if token != expected {
            return refuse(format!(
                "{name}: instantiationToken {token} does not match this binary's {expected}: \
                 the modelDescription.xml belongs to another build of {}",
                M::INFO.model_name
            ));
        }
        if event_mode_used {
            return refuse(format!(
                "{name}: eventModeUsed is true, but {} has no Event Mode (hasEventMode=\"false\"): \
                 it handles its events inside fmi3DoStep",
                M::INFO.model_name
            ));
        }
        match Instance::<M>::new(&name, true, &token, None, log) {
            Ok(mut instance) => {
                instance.api = Api::Fmi3;
                instance.resource_dir = resources.filter(|r| !r.is_empty()).map(PathBuf::from);
                Some(Box::new(Component {
                    magic: MAGIC,
                    instance,
                    states: Vec::new(),
                    strings: Vec::new(),
                    string_ptrs: Vec::new(),
                }))
            }
            Err((log, message)) => {
                log.status(
                    fmi2Status::ERROR,
                    &format!("fmi3InstantiateCoSimulation: {message}"),
                );
                None
            }
        }
    }));
    match result {
        Ok(Some(component)) => Box::into_raw(component).cast::<c_void>(),
        _ => std::ptr::null_mut(),
    }
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: NULL, and the reason
/// to the logger.
///
/// # Safety
/// `instance_name` NULL or NUL-terminated; `log_message` NULL or a valid callback.
pub unsafe fn instantiate_other<M: Model>(
    function: &str,
    interface: &str,
    instance_name: fmi3String,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or NUL-terminated per the contract.
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        let log = Log::new_fmi3(log_message, environment, &name, true);
        log.status(
            fmi2Status::ERROR,
            &format!(
                "{name}: {function}: {} is a Co-Simulation FMU; it has no {interface} interface",
                M::INFO.model_name
            ),
        );
    }));
    std::ptr::null_mut()
}

/// fmi3FreeInstance.
///
/// # Safety
/// `c` must be NULL or a live instance of `M`; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    // SAFETY: forwarded contract; the component is the FMI 2 layer's.
    unsafe { fmi2::free_instance::<M>(c) }
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// `c` as [`free_instance`]; `categories` NULL or `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { fmi2::set_debug_logging::<M>(c, boolean(logging_on), n, categories) })
}

/// fmi3EnterInitializationMode: the experiment's start and stop time (fmi2SetupExperiment's
/// part) and the mode change, in one call.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let stop = stop_time_defined.then_some(stop_time);
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, |i| {
            i.setup_experiment(start_time, stop)?;
            i.enter_initialization_mode()
        })
    })
}

/// fmi3ExitInitializationMode, fmi3Terminate, fmi3Reset.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn simple<M: Model>(c: fmi3Instance, call: Call) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { fmi2::simple::<M>(c, call) })
}

/// A function the FMU exports because FMI 3.0 asks every binary for all of them, but that does
/// not apply to it: fmi3Error, the reason logged, nothing changed.
///
/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn not_applicable<M: Model>(c: fmi3Instance, function: &str, why: &str) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_component::<M>(c, Call::Get, |component| {
            let instance = &component.instance;
            let message = format!("{}: {function}: {why}", instance.name);
            instance.log.status(fmi2Status::ERROR, &message);
            fmi2Status::ERROR
        })
    })
}

/// The scalar variables FMI 3 asks for: one value per reference.
fn check_counts(n_refs: usize, n_values: usize) -> CallResult<()> {
    if n_refs == n_values {
        return Ok(());
    }
    Err(Failure::refused(format!(
        "{n_values} values for {n_refs} value references: every variable of this FMU is a scalar"
    )))
}

/// The variable behind `vr` if it has the FMI 3 type `wanted` (`accepts` says which kinds do).
fn variable_of<M: Model>(
    vr: u32,
    wanted: &str,
    accepts: fn(&Kind<M>) -> bool,
) -> CallResult<&'static Variable<M>> {
    match target::<M>(vr) {
        Some(Target::Variable(v)) if accepts(&v.kind) => Ok(v),
        Some(Target::Variable(v)) => Err(Failure::refused(format!(
            "value reference {vr} is {} ({}), not a {wanted} variable",
            v.name,
            super::references::type_name(&v.kind)
        ))),
        Some(Target::Time) => Err(Failure::refused(format!(
            "value reference {vr} is time (Float64), not a {wanted} variable"
        ))),
        None => Err(Failure::refused(format!("unknown value reference {vr}"))),
    }
}

/// The FMI 2 value references of `vrs`, each checked to be of the FMI 3 type `wanted`.
fn fmi2_references<M: Model>(
    vrs: &[u32],
    wanted: &str,
    accepts: fn(&Kind<M>) -> bool,
) -> CallResult<Vec<u32>> {
    vrs.iter()
        .map(|vr| variable_of::<M>(*vr, wanted, accepts).map(|v| v.vr))
        .collect()
}

fn is_real<M>(kind: &Kind<M>) -> bool {
    matches!(kind, Kind::Real(..))
}
fn is_integer<M>(kind: &Kind<M>) -> bool {
    matches!(kind, Kind::Integer(..))
}
fn is_enumeration<M>(kind: &Kind<M>) -> bool {
    matches!(kind, Kind::Enumeration(..))
}
fn is_boolean<M>(kind: &Kind<M>) -> bool {
    matches!(kind, Kind::Boolean(..))
}
fn is_string<M>(kind: &Kind<M>) -> bool {
    matches!(kind, Kind::String(..))
}

/// fmi3GetFloat64: the Real variables, and `time`.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` NULL or `n_refs` elements, `values` NULL or `n_values`.
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            check_counts(n_refs, n_values)?;
            let vrs = slice(vr, n_refs, "valueReferences")?;
            let out = slice_mut(values, n_values, "values")?;
            for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
                if matches!(target::<M>(*vr), Some(Target::Time)) {
                    *slot = i.core.time;
                    continue;
                }
                let v = variable_of::<M>(*vr, "Float64", is_real)?;
                i.get_real(&[v.vr], std::slice::from_mut(slot))?;
            }
            Ok(())
        })
    })
}

/// fmi3SetFloat64: every value checked before any is set, as fmi2SetReal.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "Float64", is_real)?;
            i.set_real(&vrs, slice(values, n_values, "values")?)
        })
    })
}

/// fmi3GetInt32: the Integer variables.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "Int32", is_integer)?;
            i.get_integer(&vrs, slice_mut(values, n_values, "values")?)
        })
    })
}

/// fmi3SetInt32.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "Int32", is_integer)?;
            i.set_integer(&vrs, slice(values, n_values, "values")?)
        })
    })
}

/// fmi3GetInt64: the Enumeration variables (FMI 3 passes enumerations as Int64).
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            check_counts(n_refs, n_values)?;
            let vrs = fmi2_references::<M>(
                slice(vr, n_refs, "valueReferences")?,
                "Enumeration (Int64)",
                is_enumeration,
            )?;
            let mut narrow = vec![0i32; vrs.len()];
            i.get_integer(&vrs, &mut narrow)?;
            let out = slice_mut(values, n_values, "values")?;
            for (slot, value) in out.iter_mut().zip(narrow) {
                *slot = i64::from(value);
            }
            Ok(())
        })
    })
}

/// fmi3SetInt64: an Enumeration takes only its items' values, as in FMI 2.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            check_counts(n_refs, n_values)?;
            let refs = slice(vr, n_refs, "valueReferences")?;
            let vrs = fmi2_references::<M>(refs, "Enumeration (Int64)", is_enumeration)?;
            let narrow = slice(values, n_values, "values")?
                .iter()
                .zip(refs)
                .map(|(value, vr)| {
                    i32::try_from(*value).map_err(|_| {
                        Failure::refused(format!(
                            "value reference {vr}: {value} is no item value of its enumeration"
                        ))
                    })
                })
                .collect::<CallResult<Vec<i32>>>()?;
            i.set_integer(&vrs, &narrow)
        })
    })
}

/// fmi3GetBoolean.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Get, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "Boolean", is_boolean)?;
            i.get_boolean(&vrs, slice_mut(values, n_values, "values")?)
        })
    })
}

/// fmi3SetBoolean: the caller's bytes are read as bytes (any non-zero is true), never as a Rust
/// `bool`, which may only hold 0 or 1.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "Boolean", is_boolean)?;
            let bytes = slice(values.cast::<u8>(), n_values, "values")?;
            let values: Vec<bool> = bytes.iter().map(|b| *b != 0).collect();
            i.set_boolean(&vrs, &values)
        })
    })
}

/// fmi3GetString: the returned pointers stay valid until the next call on this instance.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_component::<M>(c, Call::Get, |component| {
            let Component {
                instance,
                strings,
                string_ptrs,
                ..
            } = component;
            instance.run(Call::Get, |i| {
                check_counts(n_refs, n_values)?;
                let vrs = fmi2_references::<M>(
                    slice(vr, n_refs, "valueReferences")?,
                    "String",
                    is_string,
                )?;
                let out = slice_mut(values, n_values, "values")?;
                strings.clear();
                for vr in vrs {
                    let text = i.get_string(vr)?;
                    strings.push(CString::new(text.replace('\0', "")).unwrap_or_default());
                }
                string_ptrs.clear();
                string_ptrs.extend(strings.iter().map(|s| s.as_ptr()));
                out.copy_from_slice(string_ptrs);
                Ok(())
            })
        })
    })
}

/// fmi3SetString: the strings are copied.
///
/// # Safety
/// As [`get_float64`], each string NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    values: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::Set, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "String", is_string)?;
            let texts = slice(values, n_values, "values")?
                .iter()
                .map(|p| string(*p).ok_or_else(|| Failure::refused("a string value is NULL")))
                .collect::<CallResult<Vec<_>>>()?;
            i.set_string(&vrs, &texts)
        })
    })
}

/// The getters and setters of the types the model has no variable of (Float32, the integer
/// types but Int32 and Int64, Binary): a call with references is refused naming the first one;
/// one without any has nothing to do.
///
/// # Safety
/// `c` as [`free_instance`]; `vr` NULL or `n_refs` elements.
pub unsafe fn no_variables_of<M: Model>(
    c: fmi3Instance,
    call: Call,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    n_refs: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, call, |_| {
            let Some(first) = slice(vr, n_refs, "valueReferences")?.first() else {
                return Ok(());
            };
            variable_of::<M>(*first, type_name, |_| false)?;
            Ok(())
        })
    })
}

/// fmi3DoStep: always the whole step (the FMU never returns early, never asks for event handling
/// or to terminate); `lastSuccessfulTime` is where the FMU is after the call, also after a
/// refused or discarded step. NULL output pointers are skipped.
///
/// # Safety
/// `c` as [`free_instance`]; each output pointer NULL or valid.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    time: fmi3Float64,
    step: fmi3Float64,
    _no_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: forwarded contract; each output pointer is NULL or valid.
    status(unsafe {
        with_component::<M>(c, Call::DoStep, |component| {
            let result = component
                .instance
                .run(Call::DoStep, |i| i.do_step(time, step));
            for flag in [event_handling_needed, terminate_simulation, early_return] {
                if let Some(flag) = flag.as_mut() {
                    *flag = false;
                }
            }
            if let Some(last) = last_successful_time.as_mut() {
                *last = component.instance.core.time;
            }
            result
        })
    })
}

/// fmi3GetDirectionalDerivative, for a model that provides them: the Float64 unknowns and
/// knowns of FMI 3 are the Real variables of FMI 2's call.
///
/// # Safety
/// `c` as [`free_instance`]; arrays NULL or of the announced lengths.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::GetDirectionalDerivative, |i| {
            if n_seed != n_knowns || n_sensitivity != n_unknowns {
                return Err(Failure::refused(format!(
                    "{n_seed} seeds for {n_knowns} knowns and {n_sensitivity} sensitivities for \
                     {n_unknowns} unknowns: every variable of this FMU is a scalar"
                )));
            }
            let unknown =
                fmi2_references::<M>(slice(unknowns, n_unknowns, "unknowns")?, "Float64", is_real)?;
            let known =
                fmi2_references::<M>(slice(knowns, n_knowns, "knowns")?, "Float64", is_real)?;
            i.directional_derivative(
                &unknown,
                &known,
                slice(seed, n_seed, "seed")?,
                slice_mut(sensitivity, n_sensitivity, "sensitivity")?,
            )
        })
    })
}

/// fmi3GetOutputDerivatives: refused for every order the model does not provide
/// (`maxOutputDerivativeOrder`), as fmi2GetRealOutputDerivatives.
///
/// # Safety
/// `c` as [`free_instance`]; arrays NULL or of the announced lengths.
pub unsafe fn get_output_derivatives<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_refs: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, Call::GetRealOutputDerivatives, |i| {
            check_counts(n_refs, n_values)?;
            let vrs =
                fmi2_references::<M>(slice(vr, n_refs, "valueReferences")?, "Float64", is_real)?;
            i.output_derivatives(
                &vrs,
                slice(orders, n_refs, "orders")?,
                slice_mut(values, n_values, "values")?,
            )
        })
    })
}

/// fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState and the serialization: the FMI 2 layer's,
/// whose states capture the model, the time and the state machine.
///
/// # Safety
/// `c` as [`free_instance`]; `state` NULL or valid.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract (fmi3FMUState and fmi2FMUstate are both `void*`).
    status(unsafe { fmi2::get_fmu_state::<M>(c, state) })
}

/// # Safety
/// `c` as [`free_instance`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { fmi2::set_fmu_state::<M>(c, state) })
}

/// # Safety
/// `c` as [`free_instance`]; `state` NULL or valid.
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { fmi2::free_fmu_state::<M>(c, state) })
}

/// # Safety
/// `c` as [`free_instance`]; `size` NULL or valid.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { fmi2::serialized_fmu_state_size::<M>(c, state, size) })
}

/// # Safety
/// `c` as [`free_instance`]; `bytes` NULL or `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract; a byte is a byte whatever its signedness.
    status(unsafe { fmi2::serialize_fmu_state::<M>(c, state, bytes.cast(), size) })
}

/// # Safety
/// `c` as [`free_instance`]; `bytes` NULL or `size` readable bytes; `state` NULL or valid.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { fmi2::deserialize_fmu_state::<M>(c, bytes.cast(), size, state) })
}
