//! Benchmark of the master: its own cost per macro step (two FMUs, 12 contacts, everything but the
//! FMUs' work), the 25 m case at H = 1 ms end to end, the VIRM-6 coach model over the beam at 125 km/h,
//! and the same coupling written with fmpy (`fmpy_peer.py`) in the same run, as a ratio.
//!
//! Each timed run is checked first: its outputs are finite (the VIRM-6 coach model is run with
//! Gauss–Seidel of degree 0, which is stable on it at 1 ms; degree 1 is not, see docs/cosim.md).
//!
//! Run: `cargo bench --bench master_step` (the fmpy peer needs `.venv` from `scripts/test`).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use vbi::coupled::ScenarioFmus;
use vbi_cosim::scheme::{GaussSeidel, Jacobi};
use vbi_cosim::{System, simulate};
use vbi_scenario::Scenario;

const VIRM6: &str = include_str!("../scenarios/virm6-coach-25m.toml");

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Panics unless every connected output of the system is finite now.
fn assert_finite(sim: &mut System) {
    for c in 0..sim.connections().len() {
        assert!(
            sim.latest(c).is_finite(),
            "{} is {} at the end of the run",
            sim.connections()[c].from.name,
            sim.latest(c)
        );
    }
}

/// Seconds of one run of the coupled system, Gauss–Seidel (vehicle first), degree `degree`.
fn run(fmus: &ScenarioFmus, h: f64, end: f64, degree: usize) -> (f64, usize) {
    let mut sim = fmus.system(false).unwrap();
    let start = Instant::now();
    let report = simulate(&mut sim, &mut GaussSeidel::two(degree, 0), h, end, &mut [], |_, _| {}).unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    assert_finite(&mut sim);
    (elapsed, report.steps)
}

/// Seconds spent in the FMU calls alone for `steps` steps of the same exchange pattern (Gauss–Seidel,
/// vehicle first: the values are passed back and forth as the master does, with first differences
/// for derivatives, and none of the master's logic).
fn fmu_work_only(fmus: &ScenarioFmus, h: f64, steps: usize, degree: usize) -> f64 {
    let mut sim = fmus.system(false).unwrap();
    sim.initialize(0.0, None).unwrap();
    let n = fmus.contacts;
    let vr = |k: usize, name: String| {
        if k == 0 { &fmus.vehicle } else { &fmus.bridge }.description.variable(&name).unwrap().value_reference
    };
    let v_out: Vec<u32> =
        (1..=n).flat_map(|i| [vr(0, format!("contact[{i}].x")), vr(0, format!("contact[{i}].force"))]).collect();
    let b_in: Vec<u32> =
        (1..=n).flat_map(|i| [vr(1, format!("contact[{i}].x")), vr(1, format!("contact[{i}].force"))]).collect();
    let b_out: Vec<u32> = (1..=n).flat_map(|i| ["u", "v", "a"].map(|k| vr(1, format!("contact[{i}].{k}")))).collect();
    let v_in: Vec<u32> = (1..=n).flat_map(|i| ["u", "v", "a"].map(|k| vr(0, format!("contact[{i}].{k}")))).collect();
    let (mut to_b, mut to_v) = (vec![0.0; v_out.len()], vec![0.0; b_out.len()]);
    // Derivatives as first differences of the last two samples, so that the FMUs do the same work
    // as under the master's degree-1 polynomials.
    let (mut last_b, mut last_v) = (to_b.clone(), to_v.clone());
    sim.simulator_mut(0).get_real(&v_out, &mut last_b).unwrap();
    let (mut rates_b, mut rates_v) = (to_b.clone(), to_v.clone());
    let orders_b: Vec<i32> = vec![1; b_in.len()];
    let orders_v: Vec<i32> = vec![1; v_in.len()];
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * h;
        sim.simulator_mut(1).get_real(&b_out, &mut to_v).unwrap();
        sim.simulator_mut(0).set_real(&v_in, &to_v).unwrap();
        if degree > 0 && k > 0 {
            for ((r, now), last) in rates_v.iter_mut().zip(&to_v).zip(&last_v) {
                *r = (now - last) / h;
            }
            sim.simulator_mut(0).set_input_derivatives(&v_in, &orders_v, &rates_v).unwrap();
        }
        last_v.copy_from_slice(&to_v);
        sim.simulator_mut(0).do_step(t, h).unwrap();
        sim.simulator_mut(0).get_real(&v_out, &mut to_b).unwrap();
        // The bridge steps second: held at the vehicle's new output (degree 0), or from the value at
        // t towards it (degree 1).
        sim.simulator_mut(1).set_real(&b_in, if degree == 0 { &to_b } else { &last_b }).unwrap();
        if degree > 0 {
            for ((r, now), last) in rates_b.iter_mut().zip(&to_b).zip(&last_b) {
                *r = (now - last) / h;
            }
            sim.simulator_mut(1).set_input_derivatives(&b_in, &orders_b, &rates_b).unwrap();
        }
        last_b.copy_from_slice(&to_b);
        sim.simulator_mut(1).do_step(t, h).unwrap();
    }
    start.elapsed().as_secs_f64()
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::parse(VIRM6, "virm6").unwrap();
    let fmus = ScenarioFmus::new(&scenario).unwrap();
    let (h, end) = (1e-3, scenario.end_time());
    println!("VIRM-6 coach model over the 25 m beam at 125 km/h: 12 contacts, {} steps of 1 ms", (end / h) as usize);
    for degree in [0usize] {
        // Interleaved pairs, so that the machine's changes of speed hit both alike; the overhead is
        // the median of the pairwise differences.
        let steps = (end / h * (1.0 + 1e-12)).floor() as usize;
        let (mut totals, mut fmu_only, mut differences) = (vec![], vec![], vec![]);
        for _ in 0..11 {
            let total = run(&fmus, h, end, degree).0;
            let fmu = fmu_work_only(&fmus, h, steps, degree);
            totals.push(total);
            fmu_only.push(fmu);
            differences.push(total - fmu);
        }
        let (total, fmu) = (median(totals), median(fmu_only));
        println!(
            "  gauss-seidel degree {degree}: {:.1} ms total, {:.0} ns per step; FMU calls alone {:.0} ns; master overhead {:.0} ns per step",
            total * 1e3,
            total / steps as f64 * 1e9,
            fmu / steps as f64 * 1e9,
            median(differences) / steps as f64 * 1e9
        );
    }
    let s1 = Scenario::load(&root.join("scenarios/thesis-e1-single-25m.toml")).unwrap();
    let f1 = ScenarioFmus::new(&s1).unwrap();
    let t: Vec<f64> = (0..7).map(|_| run(&f1, 1e-3, s1.end_time(), 1).0).collect();
    println!("25 m case (App. E.1.3), H = 1 ms, gauss-seidel degree 1, end to end: {:.2} ms", median(t) * 1e3);

    // The same coupling written with fmpy, on the same FMUs.
    let python = std::env::var("VBI_PYTHON").unwrap_or_else(|_| root.join(".venv/bin/python").display().to_string());
    let dir = tempfile::tempdir().unwrap();
    let libraries = vbi::package::fmu_libraries().unwrap();
    let paths: Vec<_> =
        libraries.iter().map(|(id, lib)| vbi::package::package(id, lib, VIRM6, dir.path()).unwrap()).collect();
    let ours = median((0..5).map(|_| run(&fmus, h, end, 0).0).collect());
    let out = Command::new(&python)
        .arg(root.join("benches/fmpy_peer.py"))
        .args([paths[0].to_str().unwrap(), paths[1].to_str().unwrap(), "12", "0.001", &end.to_string()])
        .output();
    match out {
        Ok(o) if o.status.success() => {
            let text = String::from_utf8_lossy(&o.stdout);
            let theirs: f64 = text.split_whitespace().next().unwrap().parse().unwrap();
            println!(
                "fmpy (FMU2Slave, same Gauss-Seidel loop, inputs held): {:.1} ms; vbi {:.1} ms: {:.0}x faster",
                theirs * 1e3,
                ours * 1e3,
                theirs / ours
            );
        }
        _ => println!("fmpy peer not run: make .venv with `scripts/test` (or set VBI_PYTHON)"),
    }
    // fmpy's own co-simulation: simulate_ssp on the .ssp vbi writes (Jacobi, inputs held), against
    // vbi's Jacobi of degree 0, on the 25 m case (Jacobi of degree 0 diverges on the VIRM-6 at 1 ms).
    let ssp = dir.path().join("e1.ssp");
    let (fmus, end) = (f1, s1.end_time());
    fmus.write_ssp(&ssp, end).unwrap();
    // The fastest of several runs on each side: the least disturbed by the machine's other work.
    let ours = (0..9)
        .map(|_| {
            let mut sim = fmus.system(false).unwrap();
            let start = Instant::now();
            simulate(&mut sim, &mut Jacobi { degree: 0 }, h, end, &mut [], |_, _| {}).unwrap();
            let elapsed = start.elapsed().as_secs_f64();
            assert_finite(&mut sim);
            elapsed
        })
        .fold(f64::INFINITY, f64::min);
    let mut theirs = f64::INFINITY;
    for _ in 0..3 {
        let script = root.join("benches/fmpy_ssp_peer.py");
        let out = Command::new(&python).arg(script).args([ssp.to_str().unwrap(), &end.to_string(), "0.001"]).output();
        match out {
            Ok(o) if o.status.success() => {
                theirs =
                    theirs.min(String::from_utf8_lossy(&o.stdout).split_whitespace().next().unwrap().parse().unwrap())
            }
            _ => break,
        }
    }
    if theirs.is_finite() {
        println!(
            "25 m case: fmpy simulate_ssp (Jacobi), fastest of 3: {:.0} ms; vbi jacobi degree 0, fastest of 9: {:.1} ms: {:.0}x faster",
            theirs * 1e3,
            ours * 1e3,
            theirs / ours
        );
    } else {
        println!("fmpy simulate_ssp peer not run");
    }
}
