//! Benchmark: ns per fmi2DoStep through the C API of the release FMU libraries, for the Bridge (beam,
//! 10 modes, 12 contacts moving over it) and the Vehicle (VIRM-6, coach model). Target: under 2 µs.
//!
//! Run: `cargo bench --bench fmu_step`.

use std::ffi::CString;
use std::time::Instant;

use vbi_cosim::import::{Callbacks, Fmi2Library};

const SCENARIO: &str = include_str!("../scenarios/virm6-coach-25m.toml");

fn main() {
    let libraries = vbi::package::fmu_libraries().expect("FMU libraries");
    let resources = tempfile::tempdir().expect("temp dir");
    std::fs::write(resources.path().join("config.toml"), SCENARIO).expect("config");
    let location = CString::new(format!("file://{}", resources.path().display())).unwrap();
    let callbacks = Callbacks::silent();
    println!("fmi2DoStep, h = 1 ms, release build, median of 7 runs of 20 000 steps");
    for (identifier, path) in libraries {
        let (xml, _) = vbi::package::describe(&path, SCENARIO).expect("describe");
        let guid = xml.split("guid=\"").nth(1).and_then(|r| r.split('"').next()).expect("guid").to_string();
        let vr = |name: &str| -> u32 {
            let at = xml.find(&format!("name=\"{name}\"")).unwrap_or_else(|| panic!("{name}"));
            let tail = &xml[at..];
            tail.split("valueReference=\"").nth(1).and_then(|r| r.split('"').next()).unwrap().parse().unwrap()
        };
        let fmu = Fmi2Library::open(&path).expect("load");
        let f = &fmu.functions;
        let (name, guid) = (CString::new("bench").unwrap(), CString::new(guid).unwrap());
        let h = 1e-3;
        let steps = 20_000;
        let mut per_step = Vec::new();
        // SAFETY: the standard's call sequence with valid arguments.
        unsafe {
            for _ in 0..7 {
                let c = (f.instantiate)(name.as_ptr(), 1, guid.as_ptr(), location.as_ptr(), &callbacks, 0, 0);
                assert!(!c.is_null());
                (f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0);
                (f.enter_initialization_mode)(c);
                (f.exit_initialization_mode)(c);
                let (inputs, values): (Vec<u32>, Vec<f64>) = if identifier == "Bridge" {
                    // Twelve contacts spread over the span, moving at 34.7 m/s with 60 kN each.
                    let mut vrs = Vec::new();
                    let mut vals = Vec::new();
                    for i in 1..=12 {
                        vrs.push(vr(&format!("contact[{i}].x")));
                        vals.push(2.0 * i as f64 - 1.0);
                        vrs.push(vr(&format!("contact[{i}].force")));
                        vals.push(6.0e4);
                    }
                    (vrs, vals)
                } else {
                    ((1..=12).map(|i| vr(&format!("contact[{i}].u"))).collect(), vec![1e-3; 12])
                };
                let rates: Vec<u32> = if identifier == "Bridge" {
                    (1..=12).map(|i| vr(&format!("contact[{i}].x"))).collect()
                } else {
                    vec![]
                };
                let speeds = vec![34.7; rates.len()];
                let orders = vec![1; rates.len()];
                (f.set_real)(c, inputs.as_ptr(), inputs.len(), values.as_ptr());
                let start = Instant::now();
                for k in 0..steps {
                    if !rates.is_empty() {
                        (f.set_real_input_derivatives)(
                            c,
                            rates.as_ptr(),
                            rates.len(),
                            orders.as_ptr(),
                            speeds.as_ptr(),
                        );
                    }
                    assert_eq!((f.do_step)(c, k as f64 * h, h, 1), 0);
                }
                per_step.push(start.elapsed().as_secs_f64() / steps as f64 * 1e9);
                (f.free_instance)(c);
            }
        }
        per_step.sort_by(f64::total_cmp);
        let what = if identifier == "Bridge" {
            "Bridge (beam, 10 modes, 12 moving contacts; incl. setting 12 speeds)"
        } else {
            "Vehicle (VIRM-6, 6 coaches, 24 dofs)"
        };
        println!("{what}: {:.0} ns per step", per_step[3]);
    }
}
