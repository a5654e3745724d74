//! The FMI 2.0 Co-Simulation call sequence as the master enforces it (FMI 2.0 §4.2.4, Fig. 8), in
//! one table: which call is allowed in which phase, and the phase it leads to. Every simulator, FMU
//! or test double, is checked against it before a call is made.

/// Where a simulator is in its life, as the master tracks it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated, before initialization.
    Instantiated,
    /// In initialization mode.
    Initialization,
    /// Initialized: stepping (stepComplete).
    Stepping,
    /// fmi2Terminate done.
    Terminated,
    /// A call failed: only freeing remains.
    Failed,
}

/// The calls a master makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2SetReal.
    SetReal,
    /// fmi2GetReal.
    GetReal,
    /// fmi2SetRealInputDerivatives.
    SetRealInputDerivatives,
    /// fmi2DoStep.
    DoStep,
    /// fmi2GetFMUstate.
    GetFmuState,
    /// fmi2SetFMUstate.
    SetFmuState,
    /// fmi2Terminate.
    Terminate,
    /// fmi2GetDirectionalDerivative.
    GetDirectionalDerivative,
}

impl std::fmt::Display for Call {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::SetReal => "fmi2SetReal",
            Call::GetReal => "fmi2GetReal",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::Terminate => "fmi2Terminate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
        })
    }
}

use Phase::*;

/// The rules: a call, the phases that allow it, and the phase after it succeeds (None: unchanged).
const RULES: [(Call, &[Phase], Option<Phase>); 11] = [
    (Call::SetupExperiment, &[Instantiated], None),
    (Call::EnterInitializationMode, &[Instantiated], Some(Initialization)),
    (Call::ExitInitializationMode, &[Initialization], Some(Stepping)),
    (Call::SetReal, &[Instantiated, Initialization, Stepping], None),
    (Call::GetReal, &[Initialization, Stepping, Terminated], None),
    (Call::SetRealInputDerivatives, &[Instantiated, Initialization, Stepping], None),
    (Call::DoStep, &[Stepping], None),
    (Call::GetFmuState, &[Instantiated, Initialization, Stepping, Terminated], None),
    (Call::SetFmuState, &[Instantiated, Initialization, Stepping, Terminated], None),
    (Call::Terminate, &[Stepping], Some(Terminated)),
    (Call::GetDirectionalDerivative, &[Initialization, Stepping, Terminated], None),
];

impl Phase {
    /// Whether `call` is allowed now.
    pub fn allows(self, call: Call) -> bool {
        RULES.iter().any(|(c, phases, _)| *c == call && phases.contains(&self))
    }

    /// The phase after `call` succeeded.
    pub fn after(self, call: Call) -> Phase {
        RULES.iter().find(|(c, ..)| *c == call).and_then(|(_, _, next)| *next).unwrap_or(self)
    }
}

/// A simulator's phase with the checks of the table: `begin` before a call, `end` with its outcome.
#[derive(Clone, Debug)]
pub struct Lifecycle {
    phase: Phase,
    instance: String,
}

impl Lifecycle {
    /// A freshly instantiated simulator called `instance`.
    pub fn new(instance: &str) -> Self {
        Lifecycle { phase: Phase::Instantiated, instance: instance.to_string() }
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Refuses `call` if the phase does not allow it.
    pub fn begin(&self, call: Call) -> crate::Result<()> {
        if self.phase.allows(call) {
            Ok(())
        } else {
            Err(crate::Error::CallSequence { instance: self.instance.clone(), call, phase: self.phase })
        }
    }

    /// Moves on after `call`: to the next phase if it succeeded, to `Failed` if not.
    pub fn end<T>(&mut self, call: Call, outcome: crate::Result<T>) -> crate::Result<T> {
        self.phase = if outcome.is_ok() { self.phase.after(call) } else { Phase::Failed };
        outcome
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_follows_the_standard_sequence() {
        let mut life = Lifecycle::new("m");
        assert!(matches!(life.begin(Call::DoStep), Err(crate::Error::CallSequence { phase: Instantiated, .. })));
        assert!(life.begin(Call::GetReal).is_err(), "no outputs before initialization");
        for call in [Call::SetupExperiment, Call::SetReal, Call::EnterInitializationMode, Call::GetReal] {
            life.begin(call).unwrap();
            life.end(call, Ok(())).unwrap();
        }
        assert_eq!(life.phase(), Initialization);
        assert!(life.begin(Call::DoStep).is_err());
        life.end(Call::ExitInitializationMode, Ok(())).unwrap();
        life.begin(Call::DoStep).unwrap();
        assert!(life.begin(Call::EnterInitializationMode).is_err());
        let failed: crate::Result<()> = Err(crate::Error::Invalid("x".into()));
        assert!(life.end(Call::DoStep, failed).is_err());
        assert_eq!(life.phase(), Failed);
        for call in [Call::DoStep, Call::GetReal, Call::SetReal, Call::Terminate, Call::GetFmuState] {
            assert!(life.begin(call).is_err(), "{call} after a failure");
        }
    }
}
