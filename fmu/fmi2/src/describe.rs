//! The packager's entry point, exported by [`crate::export_fmi2!`] as `vbi_fmu_describe`: the FMU
//! binary describes itself, so that the modelDescription always matches the code that runs.

use std::ffi::{CStr, CString, c_char};

use crate::description::{documentation, model_description};
use crate::model::Model;

/// Separates the XML and the HTML in the returned string.
pub const SEPARATOR: char = '\u{1e}';

/// The modelDescription.xml and documentation of `config`, or `error: …`.
///
/// # Safety
/// `config` is a NUL-terminated string.
pub unsafe fn describe_for_packager<M: Model>(config: *const c_char) -> *mut c_char {
    let answer = std::panic::catch_unwind(|| {
        if config.is_null() {
            return "error: no configuration".to_string();
        }
        // SAFETY: NUL-terminated, per the contract above.
        let config = unsafe { CStr::from_ptr(config) }.to_string_lossy().into_owned();
        match M::for_description(&config) {
            Ok(model) => format!("{}{SEPARATOR}{}", model_description(&model, &config), documentation(&model)),
            Err(e) => format!("error: {e}"),
        }
    })
    .unwrap_or_else(|_| "error: internal error while describing the model".into());
    CString::new(answer.replace('\0', " ")).expect("no NUL").into_raw()
}

/// Frees a string from [`describe_for_packager`].
///
/// # Safety
/// `s` came from [`describe_for_packager`] and is freed once.
pub unsafe fn free_string(s: *mut c_char) {
    if !s.is_null() {
        // SAFETY: per the contract above.
        drop(unsafe { CString::from_raw(s) });
    }
}
