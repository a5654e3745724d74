//! Runs a scenario's co-simulation once (Gauss–Seidel, vehicle first, degree 0 unless given), for
//! profiling.
//!
//! Usage: profile_run SCENARIO [DEGREE]

use vbi::master::coupling::GaussSeidel;
use vbi::master::run::{ScenarioFmus, simulate};
use vbi_scenario::Scenario;

fn main() {
    let path = std::env::args().nth(1).expect("usage: profile_run SCENARIO [DEGREE]");
    let degree: usize = std::env::args().nth(2).map_or(0, |d| d.parse().expect("DEGREE: 0, 1 or 2"));
    let text = std::fs::read_to_string(&path).expect("scenario");
    let scenario = Scenario::parse(&text, &path).expect("valid");
    let fmus = ScenarioFmus::new(&scenario, &text).expect("FMUs");
    let mut sim = fmus.system(false).expect("system");
    let report = simulate(
        &mut sim,
        &mut GaussSeidel { degree, first: 0 },
        scenario.run.step,
        scenario.end_time(),
        &mut [],
        |_| {},
    )
    .expect("runs");
    println!("{} steps in {:.1} ms", report.steps, report.elapsed.as_secs_f64() * 1e3);
}
