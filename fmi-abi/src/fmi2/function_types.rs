//! `fmi2FunctionTypes.h`: the status and enumeration types, the callbacks an importer hands to
//! `fmi2Instantiate`, and the type of every FMI 2.0 function (`fmi2...TYPE`), so that the
//! exporting side can check its functions against them and the importing side can call them.
//!
//! Statuses and enumerations are `c_int` newtypes, never Rust enums: across the C boundary
//! either side may hand over any integer, and an out-of-range Rust enum would be undefined
//! behaviour. Each names its values as associated constants (`fmi2Status::OK`), which work
//! as patterns in a `match`.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{CStr, c_char, c_int, c_void};
use std::fmt;

use super::types_platform::*;

/// What `fmi2GetVersion` returns (`fmi2Version` of `fmi2Functions.h`).
pub const fmi2Version: &CStr = c"2.0";

/// The status every FMI function returns (fmi2OK = 0 ... fmi2Pending = 5).
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi2Status(pub c_int);

impl fmi2Status {
    pub const OK: Self = Self(0);
    pub const WARNING: Self = Self(1);
    pub const DISCARD: Self = Self(2);
    pub const ERROR: Self = Self(3);
    pub const FATAL: Self = Self(4);
    pub const PENDING: Self = Self(5);
}

impl fmt::Display for fmi2Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::OK => f.write_str("fmi2OK"),
            Self::WARNING => f.write_str("fmi2Warning"),
            Self::DISCARD => f.write_str("fmi2Discard"),
            Self::ERROR => f.write_str("fmi2Error"),
            Self::FATAL => f.write_str("fmi2Fatal"),
            Self::PENDING => f.write_str("fmi2Pending"),
            Self(other) => write!(f, "invalid fmi2Status {other}"),
        }
    }
}

/// fmi2Type: which interface fmi2Instantiate is asked for.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct fmi2Type(pub c_int);

impl fmi2Type {
    pub const MODEL_EXCHANGE: Self = Self(0);
    pub const CO_SIMULATION: Self = Self(1);
}

/// fmi2StatusKind: what fmi2Get*Status is asked about.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct fmi2StatusKind(pub c_int);

impl fmi2StatusKind {
    pub const DO_STEP_STATUS: Self = Self(0);
    pub const PENDING_STATUS: Self = Self(1);
    pub const LAST_SUCCESSFUL_TIME: Self = Self(2);
    pub const TERMINATED: Self = Self(3);
}

/// The logger is C-variadic (printf-like); stable Rust can call and point to such a function,
/// but not define one, hence the C shim in csrc/logger.c.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    componentEnvironment: fmi2ComponentEnvironment,
    instanceName: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
pub type fmi2StepFinished =
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status);

/// `fmi2CallbackFunctions`; an FMU copies it at instantiation, as the caller may free its own.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// Common functions.
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2SetDebugLoggingTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status;
pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component;
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(c: fmi2Component);
pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status;
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2TerminateTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2ResetTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;

// Getting and setting variable values.
pub type fmi2GetRealTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status;
pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status;
pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status;
pub type fmi2GetStringTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status;
pub type fmi2SetRealTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status;
pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status;
pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status;
pub type fmi2SetStringTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status;

// FMU state.
pub type fmi2GetFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2SetFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
pub type fmi2FreeFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status;
pub type fmi2SerializeFMUstateTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status;
pub type fmi2DeSerializeFMUstateTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status;

// Directional derivatives.
pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status;

// Co-Simulation.
pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status;
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status;
pub type fmi2DoStepTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status;
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
pub type fmi2GetStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
pub type fmi2GetRealStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
pub type fmi2GetIntegerStatusTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status;
pub type fmi2GetBooleanStatusTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status;
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_print_with_their_standard_names() {
        assert_eq!(fmi2Status::DISCARD.to_string(), "fmi2Discard");
        assert_eq!(fmi2Status(17).to_string(), "invalid fmi2Status 17");
    }

    /// The newtypes are passed where the header has a plain `int` or enum: same size and
    /// alignment, and the values the header's enumerations count up to.
    #[test]
    fn the_newtypes_have_the_layout_and_values_of_the_header() {
        use std::mem::{align_of, size_of};
        for (size, align) in [
            (size_of::<fmi2Status>(), align_of::<fmi2Status>()),
            (size_of::<fmi2Type>(), align_of::<fmi2Type>()),
            (size_of::<fmi2StatusKind>(), align_of::<fmi2StatusKind>()),
        ] {
            assert_eq!((size, align), (size_of::<c_int>(), align_of::<c_int>()));
        }
        let statuses = [
            fmi2Status::OK,
            fmi2Status::WARNING,
            fmi2Status::DISCARD,
            fmi2Status::ERROR,
            fmi2Status::FATAL,
            fmi2Status::PENDING,
        ];
        assert_eq!(statuses.map(|s| s.0), [0, 1, 2, 3, 4, 5]);
        assert_eq!(
            [fmi2Type::MODEL_EXCHANGE.0, fmi2Type::CO_SIMULATION.0],
            [0, 1]
        );
        let kinds = [
            fmi2StatusKind::DO_STEP_STATUS,
            fmi2StatusKind::PENDING_STATUS,
            fmi2StatusKind::LAST_SUCCESSFUL_TIME,
            fmi2StatusKind::TERMINATED,
        ];
        assert_eq!(kinds.map(|k| k.0), [0, 1, 2, 3]);
        // Four function pointers and the environment, in the header's order.
        assert_eq!(
            size_of::<fmi2CallbackFunctions>(),
            5 * size_of::<*mut c_void>()
        );
    }
}
