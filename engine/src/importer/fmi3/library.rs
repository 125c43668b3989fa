//! Loading an FMI 3.0 Co-Simulation binary and resolving its functions once into plain
//! function pointers, as [`super::super::library`] does for FMI 2.0.

use std::path::{Path, PathBuf};

use libloading::Library;

use super::super::error::ImportError;
use super::super::library::Resolver;
use fmi_abi::fmi3::*;
use modeldesc::fmi3::Fmi3CoSimulation;

/// The FMU state functions (canGetAndSetFMUState).
#[derive(Debug, Clone, Copy)]
pub struct StateFunctions {
    pub get: fmi3GetFMUStateTYPE,
    pub set: fmi3SetFMUStateTYPE,
    pub free: fmi3FreeFMUStateTYPE,
}

/// The serialization functions (canSerializeFMUState).
#[derive(Debug, Clone, Copy)]
pub struct SerializeFunctions {
    pub size: fmi3SerializedFMUStateSizeTYPE,
    pub serialize: fmi3SerializeFMUStateTYPE,
    pub deserialize: fmi3DeserializeFMUStateTYPE,
}

/// The event mode functions (hasEventMode).
#[derive(Debug, Clone, Copy)]
pub struct EventFunctions {
    pub enter_event_mode: fmi3EnterEventModeTYPE,
    pub update_discrete_states: fmi3UpdateDiscreteStatesTYPE,
    pub enter_step_mode: fmi3EnterStepModeTYPE,
}

/// The FMI 3.0 CS functions of one loaded library; valid while `_library`, owned here, is.
#[derive(Debug)]
pub struct Fmi3Library {
    pub set_debug_logging: fmi3SetDebugLoggingTYPE,
    pub instantiate: fmi3InstantiateCoSimulationTYPE,
    pub free_instance: fmi3FreeInstanceTYPE,
    pub enter_initialization_mode: fmi3EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi3ExitInitializationModeTYPE,
    pub terminate: fmi3TerminateTYPE,
    pub get_float32: fmi3GetFloat32TYPE,
    pub get_float64: fmi3GetFloat64TYPE,
    pub get_int8: fmi3GetInt8TYPE,
    pub get_uint8: fmi3GetUInt8TYPE,
    pub get_int16: fmi3GetInt16TYPE,
    pub get_uint16: fmi3GetUInt16TYPE,
    pub get_int32: fmi3GetInt32TYPE,
    pub get_uint32: fmi3GetUInt32TYPE,
    pub get_int64: fmi3GetInt64TYPE,
    pub get_uint64: fmi3GetUInt64TYPE,
    pub get_boolean: fmi3GetBooleanTYPE,
    pub get_string: fmi3GetStringTYPE,
    pub get_binary: fmi3GetBinaryTYPE,
    pub set_float32: fmi3SetFloat32TYPE,
    pub set_float64: fmi3SetFloat64TYPE,
    pub set_int8: fmi3SetInt8TYPE,
    pub set_uint8: fmi3SetUInt8TYPE,
    pub set_int16: fmi3SetInt16TYPE,
    pub set_uint16: fmi3SetUInt16TYPE,
    pub set_int32: fmi3SetInt32TYPE,
    pub set_uint32: fmi3SetUInt32TYPE,
    pub set_int64: fmi3SetInt64TYPE,
    pub set_uint64: fmi3SetUInt64TYPE,
    pub set_boolean: fmi3SetBooleanTYPE,
    pub set_string: fmi3SetStringTYPE,
    pub set_binary: fmi3SetBinaryTYPE,
    pub do_step: fmi3DoStepTYPE,
    pub events: Option<EventFunctions>,
    pub state: Option<StateFunctions>,
    pub serialize: Option<SerializeFunctions>,
    path: PathBuf,
    // Last, so it is unloaded after everything else in the struct is gone.
    _library: Library,
}

impl Fmi3Library {
    /// Loads the library at `path`; resolves every Co-Simulation function, and the optional
    /// groups that `cs` declares.
    pub fn load(path: &Path, cs: &Fmi3CoSimulation) -> Result<Self, ImportError> {
        // SAFETY: loading runs the library's initialisers: foreign code, which importing the
        // FMU the user named is the point of; the path is the one the archive designates.
        let library = unsafe { Library::new(path) }.map_err(|source| ImportError::Load {
            path: path.to_path_buf(),
            source,
        })?;
        let r = Resolver {
            library: &library,
            path,
        };
        // SAFETY: each name is paired with its fmi3FunctionTypes.h type by the field it fills.
        unsafe {
            Ok(Self {
                set_debug_logging: r.required("fmi3SetDebugLogging")?,
                instantiate: r.required("fmi3InstantiateCoSimulation")?,
                free_instance: r.required("fmi3FreeInstance")?,
                enter_initialization_mode: r.required("fmi3EnterInitializationMode")?,
                exit_initialization_mode: r.required("fmi3ExitInitializationMode")?,
                terminate: r.required("fmi3Terminate")?,
                get_float32: r.required("fmi3GetFloat32")?,
                get_float64: r.required("fmi3GetFloat64")?,
                get_int8: r.required("fmi3GetInt8")?,
                get_uint8: r.required("fmi3GetUInt8")?,
                get_int16: r.required("fmi3GetInt16")?,
                get_uint16: r.required("fmi3GetUInt16")?,
                get_int32: r.required("fmi3GetInt32")?,
                get_uint32: r.required("fmi3GetUInt32")?,
                get_int64: r.required("fmi3GetInt64")?,
                get_uint64: r.required("fmi3GetUInt64")?,
                get_boolean: r.required("fmi3GetBoolean")?,
                get_string: r.required("fmi3GetString")?,
                get_binary: r.required("fmi3GetBinary")?,
                set_float32: r.required("fmi3SetFloat32")?,
                set_float64: r.required("fmi3SetFloat64")?,
                set_int8: r.required("fmi3SetInt8")?,
                set_uint8: r.required("fmi3SetUInt8")?,
                set_int16: r.required("fmi3SetInt16")?,
                set_uint16: r.required("fmi3SetUInt16")?,
                set_int32: r.required("fmi3SetInt32")?,
                set_uint32: r.required("fmi3SetUInt32")?,
                set_int64: r.required("fmi3SetInt64")?,
                set_uint64: r.required("fmi3SetUInt64")?,
                set_boolean: r.required("fmi3SetBoolean")?,
                set_string: r.required("fmi3SetString")?,
                set_binary: r.required("fmi3SetBinary")?,
                do_step: r.required("fmi3DoStep")?,
                events: events(&r, cs.has_event_mode)?,
                state: state(&r, cs.can_get_and_set_fmu_state)?,
                serialize: serialize(&r, cs.can_serialize_fmu_state)?,
                path: path.to_path_buf(),
                _library: library,
            })
        }
    }

    /// The file the functions come from.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

fn events(r: &Resolver<'_>, wanted: bool) -> Result<Option<EventFunctions>, ImportError> {
    const FLAG: &str = "hasEventMode=\"true\"";
    if !wanted {
        return Ok(None);
    }
    // SAFETY: names paired with their fmi3FunctionTypes.h types.
    unsafe {
        Ok(Some(EventFunctions {
            enter_event_mode: r.needed("fmi3EnterEventMode", FLAG)?,
            update_discrete_states: r.needed("fmi3UpdateDiscreteStates", FLAG)?,
            enter_step_mode: r.needed("fmi3EnterStepMode", FLAG)?,
        }))
    }
}

fn state(r: &Resolver<'_>, wanted: bool) -> Result<Option<StateFunctions>, ImportError> {
    const FLAG: &str = "canGetAndSetFMUState=\"true\"";
    if !wanted {
        return Ok(None);
    }
    // SAFETY: names paired with their fmi3FunctionTypes.h types.
    unsafe {
        Ok(Some(StateFunctions {
            get: r.needed("fmi3GetFMUState", FLAG)?,
            set: r.needed("fmi3SetFMUState", FLAG)?,
            free: r.needed("fmi3FreeFMUState", FLAG)?,
        }))
    }
}

fn serialize(r: &Resolver<'_>, wanted: bool) -> Result<Option<SerializeFunctions>, ImportError> {
    const FLAG: &str = "canSerializeFMUState=\"true\"";
    if !wanted {
        return Ok(None);
    }
    // SAFETY: names paired with their fmi3FunctionTypes.h types.
    unsafe {
        Ok(Some(SerializeFunctions {
            size: r.needed("fmi3SerializedFMUStateSize", FLAG)?,
            serialize: r.needed("fmi3SerializeFMUState", FLAG)?,
            deserialize: r.needed("fmi3DeserializeFMUState", FLAG)?,
        }))
    }
}
