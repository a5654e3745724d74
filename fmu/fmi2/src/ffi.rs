//! The C types of the FMI 2.0 API (fmi2TypesPlatform.h, fmi2FunctionTypes.h).

use std::ffi::{c_char, c_int, c_uint, c_void};

/// fmi2Component: the instance handle.
pub type Fmi2Component = *mut c_void;
/// fmi2ComponentEnvironment: the importer's pointer handed back to its callbacks.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// fmi2FMUstate: a saved state.
pub type Fmi2FmuState = *mut c_void;
/// fmi2ValueReference.
pub type Fmi2ValueReference = c_uint;
/// fmi2Real.
pub type Fmi2Real = f64;
/// fmi2Integer.
pub type Fmi2Integer = c_int;
/// fmi2Boolean (0 false, else true).
pub type Fmi2Boolean = c_int;
/// fmi2String.
pub type Fmi2String = *const c_char;
/// fmi2Byte.
pub type Fmi2Byte = c_char;

/// fmi2Status.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// All well.
    Ok = 0,
    /// Not quite right; the computation can go on.
    Warning = 1,
    /// The step or value was refused; the master may retry.
    Discard = 2,
    /// The call failed; the instance may still be freed or reset.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
    /// An asynchronous step is running.
    Pending = 5,
}

impl Fmi2Status {
    /// The status name as the standard spells it in log messages.
    pub fn name(self) -> &'static str {
        match self {
            Fmi2Status::Ok => "fmi2OK",
            Fmi2Status::Warning => "fmi2Warning",
            Fmi2Status::Discard => "fmi2Discard",
            Fmi2Status::Error => "fmi2Error",
            Fmi2Status::Fatal => "fmi2Fatal",
            Fmi2Status::Pending => "fmi2Pending",
        }
    }
}

/// fmi2Type (fmi2ModelExchange = 0, fmi2CoSimulation = 1).
pub type Fmi2Type = c_int;
/// fmi2CoSimulation.
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// fmi2StatusKind.
pub type Fmi2StatusKind = c_int;
/// fmi2LastSuccessfulTime.
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
/// fmi2Terminated.
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// fmi2CallbackLogger: variadic, printf-style.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    environment: Fmi2ComponentEnvironment,
    instance_name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    message: Fmi2String,
    ...
);

/// fmi2CallbackAllocateMemory.
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// fmi2CallbackFreeMemory.
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// fmi2StepFinished.
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status);

/// fmi2CallbackFunctions.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// The logger (may be null).
    pub logger: Option<Fmi2CallbackLogger>,
    /// Memory allocation (unused: the FMU allocates with Rust's allocator).
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    /// Memory release (unused).
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    /// Asynchronous step completion (unused: steps are synchronous).
    pub step_finished: Option<Fmi2StepFinished>,
    /// Handed back to the logger.
    pub component_environment: Fmi2ComponentEnvironment,
}
