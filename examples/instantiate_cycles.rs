//! Instantiates, initializes, steps, saves a state and frees an FMU library many times through the
//! FMI C API, for the leak check (tests/fmu_leaks.rs runs it under valgrind).
//!
//! Usage: instantiate_cycles LIBRARY SCENARIO CYCLES

use std::ffi::CString;
use std::path::Path;

use vbi_cosim::import::{Callbacks, Fmi2Library};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    assert_eq!(args.len(), 4, "usage: instantiate_cycles LIBRARY SCENARIO CYCLES");
    let (library, scenario, cycles) = (Path::new(&args[1]), &args[2], args[3].parse::<usize>().expect("CYCLES"));
    let config = std::fs::read_to_string(scenario).expect("scenario");
    let (xml, _) = vbi::package::describe(library, &config).expect("describe");
    let guid = xml.split("guid=\"").nth(1).and_then(|r| r.split('"').next()).expect("guid").to_string();
    let resources = tempfile::tempdir().expect("temp dir");
    std::fs::write(resources.path().join("config.toml"), &config).expect("write config");
    let location = CString::new(format!("file://{}", resources.path().display())).unwrap();
    let (name, guid) = (CString::new("cycle").unwrap(), CString::new(guid).unwrap());
    let callbacks = Callbacks::silent();
    let fmu = Fmi2Library::open(library).expect("load");
    let f = &fmu.functions;
    // SAFETY: the calls follow the standard's sequence with valid arguments.
    unsafe {
        for k in 0..cycles {
            let c = (f.instantiate)(name.as_ptr(), 1, guid.as_ptr(), location.as_ptr(), &callbacks, 0, 0);
            assert!(!c.is_null(), "instantiate failed in cycle {k}");
            assert_eq!((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!((f.enter_initialization_mode)(c), 0);
            assert_eq!((f.exit_initialization_mode)(c), 0);
            assert_eq!((f.do_step)(c, 0.0, 1e-3, 1), 0);
            let mut state = std::ptr::null_mut();
            assert_eq!((f.get_fmu_state)(c, &mut state), 0);
            assert_eq!((f.free_fmu_state)(c, &mut state), 0);
            (f.free_instance)(c);
        }
    }
    println!("{cycles} cycles done");
}
