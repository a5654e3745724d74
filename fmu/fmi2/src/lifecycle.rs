//! The Co-Simulation state machine of FMI 2.0 (standard §4.2.4, Fig. 10), as one table: for each call,
//! the states in which it is allowed. Every exported function checks it before doing anything.

use serde::{Deserialize, Serialize};

/// The state of an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Lifecycle {
    /// After fmi2Instantiate (and fmi2Reset).
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Ready for fmi2DoStep.
    StepComplete,
    /// fmi2DoStep returned fmi2Error or fmi2Discard.
    StepFailed,
    /// fmi2Terminate was called.
    Terminated,
    /// A call returned fmi2Error: only reading, freeing and resetting remain.
    Error,
    /// A call returned fmi2Fatal: only freeing remains.
    Fatal,
}

/// The calls that depend on the state (the rest, fmi2GetVersion and fmi2GetTypesPlatform, never do).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValue,
    SetReal,
    SetOther,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

use Lifecycle::*;

const ANY_BUT_FATAL: &[Lifecycle] = &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error];

impl Call {
    /// The states in which the call is allowed (after the Reference FMUs' masks of fmi2Functions.c).
    pub fn allowed_in(self) -> &'static [Lifecycle] {
        match self {
            // Freeing is always allowed, so that no state leaks memory.
            Call::FreeInstance => {
                &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error, Fatal]
            }
            Call::SetDebugLogging | Call::Reset => ANY_BUT_FATAL,
            Call::GetFmuState | Call::SetFmuState | Call::FreeFmuState => ANY_BUT_FATAL,
            Call::SerializeFmuState | Call::DeserializeFmuState => ANY_BUT_FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[InitializationMode],
            Call::Terminate => &[StepComplete, StepFailed],
            Call::GetValue | Call::GetDirectionalDerivative => {
                &[InitializationMode, StepComplete, StepFailed, Terminated, Error]
            }
            Call::SetReal | Call::SetOther | Call::SetRealInputDerivatives => {
                &[Instantiated, InitializationMode, StepComplete]
            }
            Call::GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
            Call::DoStep => &[StepComplete],
            Call::CancelStep => &[],
            Call::GetStatus => &[StepComplete, StepFailed, Terminated],
        }
    }

    /// Whether the call is allowed in `state`.
    pub fn allowed(self, state: Lifecycle) -> bool {
        self.allowed_in().contains(&state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stepping_needs_initialization() {
        assert!(!Call::DoStep.allowed(Instantiated));
        assert!(!Call::DoStep.allowed(InitializationMode));
        assert!(Call::DoStep.allowed(StepComplete));
        assert!(!Call::DoStep.allowed(Terminated));
    }

    #[test]
    fn only_freeing_after_fatal() {
        for call in [Call::GetValue, Call::Reset, Call::DoStep, Call::SetReal, Call::GetFmuState] {
            assert!(!call.allowed(Fatal), "{call:?}");
        }
        assert!(Call::FreeInstance.allowed(Fatal));
    }

    #[test]
    fn error_state_allows_reading_and_reset_only() {
        assert!(Call::GetValue.allowed(Error) && Call::Reset.allowed(Error));
        assert!(!Call::SetReal.allowed(Error) && !Call::DoStep.allowed(Error) && !Call::Terminate.allowed(Error));
    }
}
