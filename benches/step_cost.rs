//! Cost per macro step of the default coupling (Gauss–Seidel, bridge first, degree 1, the unsprung
//! masses on the bridge side) on the VIRM-6 coach model at H = 2, 1, 0.5, 0.25 and 0.1 ms, and, on
//! the .ssp of the same systems, the peers ecos (C++, `ecospy`) and fmpy's simulate_ssp.
//!
//! Every timed run is checked first: finite, and its peak midspan deflection (sampled every 8 ms)
//! within 0.2 % (VIRM-6; a step where it is not is reported, not timed) or 1 % (peers, and the 25 m
//! case) of the independent reference solution; a peer run that fails its check is reported, not
//! timed against.
//!
//! Run: `cargo bench --bench step_cost` (the peers need `.venv` from `scripts/test` with ecospy and
//! tbb: `.venv/bin/pip install ecospy tbb`).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::simulate;
use vbi_reference::{peak, solve};
use vbi_scenario::Scenario;
use vbi_verification::scenario_reference::reference_problem;

/// (fastest seconds per step of `runs`, steps, peak |midspan| sampled every 8 ms).
fn ours(fmus: &ScenarioFmus, scenario: &Scenario, h: f64, runs: usize) -> (f64, usize, f64) {
    let (mut best, mut steps, mut top) = (f64::INFINITY, 0, 0.0);
    for _ in 0..runs {
        let mut sim = fmus.system(false).unwrap();
        let mut scheme = scheme_of(&scenario.run, sim.names()).unwrap();
        let every = ((0.008 / h).round() as usize).max(1);
        let mut recorder = Recorder::in_memory(vec![Column::of(&sim, "bridge.midspan.u").unwrap()], every);
        let start = Instant::now();
        let report =
            simulate(&mut sim, scheme.as_mut(), h, scenario.end_time(), &mut [&mut recorder], |_, _| {}).unwrap();
        best = best.min(start.elapsed().as_secs_f64() / report.steps as f64);
        steps = report.steps;
        top = recorder.rows().map(|r| r[1].abs()).fold(0.0, f64::max);
        assert!(top.is_finite(), "not finite at H = {h}");
    }
    (best, steps, top)
}

/// The peer's (seconds per step, peak) from its script, or why not.
fn peer(python: &str, script: &Path, ssp: &Path, end: f64, h: f64) -> Result<(f64, f64), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new(python)
        .arg(script)
        .args([ssp.to_str().unwrap(), &end.to_string(), &h.to_string()])
        .env("LD_LIBRARY_PATH", root.join(".venv/lib"))
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("failed").to_string());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let v: Vec<f64> = text.split_whitespace().filter_map(|x| x.parse().ok()).collect();
    let steps = (end / h).round();
    Ok((v[0] / steps, *v.get(1).unwrap_or(&f64::NAN)))
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var("VBI_PYTHON").unwrap_or_else(|_| root.join(".venv/bin/python").display().to_string());
    let dir = tempfile::tempdir().unwrap();

    let virm = Scenario::load(&root.join("scenarios/virm6-coach-25m.toml")).unwrap();
    println!("VIRM-6 coach model, 12 contacts, {}:", {
        let f = ScenarioFmus::new(&virm).unwrap();
        let s = f.system(false).unwrap();
        scheme_of(&virm.run, s.names()).unwrap().name()
    });
    let steps_h = [2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4];
    let mut rows = Vec::new();
    for &h in &steps_h {
        let mut s = virm.clone();
        s.run.step = h;
        let fmus = ScenarioFmus::new(&s).unwrap();
        rows.push((h, ours(&fmus, &s, h, 3)));
    }
    let reference_peak = |scenario: &Scenario| {
        let (crossing, mut options) = reference_problem(scenario).unwrap();
        options.step = 0.008;
        peak(&solve(&crossing, &options).unwrap().midspan_u)
    };
    let finest = reference_peak(&virm);
    println!("  reference: peak midspan {finest:.6e} m");
    let mut costs = Vec::new();
    for (h, (cost, steps, top)) in &rows {
        if (top / finest - 1.0).abs() < 2e-3 {
            println!(
                "  H = {:>5.2} ms: {steps:>6} steps, {:.2} µs per step; peak midspan {top:.6e} m",
                h * 1e3,
                cost * 1e6
            );
            costs.push(*cost);
        } else {
            println!(
                "  H = {:>5.2} ms: peak midspan {top:.3e} m against the reference's {finest:.6e} m: not timed",
                h * 1e3
            );
        }
    }
    assert_eq!(costs.len(), steps_h.len(), "every step agrees with the reference");
    let spread = costs.iter().copied().fold(0.0, f64::max) / costs.iter().copied().fold(f64::INFINITY, f64::min);
    println!("  largest / smallest cost per step: {spread:.2} (target within 1.5)");

    // The peers on the .ssp of the same systems.
    let e1 = Scenario::load(&root.join("scenarios/thesis-e1-single-25m.toml")).unwrap();
    for (name, scenario) in [("25 m case (App. E.1.3)", &e1), ("VIRM-6 coach model", &virm)] {
        let fmus = ScenarioFmus::new(scenario).unwrap();
        let h = scenario.run.step;
        let (cost, _, top) = ours(&fmus, scenario, h, 5);
        let yardstick = reference_peak(scenario);
        assert!((top / yardstick - 1.0).abs() < 1e-2, "{name}: ours {top} vs reference {yardstick}");
        let ssp = dir.path().join("system.ssp");
        fmus.write_ssp(&ssp, scenario.end_time()).unwrap();
        println!("{name}, H = {} ms: vbi {:.2} µs per step (peak midspan {top:.6e} m)", h * 1e3, cost * 1e6);
        for (peer_name, script) in [("ecos", "benches/ecos_peer.py"), ("fmpy simulate_ssp", "benches/fmpy_ssp_peer.py")]
        {
            match peer(&python, &root.join(script), &ssp, scenario.end_time(), h) {
                Ok((theirs, their_peak)) if their_peak.is_nan() || (their_peak / yardstick - 1.0).abs() < 1e-2 => {
                    println!(
                        "  {peer_name}: {:.2} µs per step{}: vbi is {:.1}× faster",
                        theirs * 1e6,
                        if their_peak.is_nan() { String::new() } else { format!(" (peak midspan {their_peak:.6e} m)") },
                        theirs / cost
                    )
                }
                Ok((theirs, their_peak)) => println!(
                    "  {peer_name}: {:.2} µs per step, but its peak midspan {their_peak:.3e} m is not the physics (reference {yardstick:.6e} m): not compared",
                    theirs * 1e6
                ),
                Err(e) => println!("  {peer_name}: not run ({e})"),
            }
        }
    }
}
