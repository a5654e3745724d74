//! What the benchmarks share: a passage run in process.

use std::time::Instant;

use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi_cosim::observer::{Observer, Recorder};
use vbi_cosim::simulate;
use vbi_scenario::Scenario;

/// One passage of `scenario` on `fmus` with its own coupling, recording the default columns: seconds,
/// and each column's peak |value| (every one checked finite).
pub fn passage(fmus: &ScenarioFmus, scenario: &Scenario) -> (f64, Vec<(String, f64)>) {
    let start = Instant::now();
    let mut sim = fmus.system(false).unwrap();
    let mut scheme = scheme_of(&scenario.run, sim.names()).unwrap();
    let columns = ScenarioFmus::columns(&sim, &fmus.default_column_names()).unwrap();
    let mut recorder = Recorder::in_memory(columns, 1);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder];
    simulate(&mut sim, scheme.as_mut(), scenario.run.step, scenario.end_time(), &mut observers, |_, _| {}).unwrap();
    recorder.finish().unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    let peaks: Vec<(String, f64)> = recorder.peaks().map(|(n, p)| (n.to_string(), p.value)).collect();
    for (name, value) in &peaks {
        assert!(value.is_finite(), "{name}: {value}");
    }
    (elapsed, peaks)
}
