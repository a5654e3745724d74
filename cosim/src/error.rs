//! Typed errors of the co-simulation library.

use std::path::PathBuf;

use crate::lifecycle::{Call, Phase};

/// A result of this library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A non-OK status a simulator returned (fmi2Status, FMI 2.0 §2.1.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// fmi2Discard: the step was not done; the simulator may go on with a smaller one.
    Discard,
    /// fmi2Error: the call failed; the instance may only be freed (or reset).
    Error,
    /// fmi2Fatal: the model is unusable.
    Fatal,
    /// fmi2Pending, or a status the standard does not define.
    Other(i32),
}

impl Status {
    /// From an fmi2Status code that is not OK or Warning.
    pub fn from_code(code: i32) -> Self {
        match code {
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            other => Status::Other(other),
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Discard => f.write_str("fmi2Discard"),
            Status::Error => f.write_str("fmi2Error"),
            Status::Fatal => f.write_str("fmi2Fatal"),
            Status::Other(5) => f.write_str("fmi2Pending"),
            Status::Other(code) => write!(f, "status {code}"),
        }
    }
}

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A simulator returned fmi2Discard, fmi2Error or fmi2Fatal; `messages` are what it logged.
    #[error("{instance}: {call} returned {status}{}", joined(messages))]
    Simulator {
        /// The instance.
        instance: String,
        /// The call.
        call: Call,
        /// What it returned.
        status: Status,
        /// Its log messages of status Discard or worse.
        messages: Vec<String>,
    },
    /// fmi2Instantiate returned NULL.
    #[error("{instance}: fmi2Instantiate failed{}", joined(messages))]
    Instantiation {
        /// The instance name asked for.
        instance: String,
        /// What the FMU logged.
        messages: Vec<String>,
    },
    /// A call the FMI 2.0 state machine does not allow in the simulator's phase (checked on the
    /// master's side before the call is made).
    #[error("{instance}: {call} not allowed while {phase:?} (master-side check)")]
    CallSequence {
        /// The instance.
        instance: String,
        /// The call refused.
        call: Call,
        /// The phase it was in.
        phase: Phase,
    },
    /// An FMU's binary lacks an FMI function.
    #[error("{}: missing FMI function {symbol}", library.display())]
    MissingSymbol {
        /// The shared library.
        library: PathBuf,
        /// The function.
        symbol: &'static str,
    },
    /// A shared library that cannot be loaded.
    #[error("cannot load {}: {reason}", library.display())]
    Load {
        /// The shared library.
        library: PathBuf,
        /// The loader's message.
        reason: String,
    },
    /// A modelDescription.xml that is malformed or lacks what a master needs.
    #[error("{origin}: {problem}")]
    ModelDescription {
        /// The file.
        origin: String,
        /// What is wrong.
        problem: String,
    },
    /// The implicit iteration did not reach its tolerance within its iteration limit.
    #[error(
        "implicit coupling did not converge at t = {t} s: residual {residual:.3e} > tolerance {tolerance:.1e} after {iterations} iterations (raise run.max_iterations, or try another acceleration)"
    )]
    NotConverged {
        /// Start of the step, s.
        t: f64,
        /// Final scaled residual.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
        /// Iterations made.
        iterations: usize,
    },
    /// The implicit iteration produced a non-finite residual.
    #[error("implicit coupling diverged at t = {t} s (iteration {iteration})")]
    Diverged {
        /// Start of the step, s.
        t: f64,
        /// The iteration.
        iteration: usize,
    },
    /// An output the coupling carries is no longer a finite number: the coupled system diverged.
    #[error(
        "{output} is {value}: the coupled system diverged (try a smaller step, another scheme, or implicit coupling)"
    )]
    NonFinite {
        /// `<instance>.<variable>` of the output.
        output: String,
        /// Its value.
        value: f64,
    },
    /// A connected output beyond the range its system declares possible.
    #[error(
        "{output} is {value:.4e}, beyond ±{bound:.4e}, the most this system can physically reach: the coupling became unstable (try a smaller step or another scheme)"
    )]
    OutOfRange {
        /// `<instance>.<variable>` of the output.
        output: String,
        /// Its value.
        value: f64,
        /// The bound.
        bound: f64,
    },
    /// An output fell below the least value its model holds for (a wheel load below zero: the wheel
    /// would pull on the rail, so it has left it, which a model of rigid contact cannot follow).
    #[error("{output} is {value:.4e}, below {floor:.4e}: {meaning}")]
    BelowFloor {
        /// `<instance>.<variable>` of the output.
        output: String,
        /// Its value.
        value: f64,
        /// The floor.
        floor: f64,
        /// What falling below it means.
        meaning: String,
    },
    /// The interface created or destroyed more energy than the limit allows, relative to the work
    /// exchanged: the coupling is unstable or far from converged.
    #[error(
        "the coupling created {residual:.3e} J at the interface, more than {limit} × the {scale:.3e} J exchanged: the coupled system is diverging (try a smaller step, another scheme, or implicit coupling)"
    )]
    EnergyDrift {
        /// |work as one side saw it − as the other did|, J.
        residual: f64,
        /// The largest work exchanged so far, J.
        scale: f64,
        /// The limit, as a ratio.
        limit: f64,
    },
    /// An explicit scheme on an algebraic loop that it makes unstable: an error passed from one step
    /// to the next grows by `gain` ≥ 1 (see [`crate::observer::StabilityGuard`]).
    #[error(
        "an error in the interface's algebraic loop would grow by {gain:.3} per step (through {through}): this explicit scheme diverges; close the interface at each step (interface_jacobian = true) or couple implicitly"
    )]
    Unstable {
        /// The growth per step.
        gain: f64,
        /// The loop's connections, as `<instance>.<variable>`.
        through: String,
    },
    /// The run was asked to stop (a signal); it stopped at a communication point.
    #[error("interrupted by {what}")]
    Interrupted {
        /// What asked.
        what: String,
    },
    /// A system or scheme that cannot be run as given (an unknown variable, an input connected
    /// twice, a Gauss–Seidel order that is not a permutation, …).
    #[error("{0}")]
    Invalid(String),
    /// An SSP archive or SystemStructure.ssd that cannot be read or written.
    #[error("{origin}: {problem}")]
    Ssp {
        /// The file.
        origin: String,
        /// What is wrong.
        problem: String,
    },
    /// A file operation failed.
    #[error("{what}: {cause}")]
    Io {
        /// What was being done.
        what: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// A zip archive that cannot be read or written.
    #[error("{what}: {cause}")]
    Archive {
        /// What was being done.
        what: String,
        /// The cause.
        cause: zip::result::ZipError,
    },
    /// An error in a macro step.
    #[error("step {step} at t = {t} s: {error}")]
    AtStep {
        /// The step (1 is the first).
        step: usize,
        /// Its start, s.
        t: f64,
        /// The error.
        error: Box<Error>,
    },
}

fn joined(messages: &[String]) -> String {
    if messages.is_empty() { String::new() } else { format!(": {}", messages.join("; ")) }
}

impl Error {
    /// The error itself, without the step it happened in.
    pub fn root(&self) -> &Error {
        match self {
            Error::AtStep { error, .. } => error.root(),
            e => e,
        }
    }

    /// An I/O error while doing `what`.
    pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
        let what = what.into();
        move |cause| Error::Io { what, cause }
    }

    /// A zip error while doing `what`.
    pub fn archive(what: impl Into<String>) -> impl FnOnce(zip::result::ZipError) -> Error {
        let what = what.into();
        move |cause| Error::Archive { what, cause }
    }
}
