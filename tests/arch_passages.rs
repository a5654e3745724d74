//! The VIRM-6 at 125 km/h over the 2D Kuilenburgse spoorbrug (App. M) through both FMUs, with each
//! train model, beside the thesis author's Ansys runs (`ansys/2d_arch_nv_12_*`, HHT at 6.35 ms with
//! 50 girder elements a panel); and the spectra of a passage: the hanger spacing under a wheel and the
//! first natural frequency in the free vibration after the train.
//!
//! What agrees and what does not (the reasons in README, "The tied-arch bridges"):
//! - the midspan deflection, 11.9 mm against Ansys's 12.0 mm, within 1 %;
//! - the peak body accelerations of the 1-DOF and 2-DOF bogies, within 4 % and 7 %;
//! - the quarter-span deflection is 21.5 mm against 17.4–17.6 mm: our model is softer in the
//!   antisymmetric mode (1.14 against the thesis's 1.38 Hz), as the thesis's own hand calculation and
//!   its 3D model are (L.3.3: 19 and 25 mm on the two main girders);
//! - the full coach's body accelerations are 0.20 m/s² against Ansys's 0.44: Ansys's coach (a massless
//!   beam of I = 10000 m⁴ carrying point masses, App. L.4.3, its accelerations second differences of
//!   displacements at 6.35 ms) gives 2.4 times its own 2-DOF bogies; ours, a rigid body in bounce and
//!   pitch, gives about the same as the bogies.

use std::path::{Path, PathBuf};
use std::process::Command;

const ANSYS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference-data/komen2016/ansys");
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

/// An Ansys result file's columns (four header lines, comma-separated rows with a trailing comma).
fn ansys(run: &str, file: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(Path::new(ANSYS).join(run).join(file)).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(4)
        .map(|l| l.split(',').filter(|v| !v.trim().is_empty()).map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    let width = rows.iter().map(Vec::len).max().unwrap_or(0);
    (0..width).map(|c| rows.iter().filter_map(|r| r.get(c).copied()).collect()).collect()
}

#[test]
fn virm6_passages_beside_the_thesis_ansys_runs() {
    let dir = tempfile::tempdir().unwrap();
    println!("model  | midspan mm (Ansys) | quarter mm (Ansys) | peak body a m/s² (Ansys)");
    for (model, run) in
        [("1dof", "2d_arch_nv_12_1dofs"), ("2dof", "2d_arch_nv_12_2dofs"), ("coach", "2d_arch_nv_12_full_coach")]
    {
        let (header, rows) = vbi_run(&scenario(model), dir.path(), &[]);
        let midspan = peak(&column(&header, &rows, "bridge.midspan.u"));
        let quarter = peak(&column(&header, &rows, "bridge.quarter.u"));
        let bodies: Vec<f64> =
            (1..=12).map(|i| peak(&column(&header, &rows, &format!("vehicle.body[{i}].a")))).collect();
        let body = peak(&bodies);
        let deflections = ansys(run, "0.txt");
        let (a_mid, a_quarter) = (peak(&deflections[0]), peak(&deflections[1]));
        let a_body = peak(&ansys(run, "3.txt").iter().map(|c| peak(c)).collect::<Vec<_>>());
        println!(
            "{model:6} | {:.2} ({:.2}) | {:.2} ({:.2}) | {body:.3} ({a_body:.3})",
            midspan * 1e3,
            a_mid * 1e3,
            quarter * 1e3,
            a_quarter * 1e3
        );
        assert!((midspan / a_mid - 1.0).abs() < 0.03, "{model}: midspan {midspan} against Ansys {a_mid}");
        if model != "coach" {
            assert!((body / a_body - 1.0).abs() < 0.10, "{model}: body {body} against Ansys {a_body}");
        }
        assert!(bodies.iter().all(|a| a.is_finite() && *a > 0.0));
    }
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

/// The thesis's Fig. 3.18 on the model that matches its own (2D arch, twelve 2-DOF bogies): the peak
/// acceleration above the 12th bogie against speed, from `vbi sweep` at 50–300 km/h, beside the
/// author's Ansys runs at 50, 100, 120, 150, 160, 200, 250 and 300 km/h
/// (`ansys/par_study_velocity`). Both grow with speed through resonance peaks (Pearson correlation
/// 0.80 over the eight speeds); ours peak at lower speeds (110–120 against 150–160 km/h) because
/// our first frequency is lower (1.14 against 1.38 Hz; resonance speeds v = f d / i scale with f),
/// and higher where a resonance meets a bogie spacing (250 km/h: 0.52 against 0.23 m/s²).
#[test]
fn the_speed_study_has_the_shape_of_fig_3_18() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let run = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .arg("sweep")
        .arg(scenario("2dof"))
        .args(["--speeds", "50:300:10", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let body12 = header.iter().position(|h| *h == "vehicle.body[12].a.peak").unwrap();
    let ours: Vec<(f64, f64)> = lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[0].parse().unwrap(), v[body12].parse().unwrap())
        })
        .collect();
    let speeds = [50.0, 100.0, 120.0, 150.0, 160.0, 200.0, 250.0, 300.0];
    let (mut x, mut y) = (Vec::new(), Vec::new());
    println!("km/h | ours m/s² | Ansys m/s²");
    for v in speeds {
        let theirs = peak(&ansys(&format!("par_study_velocity/par_study_nv_12_vel_{v}"), "3.txt")[11]);
        let mine = ours.iter().find(|(s, _)| *s == v).unwrap().1;
        println!("{v:5} | {mine:.3} | {theirs:.3}");
        x.push(mine);
        y.push(theirs);
    }
    use vbi_verification::report::{correlation, mean};
    let r = correlation(&x, &y);
    println!("Pearson correlation over the eight speeds: {r:.3}");
    assert!(r > 0.7, "correlation {r}");
    // Both grow with speed: the fast half's mean is more than twice the slow half's.
    for (name, series) in [("ours", &x), ("Ansys", &y)] {
        assert!(mean(&series[5..]) > 2.0 * mean(&series[..3]), "{name}: {series:?}");
    }
    assert!(ours.iter().all(|(_, a)| a.is_finite() && *a > 0.0));
}

/// The VIRM-6 over the 3D model (App. N, modes up to 30 Hz that move the track) beside the thesis
/// author's Ansys runs (`ansys/3d_arch_nv_12_*`). Our deflections are on the track line (the
/// longitudinal girder at z = 7.15 m); Ansys's `ub_mid` is the main girder at z = 0, the side away
/// from the track, which deflects 8 mm against 16 mm on the other side (L.3.3): the track line lies
/// between them. The 2-DOF bogies' peak body acceleration is 13 % above Ansys's (0.229 against
/// 0.203 m/s²); with modes only up to 10 Hz it is 0.200, so the difference lies in the modes
/// between 10 and 30 Hz (the longitudinal girders' local bending between cross girders), which the
/// thesis's HHT with γ = 0.1 at its 6.35 ms steps (App. L.4) damps numerically and we keep.
/// Ansys's 1-DOF and coach runs on the 3D model peak at 0.79 and 1.71 m/s², four and eight times
/// its 2-DOF run, which the thesis attributes to numerical noise of its acceleration
/// post-processing (L.2, L.4); ours give 0.21 and 0.21. The thesis's "3D up to 40 % more than 2D":
/// ours are 7–20 % more (1-DOF 1.20, 2-DOF 1.16, coach 1.07; Ansys's own 2-DOF runs 1.10).
#[test]
fn virm6_passages_over_the_3d_model_beside_the_thesis_ansys_runs() {
    let dir = tempfile::tempdir().unwrap();
    println!("model  | track midspan mm (Ansys z = 0) | peak body a m/s² 3D (Ansys 3D) | ours 3D / 2D");
    for (model, run) in
        [("1dof", "3d_arch_nv_12_1dofs"), ("2dof", "3d_arch_nv_12_2dofs"), ("coach", "3d_arch_nv_12_full_coach")]
    {
        let body_peak = |header: &[String], rows: &[Vec<f64>]| {
            peak(&(1..=12).map(|i| peak(&column(header, rows, &format!("vehicle.body[{i}].a")))).collect::<Vec<_>>())
        };
        let three =
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).join(format!("virm6-{model}-arch3d.toml"));
        let (header, rows) = vbi_run(&three, dir.path(), &[]);
        let (midspan, body) = (peak(&column(&header, &rows, "bridge.midspan.u")), body_peak(&header, &rows));
        let (header2, rows2) = vbi_run(&scenario(model), dir.path(), &[]);
        let body2 = body_peak(&header2, &rows2);
        let a_mid = peak(&ansys(run, "0.txt")[0]);
        let a_body = peak(&ansys(run, "3.txt").iter().map(|c| peak(c)).collect::<Vec<_>>());
        println!(
            "{model:6} | {:.2} ({:.2}) | {body:.3} ({a_body:.3}) | {:.3}",
            midspan * 1e3,
            a_mid * 1e3,
            body / body2
        );
        assert!(midspan > a_mid && midspan < 0.016, "{model}: track-line midspan {midspan}");
        if model == "2dof" {
            // 13 % above (see above): bracketed, so that a change either way shows.
            assert!((1.10..1.16).contains(&(body / a_body)), "{model}: body {body} against Ansys {a_body}");
        }
        assert!(body.is_finite() && body > body2 && body < 1.4 * body2, "{model}: 3D {body}, 2D {body2}");
    }
}

/// The thesis's Fig. 3.20 (2D arch, 2-DOF bogies): "especially the secondary suspension damping has
/// a significant influence". Without secondary damping the peak body acceleration is 2.9 times that
/// with the preset's 25 %; without primary damping 1.13 times (`vbi sweep … --secondary-damping
/// 0:0.25:0.05` prints the whole curve).
#[test]
fn the_secondary_damping_governs_as_in_fig_3_20() {
    let dir = tempfile::tempdir().unwrap();
    let ratio = |option: &str| {
        let out = dir.path().join(option);
        let run = Command::new(env!("CARGO_BIN_EXE_vbi"))
            .arg("sweep")
            .arg(scenario("2dof"))
            .args([option, "0:0.25:0.25", "--quiet", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
        let peaks: Vec<f64> = text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
        peaks[0] / peaks[1]
    };
    let (secondary, primary) = (ratio("--secondary-damping"), ratio("--primary-damping"));
    println!("peak without / with 25 % damping: secondary {secondary:.3}, primary {primary:.3}");
    assert!(secondary > 2.0 && primary > 1.0 && primary < 1.3, "secondary {secondary}, primary {primary}");
}

/// The mode cut-off study of the 3D passage (issue 10): the VIRM-6 with 2-DOF bogies over the 3D
/// arch with every mode up to 15, 30 and 60 Hz (511, 779 and 1099 modes). The deflections converge
/// by 30 Hz (within 1 % of 60 Hz's), the peak body acceleration within 2 %; the bridge's own
/// midspan acceleration does not converge: it is made of the local modes up to the cut-off.
#[test]
fn the_3d_passage_peaks_converge_with_the_mode_cut_off() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).join("virm6-2dof-arch3d.toml"),
    )
    .unwrap();
    println!("cut-off Hz | midspan mm | quarter mm | peak body a m/s² | midspan a m/s²");
    let rows: Vec<[f64; 5]> = [15.0, 30.0, 60.0]
        .iter()
        .map(|&f| {
            let path = dir.path().join(format!("cut-off-{f}.toml"));
            std::fs::write(&path, base.replace("max_frequency = 30.0", &format!("max_frequency = {f:.1}"))).unwrap();
            let (header, rows) = vbi_run(&path, dir.path(), &[]);
            let body = peak(
                &(1..=12).map(|i| peak(&column(&header, &rows, &format!("vehicle.body[{i}].a")))).collect::<Vec<_>>(),
            );
            let row = [
                f,
                peak(&column(&header, &rows, "bridge.midspan.u")),
                peak(&column(&header, &rows, "bridge.quarter.u")),
                body,
                peak(&column(&header, &rows, "bridge.midspan.a")),
            ];
            println!("{f:>10} | {:.3} | {:.3} | {:.4} | {:.3}", row[1] * 1e3, row[2] * 1e3, row[3], row[4]);
            row
        })
        .collect();
    let change = |k: usize, a: usize| (rows[a][k] / rows[2][k] - 1.0).abs();
    assert!(
        change(1, 1) < 0.01 && change(2, 1) < 0.01,
        "deflections at 30 Hz: {:?} against 60 Hz {:?}",
        rows[1],
        rows[2]
    );
    assert!(change(3, 1) < 0.02, "body acceleration at 30 Hz {} against 60 Hz {}", rows[1][3], rows[2][3]);
    // 15 Hz still misses the girders' local bending: the midspan deflection is over 5 % short.
    assert!(rows[0][1] < 0.95 * rows[2][1], "15 Hz midspan {} against 60 Hz {}", rows[0][1], rows[2][1]);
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
/// scenario) the body acceleration is 2 % low: the modes between 30 and 150 Hz that HHT keeps. On the
/// 3D arch (modes to 60 Hz; HHT from the shipped `virm6-coach-arch3d-hht.toml`): the midspan within
/// 0.2 %, the quarter span within 0.5 %, the body acceleration within 2 % (measured 0.03, 0.18 and
/// 1.1 %; with the shipped 30 Hz the modal peaks are 0.6, 0.9 and 3.4 % lower).
#[test]
fn hht_in_the_bridge_fmu_agrees_with_the_modal_passages() {
    let dir = tempfile::tempdir().unwrap();
    let read = |model: &str| {
        std::fs::read_to_string(
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).join(format!("virm6-coach-{model}.toml")),
        )
        .unwrap()
    };
    let hht = |text: &str| text.replace("max_frequency = 30.0", "max_frequency = 30.0\nintegrator = \"hht\"");
    let (plane, space) = (read("arch2d"), read("arch3d"));
    let cases = [
        (
            "2D, modes to 150 Hz",
            plane.replace("max_frequency = 30.0", "max_frequency = 150.0"),
            hht(&plane),
            [1e-3, 1e-3, 5e-3],
        ),
        (
            "3D, modes to 60 Hz",
            space.replace("max_frequency = 30.0", "max_frequency = 60.0"),
            read("arch3d-hht"),
            [2e-3, 5e-3, 2e-2],
        ),
    ];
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
