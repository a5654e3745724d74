//! The VIRM-6 coach passage at 125 km/h over the 3D Kuilenburgse spoorbrug with HHT-α in the Bridge
//! FMU (`scenarios/virm6-coach-arch3d-hht.toml`: the full system's 5093 degrees of freedom, α = −0.1,
//! 1 ms), through both FMUs (issue 22, item 7).
//!
//! Checked before the figure is printed: every output finite, and the passage's peaks agree with the
//! independent method, the modal superposition with every mode up to 60 Hz (midspan 0.2 %, quarter
//! span 0.5 %, body acceleration 2 %; measured 0.03, 0.18 and 1.1 %).
//!
//! Target: at most 3 s for the passage on this 2-core machine (the first one, which builds and
//! factorises the system, is shown beside).
//!
//! Run: `cargo bench --bench hht_passage`.

use std::path::Path;
mod common;

use common::passage;
use vbi::coupled::ScenarioFmus;
use vbi_scenario::Scenario;

/// One passage in process: seconds, and the peaks of midspan, quarter span and the largest body
/// acceleration.
fn peaks(fmus: &ScenarioFmus, scenario: &Scenario) -> (f64, [f64; 3]) {
    let (elapsed, peaks) = passage(fmus, scenario);
    let peak = |name: &str| peaks.iter().find(|(n, _)| n == name).map_or(f64::NAN, |p| p.1);
    let body = (1..=scenario.contact_count()).map(|c| peak(&format!("vehicle.body[{c}].a"))).fold(0.0, f64::max);
    (elapsed, [peak("bridge.midspan.u"), peak("bridge.quarter.u"), body])
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    // SAFETY: no other thread runs yet.
    unsafe { std::env::set_var("VBI_CACHE_DIR", dir.path().join("cache")) };
    let hht = Scenario::load(&root.join("scenarios/virm6-coach-arch3d-hht.toml")).unwrap();
    let fmus = ScenarioFmus::new(&hht).unwrap();
    let (first, ours) = peaks(&fmus, &hht);
    let mut modal = Scenario::load(&root.join("scenarios/virm6-coach-arch3d.toml")).unwrap();
    modal.bridge.max_frequency = Some(60.0);
    let (_, theirs) = peaks(&ScenarioFmus::new(&modal).unwrap(), &modal);
    for (k, (what, allowed)) in
        [("midspan", 2e-3), ("quarter span", 5e-3), ("body acceleration", 2e-2)].iter().enumerate()
    {
        let off = (ours[k] / theirs[k] - 1.0).abs();
        assert!(off <= *allowed, "{what}: HHT {} against modal {} ({off:.2e} apart)", ours[k], theirs[k]);
    }
    println!(
        "checked against the modal superposition to 60 Hz: midspan {:.3} / {:.3} mm, quarter {:.3} / {:.3} mm, body {:.4} / {:.4} m/s²",
        ours[0] * 1e3,
        theirs[0] * 1e3,
        ours[1] * 1e3,
        theirs[1] * 1e3,
        ours[2],
        theirs[2]
    );
    let timed: Vec<f64> = (0..3).map(|_| passage(&fmus, &hht).0).collect();
    let best = timed.iter().copied().fold(f64::INFINITY, f64::min);
    let steps = (hht.end_time() / hht.run.step).ceil();
    println!(
        "VIRM-6 coach passage at 125 km/h over the 3D arch by HHT-α ({steps} steps of {} ms): {best:.2} s, the fastest of three (first, building the system: {first:.2} s; target 3 s)",
        hht.run.step * 1e3
    );
}
