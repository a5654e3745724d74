//! [`export_fmi2!`]: exports the 34 functions under their standard names for one model type.

/// Exports the FMI 2.0 Co-Simulation API for `$model` (a type implementing [`crate::Model`]) from
/// the crate it is invoked in, which must be a `cdylib`. Use it once per FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use std::ffi::{c_char, c_int, c_void};
            use $crate::entry as e;
            use $crate::ffi::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                e::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                e::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                kind: Fmi2Type,
                guid: Fmi2String,
                resources: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe { e::instantiate::<M>(name, kind, guid, resources, functions, visible, logging_on) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { e::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                _tol_defined: Fmi2Boolean,
                _tol: f64,
                start: f64,
                _stop_defined: Fmi2Boolean,
                _stop: f64,
            ) -> Fmi2Status {
                e::setup_experiment::<M>(c, start)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                e::enter_initialization_mode::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                e::exit_initialization_mode::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                e::terminate::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                e::reset::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut f64,
            ) -> Fmi2Status {
                unsafe { e::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                n: usize,
                _v: *mut c_int,
            ) -> Fmi2Status {
                e::no_variables_of_type::<M>(c, n, "fmi2GetInteger", false)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                n: usize,
                _v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                e::no_variables_of_type::<M>(c, n, "fmi2GetBoolean", false)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetString(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                n: usize,
                _v: *mut Fmi2String,
            ) -> Fmi2Status {
                e::no_variables_of_type::<M>(c, n, "fmi2GetString", false)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const f64,
            ) -> Fmi2Status {
                unsafe { e::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                n: usize,
                _v: *const c_int,
            ) -> Fmi2Status {
                e::no_variables_of_type::<M>(c, n, "fmi2SetInteger", true)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                n: usize,
                _v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                e::no_variables_of_type::<M>(c, n, "fmi2SetBoolean", true)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetString(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                n: usize,
                _v: *const Fmi2String,
            ) -> Fmi2Status {
                e::no_variables_of_type::<M>(c, n, "fmi2SetString", true)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { e::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status {
                unsafe { e::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { e::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { e::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                out: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe { e::serialize_fmu_state::<M>(c, s, out, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { e::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                unknown: *const Fmi2ValueReference,
                n_unknown: usize,
                known: *const Fmi2ValueReference,
                n_known: usize,
                dv_known: *const f64,
                dv_unknown: *mut f64,
            ) -> Fmi2Status {
                unsafe {
                    e::get_directional_derivative::<M>(c, unknown, n_unknown, known, n_known, dv_known, dv_unknown)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *const f64,
            ) -> Fmi2Status {
                unsafe { e::set_real_input_derivatives::<M>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _v: *mut f64,
            ) -> Fmi2Status {
                e::get_real_output_derivatives::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2DoStep(c: Fmi2Component, t: f64, h: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
                e::do_step::<M>(c, t, h)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                e::cancel_step::<M>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetStatus(c: Fmi2Component, _s: Fmi2StatusKind, _v: *mut Fmi2Status) -> Fmi2Status {
                e::get_status::<M>(c, "fmi2GetStatus")
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, s: Fmi2StatusKind, v: *mut f64) -> Fmi2Status {
                unsafe { e::get_real_status::<M>(c, s, v) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetIntegerStatus(c: Fmi2Component, _s: Fmi2StatusKind, _v: *mut c_int) -> Fmi2Status {
                e::get_status::<M>(c, "fmi2GetIntegerStatus")
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                s: Fmi2StatusKind,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::get_boolean_status::<M>(c, s, v) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                _s: Fmi2StatusKind,
                _v: *mut Fmi2String,
            ) -> Fmi2Status {
                e::get_status::<M>(c, "fmi2GetStringStatus")
            }

            /// Not part of FMI: the modelDescription.xml and documentation/index.html for a
            /// configuration, for the packager (`vbi fmu`). Returns a string to free with
            /// [`vbi_fmu_free_string`]: the XML, a NUL-free line `\u{1e}`, then the HTML; or
            /// `error: <reason>`.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn vbi_fmu_describe(config: *const c_char) -> *mut c_char {
                unsafe { $crate::describe::describe_for_packager::<M>(config) }
            }
            /// Frees a string returned by [`vbi_fmu_describe`].
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn vbi_fmu_free_string(s: *mut c_char) {
                unsafe { $crate::describe::free_string(s) }
            }
            #[allow(dead_code)]
            fn _unused(_: *mut c_void) {}
        }
    };
}
