//! The thesis's own train, the VIRM-6, over the 25 m beam at 125 km/h with 10 modes: the default
//! coupling (Gauss–Seidel, vehicle first, degree 1, the interface closed at every communication
//! point with the interface Jacobian) is stable for every train model at H = 1 ms and agrees with the
//! same scheme converged in H (at 0.125 ms); with the interface left open, the guard refuses
//! the run, naming how fast the loop's error would grow, and the CSV written so far is kept.
//!
//! The yardstick is the co-simulation's own limit, not an independent solution: the reference does
//! not solve multi-body vehicles yet (issue 9).

use std::path::{Path, PathBuf};
use std::process::Command;

fn scenario(dir: &Path, model: &str) -> PathBuf {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/virm6-coach-25m.toml")).unwrap();
    let path = dir.join(format!("virm6-{model}.toml"));
    std::fs::write(&path, text.replace("model = \"coach\"", &format!("model = \"{model}\""))).unwrap();
    path
}

/// `vbi run SCENARIO --quiet --out CSV` with more options.
fn vbi_run(scenario: &Path, csv: &Path, options: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("run")
        .arg(scenario)
        .args(["--quiet", "--out"])
        .arg(csv)
        .args(options)
        .output()
        .unwrap()
}

/// Peak |value| of the midspan deflection and of every body acceleration.
fn peaks(csv: &Path) -> Vec<(String, f64)> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    header
        .iter()
        .enumerate()
        .filter(|(_, n)| *n == "bridge.midspan.u" || (n.starts_with("vehicle.body") && n.ends_with(".a")))
        .map(|(i, n)| (n.clone(), rows.iter().map(|r| r[i].abs()).fold(0.0, f64::max)))
        .collect()
}

#[test]
fn the_default_coupling_is_stable_and_converged_for_every_virm_model() {
    let dir = tempfile::tempdir().unwrap();
    for (model, midspan, body) in [("coach", 1e-3, 1e-2), ("2dof", 1e-3, 1e-2), ("1dof", 1e-3, 1e-2)] {
        let path = scenario(dir.path(), model);
        let (coarse, fine) =
            (dir.path().join(format!("{model}-1ms.csv")), dir.path().join(format!("{model}-fine.csv")));
        for (csv, options) in [(&coarse, &[][..]), (&fine, &["--step", "0.000125", "--every", "8"][..])] {
            let out = vbi_run(&path, csv, options);
            assert!(out.status.success(), "{model}: {}", String::from_utf8_lossy(&out.stderr));
        }
        for ((name, a), (_, b)) in peaks(&coarse).into_iter().zip(peaks(&fine)) {
            let tolerance = if name == "bridge.midspan.u" { midspan } else { body };
            assert!(
                a.is_finite() && b > 0.0 && (a / b - 1.0).abs() <= tolerance,
                "{model} {name}: {a} at 1 ms, {b} converged"
            );
        }
    }
}

#[test]
fn an_open_interface_on_the_virm_is_refused_with_its_growth_and_the_csv_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "coach");
    let csv = dir.path().join("open.csv");
    let out = vbi_run(&path, &csv, &["--interface-jacobian", "false"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "an unstable run must not exit 0");
    assert!(stderr.contains("would grow by") && stderr.contains("interface_jacobian = true"), "{stderr}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!(rows > 10, "the rows until the stop are kept: {rows}");
}
