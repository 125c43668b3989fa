//! `fmi3FunctionTypes.h`, the part a Co-Simulation importer calls: the status, the callbacks
//! handed to `fmi3InstantiateCoSimulation`, and the function types (`fmi3...TYPE`).
//!
//! The status is a `c_int` newtype for the reason given in [`crate::fmi2`]: a foreign integer
//! out of range must not become an invalid Rust enum. FMI 3's logger takes a plain message (no
//! format string), so, unlike FMI 2's, it can be written in Rust.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{CStr, c_char, c_int};
use std::fmt;

use super::platform_types::*;

/// The status every FMI 3 function returns (fmi3OK = 0 ... fmi3Fatal = 4).
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi3Status(pub c_int);

impl fmi3Status {
    pub const OK: Self = Self(0);
    pub const WARNING: Self = Self(1);
    pub const DISCARD: Self = Self(2);
    pub const ERROR: Self = Self(3);
    pub const FATAL: Self = Self(4);
}

impl fmt::Display for fmi3Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::OK => f.write_str("fmi3OK"),
            Self::WARNING => f.write_str("fmi3Warning"),
            Self::DISCARD => f.write_str("fmi3Discard"),
            Self::ERROR => f.write_str("fmi3Error"),
            Self::FATAL => f.write_str("fmi3Fatal"),
            Self(other) => write!(f, "invalid fmi3Status {other}"),
        }
    }
}

pub type fmi3LogMessageCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
);

pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    intermediateUpdateTime: fmi3Float64,
    intermediateVariableSetRequested: fmi3Boolean,
    intermediateVariableGetAllowed: fmi3Boolean,
    intermediateStepFinished: fmi3Boolean,
    canReturnEarly: fmi3Boolean,
    earlyReturnRequested: *mut fmi3Boolean,
    earlyReturnTime: *mut fmi3Float64,
);

/// What fmi3GetVersion returns.
pub const fmi3Version: &CStr = c"3.0";

pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi3SetDebugLoggingTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status;
pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    intermediateUpdate: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance;
pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(instance: fmi3Instance);
pub type fmi3EnterInitializationModeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status;
/// fmi3ExitInitializationMode, fmi3EnterEventMode, fmi3EnterStepMode, fmi3Terminate and
/// fmi3Reset all take the instance alone.
pub type fmi3InstanceCallTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
pub type fmi3ExitInitializationModeTYPE = fmi3InstanceCallTYPE;
pub type fmi3EnterEventModeTYPE = fmi3InstanceCallTYPE;
pub type fmi3EnterStepModeTYPE = fmi3InstanceCallTYPE;
pub type fmi3TerminateTYPE = fmi3InstanceCallTYPE;
pub type fmi3ResetTYPE = fmi3InstanceCallTYPE;

/// The getter of values of type `T` (fmi3GetFloat64TYPE is `fmi3GetTYPE<fmi3Float64>`, ...).
pub type fmi3GetTYPE<T> = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut T,
    nValues: usize,
) -> fmi3Status;
/// The setter of values of type `T`.
pub type fmi3SetTYPE<T> = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const T,
    nValues: usize,
) -> fmi3Status;
pub type fmi3GetFloat32TYPE = fmi3GetTYPE<fmi3Float32>;
pub type fmi3GetFloat64TYPE = fmi3GetTYPE<fmi3Float64>;
pub type fmi3GetInt8TYPE = fmi3GetTYPE<fmi3Int8>;
pub type fmi3GetUInt8TYPE = fmi3GetTYPE<fmi3UInt8>;
pub type fmi3GetInt16TYPE = fmi3GetTYPE<fmi3Int16>;
pub type fmi3GetUInt16TYPE = fmi3GetTYPE<fmi3UInt16>;
pub type fmi3GetInt32TYPE = fmi3GetTYPE<fmi3Int32>;
pub type fmi3GetUInt32TYPE = fmi3GetTYPE<fmi3UInt32>;
pub type fmi3GetInt64TYPE = fmi3GetTYPE<fmi3Int64>;
pub type fmi3GetUInt64TYPE = fmi3GetTYPE<fmi3UInt64>;
pub type fmi3GetBooleanTYPE = fmi3GetTYPE<fmi3Boolean>;
pub type fmi3GetStringTYPE = fmi3GetTYPE<fmi3String>;
pub type fmi3SetFloat32TYPE = fmi3SetTYPE<fmi3Float32>;
pub type fmi3SetFloat64TYPE = fmi3SetTYPE<fmi3Float64>;
pub type fmi3SetInt8TYPE = fmi3SetTYPE<fmi3Int8>;
pub type fmi3SetUInt8TYPE = fmi3SetTYPE<fmi3UInt8>;
pub type fmi3SetInt16TYPE = fmi3SetTYPE<fmi3Int16>;
pub type fmi3SetUInt16TYPE = fmi3SetTYPE<fmi3UInt16>;
pub type fmi3SetInt32TYPE = fmi3SetTYPE<fmi3Int32>;
pub type fmi3SetUInt32TYPE = fmi3SetTYPE<fmi3UInt32>;
pub type fmi3SetInt64TYPE = fmi3SetTYPE<fmi3Int64>;
pub type fmi3SetUInt64TYPE = fmi3SetTYPE<fmi3UInt64>;
pub type fmi3SetBooleanTYPE = fmi3SetTYPE<fmi3Boolean>;
pub type fmi3SetStringTYPE = fmi3SetTYPE<fmi3String>;
pub type fmi3GetBinaryTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status;
pub type fmi3SetBinaryTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status;

pub type fmi3GetFMUStateTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status;
pub type fmi3SetFMUStateTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status;
pub type fmi3FreeFMUStateTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status;
pub type fmi3SerializedFMUStateSizeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status;
pub type fmi3SerializeFMUStateTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status;
pub type fmi3DeserializeFMUStateTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status;

pub type fmi3UpdateDiscreteStatesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status;

pub type fmi3DoStepTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status;
