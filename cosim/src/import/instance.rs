//! A safe handle on one FMU instance: it checks the call sequence on the master's side, turns every
//! non-OK status into an error carrying the FMU's own log messages, and frees the instance on drop.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::{Arc, Mutex};

use crate::import::description::ModelDescription;
use crate::import::fmu::Fmu;
use crate::import::library::{Callbacks, Component, Fmi2Library, Logger};
use crate::lifecycle::{Call, Lifecycle, Phase};
use crate::simulator::{Simulator, StateId};
use crate::{Error, Result, Status};

/// The messages an instance logged, shared with the logger callback.
#[derive(Default)]
struct LogSink {
    instance: String,
    echo: bool,
    messages: Mutex<Vec<(c_int, String)>>,
}

/// The logger handed to FMUs. Rust cannot define a C-variadic function, so it takes the five fixed
/// arguments and shows the message as given (as fmpy does); a printf format in it is not expanded.
unsafe extern "C" fn log_message(
    environment: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if environment.is_null() || message.is_null() {
        return;
    }
    // SAFETY: the environment is the LogSink this instance owns; strings are NUL-terminated.
    let sink = unsafe { &*(environment as *const LogSink) };
    let text = |p: *const c_char| {
        if p.is_null() { String::new() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() }
    };
    let (category, message) = (text(category), text(message).replace("%%", "%"));
    if sink.echo || status >= 2 {
        let label =
            ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"].get(status as usize).copied().unwrap_or("?");
        eprintln!("[{}] {label} {category}: {message}", sink.instance);
    }
    if let Ok(mut m) = sink.messages.lock() {
        m.push((status, message));
    }
}

/// One instance of an FMU.
pub struct Instance {
    library: Arc<Fmi2Library>,
    description: Arc<ModelDescription>,
    component: Component,
    life: Lifecycle,
    name: String,
    sink: Box<LogSink>,
    _callbacks: Box<Callbacks>,
    saved: Vec<*mut c_void>,
}

// SAFETY: an FMI 2.0 instance may be called from any thread as long as calls do not overlap, which
// &mut self guarantees.
unsafe impl Send for Instance {}

impl Instance {
    /// fmi2Instantiate, with the FMU's own GUID and resources; `echo` prints every FMU log message.
    pub fn new(fmu: &Fmu, name: &str, echo: bool) -> Result<Self> {
        let sink = Box::new(LogSink { instance: name.to_string(), echo, messages: Mutex::new(Vec::new()) });
        let logger =
            log_message as unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
        // SAFETY: see `log_message`: no variadic arguments are read.
        let logger: Logger = unsafe { std::mem::transmute(logger) };
        let callbacks = Box::new(Callbacks {
            logger: Some(logger),
            allocate_memory: std::ptr::null(),
            free_memory: std::ptr::null(),
            step_finished: std::ptr::null(),
            environment: &*sink as *const LogSink as *mut c_void,
        });
        let nul = |what: &str| Error::Invalid(format!("{name}: the {what} contains a NUL byte"));
        let c_name = CString::new(name).map_err(|_| nul("instance name"))?;
        let guid = CString::new(fmu.description.guid.as_str()).map_err(|_| nul("GUID"))?;
        let resources = CString::new(fmu.resource_uri()).map_err(|_| nul("resource path"))?;
        // SAFETY: valid strings and callbacks that outlive the instance (owned by it).
        let component = unsafe {
            (fmu.library.functions.instantiate)(
                c_name.as_ptr(),
                1,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                0,
                c_int::from(echo),
            )
        };
        let instance = Instance {
            library: fmu.library.clone(),
            description: fmu.description.clone(),
            component,
            life: Lifecycle::new(name),
            name: name.to_string(),
            sink,
            _callbacks: callbacks,
            saved: Vec::new(),
        };
        if component.is_null() {
            return Err(Error::Instantiation { instance: name.to_string(), messages: instance.errors_logged() });
        }
        Ok(instance)
    }

    /// Its log messages of status Discard or worse.
    fn errors_logged(&self) -> Vec<String> {
        self.sink
            .messages
            .lock()
            .map(|m| m.iter().filter(|(s, _)| *s >= 2).map(|(_, t)| t.clone()).collect())
            .unwrap_or_default()
    }

    /// Makes `call` through `f` if the phase allows it, and turns a non-OK status into an error.
    fn call(&mut self, call: Call, f: impl FnOnce(&Fmi2Library, Component) -> c_int) -> Result<()> {
        self.life.begin(call)?;
        // SAFETY (of every caller's f): a live component of this library, arguments as the standard asks.
        let status = f(&self.library, self.component);
        let outcome = match status {
            0 | 1 => Ok(()),
            code => Err(Error::Simulator {
                instance: self.name.clone(),
                call,
                status: Status::from_code(code),
                messages: self.errors_logged(),
            }),
        };
        self.life.end(call, outcome)
    }

    /// Refuses arrays of different lengths before they reach the FMU.
    fn same_length(&self, call: &str, a: usize, b: usize) -> Result<()> {
        if a == b {
            Ok(())
        } else {
            Err(Error::Invalid(format!("{}: {call} with arrays of {a} and {b} elements", self.name)))
        }
    }

    fn state(&self, state: StateId) -> Result<*mut c_void> {
        self.saved
            .get(state.0)
            .copied()
            .ok_or_else(|| Error::Invalid(format!("{}: no saved state {}", self.name, state.0)))
    }
}

impl Simulator for Instance {
    fn name(&self) -> &str {
        &self.name
    }

    fn description(&self) -> &ModelDescription {
        &self.description
    }

    fn phase(&self) -> Phase {
        self.life.phase()
    }

    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        let (defined, stop) = (c_int::from(stop.is_some()), stop.unwrap_or(0.0));
        self.call(Call::SetupExperiment, |l, c| unsafe {
            (l.functions.setup_experiment)(c, 0, 0.0, start, defined, stop)
        })?;
        self.call(Call::EnterInitializationMode, |l, c| unsafe { (l.functions.enter_initialization_mode)(c) })
    }

    fn exit_initialization(&mut self) -> Result<()> {
        self.call(Call::ExitInitializationMode, |l, c| unsafe { (l.functions.exit_initialization_mode)(c) })
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.same_length("fmi2SetReal", vrs.len(), values.len())?;
        self.call(Call::SetReal, |l, c| unsafe { (l.functions.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        self.same_length("fmi2GetReal", vrs.len(), values.len())?;
        self.call(Call::GetReal, |l, c| unsafe {
            (l.functions.get_real)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        })
    }

    fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        self.same_length("fmi2SetRealInputDerivatives", vrs.len(), orders.len())?;
        self.same_length("fmi2SetRealInputDerivatives", vrs.len(), values.len())?;
        self.call(Call::SetRealInputDerivatives, |l, c| unsafe {
            (l.functions.set_real_input_derivatives)(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr())
        })
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.call(Call::DoStep, |l, c| unsafe { (l.functions.do_step)(c, t, h, 0) })
    }

    fn save_state(&mut self) -> Result<StateId> {
        let mut state = std::ptr::null_mut();
        self.call(Call::GetFmuState, |l, c| unsafe { (l.functions.get_fmu_state)(c, &mut state) })?;
        self.saved.push(state);
        Ok(StateId(self.saved.len() - 1))
    }

    fn save_state_into(&mut self, state: StateId) -> Result<()> {
        let mut s = self.state(state)?;
        self.call(Call::GetFmuState, |l, c| unsafe { (l.functions.get_fmu_state)(c, &mut s) })?;
        self.saved[state.0] = s;
        Ok(())
    }

    fn restore_state(&mut self, state: StateId) -> Result<()> {
        let s = self.state(state)?;
        self.call(Call::SetFmuState, |l, c| unsafe { (l.functions.set_fmu_state)(c, s) })
    }

    fn terminate(&mut self) -> Result<()> {
        self.call(Call::Terminate, |l, c| unsafe { (l.functions.terminate)(c) })
    }

    /// fmi2GetDirectionalDerivative if the FMU provides it, else a probe.
    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        if !self.description.capabilities.directional_derivative {
            return crate::simulator::probe_derivative(self, unknowns, knowns, seed, out);
        }
        self.same_length("fmi2GetDirectionalDerivative", knowns.len(), seed.len())?;
        self.same_length("fmi2GetDirectionalDerivative", unknowns.len(), out.len())?;
        self.call(Call::GetDirectionalDerivative, |l, c| unsafe {
            (l.functions.get_directional_derivative)(
                c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.component.is_null() {
            return;
        }
        // SAFETY: states and component of this instance, freed once.
        unsafe {
            for mut s in self.saved.drain(..) {
                (self.library.functions.free_fmu_state)(self.component, &mut s);
            }
            (self.library.functions.free_instance)(self.component);
        }
    }
}
