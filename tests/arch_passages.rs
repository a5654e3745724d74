//! Passages over the 2D Kuilenburgse spoorbrug (App. M) through both FMUs that the verification
//! report does not hold: the spectra of a passage (the hanger spacing under a wheel, the first
//! natural frequency in the free vibration after the train) and the Bridge FMU's HHT-α against its
//! modal superposition. The passages beside the thesis author's Ansys runs, the mode cut-off and the
//! speed and damping studies are the report's (`vbi verify`, "Reproduction: the VIRM-6 passages").

use std::path::{Path, PathBuf};
use std::process::Command;

const SPEED: f64 = 125.0 / 3.6;

fn scenario(model: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).join(format!("virm6-{model}-arch2d.toml"))
}

/// `vbi run SCENARIO --quiet --out CSV` with more options; the CSV's header and rows.
fn vbi_run(scenario: &Path, dir: &Path, options: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let csv = dir.join("run.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("run")
        .arg(scenario)
        .args(["--quiet", "--out"])
        .arg(&csv)
        .args(options)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let k = header.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r[k]).collect()
}

fn peak(values: &[f64]) -> f64 {
    values.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// App. L.5.2: a wheel passes a hanger every 11.03 m, so the rail under it moves at v / 11.03 m =
/// 3.15 Hz at 125 km/h; that is the largest peak between 2 and 12 Hz of the rail acceleration under
/// the first wheel while it is on the bridge (within the spectrum's resolution, 0.22 Hz).
#[test]
fn the_rail_under_a_wheel_shows_the_hanger_spacing() {
    let dir = tempfile::tempdir().unwrap();
    let (header, rows) = vbi_run(&scenario("1dof"), dir.path(), &["--variables", "bridge.contact[1].a"]);
    let t = column(&header, &rows, "time");
    let a = column(&header, &rows, "bridge.contact[1].a");
    let on: Vec<f64> = t.iter().zip(&a).filter(|(t, _)| **t > 0.0 && **t < 154.42 / SPEED).map(|(_, a)| *a).collect();
    let spectrum = vbi_comfort::spectrum::amplitude(&on, 1e-3);
    let resolution = 1.0 / (on.len() as f64 * 1e-3);
    let (band, values): (Vec<f64>, Vec<f64>) =
        spectrum.frequency.iter().zip(&spectrum.value).filter(|(f, _)| **f > 2.0 && **f < 12.0).unzip();
    let top = band[values.iter().enumerate().max_by(|x, y| x.1.total_cmp(y.1)).unwrap().0];
    let hangers = SPEED / 11.03;
    println!("largest peak in 2-12 Hz: {top:.3} Hz; v / 11.03 m = {hangers:.3} Hz; resolution {resolution:.3} Hz");
    assert!((top - hangers).abs() <= resolution, "{top} Hz against {hangers} Hz");
}

/// After the train has left, the bridge vibrates freely in its modes: the quarter point, where the
/// antisymmetric first mode is largest, rings at the first natural frequency of `vbi modes`.
#[test]
fn the_free_vibration_rings_at_the_first_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scenario("1dof")).unwrap().replace("step = 0.001", "step = 0.001\nend = 40.0");
    let path = dir.path().join("free.toml");
    std::fs::write(&path, text).unwrap();
    let (header, rows) = vbi_run(&path, dir.path(), &["--variables", "bridge.quarter.u"]);
    let t = column(&header, &rows, "time");
    let u = column(&header, &rows, "bridge.quarter.u");
    let free: Vec<f64> = t.iter().zip(&u).filter(|(t, _)| **t > 10.0).map(|(_, u)| *u).collect();
    let spectrum = vbi_comfort::spectrum::amplitude(&free, 1e-3);
    let top = spectrum.peak_above(0.5).unwrap();
    let modes = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["modes"])
        .arg(&path)
        .args(["--count", "1", "--json"])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&modes.stdout).unwrap();
    let first = json["frequencies_hz"][0].as_f64().unwrap();
    let resolution = 1.0 / (free.len() as f64 * 1e-3);
    println!("free vibration peak {top:.3} Hz; first natural frequency {first:.4} Hz; resolution {resolution:.3} Hz");
    assert!((top - first).abs() <= resolution, "{top} against {first}");
}

/// The peaks of a passage: midspan and quarter-span deflection, and the largest body acceleration.
fn passage_peaks(dir: &Path, name: &str, text: &str) -> [f64; 3] {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let (header, rows) = vbi_run(&path, dir, &[]);
    let body = (1..=12).map(|i| peak(&column(&header, &rows, &format!("vehicle.body[{i}].a")))).fold(0.0, f64::max);
    [peak(&column(&header, &rows, "bridge.midspan.u")), peak(&column(&header, &rows, "bridge.quarter.u")), body]
}

/// The Bridge FMU's second method, `integrator = "hht"` (the thesis's α = −0.1, every mode of the
/// full system), against its modal superposition, coupled to the VIRM-6 coaches at 1 ms. On the 2D
/// arch, with the modes up to 150 Hz, all peaks agree within 0.1 %; with 30 Hz (the shipped
/// scenario) the body acceleration is 2 % low: the modes between 30 and 150 Hz that HHT keeps. The 3D
/// arch's comparison (modes to 60 Hz against the shipped `virm6-coach-arch3d-hht.toml`) is the check
/// `cargo bench --bench hht_passage` makes before it times the passage.
#[test]
fn hht_in_the_bridge_fmu_agrees_with_the_modal_passages() {
    let dir = tempfile::tempdir().unwrap();
    let read = |model: &str| {
        std::fs::read_to_string(
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).join(format!("virm6-coach-{model}.toml")),
        )
        .unwrap()
    };
    let hht = |text: &str| text.replace("max_frequency = 30.0", "integrator = \"hht\"");
    let plane = read("arch2d");
    let cases = [(
        "2D, modes to 150 Hz",
        plane.replace("max_frequency = 30.0", "max_frequency = 150.0"),
        hht(&plane),
        [1e-3, 1e-3, 5e-3],
    )];
    println!("case | midspan mm modal / HHT | quarter mm | peak body a m/s²");
    for (name, modal, full, tolerance) in cases {
        let (a, b) = (passage_peaks(dir.path(), "modal", &modal), passage_peaks(dir.path(), "hht", &full));
        println!(
            "{name} | {:.3} / {:.3} | {:.3} / {:.3} | {:.4} / {:.4}",
            a[0] * 1e3,
            b[0] * 1e3,
            a[1] * 1e3,
            b[1] * 1e3,
            a[2],
            b[2]
        );
        for k in 0..3 {
            assert!(b[k] > 0.0 && (b[k] / a[k] - 1.0).abs() < tolerance[k], "{name}, peak {k}: modal {a:?}, HHT {b:?}");
        }
    }
}
