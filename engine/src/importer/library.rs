//! Loading an FMU's shared library and resolving its FMI 2.0 Co-Simulation functions once, into
//! plain function pointers, so a call costs an indirect jump and no symbol lookup.

use std::path::{Path, PathBuf};

use libloading::Library;

use super::error::ImportError;
use fmi_abi::fmi2::*;

/// Which optional function groups to resolve, from the capability flags of `<CoSimulation>`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Capabilities {
    pub get_and_set_state: bool,
    pub serialize_state: bool,
    pub directional_derivative: bool,
    pub interpolate_inputs: bool,
    pub output_derivatives: bool,
}

/// The optional functions for getting, setting and serializing the FMU state.
#[derive(Debug, Clone, Copy)]
pub struct StateFunctions {
    pub get: fmi2GetFMUstateTYPE,
    pub set: fmi2SetFMUstateTYPE,
    pub free: fmi2FreeFMUstateTYPE,
}

#[derive(Debug, Clone, Copy)]
pub struct SerializeFunctions {
    pub size: fmi2SerializedFMUstateSizeTYPE,
    pub serialize: fmi2SerializeFMUstateTYPE,
    pub deserialize: fmi2DeSerializeFMUstateTYPE,
}

/// The FMI 2.0 CS functions of one loaded library. The pointers are valid while `library` is
/// loaded, and this struct owns it: whoever holds the pointers holds the library.
#[derive(Debug)]
pub struct Fmi2Library {
    pub get_types_platform: fmi2GetTypesPlatformTYPE,
    pub get_version: fmi2GetVersionTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub terminate: fmi2TerminateTYPE,
    pub reset: fmi2ResetTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub do_step: fmi2DoStepTYPE,
    pub cancel_step: fmi2CancelStepTYPE,
    pub get_status: fmi2GetStatusTYPE,
    pub get_real_status: fmi2GetRealStatusTYPE,
    pub get_integer_status: fmi2GetIntegerStatusTYPE,
    pub get_boolean_status: fmi2GetBooleanStatusTYPE,
    pub get_string_status: fmi2GetStringStatusTYPE,
    pub state: Option<StateFunctions>,
    pub serialize: Option<SerializeFunctions>,
    pub get_directional_derivative: Option<fmi2GetDirectionalDerivativeTYPE>,
    pub set_real_input_derivatives: Option<fmi2SetRealInputDerivativesTYPE>,
    pub get_real_output_derivatives: Option<fmi2GetRealOutputDerivativesTYPE>,
    path: PathBuf,
    // Last, so it is unloaded after everything else in the struct is gone.
    _library: Library,
}

/// Resolves symbols of one library, naming the library and the function when one is missing
/// (the FMI 2 and the FMI 3 libraries alike).
pub(super) struct Resolver<'a> {
    pub(super) library: &'a Library,
    pub(super) path: &'a Path,
}

impl Resolver<'_> {
    /// # Safety
    /// `T` must be the function pointer type that the standard's function types header
    /// (fmi2FunctionTypes.h, fmi3FunctionTypes.h) gives `name`.
    pub(super) unsafe fn required<T: Copy>(&self, name: &'static str) -> Result<T, ImportError> {
        // SAFETY: the caller's contract is the same as `needed`'s.
        unsafe { self.needed(name, "") }
    }

    /// A function required because a capability flag (`flag`) says it is there.
    ///
    /// # Safety
    /// As for [`Resolver::required`].
    unsafe fn flagged<T: Copy>(
        &self,
        wanted: bool,
        name: &'static str,
        flag: &'static str,
    ) -> Result<Option<T>, ImportError> {
        if !wanted {
            return Ok(None);
        }
        // SAFETY: the caller's contract is the same as `needed`'s.
        unsafe { self.needed(name, flag) }.map(Some)
    }

    /// # Safety
    /// As for [`Resolver::required`].
    pub(super) unsafe fn needed<T: Copy>(
        &self,
        name: &'static str,
        reason: &'static str,
    ) -> Result<T, ImportError> {
        // SAFETY: the caller passes the standard's type for `name`; the value is copied out and used only while the library stays loaded,
        // which the library struct that owns it (Fmi2Library, Fmi3Library) guarantees.
        let symbol = unsafe { self.library.get::<T>(name.as_bytes()) };
        symbol
            .map(|symbol| *symbol)
            .map_err(|_| ImportError::MissingFunction {
                library: self.path.to_path_buf(),
                function: name,
                reason,
            })
    }
}

impl Fmi2Library {
    /// Loads the library at `path` and resolves every required function, and the optional ones
    /// that `capabilities` declares.
    pub fn load(path: &Path, capabilities: Capabilities) -> Result<Self, ImportError> {
        // SAFETY: loading runs the library's initialisers. An FMU's binary is foreign code by
        // definition; importing it is the point of this module, and the path is the one the FMU
        // archive designates for this platform.
        let library = unsafe { Library::new(path) }.map_err(|source| ImportError::Load {
            path: path.to_path_buf(),
            source,
        })?;
        let r = Resolver {
            library: &library,
            path,
        };
        let c = capabilities;
        // SAFETY: each name is paired with its fmi2FunctionTypes.h type by the field it fills.
        let functions = unsafe {
            Self {
                get_types_platform: r.required("fmi2GetTypesPlatform")?,
                get_version: r.required("fmi2GetVersion")?,
                set_debug_logging: r.required("fmi2SetDebugLogging")?,
                instantiate: r.required("fmi2Instantiate")?,
                free_instance: r.required("fmi2FreeInstance")?,
                setup_experiment: r.required("fmi2SetupExperiment")?,
                enter_initialization_mode: r.required("fmi2EnterInitializationMode")?,
                exit_initialization_mode: r.required("fmi2ExitInitializationMode")?,
                terminate: r.required("fmi2Terminate")?,
                reset: r.required("fmi2Reset")?,
                get_real: r.required("fmi2GetReal")?,
                get_integer: r.required("fmi2GetInteger")?,
                get_boolean: r.required("fmi2GetBoolean")?,
                get_string: r.required("fmi2GetString")?,
                set_real: r.required("fmi2SetReal")?,
                set_integer: r.required("fmi2SetInteger")?,
                set_boolean: r.required("fmi2SetBoolean")?,
                set_string: r.required("fmi2SetString")?,
                do_step: r.required("fmi2DoStep")?,
                cancel_step: r.required("fmi2CancelStep")?,
                get_status: r.required("fmi2GetStatus")?,
                get_real_status: r.required("fmi2GetRealStatus")?,
                get_integer_status: r.required("fmi2GetIntegerStatus")?,
                get_boolean_status: r.required("fmi2GetBooleanStatus")?,
                get_string_status: r.required("fmi2GetStringStatus")?,
                state: state_functions(&r, c.get_and_set_state)?,
                serialize: serialize_functions(&r, c.serialize_state)?,
                get_directional_derivative: r.flagged(
                    c.directional_derivative,
                    "fmi2GetDirectionalDerivative",
                    "providesDirectionalDerivative=\"true\"",
                )?,
                set_real_input_derivatives: r.flagged(
                    c.interpolate_inputs,
                    "fmi2SetRealInputDerivatives",
                    "canInterpolateInputs=\"true\"",
                )?,
                get_real_output_derivatives: r.flagged(
                    c.output_derivatives,
                    "fmi2GetRealOutputDerivatives",
                    "maxOutputDerivativeOrder > 0",
                )?,
                path: path.to_path_buf(),
                _library: library,
            }
        };
        Ok(functions)
    }

    /// The file the functions come from.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

const STATE_FLAG: &str = "canGetAndSetFMUstate=\"true\"";
const SERIALIZE_FLAG: &str = "canSerializeFMUstate=\"true\"";

fn state_functions(r: &Resolver<'_>, wanted: bool) -> Result<Option<StateFunctions>, ImportError> {
    if !wanted {
        return Ok(None);
    }
    // SAFETY: names paired with their fmi2FunctionTypes.h types.
    unsafe {
        Ok(Some(StateFunctions {
            get: r.needed("fmi2GetFMUstate", STATE_FLAG)?,
            set: r.needed("fmi2SetFMUstate", STATE_FLAG)?,
            free: r.needed("fmi2FreeFMUstate", STATE_FLAG)?,
        }))
    }
}

fn serialize_functions(
    r: &Resolver<'_>,
    wanted: bool,
) -> Result<Option<SerializeFunctions>, ImportError> {
    if !wanted {
        return Ok(None);
    }
    // SAFETY: names paired with their fmi2FunctionTypes.h types.
    unsafe {
        Ok(Some(SerializeFunctions {
            size: r.needed("fmi2SerializedFMUstateSize", SERIALIZE_FLAG)?,
            serialize: r.needed("fmi2SerializeFMUstate", SERIALIZE_FLAG)?,
            deserialize: r.needed("fmi2DeSerializeFMUstate", SERIALIZE_FLAG)?,
        }))
    }
}
