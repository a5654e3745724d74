//! A system of three FMUs from an .ssp: the two-mass oscillator split into `mass`, `spring` and
//! `mass2` (force–displacement coupling through a stateless spring). `vbi run SYSTEM.ssp` with
//! Jacobi of degree 0, the algorithm of fmpy's simulate_ssp, gives fmpy's numbers; Gauss–Seidel of
//! degree 1 in the order mass → spring → mass2 is far closer to the monolithic solution; and an order
//! that names no component is refused.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{Matrix4, Vector4};
use vbi_cosim::ssp::{Component, SspConnection, SystemStructure};

/// k₂ = 1000 makes m₂ ten times faster than m₁; no coupling damper (see `agree_with_fmpy`).
const P: &str = "m1 = 1.0\nk1 = 10.0\nc1 = 0.0\nm2 = 1.0\nk2 = 1000.0\nc2 = 0.0\nkc = 100.0\ndc = 0.0\nx1 = 0.0\nx2 = 0.0\nv1 = 1.0\nv2 = 0.0\n";
const H: f64 = 1e-3;
const END: f64 = 2.0;

fn write_ssp(dir: &Path) -> PathBuf {
    common::cargo_build(&["-p", "vbi-oscillator-fmu"]);
    let lib = common::library("oscillator");
    let roles = [
        ("mass", vec![("F", "input"), ("x1", "output"), ("v1", "output")]),
        (
            "spring",
            vec![
                ("x1", "input"),
                ("v1", "input"),
                ("x2", "input"),
                ("v2", "input"),
                ("F1", "output"),
                ("F2", "output"),
            ],
        ),
        ("mass2", vec![("F", "input"), ("x2", "output"), ("v2", "output")]),
    ];
    let mut fmus = Vec::new();
    let mut components = Vec::new();
    for (role, connectors) in &roles {
        let config = format!("role = \"{role}\"\n[parameters]\n{P}");
        fmus.push((*role, vbi::package::package("Oscillator", &lib, &config, &dir.join(role)).unwrap()));
        components.push(Component {
            name: role.to_string(),
            source: format!("resources/{role}.fmu"),
            connectors: connectors.iter().map(|(n, k)| (n.to_string(), k.to_string())).collect(),
            parameters: vec![],
        });
    }
    let link =
        |a: &str, b: &str, c: &str, d: &str| SspConnection { from: (a.into(), b.into()), to: (c.into(), d.into()) };
    let connections = vec![
        link("mass", "x1", "spring", "x1"),
        link("mass", "v1", "spring", "v1"),
        link("mass2", "x2", "spring", "x2"),
        link("mass2", "v2", "spring", "v2"),
        link("spring", "F1", "mass", "F"),
        link("spring", "F2", "mass2", "F"),
    ];
    let ssp = dir.join("three.ssp");
    let structure = SystemStructure {
        name: "oscillator".into(),
        components,
        connections,
        stop_time: Some(END),
        start_time: 0.0,
        step: None,
    };
    let files: Vec<(&str, &Path)> = fmus.iter().map(|(r, p)| (*r, p.as_path())).collect();
    structure.write_ssp(&ssp, &files).unwrap();
    ssp
}

/// `vbi run` of the .ssp with extra arguments: rows of (time, mass.x1, mass2.x2).
fn vbi_run(ssp: &Path, h: f64, args: &[&str]) -> Result<Vec<[f64; 3]>, String> {
    let csv = ssp.with_extension(format!("{h}{}.csv", args.join("_").replace([',', '-'], "")));
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args([
            "run",
            ssp.to_str().unwrap(),
            "--quiet",
            "--variables",
            "mass.x1,mass2.x2",
            "--out",
            csv.to_str().unwrap(),
        ])
        .args(["--step", &h.to_string()])
        .args(args)
        .output()
        .unwrap();
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,mass.x1,mass2.x2"));
    Ok(lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect())
}

/// The monolithic solution: (x₁, x₂) at t.
fn exact(t: f64) -> (f64, f64) {
    let (k1, k2, kc) = (10.0, 1000.0, 100.0);
    let a = Matrix4::new(0.0, 1.0, 0.0, 0.0, -(k1 + kc), 0.0, kc, 0.0, 0.0, 0.0, 0.0, 1.0, kc, 0.0, -(k2 + kc), 0.0);
    let z = (a * t).exp() * Vector4::new(0.0, 1.0, 0.0, 0.0);
    (z[0], z[2])
}

fn worst_error(rows: &[[f64; 3]]) -> f64 {
    rows.iter().map(|r| (r[1] - exact(r[0]).0).abs().max((r[2] - exact(r[0]).1).abs())).fold(0.0, f64::max)
}

/// fmpy's simulate_ssp: Jacobi with held inputs and the interface left as the steps leave it (no
/// closing at communication points), every connector starting at 0 (here every connected
/// output is 0 at t = 0 too: no displacement, and the velocities act only through the absent damper),
/// and its row at t holds the values after the step from t. So its row k is our row k + 1.
#[test]
fn a_three_fmu_ssp_runs_in_vbi_and_in_fmpy_with_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = write_ssp(dir.path());
    let ours =
        vbi_run(&ssp, H, &["--coupling", "jacobi", "--extrapolation", "0", "--interface-jacobian", "false"]).unwrap();
    assert_eq!(ours.len(), 2001);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var("VBI_PYTHON").unwrap_or_else(|_| root.join(".venv/bin/python").display().to_string());
    let script = format!(
        "from fmpy.ssp.simulation import simulate_ssp\nr = simulate_ssp(r'{}', stop_time={END}, step_size={H})\nfor row in r: print(repr(float(row['time'])), repr(float(row['mass.x1'])), repr(float(row['mass2.x2'])))",
        ssp.display()
    );
    let out =
        Command::new(&python).args(["-c", &script]).output().expect("python with fmpy (scripts/test makes .venv)");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let theirs: Vec<Vec<f64>> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(theirs.len() >= 2000, "{} rows from fmpy", theirs.len());
    let peak = ours.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
    assert!(peak > 0.05, "it moves: peak {peak}");
    for (k, row) in theirs.iter().take(2000).enumerate() {
        let mine = &ours[k + 1];
        assert!((row[0] + H - mine[0]).abs() < 1e-9, "times {} + h vs {}", row[0], mine[0]);
        for j in 1..3 {
            assert!((row[j] - mine[j]).abs() <= 1e-12 * peak, "row {k}, column {j}: fmpy {} vbi {}", row[j], mine[j]);
        }
    }
}

#[test]
fn any_scheme_runs_a_three_fmu_ssp_and_a_bad_order_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = write_ssp(dir.path());
    let jacobi = worst_error(
        &vbi_run(&ssp, H, &["--coupling", "jacobi", "--extrapolation", "0", "--interface-jacobian", "false"]).unwrap(),
    );
    let gs = worst_error(
        &vbi_run(&ssp, H, &["--coupling", "gauss-seidel", "--extrapolation", "1", "--order", "mass,spring,mass2"])
            .unwrap(),
    );
    let implicit = worst_error(
        &vbi_run(&ssp, H, &["--coupling", "implicit", "--extrapolation", "2", "--tolerance", "1e-12"]).unwrap(),
    );
    let half = worst_error(
        &vbi_run(&ssp, H / 2.0, &["--coupling", "jacobi", "--extrapolation", "0", "--interface-jacobian", "false"])
            .unwrap(),
    );
    println!(
        "worst |x − exact|: jacobi 0 {jacobi:.3e} (half the step {half:.3e}), gauss-seidel 1 {gs:.3e}, implicit 2 {implicit:.3e}"
    );
    assert!((1.8..2.2).contains(&(jacobi / half)), "jacobi of degree 0 is first order: {jacobi:e} → {half:e}");
    assert!(
        gs < jacobi / 50.0 && implicit < gs / 50.0,
        "jacobi {jacobi:e}, gauss-seidel {gs:e}, implicit {implicit:e}"
    );
    let e = vbi_run(&ssp, H, &["--order", "mass,damper,mass2"]).unwrap_err();
    assert!(e.contains("run.order: no component `damper`"), "{e}");
    let e = vbi_run(&ssp, H, &["--order", "mass,spring"]).unwrap_err();
    assert!(e.contains("must name each of the 3 simulators once"), "{e}");
}
