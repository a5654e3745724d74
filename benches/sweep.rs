//! The speed study of the thesis's Fig. 3.18 on this machine: the VIRM-6 coach model at 50–300 km/h
//! in 1 km/h steps (251 runs through the FMUs) over the 2D Kuilenburgse spoorbrug (App. M, modes up
//! to 30 Hz) on all cores, `vbi sweep` end to end. The target is 60 s on this 2-core machine
//! (issue 11).
//!
//! Checked before the figures are printed: every case finite, and the peak midspan deflection at 50,
//! 100 and 150 km/h within 3 % of the thesis author's independent Ansys runs at those speeds
//! (`ansys/par_study_velocity`, HHT on the full 2D model; their bogies are 2-DOF, and the midspan
//! deflection does not depend on the train model: 11.93–11.94 mm for all three at 125 km/h). Above,
//! resonances set in where the coach spacing meets a bridge frequency, and the two models' third
//! frequencies differ (2.75 against 3.12 Hz): at 300 km/h (3.13 Hz a coach) Ansys's midspan rises to
//! 12.7 mm and ours stays at 11.8; printed, not asserted.
//!
//! Run: `cargo bench --bench sweep`.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

const ANSYS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference-data/komen2016/ansys/par_study_velocity");

/// The largest |ub_mid| of an Ansys run (four header lines, comma-separated rows).
fn ansys_midspan(speed: u32) -> f64 {
    let path = Path::new(ANSYS).join(format!("par_study_nv_12_vel_{speed}/0.txt"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(4)
        .filter_map(|l| l.split(',').next()?.trim().parse::<f64>().ok())
        .fold(0.0, |m, v| m.max(v.abs()))
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario_path = root.join("scenarios/virm6-coach-arch2d.toml");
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
    for speed in [50, 100, 150, 300] {
        let reference = ansys_midspan(speed);
        let row = rows.iter().find(|r| r[0].parse::<f64>().unwrap() == speed as f64).unwrap();
        let ours: f64 = row[4].parse().unwrap();
        if speed <= 150 {
            assert!((ours / reference - 1.0).abs() < 0.03, "{speed} km/h: midspan {ours} vs Ansys {reference}");
        }
        println!(
            "  {speed} km/h: peak midspan {ours:.4e} m (Ansys {reference:.4e} m), peak body acceleration {} m/s² at {}",
            row[1], row[3]
        );
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "VIRM-6 coach model over the 2D Kuilenburgse spoorbrug, 50–300 km/h in 1 km/h steps: 251 runs in {elapsed:.1} s on {threads} cores ({:.0} ms per run; target 60 s)",
        elapsed * 1e3 / 251.0
    );
}
