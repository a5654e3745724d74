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

/// The error of column `name` on the reference's 1 ms rows, relative: (max-norm, RMS-norm), that
/// is max |ours − reference| / max |reference| and ‖ours − reference‖₂ / ‖reference‖₂.
fn errors_against(ours: &Table, reference: &Table, name: &str) -> (f64, f64) {
    let (t, t_reference) = (ours.column("time"), reference.column("time"));
    assert_eq!(t.len(), t_reference.len(), "one row per millisecond in both");
    assert!(t.iter().zip(&t_reference).all(|(a, b)| (a - b).abs() < 1e-9), "the rows' times differ");
    let (a, b) = (ours.column(name), reference.column(name));
    let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let max = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / peak;
    let squares = |v: &mut dyn Iterator<Item = f64>| v.map(|e| e * e).sum::<f64>().sqrt();
    let rms = squares(&mut a.iter().zip(&b).map(|(x, y)| x - y)) / squares(&mut b.iter().copied());
    (max, rms)
}

/// Least-squares slope of log(error) over log(H).
fn order(steps: &[f64], errors: &[f64]) -> f64 {
    let (x, y): (Vec<f64>, Vec<f64>) = steps.iter().zip(errors).map(|(h, e)| (h.ln(), e.ln())).unzip();
    let (mx, my) = (x.iter().sum::<f64>() / x.len() as f64, y.iter().sum::<f64>() / y.len() as f64);
    x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum::<f64>() / x.iter().map(|a| (a - mx).powi(2)).sum::<f64>()
}

/// The default coupling's orders on the VIRM-6 for every train model and extrapolation degree,
/// against the reference at rtol 1e-13 (at its default 1e-10 its own error, 1.7e-8 of the peaks, is
/// as large as the coupling's at H = 0.125 ms and flattens the slopes), over the whole crossing (24
/// wheel entries and exits), for the midspan deflection and every body acceleration: in the RMS norm
/// over the 1 ms rows, degree + 1 ± 0.15; in the max norm, at least degree + 1 − 0.25 (the largest
/// error jumps between peaks from one H to the next).
///
/// The steps are H = 0.25 to 0.03125 ms, the asymptotic range: the 10th mode (478 Hz) has ωH = 3.0
/// at H = 1 ms, and degree 2's pairwise orders there are 2.5–2.6 (RMS) rising to 2.9–3.0 below
/// 0.25 ms; the 1-DOF bodies fall faster than degree + 1 at the coarse steps (pairwise 3.5–4.0).
#[test]
fn the_default_coupling_converges_with_its_order_on_the_virm() {
    let dir = tempfile::tempdir().unwrap();
    let steps: [f64; 4] = [2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5];
    for model in ["coach", "2dof", "1dof"] {
        let path = scenario(dir.path(), model);
        let tight = std::fs::read_to_string(&path).unwrap() + "\n[reference]\nrtol = 1e-13\natol = 1e-18\n";
        std::fs::write(&path, tight).unwrap();
        let reference_csv = dir.path().join(format!("{model}-ref.csv"));
        vbi_reference(&path, &reference_csv);
        let reference = Table::read(&reference_csv);
        let names = reference.compared();
        for degree in 0..=2usize {
            let mut errors = vec![];
            for h in steps {
                let csv = dir.path().join(format!("{model}-{degree}-{h}.csv"));
                let every = ((1e-3 / h).round() as usize).to_string();
                let options = ["--extrapolation", &degree.to_string(), "--step", &h.to_string(), "--every", &every];
                let out = vbi_run(&path, &csv, &options);
                assert!(out.status.success(), "{model} {degree} {h}: {}", String::from_utf8_lossy(&out.stderr));
                let ours = Table::read(&csv);
                errors.push(names.iter().map(|n| errors_against(&ours, &reference, n)).collect::<Vec<_>>());
            }
            let expected = degree as f64 + 1.0;
            for (c, name) in names.iter().enumerate() {
                let max = order(&steps, &errors.iter().map(|e| e[c].0).collect::<Vec<_>>());
                let rms = order(&steps, &errors.iter().map(|e| e[c].1).collect::<Vec<_>>());
                println!("{model}, degree {degree}, {name}: order {rms:.2} (RMS), {max:.2} (max)");
                assert!((rms - expected).abs() <= 0.15, "{model}, degree {degree}, {name}: RMS order {rms:.2}");
                assert!(max >= expected - 0.25, "{model}, degree {degree}, {name}: max-norm order {max:.2}");
            }
        }
    }
}
