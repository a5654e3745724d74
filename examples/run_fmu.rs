//! Runs one FMU on its own through the master (no connections), with inputs held at their start
//! values, and prints its outputs as CSV every step: for comparing with other importers.
//!
//! Usage: run_fmu FMU STEP END

use std::path::Path;

use vbi::import::{Fmu, Instance};
use vbi::master::coupling::Jacobi;
use vbi::master::observer::{Column, Recorder};
use vbi::master::run::simulate;
use vbi::master::system::CoSimulation;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    assert_eq!(args.len(), 4, "usage: run_fmu FMU STEP END");
    let fmu = Fmu::open(Path::new(&args[1])).unwrap_or_else(|e| panic!("{e:#}"));
    let (h, end): (f64, f64) = (args[2].parse().expect("STEP"), args[3].parse().expect("END"));
    let outputs: Vec<Column> = fmu
        .description
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.is_real)
        .map(|v| Column { instance: 0, vr: v.value_reference, name: v.name.clone() })
        .collect();
    let instance = Instance::new(&fmu, "alone", false).unwrap_or_else(|e| panic!("{e:#}"));
    let mut sim = CoSimulation::new(vec![instance], vec!["fmu".into()], vec![0], vec![], vec![]);
    let mut recorder = Recorder::new(outputs, 1, 1, Some(Box::new(std::io::stdout()))).unwrap();
    simulate(&mut sim, &mut Jacobi { degree: 0 }, h, end, &mut [&mut recorder], |_| {})
        .unwrap_or_else(|e| panic!("{e:#}"));
}
