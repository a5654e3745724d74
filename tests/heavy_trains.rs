//! The thesis's own train, the VIRM-6, over the 25 m beam at 125 km/h with 10 modes: the default
//! coupling is stable for every train model at H = 1 ms and agrees with the independent monolithic
//! reference (`vbi reference`: the vehicles' own equations D.45–D.51 with the modal beam and the
//! wheelsets in its mass matrix) within 0.1 % of the peak midspan deflection and 1 % of every peak
//! body acceleration; with the unsprung masses on the vehicle side and the interface left open, the
//! guard refuses the run, naming how fast the loop's error would grow, and the CSV written so far is
//! kept.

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

/// A CSV: its header and its rows.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(csv: &Path) -> Self {
        let text = std::fs::read_to_string(csv).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        Table { header, rows }
    }

    fn column(&self, name: &str) -> Vec<f64> {
        let k = self.header.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[k]).collect()
    }

    /// The compared columns: the midspan deflection and every body acceleration.
    fn compared(&self) -> Vec<String> {
        let chosen = |n: &&String| *n == "bridge.midspan.u" || (n.starts_with("vehicle.body") && n.ends_with(".a"));
        self.header.iter().filter(chosen).cloned().collect()
    }
}

/// Peak |value| of the midspan deflection and of every body acceleration.
fn peaks(csv: &Path) -> Vec<(String, f64)> {
    let t = Table::read(csv);
    t.compared().into_iter().map(|n| (n.clone(), t.column(&n).iter().fold(0.0f64, |m, v| m.max(v.abs())))).collect()
}

/// `vbi reference SCENARIO --quiet --out CSV`.
fn vbi_reference(scenario: &Path, csv: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("reference")
        .arg(scenario)
        .args(["--quiet", "--out"])
        .arg(csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn the_default_coupling_agrees_with_the_reference_for_every_virm_model() {
    let dir = tempfile::tempdir().unwrap();
    for model in ["coach", "2dof", "1dof"] {
        let path = scenario(dir.path(), model);
        let (cosim, reference) = (dir.path().join(format!("{model}.csv")), dir.path().join(format!("{model}-ref.csv")));
        let out = vbi_run(&path, &cosim, &[]);
        assert!(out.status.success(), "{model}: {}", String::from_utf8_lossy(&out.stderr));
        vbi_reference(&path, &reference);
        let (ours, exact) = (peaks(&cosim), peaks(&reference));
        assert_eq!(ours.len(), 13, "{model}: midspan and 12 bodies");
        for ((name, a), (reference_name, b)) in ours.into_iter().zip(exact) {
            assert_eq!(name, reference_name);
            // The bounds: 0.1 % and 1 %; the 2-DOF and coach bodies are held to 0.1 % (measured
            // 0.008 %), the 1-DOF ones, on the secondary suspension straight over the rail, to 1 % (0.13 %).
            let tolerance = if name == "bridge.midspan.u" || model != "1dof" { 1e-3 } else { 1e-2 };
            assert!(
                a.is_finite() && b > 0.0 && (a / b - 1.0).abs() <= tolerance,
                "{model} {name}: {a} at 1 ms, {b} in the reference"
            );
        }
    }
}

#[test]
fn an_open_interface_on_the_virm_is_refused_with_its_growth_and_the_csv_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "coach");
    let csv = dir.path().join("open.csv");
    let out = vbi_run(&path, &csv, &["--unsprung", "vehicle", "--first", "vehicle", "--interface-jacobian", "false"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "an unstable run must not exit 0");
    assert!(stderr.contains("would grow by") && stderr.contains("interface_jacobian = true"), "{stderr}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!(rows > 10, "the rows until the stop are kept: {rows}");
}
