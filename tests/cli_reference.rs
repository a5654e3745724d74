//! End-to-end: the `vbi` binary's reference, modes and demo subcommands, and its refusal of bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn vbi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, rows)
}

#[test]
fn reference_writes_the_contract_columns_one_row_per_step() {
    let out = scratch("reference").join("e1.csv");
    let run = vbi(&["reference", "scenarios/thesis-e1-single-25m.toml", "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = read_csv(&out);
    for column in ["time", "bridge.midspan.u", "bridge.quarter.u", "vehicle.body[1].u", "vehicle.body[1].a"] {
        assert!(header.iter().any(|h| h == column), "missing {column} in {header:?}");
    }
    assert_eq!(header[0], "time");
    assert_eq!(rows.len(), 1801);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k as f64 * 0.001);
    }
    // The midspan deflects downwards (upward positive) by about 2.4 mm under the 56 kN bogie.
    let mid = header.iter().position(|h| h == "bridge.midspan.u").unwrap();
    let lowest = rows.iter().map(|r| r[mid]).fold(f64::INFINITY, f64::min);
    assert!((-2.45e-3..-2.35e-3).contains(&lowest), "{lowest}");
    let summary = String::from_utf8_lossy(&run.stdout);
    assert!(summary.contains("peak midspan deflection") && summary.contains("energy balance"), "{summary}");
}

#[test]
fn the_same_scenario_gives_the_same_bytes() {
    let dir = scratch("reproducible");
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    for p in [&a, &b] {
        assert!(
            vbi(&["reference", "scenarios/thesis-k2-two-25m.toml", "--quiet", "--out", p.to_str().unwrap()])
                .status
                .success()
        );
    }
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn csv_goes_to_standard_output_without_out() {
    let run = vbi(&["reference", "scenarios/thesis-e1-single-25m.toml", "--quiet"]);
    assert!(run.status.success());
    let text = String::from_utf8(run.stdout).unwrap();
    assert!(text.starts_with("time,bridge.midspan.u,"));
    assert_eq!(text.lines().count(), 1802);
}

fn refused(scenario: &str, key: &str) {
    let path = scratch("bad").join(format!("{}.toml", key.replace(['[', ']', '.'], "_")));
    std::fs::write(&path, scenario).unwrap();
    let run = vbi(&["reference", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "accepted a scenario with a bad {key}");
    assert!(stderr.contains(key) && stderr.starts_with("error:"), "stderr does not name {key}: {stderr}");
    assert!(run.stdout.is_empty(), "wrote output for a refused scenario");
}

const GOOD: &str = "[bridge]\nlength = 25.0\nEI = 8.3e9\nmass_per_length = 2303.0\n[train]\nspeed = 27.78\n\
                    [[train.vehicle]]\nmass = 5750.0\nstiffness = 1.595e6\n";

#[test]
fn bad_scenarios_are_refused_naming_the_key() {
    refused(&GOOD.replace("mass = 5750.0", "mass = -1.0"), "train.vehicle[1].mass");
    refused(&GOOD.replace("length = 25.0", "length = 0.0"), "bridge.length");
    refused(&GOOD.replace("[train]", "modes = 0\n[train]"), "bridge.modes");
    refused(&GOOD.replace("EI = 8.3e9", "EI = 8.3e9\nstiffnes = 3.0"), "stiffnes");
}

#[test]
fn a_missing_file_is_an_error() {
    let run = vbi(&["reference", "no/such/scenario.toml"]);
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("no/such/scenario.toml"));
}

#[test]
fn modes_are_ascending_and_start_at_the_first_bending_frequency() {
    let run = vbi(&["modes", "scenarios/thesis-e1-single-25m.toml", "--count", "5", "--json"]);
    assert!(run.status.success());
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let f: Vec<f64> = v["frequencies_hz"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(f.len(), 5);
    assert!((f[0] - 4.778).abs() < 1e-3, "{f:?}");
    for n in 1..5 {
        assert!((f[n] / f[0] - ((n + 1) * (n + 1)) as f64).abs() < 1e-9, "f_n = n² f_1");
    }
    // Effective masses 8/π² = 81 % of the beam's 57 575 kg for the first, none for the even modes.
    let m: Vec<f64> = v["effective_vertical_mass_kg"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((m[0] / (8.0 / std::f64::consts::PI.powi(2) * 2303.0 * 25.0) - 1.0).abs() < 1e-12 && m[1] == 0.0, "{m:?}");
    assert!(v["kinds"].as_array().unwrap().iter().all(|k| k == "vertical"));
}

/// The tied arches' modes as `vbi modes` prints them: the 2D model's are its plane frame's (the
/// command reports the library's eigensolution, to rounding), its symmetric second mode is the
/// thesis's 1.91 Hz (Ansys 2D, App. M.4; 0.5 %, the thesis's two digits), and the 3D model (App. N,
/// another frame, solved by spectrum slicing) sways laterally first and then has the 2D model's
/// first vertical mode (0.5 %: two meshes of the same bridge).
#[test]
fn modes_of_the_arches_come_from_their_frame_models() {
    let dir = scratch("arch-modes");
    let path = dir.join("arch2d.toml");
    let scenario = "[bridge]\nmodel = \"arch2d\"\n[train]\nspeed_kmh = 125.0\nmodel = \"coach\"\npreset = \"virm6\"\n";
    std::fs::write(&path, scenario).unwrap();
    let printed = |count: &str| -> (Vec<f64>, serde_json::Value) {
        let run = vbi(&["modes", path.to_str().unwrap(), "--count", count, "--json"]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
        (v["frequencies_hz"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect(), v)
    };
    let (f, v) = printed("3");
    let (frame, _) = vbi_structure::arch::frame_of(vbi_structure::arch::Arch::Plane);
    let library = frame.modes(3, None).unwrap().frequencies();
    for (ours, model) in f.iter().zip(&library) {
        assert!((ours / model - 1.0).abs() < 1e-12, "printed {f:?}, the frame's {library:?}");
    }
    assert!((f[1] / 1.91 - 1.0).abs() < 5e-3, "the symmetric mode {} Hz against the thesis's 1.91 Hz", f[1]);
    // The antisymmetric first mode moves almost no net vertical mass (0.1 % of the bridge: the
    // supports are not symmetric in x); the symmetric second moves half of it.
    let m: Vec<f64> = v["effective_vertical_mass_kg"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(m[0] < 0.01 * m[1] && m[1] > 0.3 * 2_464_266.0 && m[1] < 2_464_266.0, "{m:?}");
    std::fs::write(&path, scenario.replace("arch2d", "arch3d")).unwrap();
    let (f3, v3) = printed("2");
    assert_eq!((v3["kinds"][0].as_str(), v3["kinds"][1].as_str()), (Some("lateral"), Some("vertical")), "{v3}");
    assert!((f3[1] / f[0] - 1.0).abs() < 5e-3, "3D {f3:?} against 2D {f:?}");
}

#[test]
fn demo_runs_with_nothing_prepared() {
    let dir = scratch("demo");
    let run = vbi(&["demo", "--out", dir.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = read_csv(&dir.join("reference.csv"));
    assert_eq!((header[0].as_str(), rows.len()), ("time", 1801));
    assert!(dir.join("scenario.toml").exists());
    assert!(dir.join("Vehicle.fmu").exists() && dir.join("Bridge.fmu").exists());
    // The co-simulation of the demo is within 1e-6 of the reference's 2.4 mm peak.
    let (header, cosim) = read_csv(&dir.join("cosim.csv"));
    let (_, reference) = read_csv(&dir.join("reference.csv"));
    let k = header.iter().position(|h| h == "bridge.midspan.u").unwrap();
    assert_eq!(cosim.len(), reference.len());
    let worst = cosim.iter().zip(&reference).map(|(a, b)| (a[k] - b[1]).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-6, "co-simulation vs reference: {worst:e}");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("co-simulation through the FMUs"));
    // The main job: the VIRM-6's comfort per coach, and its report.
    assert_eq!(stdout.matches("not uncomfortable").count(), 6, "a verdict per coach: {stdout}");
    let page = std::fs::read_to_string(dir.join("comfort/index.html")).unwrap();
    assert_eq!(page.matches("<svg").count(), 25, "two plots for each of the 12 body points, and the bridge's modes");
    assert!(page.contains("The bridge's modes along the track"));
}

#[test]
fn a_system_written_as_ssp_runs_again_from_the_ssp_with_the_same_numbers() {
    let dir = scratch("ssp");
    let (a, b, ssp) = (dir.join("a.csv"), dir.join("b.csv"), dir.join("system.ssp"));
    let first = vbi(&[
        "run",
        "scenarios/thesis-e1-single-25m.toml",
        "--quiet",
        "--out",
        a.to_str().unwrap(),
        "--ssp",
        ssp.to_str().unwrap(),
    ]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let second = vbi(&["run", ssp.to_str().unwrap(), "--quiet", "--out", b.to_str().unwrap()]);
    assert!(second.status.success(), "{}", String::from_utf8_lossy(&second.stderr));
    let ((ha, ra), (hb, rb)) = (read_csv(&a), read_csv(&b));
    let (ka, kb) = (
        ha.iter().position(|h| h == "bridge.midspan.u").unwrap(),
        hb.iter().position(|h| h == "bridge.midspan.u").unwrap(),
    );
    assert_eq!(ra.len(), rb.len());
    // Until the wheel leaves the span (25 m at 27.78 m/s) the two are the same bit for bit;
    // there the scenario's run restarts its histories (an SSP carries no discontinuities), so after
    // it they differ by the extrapolation across the jump, far below the peak.
    let exit = 25.0 / 27.78;
    let before = |r: &&Vec<f64>| r[0] <= exit + 1e-9;
    assert!(
        ra.iter().take_while(before).zip(&rb).all(|(x, y)| x[ka] == y[kb]),
        "the .ssp run differs from the scenario run"
    );
    let peak = ra.iter().map(|r| r[ka].abs()).fold(0.0, f64::max);
    let after = ra.iter().zip(&rb).map(|(x, y)| (x[ka] - y[kb]).abs()).fold(0.0, f64::max);
    assert!(after < 1e-3 * peak, "after the exit: {after:e} of {peak:e}");
}
