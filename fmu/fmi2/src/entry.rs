//! The 34 functions of the FMI 2.0 Co-Simulation API, generic over the model. [`crate::export_fmi2!`]
//! exports them under their standard names. Each one checks its pointers, catches any panic (an
//! instance that panicked answers fmi2Fatal from then on, and the host never unwinds), and checks the
//! state machine before it acts.

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use crate::ffi::*;
use crate::guid::guid;
use crate::instance::{Instance, Logger, Snapshot};
use crate::lifecycle::Call;
use crate::model::Model;
use crate::resources::resource_folder;

/// The configuration file inside the FMU's resources folder.
pub const CONFIG_FILE: &str = "config.toml";

fn text(s: Fmi2String) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: the standard requires NUL-terminated strings.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// Runs `body` on the instance behind `c` after the state check for `call`.
fn with_instance<M: Model>(
    c: Fmi2Component,
    call: Call,
    function: &str,
    body: impl FnOnce(&mut Instance<M>) -> Fmi2Status,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    // SAFETY: a non-null component is one that fmi2Instantiate returned and that is not yet freed.
    let instance = unsafe { &mut *(c as *mut Instance<M>) };
    let result = catch_unwind(AssertUnwindSafe(|| {
        instance.trace(|| function.to_string());
        match instance.check(call, function) {
            Ok(()) => body(instance),
            Err(status) => status,
        }
    }));
    match result {
        Ok(status) => status,
        Err(p) => instance.fatal(function, &panic_message(p.as_ref())),
    }
}

/// A slice from an importer's array, or an error if it is null while n > 0.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the importer passes arrays of n elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: as above.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// fmi2GetTypesPlatform.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate: NULL, with a logged reason, for a wrong type or GUID, a missing resource folder or
/// configuration, or a configuration the model refuses.
///
/// # Safety
/// The arguments are those of the C function.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, provided by the importer.
    let functions = unsafe { *functions };
    let logger = Logger::new(&functions);
    let name = text(instance_name).unwrap_or_default();
    let refuse = |why: String| {
        logger.send(&name, Fmi2Status::Error, "logStatusError", &format!("fmi2Instantiate: {why}"));
        std::ptr::null_mut()
    };
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Instance<M>, String> {
        if instance_name.is_null() || name.is_empty() {
            return Err("instanceName must be a non-empty string".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return Err(format!("fmuType {fmu_type}: this FMU supports Co-Simulation (1) only"));
        }
        let location = text(resource_location).ok_or("fmuResourceLocation is NULL")?;
        let folder = resource_folder(&location)?;
        if !folder.is_dir() {
            return Err(format!("the resource folder {} does not exist", folder.display()));
        }
        let config_path = folder.join(CONFIG_FILE);
        let config = std::fs::read_to_string(&config_path)
            .map_err(|e| format!("cannot read the configuration {}: {e}", config_path.display()))?;
        let expected = guid(M::IDENTIFIER, &M::structure_of(&config));
        let given = text(fmu_guid).ok_or("fmuGUID is NULL")?;
        if given != expected {
            return Err(format!("GUID mismatch: the importer gave {given}, this FMU's configuration has {expected}"));
        }
        let model = M::from_config(&config).map_err(|e| format!("{}: {e}", Path::new(CONFIG_FILE).display()))?;
        Ok(Instance::new(name.clone(), logger, logging_on != 0, model).with_guid(expected))
    }));
    match result {
        Ok(Ok(instance)) => Box::into_raw(Box::new(instance)) as Fmi2Component,
        Ok(Err(why)) => refuse(why),
        Err(p) => refuse(format!("internal error: {}", panic_message(p.as_ref()))),
    }
}

/// fmi2FreeInstance.
///
/// # Safety
/// `c` is null or an instance from [`instantiate`] not yet freed.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if !c.is_null() {
        // SAFETY: see above; the box is dropped exactly once.
        let instance = unsafe { Box::from_raw(c as *mut Instance<M>) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
    }
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// C arguments.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, Call::SetDebugLogging, "fmi2SetDebugLogging", |i| {
        // SAFETY: an array of n strings.
        let Some(list) = (unsafe { slice(categories, n) }) else {
            return i.fail("fmi2SetDebugLogging", "categories is NULL");
        };
        let names: Vec<String> = list.iter().map(|s| text(*s).unwrap_or_default()).collect();
        i.set_debug_logging(on != 0, &names)
    })
}

/// fmi2SetupExperiment.
pub fn setup_experiment<M: Model>(c: Fmi2Component, start_time: f64) -> Fmi2Status {
    with_instance::<M>(c, Call::SetupExperiment, "fmi2SetupExperiment", |i| i.setup_experiment(start_time))
}

/// fmi2EnterInitializationMode.
pub fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Call::EnterInitializationMode, "fmi2EnterInitializationMode", |i| i.enter_initialization())
}

/// fmi2ExitInitializationMode.
pub fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Call::ExitInitializationMode, "fmi2ExitInitializationMode", |i| i.exit_initialization())
}

/// fmi2Terminate.
pub fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Call::Terminate, "fmi2Terminate", |i| i.terminate())
}

/// fmi2Reset.
pub fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Call::Reset, "fmi2Reset", |i| i.reset())
}

/// fmi2GetReal.
///
/// # Safety
/// C arguments.
pub unsafe fn get_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *mut f64,
) -> Fmi2Status {
    with_instance::<M>(c, Call::GetValue, "fmi2GetReal", |i| {
        // SAFETY: arrays of n elements.
        match unsafe { (slice(vr, n), slice_mut(value, n)) } {
            (Some(vr), Some(value)) => i.get_real(vr, value),
            _ => i.fail("fmi2GetReal", "vr[] or value[] is NULL"),
        }
    })
}

/// fmi2SetReal.
///
/// # Safety
/// C arguments.
pub unsafe fn set_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const f64,
) -> Fmi2Status {
    with_instance::<M>(c, Call::SetReal, "fmi2SetReal", |i| {
        // SAFETY: arrays of n elements.
        match unsafe { (slice(vr, n), slice(value, n)) } {
            (Some(vr), Some(value)) => i.set_real(vr, value),
            _ => i.fail("fmi2SetReal", "vr[] or value[] is NULL"),
        }
    })
}

/// fmi2GetInteger, fmi2GetBoolean, fmi2GetString, fmi2SetInteger, fmi2SetBoolean, fmi2SetString:
/// the models have Real variables only, so any value reference is unknown.
pub fn no_variables_of_type<M: Model>(c: Fmi2Component, n: usize, function: &str, set: bool) -> Fmi2Status {
    let call = if set { Call::SetOther } else { Call::GetValue };
    with_instance::<M>(c, call, function, |i| {
        if n == 0 { Fmi2Status::Ok } else { i.fail(function, "this FMU has no variables of this type") }
    })
}

/// Puts a snapshot behind `*state`: a new box if it is null, else over the state of ours it holds.
///
/// # Safety
/// `state` is non-null and `*state` is null or a `Snapshot<M>` this FMU made.
unsafe fn store<M: Model>(state: *mut Fmi2FmuState, snapshot: Snapshot<M>) {
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(snapshot)) as Fmi2FmuState;
        } else {
            *((*state) as *mut Snapshot<M>) = snapshot;
        }
    }
}

/// fmi2GetFMUstate.
///
/// # Safety
/// C arguments.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, Call::GetFmuState, "fmi2GetFMUstate", |i| {
        if state.is_null() {
            return i.fail("fmi2GetFMUstate", "FMUstate is NULL");
        }
        // SAFETY: non-null out pointer to null or to a state of ours.
        unsafe { store(state, i.snapshot()) };
        Fmi2Status::Ok
    })
}

/// fmi2SetFMUstate.
///
/// # Safety
/// C arguments; `state` from [`get_fmu_state`] or [`deserialize_fmu_state`] of this FMU.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, Call::SetFmuState, "fmi2SetFMUstate", |i| {
        if state.is_null() {
            return i.fail("fmi2SetFMUstate", "FMUstate is NULL");
        }
        // SAFETY: a state this FMU made.
        let snapshot = unsafe { &*(state as *const Snapshot<M>) };
        i.restore(snapshot)
    })
}

/// fmi2FreeFMUstate.
///
/// # Safety
/// C arguments.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, Call::FreeFmuState, "fmi2FreeFMUstate", |_| {
        // SAFETY: a state this FMU made, freed once and nulled.
        unsafe {
            if !state.is_null() && !(*state).is_null() {
                drop(Box::from_raw((*state) as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
            }
        }
        Fmi2Status::Ok
    })
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// C arguments.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, Call::SerializeFmuState, "fmi2SerializedFMUstateSize", |i| {
        if state.is_null() || size.is_null() {
            return i.fail("fmi2SerializedFMUstateSize", "FMUstate or size is NULL");
        }
        // SAFETY: a state this FMU made; size is writable.
        unsafe { *size = (*(state as *const Snapshot<M>)).to_bytes().len() };
        Fmi2Status::Ok
    })
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// C arguments.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    out: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, Call::SerializeFmuState, "fmi2SerializeFMUstate", |i| {
        if state.is_null() || out.is_null() {
            return i.fail("fmi2SerializeFMUstate", "FMUstate or serializedState is NULL");
        }
        // SAFETY: a state this FMU made.
        let bytes = unsafe { (*(state as *const Snapshot<M>)).to_bytes() };
        if bytes.len() != size {
            return i.fail("fmi2SerializeFMUstate", &format!("size {size}, but the state needs {} bytes", bytes.len()));
        }
        // SAFETY: out holds size bytes.
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), out as *mut u8, size) };
        Fmi2Status::Ok
    })
}

/// fmi2DeSerializeFMUstate.
///
/// # Safety
/// C arguments.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, Call::DeserializeFmuState, "fmi2DeSerializeFMUstate", |i| {
        if state.is_null() {
            return i.fail("fmi2DeSerializeFMUstate", "FMUstate is NULL");
        }
        // SAFETY: size bytes.
        let Some(data) = (unsafe { slice(bytes as *const u8, size) }) else {
            return i.fail("fmi2DeSerializeFMUstate", "serializedState is NULL");
        };
        match Snapshot::<M>::from_bytes(data) {
            Ok(snapshot) if i.foreign(&snapshot).is_some() => {
                let why = i.foreign(&snapshot).unwrap_or_default();
                i.fail("fmi2DeSerializeFMUstate", &why)
            }
            Ok(snapshot) => {
                // SAFETY: non-null out pointer to null or to a state of ours.
                unsafe { store(state, snapshot) };
                Fmi2Status::Ok
            }
            Err(e) => i.fail("fmi2DeSerializeFMUstate", &e),
        }
    })
}

/// fmi2GetDirectionalDerivative (see [`Instance::directional_derivative`]).
///
/// # Safety
/// C arguments: arrays of the given lengths.
pub unsafe fn get_directional_derivative<M: Model>(
    c: Fmi2Component,
    unknown: *const Fmi2ValueReference,
    n_unknown: usize,
    known: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    with_instance::<M>(c, Call::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", |i| {
        // SAFETY: arrays of the given lengths.
        let arrays = unsafe { (slice(unknown, n_unknown), slice(known, n_known), slice(dv_known, n_known)) };
        let out = if n_unknown == 0 {
            Some(&mut [][..])
        } else if dv_unknown.is_null() {
            None
        } else {
            // SAFETY: an array of n_unknown elements.
            Some(unsafe { std::slice::from_raw_parts_mut(dv_unknown, n_unknown) })
        };
        match (arrays, out) {
            ((Some(u), Some(k), Some(s)), Some(out)) => i.directional_derivative(u, k, s, out),
            _ => i.fail("fmi2GetDirectionalDerivative", "an array argument is NULL"),
        }
    })
}

/// fmi2SetRealInputDerivatives.
///
/// # Safety
/// C arguments.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    order: *const Fmi2Integer,
    value: *const f64,
) -> Fmi2Status {
    with_instance::<M>(c, Call::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", |i| {
        // SAFETY: arrays of n elements.
        match unsafe { (slice(vr, n), slice(order, n), slice(value, n)) } {
            (Some(vr), Some(order), Some(value)) => i.set_input_derivatives(vr, order, value),
            _ => i.fail("fmi2SetRealInputDerivatives", "vr[], order[] or value[] is NULL"),
        }
    })
}

/// fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
pub fn get_real_output_derivatives<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Call::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", |i| {
        i.fail("fmi2GetRealOutputDerivatives", "not provided by this FMU (maxOutputDerivativeOrder=0)")
    })
}

/// fmi2DoStep.
pub fn do_step<M: Model>(c: Fmi2Component, communication_point: f64, step: f64) -> Fmi2Status {
    with_instance::<M>(c, Call::DoStep, "fmi2DoStep", |i| i.do_step(communication_point, step))
}

/// fmi2CancelStep: steps are synchronous, there is never one to cancel.
pub fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Call::CancelStep, "fmi2CancelStep", |i| i.fail("fmi2CancelStep", "no asynchronous step"))
}

/// fmi2GetStatus, fmi2GetIntegerStatus, fmi2GetStringStatus: nothing to report (fmi2Discard).
pub fn get_status<M: Model>(c: Fmi2Component, function: &str) -> Fmi2Status {
    with_instance::<M>(c, Call::GetStatus, function, |_| Fmi2Status::Discard)
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// C arguments.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut f64) -> Fmi2Status {
    with_instance::<M>(c, Call::GetStatus, "fmi2GetRealStatus", |i| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME || value.is_null() {
            return Fmi2Status::Discard;
        }
        // SAFETY: writable.
        unsafe { *value = i.time() };
        Fmi2Status::Ok
    })
}

/// fmi2GetBooleanStatus: fmi2Terminated (the models never ask to stop).
///
/// # Safety
/// C arguments.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, Call::GetStatus, "fmi2GetBooleanStatus", |_| {
        if kind != FMI2_TERMINATED || value.is_null() {
            return Fmi2Status::Discard;
        }
        // SAFETY: writable.
        unsafe { *value = 0 };
        Fmi2Status::Ok
    })
}
