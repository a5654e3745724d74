//! A safe handle on one FMU instance: it checks the call sequence on the master's side, turns every
//! non-OK status into an error carrying the FMU's own log messages, and frees the instance on drop.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::{Arc, Mutex};

use anyhow::{Result, anyhow, bail};

use crate::import::fmu::Fmu;
use crate::import::library::{Callbacks, Component, Fmi2Library, Logger};

/// Where an instance is in its life, as the master tracks it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated.
    Instantiated,
    /// In initialization mode.
    Initialization,
    /// Initialized: stepping.
    Stepping,
    /// A call failed; only freeing remains.
    Failed,
}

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

/// A saved FMU state, freed with its instance's fmi2FreeFMUstate.
pub struct SavedState(*mut c_void);

/// One instance of an FMU.
pub struct Instance {
    library: Arc<Fmi2Library>,
    component: Component,
    phase: Phase,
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
        let c_name = CString::new(name)?;
        let guid = CString::new(fmu.description.guid.as_str())?;
        let resources = CString::new(fmu.resource_uri())?;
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
        let mut instance = Instance {
            library: fmu.library.clone(),
            component,
            phase: Phase::Instantiated,
            name: name.to_string(),
            sink,
            _callbacks: callbacks,
            saved: Vec::new(),
        };
        if component.is_null() {
            instance.phase = Phase::Failed;
            bail!("{name}: fmi2Instantiate failed{}", instance.log_tail());
        }
        Ok(instance)
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    fn log_tail(&self) -> String {
        let m = self
            .sink
            .messages
            .lock()
            .map(|m| m.iter().filter(|(s, _)| *s >= 2).map(|(_, t)| t.clone()).collect::<Vec<_>>())
            .unwrap_or_default();
        if m.is_empty() { String::new() } else { format!(": {}", m.join("; ")) }
    }

    fn require(&self, phases: &[Phase], call: &str) -> Result<()> {
        if phases.contains(&self.phase) {
            Ok(())
        } else {
            bail!("{}: {call} not allowed while {:?} (master-side check)", self.name, self.phase)
        }
    }

    fn check(&mut self, status: c_int, call: &str) -> Result<()> {
        match status {
            0 => Ok(()),
            1 => Ok(()),
            _ => {
                self.phase = Phase::Failed;
                let label = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
                    .get(status as usize)
                    .copied()
                    .unwrap_or("?");
                Err(anyhow!("{}: {call} returned fmi2{label}{}", self.name, self.log_tail()))
            }
        }
    }

    /// fmi2SetupExperiment and fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self, start: f64) -> Result<()> {
        self.require(&[Phase::Instantiated], "fmi2SetupExperiment")?;
        let f = &self.library.functions;
        // SAFETY: a live component.
        let s = unsafe { (f.setup_experiment)(self.component, 0, 0.0, start, 0, 0.0) };
        self.check(s, "fmi2SetupExperiment")?;
        let s = unsafe { (self.library.functions.enter_initialization_mode)(self.component) };
        self.check(s, "fmi2EnterInitializationMode")?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization(&mut self) -> Result<()> {
        self.require(&[Phase::Initialization], "fmi2ExitInitializationMode")?;
        // SAFETY: a live component.
        let s = unsafe { (self.library.functions.exit_initialization_mode)(self.component) };
        self.check(s, "fmi2ExitInitializationMode")?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        self.require(&[Phase::Instantiated, Phase::Initialization, Phase::Stepping], "fmi2SetReal")?;
        // SAFETY: arrays of equal length.
        let s = unsafe { (self.library.functions.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check(s, "fmi2SetReal")
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        self.require(&[Phase::Initialization, Phase::Stepping], "fmi2GetReal")?;
        // SAFETY: arrays of equal length.
        let s =
            unsafe { (self.library.functions.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check(s, "fmi2GetReal")
    }

    /// fmi2SetRealInputDerivatives.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        self.require(&[Phase::Instantiated, Phase::Initialization, Phase::Stepping], "fmi2SetRealInputDerivatives")?;
        // SAFETY: arrays of equal length.
        let s = unsafe {
            (self.library.functions.set_real_input_derivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        self.check(s, "fmi2SetRealInputDerivatives")
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.require(&[Phase::Stepping], "fmi2DoStep")?;
        // SAFETY: a live component.
        let s = unsafe { (self.library.functions.do_step)(self.component, t, h, 0) };
        self.check(s, "fmi2DoStep")
    }

    /// fmi2GetFMUstate into a new saved state.
    pub fn save(&mut self) -> Result<SavedState> {
        self.require(&[Phase::Stepping], "fmi2GetFMUstate")?;
        let mut state = std::ptr::null_mut();
        // SAFETY: a live component; state is written by the FMU.
        let s = unsafe { (self.library.functions.get_fmu_state)(self.component, &mut state) };
        self.check(s, "fmi2GetFMUstate")?;
        self.saved.push(state);
        Ok(SavedState(state))
    }

    /// fmi2GetFMUstate into an existing saved state (no allocation).
    pub fn save_into(&mut self, state: &mut SavedState) -> Result<()> {
        self.require(&[Phase::Stepping], "fmi2GetFMUstate")?;
        // SAFETY: a state of this instance.
        let s = unsafe { (self.library.functions.get_fmu_state)(self.component, &mut state.0) };
        self.check(s, "fmi2GetFMUstate")
    }

    /// fmi2SetFMUstate.
    pub fn restore(&mut self, state: &SavedState) -> Result<()> {
        self.require(&[Phase::Stepping], "fmi2SetFMUstate")?;
        // SAFETY: a state of this instance.
        let s = unsafe { (self.library.functions.set_fmu_state)(self.component, state.0) };
        self.check(s, "fmi2SetFMUstate")
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<()> {
        self.require(&[Phase::Stepping], "fmi2Terminate")?;
        // SAFETY: a live component.
        let s = unsafe { (self.library.functions.terminate)(self.component) };
        self.check(s, "fmi2Terminate")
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
