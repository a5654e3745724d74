//! A Monte Carlo study of the rail's randomness on this machine: the VIRM-6 coach model over the 2D
//! Kuilenburgse spoorbrug (App. M, modes up to 30 Hz) at 125 km/h, 100 seeds of the calibrated
//! random rail (`scenarios/kuilenburg-measured-ride.toml`'s `[track]`, 300 m of run-in), through the
//! FMUs on all cores. The target is 60 s on this 2-core machine (issue 23).
//!
//! Checked before the figures are printed, for every seed: every recorded column finite, and its
//! smooth-rail part, the run less the rail's part alone (the same seed with gravity 0: the coupled
//! system is linear), equal to the passage on a smooth rail without `[track]` to 1e-9 of each
//! column's peak.
//!
//! Run: `cargo bench --bench monte_carlo`.

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi_cosim::observer::{Observer, Recorder};
use vbi_scenario::Scenario;

const SEEDS: u64 = 100;

/// The default columns of a run from t = 0 (the run-in dropped).
fn passage(fmus: &ScenarioFmus, scenario: &Scenario) -> Vec<Vec<f64>> {
    let mut sim = fmus.system_for(scenario, false).unwrap();
    let mut scheme = scheme_of(&scenario.run, sim.names()).unwrap();
    let names = fmus.default_column_names();
    let columns = ScenarioFmus::columns(&sim, &names).unwrap();
    let mut recorder = Recorder::in_memory(columns, 1);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder];
    let (h, lead) = (scenario.run.step, scenario.lead_in_steps());
    vbi_cosim::simulate_from(&mut sim, scheme.as_mut(), h, lead, scenario.end_time(), &mut observers, |_, _| {})
        .unwrap();
    names
        .iter()
        .map(|n| {
            let mut c = recorder.column(n).unwrap();
            c.drain(..lead);
            assert!(c.iter().all(|v| v.is_finite()), "{n} is not finite");
            c
        })
        .collect()
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let smooth = Scenario::load(&root.join("scenarios/virm6-coach-arch2d.toml")).unwrap();
    let ride = Scenario::load(&root.join("scenarios/kuilenburg-measured-ride.toml")).unwrap();
    let mut rough = smooth.clone();
    rough.track = ride.track.clone();
    let earlier = passage(&ScenarioFmus::new(&smooth).unwrap(), &smooth);
    let fmus = ScenarioFmus::new(&rough).unwrap();
    let with_seed = |seed: u64, gravity: f64| {
        let mut s = rough.clone();
        s.track.as_mut().unwrap().seed = seed;
        s.run.gravity = gravity;
        s
    };
    let started = Instant::now();
    let runs: Vec<Vec<Vec<f64>>> =
        (1..=SEEDS).into_par_iter().map(|seed| passage(&fmus, &with_seed(seed, rough.run.gravity))).collect();
    let seconds = started.elapsed().as_secs_f64();
    let checked = Instant::now();
    let worst = (1..=SEEDS)
        .into_par_iter()
        .map(|seed| {
            let rail = passage(&fmus, &with_seed(seed, 0.0));
            let total = &runs[seed as usize - 1];
            let mut worst = 0.0f64;
            for ((t, r), p) in total.iter().zip(&rail).zip(&earlier) {
                let scale = p.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
                let gap = (0..p.len()).map(|k| (t[k] - r[k] - p[k]).abs()).fold(0.0, f64::max);
                assert!(gap <= 1e-9 * scale, "seed {seed}: the smooth-rail part is {gap:e} off (peak {scale:e})");
                worst = worst.max(gap / scale);
            }
            worst
        })
        .reduce(|| 0.0, f64::max);
    let body: Vec<f64> = runs.iter().map(|r| r[4].iter().fold(0.0f64, |m, v| m.max(v.abs()))).collect();
    println!(
        "{SEEDS} seeds of the VIRM-6 coach over the 2D arch on a random rail ({} steps each): {seconds:.1} s on {} threads (target 60 s); checks {:.1} s, the smooth-rail part within {worst:.1e} of the earlier passage",
        runs[0][0].len() + rough.lead_in_steps() - 1,
        rayon::current_num_threads(),
        checked.elapsed().as_secs_f64()
    );
    let mean = body.iter().sum::<f64>() / body.len() as f64;
    println!(
        "peak |vehicle.body[1].a| over the seeds: mean {mean:.3} m/s², 5 % {:.3}, 95 % {:.3}",
        vbi_comfort::measures::percentile(&body, 5.0),
        vbi_comfort::measures::percentile(&body, 95.0)
    );
    println!("target 60 s: {}", if seconds < 60.0 { "met" } else { "NOT met" });
}
