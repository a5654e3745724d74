//! The export layer's protocol with a toy model: the state machine, value checks, panics turned into
//! fmi2Fatal, FMU state round trips, logging categories.

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use vbi_fmi2::entry;
use vbi_fmi2::ffi::{Fmi2CallbackFunctions, Fmi2Component, Fmi2Status};
use vbi_fmi2::instance::{Instance, Logger};
use vbi_fmi2::{DefaultExperiment, Model, Variable};

/// x' = input, with a parameter that makes do_step panic when negative.
#[derive(Clone, Serialize, Deserialize)]
struct Toy {
    x: f64,
    input: f64,
    trap: f64,
}

impl Model for Toy {
    const IDENTIFIER: &'static str = "Toy";
    const DESCRIPTION: &'static str = "toy";
    fn from_config(_: &str) -> Result<Self, String> {
        Ok(Toy { x: 0.0, input: 0.0, trap: 1.0 })
    }
    fn variables(&self) -> Vec<Variable> {
        vec![
            Variable::parameter("trap", 1.0, "1", ""),
            Variable::input("u", 0.0, "1", ""),
            Variable::output("x", "1", "", vec![]),
        ]
    }
    fn default_experiment(&self) -> DefaultExperiment {
        DefaultExperiment { start: 0.0, stop: 1.0, step: 0.1 }
    }
    fn get_real(&mut self, vr: usize) -> f64 {
        [self.trap, self.input, self.x][vr]
    }
    fn set_real(&mut self, vr: usize, value: f64) {
        match vr {
            0 => self.trap = value,
            _ => self.input = value,
        }
    }
    fn set_input_derivative(&mut self, _: usize, _: usize, _: f64) -> Result<(), String> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, h: f64) -> Result<(), String> {
        assert!(self.trap >= 0.0, "trap sprung");
        self.x += self.input * h;
        Ok(())
    }
}

static LOG: Mutex<Vec<(i32, String, String)>> = Mutex::new(Vec::new());

/// The logger, non-variadic: Rust cannot define C-variadic functions, and the layer passes no variadic
/// arguments, so the fixed ones arrive as declared (as for fmpy's ctypes logger).
unsafe extern "C" fn logger(
    _: *mut c_void,
    _: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    LOG.lock().unwrap().push((status as i32, text(category), text(message)));
}

fn toy() -> Fmi2Component {
    toy_of("{toy-guid}")
}

/// A toy instance of the configuration with GUID `guid`.
fn toy_of(guid: &str) -> Fmi2Component {
    let callbacks = Fmi2CallbackFunctions {
        // SAFETY: see `logger`.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char),
                vbi_fmi2::ffi::Fmi2CallbackLogger,
            >(logger)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let instance = Instance::new("toy".into(), Logger::new(&callbacks), false, Toy::from_config("").unwrap())
        .with_guid(guid.into());
    Box::into_raw(Box::new(instance)) as Fmi2Component
}

fn initialized() -> Fmi2Component {
    let c = toy();
    assert_eq!(entry::setup_experiment::<Toy>(c, 0.0), Fmi2Status::Ok);
    assert_eq!(entry::enter_initialization_mode::<Toy>(c), Fmi2Status::Ok);
    assert_eq!(entry::exit_initialization_mode::<Toy>(c), Fmi2Status::Ok);
    c
}

fn messages() -> String {
    LOG.lock().unwrap().iter().map(|(_, _, m)| m.clone()).collect::<Vec<_>>().join("\n")
}

#[test]
fn a_panic_becomes_fatal_and_only_freeing_remains() {
    let c = initialized();
    let refused = unsafe { entry::set_real::<Toy>(c, [0u32].as_ptr(), 1, [-1.0].as_ptr()) };
    assert_eq!(refused, Fmi2Status::Error, "a fixed parameter after initialization");
    let c2 = toy();
    unsafe { entry::set_real::<Toy>(c2, [0u32].as_ptr(), 1, [-1.0].as_ptr()) };
    entry::enter_initialization_mode::<Toy>(c2);
    entry::exit_initialization_mode::<Toy>(c2);
    assert_eq!(entry::do_step::<Toy>(c2, 0.0, 0.1), Fmi2Status::Fatal);
    assert!(messages().contains("trap sprung"));
    let mut v = [0.0];
    assert_eq!(unsafe { entry::get_real::<Toy>(c2, [2u32].as_ptr(), 1, v.as_mut_ptr()) }, Fmi2Status::Error);
    assert_eq!(entry::reset::<Toy>(c2), Fmi2Status::Error);
    unsafe {
        entry::free_instance::<Toy>(c2);
        entry::free_instance::<Toy>(c);
    }
}

#[test]
fn the_state_machine_refuses_calls_out_of_order() {
    let c = toy();
    assert_eq!(entry::do_step::<Toy>(c, 0.0, 0.1), Fmi2Status::Error);
    assert_eq!(entry::terminate::<Toy>(c), Fmi2Status::Error);
    assert_eq!(entry::exit_initialization_mode::<Toy>(c), Fmi2Status::Error);
    assert!(messages().contains("illegal call sequence"));
    // An illegal call does not change the state: initialization still works.
    assert_eq!(entry::enter_initialization_mode::<Toy>(c), Fmi2Status::Ok);
    assert_eq!(entry::setup_experiment::<Toy>(c, 0.0), Fmi2Status::Error);
    assert_eq!(entry::exit_initialization_mode::<Toy>(c), Fmi2Status::Ok);
    assert_eq!(entry::do_step::<Toy>(c, 0.0, 0.1), Fmi2Status::Ok);
    assert_eq!(entry::do_step::<Toy>(c, 0.5, 0.1), Fmi2Status::Error, "wrong communication point");
    assert_eq!(entry::reset::<Toy>(c), Fmi2Status::Ok);
    assert_eq!(entry::do_step::<Toy>(c, 0.0, 0.1), Fmi2Status::Error, "reset goes back to Instantiated");
    unsafe { entry::free_instance::<Toy>(c) };
}

fn set_on(c: Fmi2Component, vr: u32, v: f64) -> Fmi2Status {
    unsafe { entry::set_real::<Toy>(c, [vr].as_ptr(), 1, [v].as_ptr()) }
}

#[test]
fn values_are_checked() {
    let c = initialized();
    let set = |vr: u32, v: f64| unsafe { entry::set_real::<Toy>(c, [vr].as_ptr(), 1, [v].as_ptr()) };
    assert_eq!(set(2, 1.0), Fmi2Status::Error, "an output");
    assert!(messages().contains("`x` (output"));
    let c = initialized();
    let set = |vr: u32, v: f64| unsafe { entry::set_real::<Toy>(c, [vr].as_ptr(), 1, [v].as_ptr()) };
    assert_eq!(set(7, 1.0), Fmi2Status::Error, "unknown reference");
    assert!(messages().contains("unknown value reference 7"));
    let c = initialized();
    let set = |vr: u32, v: f64| unsafe { entry::set_real::<Toy>(c, [vr].as_ptr(), 1, [v].as_ptr()) };
    assert_eq!(set(1, f64::INFINITY), Fmi2Status::Error);
    assert!(messages().contains("`u` must be a finite number"));
    let c = initialized();
    assert_eq!(unsafe { entry::get_real::<Toy>(c, std::ptr::null(), 1, std::ptr::null_mut()) }, Fmi2Status::Error);
    // x grows by 1e307 a step: past f64::MAX it is infinite, and fmi2GetReal says so instead of fmi2OK.
    let c = initialized();
    assert_eq!(set_on(c, 1, 1e308), Fmi2Status::Ok);
    let get = || {
        let mut x = 0.0;
        (unsafe { entry::get_real::<Toy>(c, [2].as_ptr(), 1, &mut x) }, x)
    };
    let mut t = 0.0;
    while get().0 == Fmi2Status::Ok {
        assert!(get().1.is_finite() && t < 10.0, "only finite values come with fmi2OK");
        assert_eq!(entry::do_step::<Toy>(c, t, 0.1), Fmi2Status::Ok);
        t += 0.1;
    }
    assert_eq!(get().0, Fmi2Status::Error);
    assert!(messages().contains("`x` is inf, not a finite number"), "{}", messages());
    assert_eq!(entry::do_step::<Toy>(std::ptr::null_mut(), 0.0, 0.1), Fmi2Status::Error, "a null instance");
}

#[test]
fn fmu_state_round_trips_through_bytes() {
    let c = initialized();
    let set = |vr: u32, v: f64| unsafe { entry::set_real::<Toy>(c, [vr].as_ptr(), 1, [v].as_ptr()) };
    set(1, 2.0);
    entry::do_step::<Toy>(c, 0.0, 0.5);
    let mut state = std::ptr::null_mut();
    let mut size = 0usize;
    unsafe {
        assert_eq!(entry::get_fmu_state::<Toy>(c, &mut state), Fmi2Status::Ok);
        assert_eq!(entry::serialized_fmu_state_size::<Toy>(c, state, &mut size), Fmi2Status::Ok);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(entry::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size), Fmi2Status::Ok);
        entry::do_step::<Toy>(c, 0.5, 0.5);
        let mut restored = std::ptr::null_mut();
        assert_eq!(entry::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), size, &mut restored), Fmi2Status::Ok);
        assert_eq!(entry::set_fmu_state::<Toy>(c, restored), Fmi2Status::Ok);
        let mut x = [0.0];
        entry::get_real::<Toy>(c, [2u32].as_ptr(), 1, x.as_mut_ptr());
        assert_eq!(x[0], 1.0, "back at t = 0.5");
        assert_eq!(entry::do_step::<Toy>(c, 0.5, 0.5), Fmi2Status::Ok, "the time came back with the state");
        assert_eq!(entry::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), 3, &mut restored), Fmi2Status::Error);
        entry::free_fmu_state::<Toy>(c, &mut state);
        entry::free_fmu_state::<Toy>(c, &mut restored);
        assert!(state.is_null());
        entry::free_instance::<Toy>(c);
    }
}

#[test]
fn calls_are_logged_in_their_category_when_switched_on() {
    let c = initialized();
    let before = LOG.lock().unwrap().iter().filter(|(_, cat, _)| cat == "logFmiCalls").count();
    entry::do_step::<Toy>(c, 0.0, 0.1);
    let cats = [c"logFmiCalls".as_ptr()];
    assert_eq!(unsafe { entry::set_debug_logging::<Toy>(c, 1, 1, cats.as_ptr()) }, Fmi2Status::Ok);
    entry::do_step::<Toy>(c, 0.1, 0.1);
    let after =
        LOG.lock().unwrap().iter().filter(|(_, cat, m)| cat == "logFmiCalls" && m.contains("fmi2DoStep")).count();
    assert!(after > before, "{before} -> {after}");
    let bad = [c"logNothing".as_ptr()];
    assert_eq!(unsafe { entry::set_debug_logging::<Toy>(c, 1, 1, bad.as_ptr()) }, Fmi2Status::Error);
    unsafe { entry::free_instance::<Toy>(c) };
}

/// The serialized state of an initialized toy after one step.
fn serialized(c: Fmi2Component) -> Vec<c_char> {
    entry::do_step::<Toy>(c, 0.0, 0.5);
    let (mut state, mut size) = (std::ptr::null_mut(), 0usize);
    unsafe {
        assert_eq!(entry::get_fmu_state::<Toy>(c, &mut state), Fmi2Status::Ok);
        assert_eq!(entry::serialized_fmu_state_size::<Toy>(c, state, &mut size), Fmi2Status::Ok);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(entry::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size), Fmi2Status::Ok);
        entry::free_fmu_state::<Toy>(c, &mut state);
        bytes
    }
}

/// A state is tied to its configuration's GUID and checked whole: one from an instance of another
/// configuration is refused (by fmi2DeSerializeFMUstate and by fmi2SetFMUstate), and so is every
/// state with one bit flipped, bytes cut off or bytes added; its own state still restores it.
#[test]
fn foreign_or_damaged_states_are_refused() {
    let (ours, theirs) = (initialized(), toy_of("{other-configuration}"));
    assert_eq!(entry::setup_experiment::<Toy>(theirs, 0.0), Fmi2Status::Ok);
    assert_eq!(entry::enter_initialization_mode::<Toy>(theirs), Fmi2Status::Ok);
    assert_eq!(entry::exit_initialization_mode::<Toy>(theirs), Fmi2Status::Ok);
    let (bytes, own) = (serialized(theirs), serialized(ours));
    let deserialize = |data: &[c_char]| {
        let mut restored = std::ptr::null_mut();
        let status = unsafe { entry::deserialize_fmu_state::<Toy>(ours, data.as_ptr(), data.len(), &mut restored) };
        if !restored.is_null() {
            unsafe { entry::free_fmu_state::<Toy>(ours, &mut restored) };
        }
        status
    };
    assert_eq!(deserialize(&bytes), Fmi2Status::Error, "another configuration's state");
    assert!(messages().contains("another configuration"));
    // Its in-memory state is refused too.
    let mut state = std::ptr::null_mut();
    unsafe {
        assert_eq!(entry::get_fmu_state::<Toy>(theirs, &mut state), Fmi2Status::Ok);
        assert_eq!(entry::set_fmu_state::<Toy>(ours, state), Fmi2Status::Error);
        entry::free_fmu_state::<Toy>(theirs, &mut state);
    }
    assert_eq!(deserialize(&own), Fmi2Status::Ok);
    let mut refused = 0;
    for bit in 0..8 * own.len() {
        let mut damaged = own.clone();
        damaged[bit / 8] ^= 1 << (bit % 8);
        refused += usize::from(deserialize(&damaged) == Fmi2Status::Error);
    }
    assert_eq!(refused, 8 * own.len(), "every flipped bit is found");
    for damaged in [&own[..own.len() - 1], &own[1..], &[own.clone(), vec![0]].concat()[..], &[][..]] {
        assert_eq!(deserialize(damaged), Fmi2Status::Error, "{} bytes", damaged.len());
    }
    // After an fmi2Error the instance waits for a state of its own (FMI 2.0 §4.2.4); its own
    // serialized state restores it and it steps on from there.
    let mut restored = std::ptr::null_mut();
    unsafe {
        assert_eq!(entry::deserialize_fmu_state::<Toy>(ours, own.as_ptr(), own.len(), &mut restored), Fmi2Status::Ok);
        assert_eq!(entry::set_fmu_state::<Toy>(ours, restored), Fmi2Status::Ok);
        entry::free_fmu_state::<Toy>(ours, &mut restored);
    }
    assert_eq!(entry::do_step::<Toy>(ours, 0.5, 0.5), Fmi2Status::Ok);
    unsafe {
        entry::free_instance::<Toy>(ours);
        entry::free_instance::<Toy>(theirs);
    }
}
