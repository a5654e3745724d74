//! One FMU instance: the model, its lifecycle, its logger. Every call is checked here against the
//! state machine, the variable table and the values, before the model sees it.

use std::ffi::{CString, c_void};

use serde::{Deserialize, Serialize};

use crate::ffi::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Status};
use crate::lifecycle::{Call, Lifecycle};
use crate::model::{MAX_INPUT_DERIVATIVE_ORDER, Model};
use crate::variable::{Causality, Variability, Variable};

/// The log categories an importer can switch with fmi2SetDebugLogging.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusError", "Calls that return fmi2Error or fmi2Fatal, with the reason (always logged)"),
    ("logStatusWarning", "Calls that return fmi2Warning or fmi2Discard"),
    ("logFmiCalls", "Every call of the FMI API"),
    ("logAll", "All of the above"),
];

/// Where log messages go: the importer's logger and environment.
#[derive(Clone, Copy)]
pub struct Logger {
    callback: Option<Fmi2CallbackLogger>,
    environment: *mut c_void,
}

// SAFETY: the environment pointer is the importer's, only handed back to its own logger; the standard
// lets the importer call an instance from any thread as long as calls do not overlap.
unsafe impl Send for Logger {}

impl Logger {
    /// From the callbacks of fmi2Instantiate.
    pub fn new(functions: &Fmi2CallbackFunctions) -> Self {
        Logger { callback: functions.logger, environment: functions.component_environment }
    }

    /// Sends one message. The message is the printf format itself with every % doubled: importers that
    /// format it (as the standard says) show it as written, and those that print it as it is (fmpy)
    /// still show the text.
    pub fn send(&self, instance: &str, status: Fmi2Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let clean = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
        let (name, category) = (clean(instance), clean(category));
        let message = clean(&message.replace('%', "%%"));
        // SAFETY: all strings are NUL-terminated and outlive the call; the format has no conversions.
        unsafe { callback(self.environment, name.as_ptr(), status, category.as_ptr(), message.as_ptr()) }
    }
}

/// A saved FMU state: the model and the instance's lifecycle and time, tied to the GUID of the
/// configuration it was made with.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    identifier: String,
    guid: String,
    model: M,
    lifecycle: Lifecycle,
    time: f64,
}

/// The first bytes of a serialized state.
const STATE_MAGIC: &[u8; 8] = b"vbi-st01";

/// Length of the SHA-256 digest that ends a serialized state.
const DIGEST: usize = 32;

/// One instance of a model.
pub struct Instance<M: Model> {
    name: String,
    logger: Logger,
    logging_on: bool,
    categories: [bool; 4],
    lifecycle: Lifecycle,
    time: f64,
    pristine: M,
    model: M,
    variables: Vec<Variable>,
    guid: String,
}

impl<M: Model> Instance<M> {
    /// A new instance of `model` (already built from its configuration).
    pub fn new(name: String, logger: Logger, logging_on: bool, model: M) -> Self {
        let variables = model.variables();
        Instance {
            name,
            logger,
            logging_on,
            categories: [true, false, false, false],
            lifecycle: Lifecycle::Instantiated,
            time: 0.0,
            pristine: model.clone(),
            model,
            variables,
            guid: String::new(),
        }
    }

    /// The instance's state.
    pub fn lifecycle(&self) -> Lifecycle {
        self.lifecycle
    }

    /// Logs a message in `category` (errors always; the rest when logging is on and enabled).
    pub fn log(&self, status: Fmi2Status, category: usize, message: &str) {
        let enabled = category == 0 || (self.logging_on && (self.categories[category] || self.categories[3]));
        if enabled {
            self.logger.send(&self.name, status, LOG_CATEGORIES[category].0, message);
        }
    }

    /// Logs the call when logFmiCalls is on.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logging_on && (self.categories[2] || self.categories[3]) {
            self.logger.send(&self.name, Fmi2Status::Ok, LOG_CATEGORIES[2].0, &message());
        }
    }

    /// Logs an error of `function` and enters the Error state.
    pub fn fail(&mut self, function: &str, message: &str) -> Fmi2Status {
        self.log(Fmi2Status::Error, 0, &format!("{function}: {message}"));
        if self.lifecycle != Lifecycle::Fatal {
            self.lifecycle = Lifecycle::Error;
        }
        Fmi2Status::Error
    }

    /// Marks the instance unusable after a panic.
    pub fn fatal(&mut self, function: &str, message: &str) -> Fmi2Status {
        self.log(Fmi2Status::Fatal, 0, &format!("{function}: internal error: {message}"));
        self.lifecycle = Lifecycle::Fatal;
        Fmi2Status::Fatal
    }

    /// Checks the state machine; on refusal logs "illegal call sequence" (the state is unchanged).
    pub fn check(&self, call: Call, function: &str) -> Result<(), Fmi2Status> {
        if call.allowed(self.lifecycle) {
            Ok(())
        } else {
            self.log(
                Fmi2Status::Error,
                0,
                &format!("{function}: illegal call sequence: not allowed in state {:?}", self.lifecycle),
            );
            Err(Fmi2Status::Error)
        }
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Fmi2Status {
        self.logging_on = on;
        if categories.is_empty() {
            self.categories = [true, on, on, on];
            return Fmi2Status::Ok;
        }
        let mut flags = [true, false, false, false];
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(name, _)| name == c) {
                Some(i) => flags[i] = on || i == 0,
                None => {
                    return self.fail("fmi2SetDebugLogging", &format!("unknown log category `{c}`"));
                }
            }
        }
        self.categories = flags;
        Fmi2Status::Ok
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start_time: f64) -> Fmi2Status {
        if !start_time.is_finite() {
            return self.fail("fmi2SetupExperiment", &format!("startTime must be finite, got {start_time}"));
        }
        self.time = start_time;
        self.model.setup_experiment(start_time);
        Fmi2Status::Ok
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self) -> Fmi2Status {
        self.lifecycle = Lifecycle::InitializationMode;
        Fmi2Status::Ok
    }

    /// fmi2ExitInitializationMode: the model checks its parameters here.
    pub fn exit_initialization(&mut self) -> Fmi2Status {
        match self.model.exit_initialization() {
            Ok(()) => {
                self.lifecycle = Lifecycle::StepComplete;
                Fmi2Status::Ok
            }
            Err(e) => self.fail("fmi2ExitInitializationMode", &e),
        }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Fmi2Status {
        self.lifecycle = Lifecycle::Terminated;
        Fmi2Status::Ok
    }

    /// fmi2Reset: back to the state right after fmi2Instantiate.
    pub fn reset(&mut self) -> Fmi2Status {
        self.model = self.pristine.clone();
        self.time = 0.0;
        self.lifecycle = Lifecycle::Instantiated;
        Fmi2Status::Ok
    }

    fn variable(&self, vr: u32) -> Result<usize, String> {
        let i = vr as usize;
        if i < self.variables.len() {
            Ok(i)
        } else {
            Err(format!("unknown value reference {vr} (the model has {} Real variables)", self.variables.len()))
        }
    }

    /// fmi2GetReal. A value that is not a finite number is never handed over with fmi2OK: the model
    /// has left its range (a state grown without bound), and the call fails naming the variable.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Fmi2Status {
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            match self.variable(*vr) {
                Ok(i) => {
                    *value = self.model.get_real(i);
                    if !value.is_finite() {
                        let why = format!(
                            "`{}` is {value}, not a finite number: the model has left the range where it holds",
                            self.variables[i].name
                        );
                        return self.fail("fmi2GetReal", &why);
                    }
                }
                Err(e) => return self.fail("fmi2GetReal", &e),
            }
        }
        Fmi2Status::Ok
    }

    /// fmi2GetDirectionalDerivative: `out` = (∂ unknowns / ∂ knowns) · `seed`, from the model's own
    /// outputs, unless the model gives it in closed form: for the inputs in which an unknown is affine
    /// (Model::affine_in) the difference at u + seed and u, exact up to rounding; for the others a
    /// central difference along their part of the seed, with a step of 1e-6 · max(1, |u|) of theirs
    /// (error of the order of the step squared).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Fmi2Status {
        const F: &str = "fmi2GetDirectionalDerivative";
        if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return self.fail(F, "not provided by this FMU (providesDirectionalDerivative=false)");
        }
        let mut outputs = Vec::with_capacity(unknowns.len());
        for &vr in unknowns {
            match self.variable(vr) {
                Ok(i) if self.variables[i].causality == Causality::Output => outputs.push(i),
                Ok(i) => return self.fail(F, &format!("unknown `{}` is not an output", self.variables[i].name)),
                Err(e) => return self.fail(F, &e),
            }
        }
        let mut inputs = Vec::with_capacity(knowns.len());
        for (&vr, s) in knowns.iter().zip(seed) {
            match self.variable(vr) {
                Ok(i) if self.variables[i].causality == Causality::Input && s.is_finite() => inputs.push(i),
                Ok(i) if self.variables[i].causality == Causality::Input => {
                    return self.fail(
                        F,
                        &format!("the seed of `{}` must be a finite number, got {s}", self.variables[i].name),
                    );
                }
                Ok(i) => return self.fail(F, &format!("known `{}` is not an input", self.variables[i].name)),
                Err(e) => return self.fail(F, &e),
            }
        }
        if let Some(answer) = self.model.directional_derivative(&outputs, &inputs, seed, out) {
            return match answer {
                Ok(()) if out.iter().all(|o| o.is_finite()) => Fmi2Status::Ok,
                Ok(()) => self.fail(F, "the derivative is not finite"),
                Err(e) => self.fail(F, &e),
            };
        }
        let held: Vec<f64> = inputs.iter().map(|&i| self.model.get_real(i)).collect();
        out.iter_mut().for_each(|o| *o = 0.0);
        // The unknowns in groups of the same affinity to the knowns (an output quadratic in an
        // input, such as an energy, does not cost the others their exact difference).
        let signature = |model: &M, o: usize| -> Vec<bool> { inputs.iter().map(|&i| model.affine_in(o, i)).collect() };
        let mut groups: Vec<(Vec<bool>, Vec<usize>)> = Vec::new();
        for (j, &o) in outputs.iter().enumerate() {
            let sig = signature(&self.model, o);
            match groups.iter_mut().find(|(s, _)| *s == sig) {
                Some((_, members)) => members.push(j),
                None => groups.push((sig, vec![j])),
            }
        }
        for (sig, members) in &groups {
            let mut high = vec![0.0; members.len()];
            let mut low = vec![0.0; members.len()];
            // The affine knowns and the others apart: J s = J_affine s_affine + J_other s_other.
            for affine in [true, false] {
                let part: Vec<usize> = (0..inputs.len()).filter(|&k| sig[k] == affine && seed[k] != 0.0).collect();
                if part.is_empty() {
                    continue;
                }
                let size = part.iter().fold(1.0f64, |m, &k| m.max(held[k].abs()));
                let largest = part.iter().fold(0.0f64, |m, &k| m.max(seed[k].abs()));
                let delta = if affine { 1.0 } else { 1e-6 * size / largest };
                let evaluate = |model: &mut M, factor: f64, values: &mut [f64]| {
                    for &k in &part {
                        model.set_real(inputs[k], held[k] + factor * delta * seed[k]);
                    }
                    for (v, &j) in values.iter_mut().zip(members) {
                        *v = model.get_real(outputs[j]);
                    }
                };
                evaluate(&mut self.model, if affine { 0.0 } else { -1.0 }, &mut low);
                evaluate(&mut self.model, 1.0, &mut high);
                for &k in &part {
                    self.model.set_real(inputs[k], held[k]);
                }
                let span = if affine { delta } else { 2.0 * delta };
                for ((&j, h), l) in members.iter().zip(&high).zip(&low) {
                    out[j] += (h - l) / span;
                }
            }
        }
        if out.iter().any(|o| !o.is_finite()) {
            return self.fail(F, "the derivative is not finite");
        }
        Fmi2Status::Ok
    }

    /// fmi2SetReal: parameters before initialization (tunable ones also between steps), inputs at any
    /// allowed point, nothing else; every value finite.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        for (vr, value) in vrs.iter().zip(values) {
            let i = match self.variable(*vr) {
                Ok(i) => i,
                Err(e) => return self.fail("fmi2SetReal", &e),
            };
            let v = &self.variables[i];
            let settable = match v.causality {
                Causality::Input => true,
                Causality::Parameter => {
                    matches!(self.lifecycle, Lifecycle::Instantiated | Lifecycle::InitializationMode)
                        || v.variability == Variability::Tunable
                }
                Causality::Output | Causality::Local => false,
            };
            if !settable {
                let why = format!(
                    "`{}` ({}, {}) cannot be set now ({:?})",
                    v.name,
                    v.causality.as_str(),
                    v.variability.as_str(),
                    self.lifecycle
                );
                return self.fail("fmi2SetReal", &why);
            }
            if !value.is_finite() {
                let why = format!("`{}` must be a finite number, got {value}", v.name);
                return self.fail("fmi2SetReal", &why);
            }
            self.model.set_real(i, *value);
        }
        Fmi2Status::Ok
    }

    /// fmi2SetRealInputDerivatives.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Fmi2Status {
        const F: &str = "fmi2SetRealInputDerivatives";
        for ((vr, order), value) in vrs.iter().zip(orders).zip(values) {
            let i = match self.variable(*vr) {
                Ok(i) => i,
                Err(e) => return self.fail(F, &e),
            };
            let v = &self.variables[i];
            if v.causality != Causality::Input {
                let why = format!("`{}` is not an input", v.name);
                return self.fail(F, &why);
            }
            if *order < 1 || *order as usize > MAX_INPUT_DERIVATIVE_ORDER {
                let why =
                    format!("order {order} for `{}`: orders 1 to {MAX_INPUT_DERIVATIVE_ORDER} are accepted", v.name);
                return self.fail(F, &why);
            }
            if !value.is_finite() {
                let why = format!("derivative of order {order} of `{}` must be finite, got {value}", v.name);
                return self.fail(F, &why);
            }
            if let Err(e) = self.model.set_input_derivative(i, *order as usize, *value) {
                return self.fail(F, &e);
            }
        }
        Fmi2Status::Ok
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, communication_point: f64, step: f64) -> Fmi2Status {
        const F: &str = "fmi2DoStep";
        if !(step.is_finite() && step > 0.0) {
            return self.fail(F, &format!("communicationStepSize must be a number > 0, got {step}"));
        }
        let tolerance = 1e-9 * self.time.abs().max(step).max(1.0);
        if !communication_point.is_finite() || (communication_point - self.time).abs() > tolerance {
            let why =
                format!("currentCommunicationPoint {communication_point} differs from the FMU's time {}", self.time);
            return self.fail(F, &why);
        }
        match self.model.do_step(self.time, step) {
            Ok(()) => {
                self.time = communication_point + step;
                Fmi2Status::Ok
            }
            Err(e) => self.fail(F, &e),
        }
    }

    /// The FMU's current time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Ties the instance's states to the GUID of its configuration.
    pub fn with_guid(mut self, guid: String) -> Self {
        self.guid = guid;
        self
    }

    /// Why a state cannot be this instance's (another model or another configuration, or one that
    /// does not fit it, [`Model::fits`]), if so.
    pub fn foreign(&self, snapshot: &Snapshot<M>) -> Option<String> {
        if snapshot.identifier != M::IDENTIFIER {
            return Some(format!("the state is of model `{}`, not `{}`", snapshot.identifier, M::IDENTIFIER));
        }
        if snapshot.guid != self.guid {
            return Some(format!(
                "the state is of another configuration (GUID {}, this instance's is {})",
                snapshot.guid, self.guid
            ));
        }
        if !snapshot.time.is_finite() {
            return Some(format!("the state's time {} is not a finite number", snapshot.time));
        }
        self.model.fits(&snapshot.model).err().map(|why| format!("the state does not fit this instance: {why}"))
    }

    /// fmi2GetFMUstate.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            identifier: M::IDENTIFIER.to_string(),
            guid: self.guid.clone(),
            model: self.model.clone(),
            lifecycle: self.lifecycle,
            time: self.time,
        }
    }

    /// fmi2SetFMUstate.
    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Fmi2Status {
        if let Some(why) = self.foreign(snapshot) {
            return self.fail("fmi2SetFMUstate", &why);
        }
        let mut model = snapshot.model.clone();
        self.model.keep_configuration(&mut model);
        self.model = model;
        self.lifecycle = snapshot.lifecycle;
        self.time = snapshot.time;
        Fmi2Status::Ok
    }
}

impl<M: Model> Snapshot<M> {
    /// The serialized bytes: a magic tag, the state (postcard; f64 as their exact bits) and the
    /// SHA-256 of both, so that a changed or cut byte is found.
    pub fn to_bytes(&self) -> Vec<u8> {
        use sha2::{Digest, Sha256};
        let mut bytes = STATE_MAGIC.to_vec();
        bytes.extend(postcard::to_stdvec(self).expect("a snapshot always serializes"));
        let digest = Sha256::digest(&bytes);
        bytes.extend_from_slice(&digest);
        bytes
    }

    /// From serialized bytes: refused unless the tag, the digest and the length are right.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        use sha2::{Digest, Sha256};
        let not = |why: &str| format!("not a serialized state of this FMU: {why}");
        if bytes.len() < STATE_MAGIC.len() + DIGEST || &bytes[..STATE_MAGIC.len()] != STATE_MAGIC {
            return Err(not("it does not start with this layer's tag"));
        }
        let (body, digest) = bytes.split_at(bytes.len() - DIGEST);
        if Sha256::digest(body).as_slice() != digest {
            return Err(not("its checksum does not match (a byte was changed, added or lost)"));
        }
        let (snapshot, rest) =
            postcard::take_from_bytes::<Self>(&body[STATE_MAGIC.len()..]).map_err(|e| not(&e.to_string()))?;
        if !rest.is_empty() {
            return Err(not(&format!("{} bytes follow the state", rest.len())));
        }
        Ok(snapshot)
    }
}
