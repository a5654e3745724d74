//! An FMU's shared library with its 34 FMI 2.0 functions resolved (an error names a missing one).

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::path::Path;

use crate::{Error, Result};

/// fmi2Component.
pub type Component = *mut c_void;
/// fmi2Status as returned (0 OK … 4 Fatal).
pub type Status = c_int;
/// The importer's logger (FMI 2.0 fmi2CallbackLogger).
pub type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// fmi2CallbackFunctions.
#[repr(C)]
pub struct Callbacks {
    /// Logger, or none.
    pub logger: Option<Logger>,
    /// allocateMemory (unused by our FMUs).
    pub allocate_memory: *const c_void,
    /// freeMemory.
    pub free_memory: *const c_void,
    /// stepFinished.
    pub step_finished: *const c_void,
    /// Handed back to the logger.
    pub environment: *mut c_void,
}

impl Callbacks {
    /// No logger and no memory functions (the FMUs of this project need none).
    pub fn silent() -> Self {
        Callbacks {
            logger: None,
            allocate_memory: std::ptr::null(),
            free_memory: std::ptr::null(),
            step_finished: std::ptr::null(),
            environment: std::ptr::null_mut(),
        }
    }
}

macro_rules! fmi2_functions {
    ($($field:ident : $symbol:literal => fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The FMI 2.0 functions of one library.
        #[allow(missing_docs)]
        pub struct Functions {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Functions {
            /// Resolves every function; the error names the first one missing.
            ///
            /// # Safety
            /// The library must implement these symbols with the standard's signatures.
            unsafe fn resolve(lib: &libloading::Library, path: &Path) -> Result<Self> {
                Ok(Functions {
                    $($field: unsafe {
                        *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>($symbol.as_bytes())
                            .map_err(|_| Error::MissingSymbol { library: path.to_path_buf(), symbol: $symbol })?
                    },)*
                })
            }
        }
    };
}

fmi2_functions! {
    get_types_platform: "fmi2GetTypesPlatform" => fn() -> *const c_char;
    get_version: "fmi2GetVersion" => fn() -> *const c_char;
    set_debug_logging: "fmi2SetDebugLogging" => fn(Component, c_int, usize, *const *const c_char) -> Status;
    instantiate: "fmi2Instantiate" => fn(*const c_char, c_int, *const c_char, *const c_char, *const Callbacks, c_int, c_int) -> Component;
    free_instance: "fmi2FreeInstance" => fn(Component);
    setup_experiment: "fmi2SetupExperiment" => fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    enter_initialization_mode: "fmi2EnterInitializationMode" => fn(Component) -> Status;
    exit_initialization_mode: "fmi2ExitInitializationMode" => fn(Component) -> Status;
    terminate: "fmi2Terminate" => fn(Component) -> Status;
    reset: "fmi2Reset" => fn(Component) -> Status;
    get_real: "fmi2GetReal" => fn(Component, *const c_uint, usize, *mut f64) -> Status;
    get_integer: "fmi2GetInteger" => fn(Component, *const c_uint, usize, *mut c_int) -> Status;
    get_boolean: "fmi2GetBoolean" => fn(Component, *const c_uint, usize, *mut c_int) -> Status;
    get_string: "fmi2GetString" => fn(Component, *const c_uint, usize, *mut *const c_char) -> Status;
    set_real: "fmi2SetReal" => fn(Component, *const c_uint, usize, *const f64) -> Status;
    set_integer: "fmi2SetInteger" => fn(Component, *const c_uint, usize, *const c_int) -> Status;
    set_boolean: "fmi2SetBoolean" => fn(Component, *const c_uint, usize, *const c_int) -> Status;
    set_string: "fmi2SetString" => fn(Component, *const c_uint, usize, *const *const c_char) -> Status;
    get_fmu_state: "fmi2GetFMUstate" => fn(Component, *mut *mut c_void) -> Status;
    set_fmu_state: "fmi2SetFMUstate" => fn(Component, *mut c_void) -> Status;
    free_fmu_state: "fmi2FreeFMUstate" => fn(Component, *mut *mut c_void) -> Status;
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fn(Component, *mut c_void, *mut usize) -> Status;
    serialize_fmu_state: "fmi2SerializeFMUstate" => fn(Component, *mut c_void, *mut c_char, usize) -> Status;
    deserialize_fmu_state: "fmi2DeSerializeFMUstate" => fn(Component, *const c_char, usize, *mut *mut c_void) -> Status;
    get_directional_derivative: "fmi2GetDirectionalDerivative" => fn(Component, *const c_uint, usize, *const c_uint, usize, *const f64, *mut f64) -> Status;
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fn(Component, *const c_uint, usize, *const c_int, *const f64) -> Status;
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fn(Component, *const c_uint, usize, *const c_int, *mut f64) -> Status;
    do_step: "fmi2DoStep" => fn(Component, f64, f64, c_int) -> Status;
    cancel_step: "fmi2CancelStep" => fn(Component) -> Status;
    get_status: "fmi2GetStatus" => fn(Component, c_int, *mut c_int) -> Status;
    get_real_status: "fmi2GetRealStatus" => fn(Component, c_int, *mut f64) -> Status;
    get_integer_status: "fmi2GetIntegerStatus" => fn(Component, c_int, *mut c_int) -> Status;
    get_boolean_status: "fmi2GetBooleanStatus" => fn(Component, c_int, *mut c_int) -> Status;
    get_string_status: "fmi2GetStringStatus" => fn(Component, c_int, *mut *const c_char) -> Status;
}

/// A loaded FMU library. The functions stay valid while it lives.
pub struct Fmi2Library {
    /// The resolved functions.
    pub functions: Functions,
    _library: libloading::Library,
}

impl Fmi2Library {
    /// Loads the library and resolves all 34 functions.
    pub fn open(path: &Path) -> Result<Self> {
        // SAFETY: loading runs the library's initialisers; an FMU's are its own business. The symbols
        // are then taken with the signatures of the FMI 2.0 standard.
        unsafe {
            let library = libloading::Library::new(path)
                .map_err(|e| Error::Load { library: path.to_path_buf(), reason: e.to_string() })?;
            let functions = Functions::resolve(&library, path)?;
            Ok(Fmi2Library { functions, _library: library })
        }
    }
}
