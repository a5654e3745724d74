//! The speed study of the thesis's Fig. 3.18 on this machine: the VIRM-6 coach model at 50–300 km/h
//! in 1 km/h steps (251 runs through the FMUs) on all cores, `vbi sweep` end to end. The target is
//! 60 s on this 2-core machine (issue 11; there on the 2D arch, here on the 25 m beam until the arch
//! models exist).
//!
//! Checked before the figures are printed: every case finite, and the peak midspan deflection at 50,
//! 125 and 300 km/h within 0.2 % of the independent reference solution at that speed.
//!
//! Run: `cargo bench --bench sweep`.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use vbi_reference::{peak, solve};
use vbi_scenario::Scenario;
use vbi_verification::scenario_reference::reference_problem;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario_path = root.join("scenarios/virm6-coach-25m.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let started = Instant::now();
    let run = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args([
            "sweep",
            scenario_path.to_str().unwrap(),
            "--speeds",
            "50:300:1",
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .env("VBI_CACHE_DIR", dir.path().join("cache"))
        .output()
        .unwrap();
    let elapsed = started.elapsed().as_secs_f64();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<Vec<String>> = table.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
    assert_eq!(rows.len(), 251);
    for r in &rows {
        let numbers = r.iter().enumerate().filter(|(i, _)| *i != 3).map(|(_, v)| v.parse::<f64>().unwrap());
        assert!(numbers.clone().all(f64::is_finite), "not finite: {r:?}");
    }
    let base = Scenario::load(&scenario_path).unwrap();
    for speed in [50.0, 125.0, 300.0] {
        let mut s = base.clone();
        s.train.speed_kmh = Some(speed);
        let (crossing, mut options) = reference_problem(&s).unwrap();
        options.step = 1e-3;
        let reference = peak(&solve(&crossing, &options).unwrap().midspan_u);
        let row = rows.iter().find(|r| r[0].parse::<f64>().unwrap() == speed).unwrap();
        let ours: f64 = row[4].parse().unwrap();
        assert!((ours / reference - 1.0).abs() < 2e-3, "{speed} km/h: midspan {ours} vs reference {reference}");
        println!(
            "  {speed} km/h: peak midspan {ours:.6e} m (reference {reference:.6e} m), peak body acceleration {} m/s² at {}",
            row[1], row[3]
        );
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "VIRM-6 coach model over the 25 m beam, 50–300 km/h in 1 km/h steps: 251 runs in {elapsed:.1} s on {threads} cores ({:.0} ms per run; target 60 s)",
        elapsed * 1e3 / 251.0
    );
}
