//! Runs a scenario's co-simulation once (Gauss–Seidel, vehicle first, degree 0 unless given), for
//! profiling.
//!
//! Usage: profile_run SCENARIO [DEGREE]

use vbi::coupled::ScenarioFmus;
use vbi_cosim::scheme::GaussSeidel;
use vbi_cosim::simulate;
use vbi_scenario::Scenario;

fn main() {
    let path = std::env::args().nth(1).expect("usage: profile_run SCENARIO [DEGREE]");
    let degree: usize = std::env::args().nth(2).map_or(0, |d| d.parse().expect("DEGREE: 0, 1 or 2"));
    let scenario = Scenario::load(std::path::Path::new(&path)).expect("a valid scenario");
    let fmus = ScenarioFmus::new(&scenario).expect("FMUs");
    let mut sim = fmus.system(false).expect("system");
    let (h, end) = (scenario.run.step, scenario.end_time());
    let report = simulate(&mut sim, &mut GaussSeidel::two(degree, 0), h, end, &mut [], |_, _| {}).expect("runs");
    println!("{} steps in {:.1} ms", report.steps, report.elapsed.as_secs_f64() * 1e3);
}
