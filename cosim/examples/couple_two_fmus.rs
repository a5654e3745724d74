//! Couples two FMUs: the two halves of the two-mass oscillator (`mass` and `coupled`, made by
//! vbi-oscillator-fmu), Gauss–Seidel of degree 1, x₁ and x₂ every 10 ms as CSV on standard output.
//!
//! Usage: couple_two_fmus MASS.fmu COUPLED.fmu

use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::{Fmu, Instance, System, scheme::GaussSeidel, simulate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        return Err("usage: couple_two_fmus MASS.fmu COUPLED.fmu".into());
    }
    let (mass, coupled) = (Fmu::open(args[1].as_ref())?, Fmu::open(args[2].as_ref())?);
    let mut system = System::builder();
    system.add(Instance::new(&mass, "mass", false)?);
    system.add(Instance::new(&coupled, "coupled", false)?);
    system.connect("coupled.F", "mass.F").connect("mass.x1", "coupled.x1").connect("mass.v1", "coupled.v1");
    let mut sim = system.build()?;
    let columns = vec![Column::of(&sim, "mass.x1")?, Column::of(&sim, "coupled.x2")?];
    let mut recorder = Recorder::to_csv(columns, 10, Box::new(std::io::stdout()))?;
    simulate(&mut sim, &mut GaussSeidel::new(1, vec![0, 1]), 1e-3, 2.0, &mut [&mut recorder], |_, _| {})?;
    recorder.finish()?;
    Ok(())
}
