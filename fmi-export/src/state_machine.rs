//! The FMI 2.0 Co-Simulation state machine (FMI 2.0, section 4.2.4).
//!
//! Each exported function names the call it is; [`State::allows`] says whether that call is legal
//! now. A call in the wrong state is answered with fmi2Error and a message, never obeyed.

/// Where an instance is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// slaveInitialized / stepComplete: ready for fmi2DoStep.
    StepComplete,
    /// The last fmi2DoStep returned fmi2Discard.
    StepFailed,
    Terminated,
    /// A call returned fmi2Error: only reset, state restore, getters and free remain.
    Error,
    /// A call returned fmi2Fatal: only fmi2FreeInstance remains.
    Fatal,
}

/// The FMI calls that depend on the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

/// Which C API an instance is driven through, for the function names in its messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Api {
    #[default]
    Fmi2,
    Fmi3,
}

impl Call {
    /// The C function name in `api`, for messages.
    pub fn name_in(self, api: Api) -> &'static str {
        match api {
            Api::Fmi2 => self.name(),
            Api::Fmi3 => self.fmi3_name(),
        }
    }

    /// The FMI 3.0 function that makes this call (fmi3EnterInitializationMode also does what
    /// fmi2SetupExperiment did).
    pub fn fmi3_name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi3SetDebugLogging",
            Call::SetupExperiment | Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Terminate => "fmi3Terminate",
            Call::Reset => "fmi3Reset",
            Call::Get => "fmi3Get*",
            Call::Set => "fmi3Set*",
            Call::FmuState => "fmi3*FMUState",
            Call::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi3SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
            Call::DoStep => "fmi3DoStep",
            Call::CancelStep => "fmi3CancelStep",
            Call::GetStatus => "fmi3Get*Status",
        }
    }

    /// The C function name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::Get => "fmi2Get*",
            Call::Set => "fmi2Set*",
            Call::FmuState => "fmi2*FMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2Get*Status",
        }
    }
}

impl State {
    /// Whether `call` is legal in this state.
    pub fn allows(self, call: Call) -> bool {
        use State::*;
        match call {
            Call::SetDebugLogging | Call::Reset | Call::FmuState => self != Fatal,
            Call::SetupExperiment | Call::EnterInitializationMode => self == Instantiated,
            Call::ExitInitializationMode => self == InitializationMode,
            Call::Terminate => matches!(self, StepComplete | StepFailed),
            Call::Get | Call::GetDirectionalDerivative => {
                matches!(
                    self,
                    InitializationMode | StepComplete | StepFailed | Terminated | Error
                )
            }
            Call::Set | Call::SetRealInputDerivatives => {
                matches!(self, Instantiated | InitializationMode | StepComplete)
            }
            Call::GetRealOutputDerivatives => {
                matches!(self, StepComplete | StepFailed | Terminated | Error)
            }
            Call::DoStep => self == StepComplete,
            // Steps are never asynchronous, so there is never a step in progress to cancel.
            Call::CancelStep => false,
            Call::GetStatus => matches!(self, StepComplete | StepFailed | Terminated),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::StepComplete => "Step Complete",
            State::StepFailed => "Step Failed",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fatal_allows_nothing_but_free() {
        let calls = [
            Call::SetDebugLogging,
            Call::Reset,
            Call::Get,
            Call::Set,
            Call::FmuState,
            Call::DoStep,
            Call::Terminate,
        ];
        assert!(calls.iter().all(|c| !State::Fatal.allows(*c)));
    }

    #[test]
    fn error_still_allows_reset_state_restore_and_getters() {
        assert!(State::Error.allows(Call::Reset));
        assert!(State::Error.allows(Call::FmuState));
        assert!(State::Error.allows(Call::Get));
        assert!(!State::Error.allows(Call::DoStep));
        assert!(!State::Error.allows(Call::Set));
    }

    #[test]
    fn step_only_after_initialization() {
        assert!(!State::Instantiated.allows(Call::DoStep));
        assert!(!State::InitializationMode.allows(Call::DoStep));
        assert!(State::StepComplete.allows(Call::DoStep));
    }
}
