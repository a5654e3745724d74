//! Start-up, cost per step and cost per recorded row of `vbi run`, for the 25 m case of App. E.1.3
//! (one 1-DOF mass, 900 steps of 1 ms while it is on the span) and the VIRM-6 coach model over the
//! same beam (12 contacts, Gauss–Seidel of degree 0, which is stable there at 1 ms).
//!
//! Before anything is timed, each case is checked: the 25 m run's peak midspan deflection against
//! the reference solution (within 0.1 %), the VIRM-6 run for finite, bounded outputs (the reference
//! does not cover coaches yet).
//!
//! Targets (issue 8): `vbi run` of the 25 m case under 50 ms from process start to exit, start-up
//! under 20 ms, a recorded row under 1 µs.
//!
//! Run: `cargo bench --bench startup`.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use vbi::coupled::{ScenarioFmus, scheme_of};
use vbi_cosim::observer::{Observer, Recorder};
use vbi_cosim::simulate;
use vbi_reference::{peak, solve};
use vbi_scenario::Scenario;
use vbi_verification::scenario_reference::reference_problem;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Wall seconds of `vbi run` from spawn to exit: (fastest, median) of `n` runs after one warm-up.
fn process(args: &[&str], n: usize) -> (f64, f64) {
    let once = || {
        let start = Instant::now();
        let status = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).status().expect("vbi runs");
        assert!(status.success(), "vbi {args:?} failed");
        start.elapsed().as_secs_f64()
    };
    once();
    let t: Vec<f64> = (0..n).map(|_| once()).collect();
    (t.iter().copied().fold(f64::INFINITY, f64::min), median(t))
}

/// An observer that records nothing but asks for a consistent interface at every step: what the
/// master does for any observer that reads values (see `vbi_cosim::communication`).
struct Consistent;

impl Observer for Consistent {
    fn observe(&mut self, _: usize, _: f64, _: &mut vbi_cosim::System) -> vbi_cosim::Result<()> {
        Ok(())
    }
}

/// What one in-process run records.
#[derive(Clone, Copy, PartialEq)]
enum Record {
    Nothing,
    ConsistencyOnly,
    Csv,
}

/// Seconds of one in-process run, recording as asked (to `csv`); and the recorder's peaks.
fn in_process(
    fmus: &ScenarioFmus,
    scenario: &Scenario,
    record: Record,
    csv: &Path,
) -> (f64, usize, Vec<(String, f64)>) {
    let mut sim = fmus.system(false).unwrap();
    let mut scheme = scheme_of(&scenario.run, sim.names()).unwrap();
    let columns = ScenarioFmus::columns(&sim, &fmus.default_column_names()).unwrap();
    let mut recorder = match record {
        Record::Csv => Recorder::to_csv(columns, 1, Box::new(std::fs::File::create(csv).unwrap())).unwrap(),
        _ => Recorder::in_memory(columns, usize::MAX),
    };
    let mut consistent = Consistent;
    let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder];
    if record == Record::ConsistencyOnly {
        observers.push(&mut consistent);
    }
    let start = Instant::now();
    let report =
        simulate(&mut sim, scheme.as_mut(), scenario.run.step, scenario.end_time(), &mut observers, |_, _| {}).unwrap();
    recorder.finish().unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    let peaks = recorder.peaks().map(|(n, p)| (n.to_string(), p.value)).collect();
    (elapsed, report.steps, peaks)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    // A cache of its own, so that the first preparation below is a cold one (the vbi processes
    // started here inherit it).
    // SAFETY: no other thread runs yet.
    unsafe { std::env::set_var("VBI_CACHE_DIR", dir.path().join("cache")) };
    let out = dir.path().join("out.csv");
    let (out_s, e1_path) = (out.to_str().unwrap(), root.join("scenarios/thesis-e1-single-25m.toml"));
    let virm_path = root.join("scenarios/virm6-coach-25m.toml");

    let mut e1 = Scenario::load(&e1_path).unwrap();
    e1.run.end = Some(0.9);
    let mut virm = Scenario::load(&virm_path).unwrap();
    virm.run.coupling = vbi_scenario::Coupling::GaussSeidel;
    virm.run.extrapolation = 0;
    let cases = [("25 m case, 1-DOF mass, 900 steps", &e1), ("VIRM-6 coach model, 12 contacts", &virm)];

    // Checks first.
    let started = Instant::now();
    let fmus_e1 = ScenarioFmus::new(&e1).unwrap();
    let first_prepare = started.elapsed().as_secs_f64();
    let (_, _, peaks) = in_process(&fmus_e1, &e1, Record::Csv, &out);
    let (crossing, options) = reference_problem(&e1).unwrap();
    let reference = peak(&solve(&crossing, &options).unwrap().midspan_u);
    let ours = peaks.iter().find(|(n, _)| n == "bridge.midspan.u").unwrap().1;
    assert!((ours / reference - 1.0).abs() < 1e-3, "25 m case: peak midspan {ours} vs reference {reference}");
    let fmus_virm = ScenarioFmus::new(&virm).unwrap();
    let (_, _, peaks) = in_process(&fmus_virm, &virm, Record::Nothing, &out);
    for (name, value) in &peaks {
        let bound = if name.ends_with(".a") {
            5.0
        } else if name.ends_with(".u") {
            0.05
        } else {
            1e7
        };
        assert!(value.is_finite() && *value < bound, "VIRM-6: peak |{name}| = {value}");
    }
    println!(
        "checked: 25 m peak midspan {ours:.6e} m vs reference {reference:.6e} m; VIRM-6 outputs finite and bounded"
    );
    println!(
        "preparing both FMUs of a new configuration (describe, package, unpack into the cache): {:.0} ms",
        first_prepare * 1e3
    );

    for (name, scenario) in cases {
        let fmus = if std::ptr::eq(scenario, &e1) { &fmus_e1 } else { &fmus_virm };
        let path = if std::ptr::eq(scenario, &e1) { &e1_path } else { &virm_path };
        let p = path.to_str().unwrap();
        let end = scenario.end_time().to_string();
        let mut common = vec!["run", p, "--quiet", "--out", out_s];
        if !std::ptr::eq(scenario, &e1) {
            common.extend(["--coupling", "gauss-seidel", "--extrapolation", "0"]);
        }
        let with_end =
            |e: &str| [common.clone(), vec!["--end", e]].concat().into_iter().map(String::from).collect::<Vec<_>>();
        let (startup_min, startup_med) = process(&with_end("0.001").iter().map(String::as_str).collect::<Vec<_>>(), 15);
        let (run_min, run_med) = process(&with_end(&end).iter().map(String::as_str).collect::<Vec<_>>(), 15);
        let t = Instant::now();
        let opened = ScenarioFmus::new(scenario).unwrap();
        let open_in_process = t.elapsed().as_secs_f64();
        drop(opened);
        let (mut plain, mut consistent, mut recorded, mut steps) = (vec![], vec![], vec![], 0);
        for _ in 0..9 {
            let (a, n, _) = in_process(fmus, scenario, Record::Nothing, &out);
            let (b, _, _) = in_process(fmus, scenario, Record::ConsistencyOnly, &out);
            let (c, _, _) = in_process(fmus, scenario, Record::Csv, &out);
            plain.push(a);
            consistent.push(b);
            recorded.push(c);
            steps = n;
        }
        let (plain, consistent, recorded) = (median(plain), median(consistent), median(recorded));
        let rows = (steps + 1) as f64;
        let (row, sweeps, own) =
            ((recorded - plain) / rows, (consistent - plain) / rows, (recorded - consistent) / rows);
        println!("{name}:");
        println!(
            "  vbi run, process start to exit: {:.1} ms fastest, {:.1} ms median{}",
            run_min * 1e3,
            run_med * 1e3,
            if std::ptr::eq(scenario, &e1) {
                format!(" (target < 50 ms: {})", if run_med < 0.05 { "met" } else { "NOT met" })
            } else {
                String::new()
            }
        );
        println!(
            "  start-up (a run of one step): {:.1} ms fastest, {:.1} ms median (target < 20 ms: {}); opening the cached FMUs in process {:.2} ms",
            startup_min * 1e3,
            startup_med * 1e3,
            if startup_med < 0.02 { "met" } else { "NOT met" },
            open_in_process * 1e3
        );
        println!(
            "  per step, nothing recorded: {:.2} µs; per recorded row ({} columns, CSV): {:.2} µs (target < 1 µs: {})",
            plain / steps as f64 * 1e6,
            fmus.default_column_names().len() + 1,
            row * 1e6,
            if row < 1e-6 { "met" } else { "NOT met" }
        );
        println!(
            "    of which the consistent interface (inputs set to the outputs, feedthrough re-read) {:.2} µs, the recorder itself {:.2} µs",
            sweeps * 1e6,
            own * 1e6
        );
    }
}
