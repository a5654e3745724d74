//! `vbi check` (issue 25): every shipped scenario passes, and a scenario that `vbi run` refuses
//! (a value out of its range, keys in conflict, a command-line option that contradicts the file,
//! damping the Bridge FMU refuses when it is instantiated, a stepping order the scheme refuses when
//! it is prepared, an archive's start time) is refused by `vbi check` with the same message,
//! without a step taken.

mod common;

use std::path::Path;
use std::process::Command;

/// (exit code, stdout, stderr) of `vbi ARGS`.
fn vbi(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).env("RUST_BACKTRACE", "0").output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn every_shipped_scenario_passes() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut checked = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let (code, out, err) = vbi(&["check", path.to_str().unwrap()]);
            assert_eq!(code, Some(0), "{}: {err}", path.display());
            assert!(out.contains(": ok, ") && out.contains(" steps of "), "{out}");
            checked += 1;
        }
    }
    assert!(checked >= 15, "{checked} scenarios in {}", folder.display());
}

const BASE: &str = "[bridge]\nlength = 25.0\nE = 2.87e9\nI = 2.90\nmass_per_length = 2303.0\nmodes = 10\n\
[train]\nspeed = 27.78\n[[train.vehicle]]\noffset = 0.0\nmass = 5750.0\nstiffness = 1.595e6\ndamping = 1000.0\n\
unsprung_mass = 0.0\n[run]\nstep = 0.001\n";

#[test]
fn what_run_refuses_check_refuses_with_the_same_message() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    // (the scenario, the command line's options, a part of the message)
    let cases: &[(String, &[&str], &str)] = &[
        (BASE.replace("mass = 5750.0", "mass = -5750.0"), &[], "train.vehicle[1].mass"),
        (BASE.replace("E = 2.87e9", "E = 1e300"), &[], "bridge.E"),
        (BASE.replace("I = 2.90", "I = 1e-9"), &[], "bridge.EI"),
        (BASE.replace("modes = 10", "modes = 10\nmax_frequency = 30"), &[], "not both"),
        (BASE.replace("modes = 10", "modes = 10\nrayleigh = [0.1, 0.001, 3]"), &[], "rayleigh"),
        // The Bridge FMU refuses this when it is instantiated: mode 10 has ζ ≈ 73.
        (BASE.replace("modes = 10", "modes = 10\nrayleigh = [0.0, 0.05]"), &[], "not below 1"),
        (BASE.replace("step = 0.001", "step = 0.001\nmax_iterations = 0"), &[], "run.max_iterations"),
        (BASE.to_string(), &["--step", "9"], "run.step"),
        (BASE.to_string(), &["--tolerance=-1"], "run.tolerance"),
        (BASE.to_string(), &["--first", "vehicle", "--order", "a,b"], "--first and --order"),
        // The Gauss–Seidel scheme refuses this order when it is prepared, after the FMUs initialize.
        (BASE.to_string(), &["--order", "vehicle"], "once"),
        (BASE.replace("[run]", "[rnu]"), &[], "rnu"),
        (BASE.to_string(), &["--variables", "bridge.midspan.u,bridge.midspan.u"], "named twice"),
    ];
    for (text, options, named) in cases {
        let path = dir.path().join("case.toml");
        std::fs::write(&path, text).unwrap();
        let scenario = path.to_str().unwrap();
        let (run_code, _, run_err) =
            vbi(&[&["run", scenario, "--quiet", "--out", out.to_str().unwrap()], *options].concat());
        let (check_code, check_out, check_err) = vbi(&[&["check", scenario], *options].concat());
        let case = format!("{named} ({options:?})");
        assert!(run_code.is_some_and(|c| c != 0), "{case}: run took it: {run_err}");
        assert!(run_err.contains(named), "{case}: {run_err}");
        assert_eq!(check_code, run_code, "{case}: {check_err}");
        assert_eq!(check_err, run_err, "{case}");
        assert!(check_out.is_empty(), "{case}: {check_out}");
        assert!(!out.exists(), "{case}: run wrote {}", out.display());
    }
    // The base case itself passes both.
    let path = dir.path().join("case.toml");
    std::fs::write(&path, BASE).unwrap();
    let (code, out, err) = vbi(&["check", path.to_str().unwrap(), "--coupling", "implicit"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("1 contact, implicit"), "{out}");
    // The command line of a run checks as it stands, its outputs against the output policy but
    // not written.
    let csv = dir.path().join("would.csv");
    let (code, _, err) = vbi(&["check", path.to_str().unwrap(), "--every", "5", "--out", csv.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(!csv.exists());
    let (code, _, err) = vbi(&["check", path.to_str().unwrap(), "--out", path.to_str().unwrap()]);
    assert!(code == Some(1) && err.contains("--out"), "{err}");
}

#[test]
fn allowed_values_are_those_of_the_scenario() {
    // The command line's enums are the scenario's: a value the file refuses, the command line refuses too,
    // listing what it accepts.
    let (code, _, err) = vbi(&["check", "scenarios/demo.toml", "--coupling", "gauss_seidel"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("jacobi, gauss-seidel, implicit"), "{err}");
    let (code, _, err) = vbi(&["check", "scenarios/demo.toml", "--acceleration", "iqn"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("constant, aitken, iqn-ils"), "{err}");
}

#[test]
fn an_archive_is_checked_as_it_is_run() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/demo.toml");
    let (ssp, csv) = (dir.path().join("s.ssp"), dir.path().join("s.csv"));
    let (code, _, err) = vbi(&["run", scenario, "-q", "--out", csv.to_str().unwrap(), "--ssp", ssp.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let (code, out, err) = vbi(&["check", ssp.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("ok, 2 components") && out.contains("1800 steps of 0.001 s"), "{out}");
    // A start time after 0, and an order of one component: refused alike.
    let late = dir.path().join("late.ssp");
    common::with_entry_edited(&ssp, &late, "SystemStructure.ssd", |x| {
        x.replace("startTime=\"0.0\"", "startTime=\"5.0\"")
    });
    for (archive, options) in [(&late, vec![]), (&ssp, vec!["--order", "bridge"]), (&ssp, vec!["--step", "10"])] {
        let path = archive.to_str().unwrap();
        let (run_code, _, run_err) =
            vbi(&[&["run", path, "-q", "--out", dir.path().join("x.csv").to_str().unwrap()], &options[..]].concat());
        let (check_code, check_out, check_err) = vbi(&[&["check", path], &options[..]].concat());
        assert!(run_code.is_some_and(|c| c != 0), "{options:?}: {run_err}");
        assert_eq!((check_code, &check_err), (run_code, &run_err), "{options:?}");
        assert!(check_out.is_empty(), "{check_out}");
    }
}
