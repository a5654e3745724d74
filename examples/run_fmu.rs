//! Runs one FMU on its own through the master (no connections), with inputs held at their start
//! values, and prints its outputs as CSV every step: for comparing with other importers.
//!
//! Usage: run_fmu FMU STEP END

use std::path::Path;

use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::scheme::Jacobi;
use vbi_cosim::{Fmu, Instance, System, simulate};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    assert_eq!(args.len(), 4, "usage: run_fmu FMU STEP END");
    let fmu = Fmu::open(Path::new(&args[1])).unwrap_or_else(|e| panic!("{e}"));
    let (h, end): (f64, f64) = (args[2].parse().expect("STEP"), args[3].parse().expect("END"));
    let mut builder = System::builder();
    builder.add(Instance::new(&fmu, "alone", false).unwrap_or_else(|e| panic!("{e}")));
    let mut sim = builder.build().unwrap_or_else(|e| panic!("{e}"));
    let outputs: Vec<Column> = fmu
        .description
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.is_real)
        .map(|v| Column { instance: 0, vr: v.value_reference, name: v.name.clone() })
        .collect();
    let mut recorder = Recorder::to_csv(outputs, 1, Box::new(std::io::stdout())).unwrap();
    simulate(&mut sim, &mut Jacobi { degree: 0 }, h, end, &mut [&mut recorder], |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"));
    recorder.finish().unwrap_or_else(|e| panic!("{e}"));
}
