//! The FMI 2.0 Co-Simulation state table (section 4.2.4), written out here independently of
//! the export layer's own state machine, so the one checks the other.

use crate::state_machine::Call;

/// The FMI 2.0 Co-Simulation states a correct importer can observe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

/// Which functions the standard allows in which state (FMI 2.0, table in section 4.2.4).
pub(super) fn allowed(s: S, call: Call) -> bool {
    use S::*;
    match call {
        Call::SetDebugLogging | Call::Reset | Call::FmuState => true,
        Call::SetupExperiment | Call::EnterInitializationMode => s == Instantiated,
        Call::ExitInitializationMode => s == Init,
        Call::Terminate => matches!(s, StepComplete | StepFailed),
        Call::Get | Call::GetDirectionalDerivative => s != Instantiated,
        Call::Set | Call::SetRealInputDerivatives => {
            matches!(s, Instantiated | Init | StepComplete)
        }
        Call::GetRealOutputDerivatives => {
            matches!(s, StepComplete | StepFailed | Terminated | Error)
        }
        Call::DoStep => s == StepComplete,
        Call::CancelStep => false,
        Call::GetStatus => matches!(s, StepComplete | StepFailed | Terminated),
    }
}

/// What the test knows about the instance: its state, its time, and parameters set to values
/// that initialization must refuse.
#[derive(Debug, Clone, PartialEq)]
pub struct Shadow {
    pub state: S,
    pub time: f64,
    pub poisoned: Vec<u32>,
}

impl Shadow {
    pub(super) fn new() -> Self {
        Shadow {
            state: S::Instantiated,
            time: 0.0,
            poisoned: Vec::new(),
        }
    }
}
