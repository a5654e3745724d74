//! The classic two-mass oscillator co-simulation benchmark (force–displacement coupling), as two FMUs
//! made with vbi-fmi2: Jacobi and Gauss–Seidel converge with order p + 1 for input polynomials of
//! degree p, and the implicit scheme closes the interface energy balance.

mod common;

use std::path::{Path, PathBuf};

use nalgebra::{Matrix4, Vector4};
use vbi_cosim::acceleration::IqnIls;
use vbi_cosim::observer::{Column, EnergyMonitor, PowerBond, Recorder};
use vbi_cosim::scheme::{CouplingScheme, GaussSeidel, Implicit, Jacobi, SchemeFactory};
use vbi_cosim::{Fmu, Instance, System, simulate};
use vbi_verification::cosim_convergence::{ErrorRow, observed_order};

const P: &str =
    "m1 = 1.0\nk1 = 10.0\nc1 = 0.0\nm2 = 1.0\nk2 = 1000.0\nc2 = 0.0\nkc = 100.0\ndc = 0.0\nx1 = 0.1\nx2 = 0.0\n";
const END: f64 = 2.0;

fn library() -> PathBuf {
    common::cargo_build(&["-p", "vbi-oscillator-fmu"]);
    common::library("oscillator")
}

fn fmus(dir: &Path) -> [Fmu; 2] {
    let lib = library();
    ["mass", "coupled"].map(|role| {
        let out = dir.join(role);
        let path =
            vbi::package::package("Oscillator", &lib, &format!("role = \"{role}\"\n[parameters]\n{P}"), &out).unwrap();
        Fmu::open(&path).unwrap()
    })
}

fn system(fmus: &[Fmu; 2]) -> (System, EnergyMonitor) {
    let mut builder = System::builder();
    builder.add(Instance::new(&fmus[0], "mass", false).unwrap());
    builder.add(Instance::new(&fmus[1], "coupled", false).unwrap());
    builder.connect("coupled.F", "mass.F").connect("mass.x1", "coupled.x1").connect("mass.v1", "coupled.v1");
    let sim = builder.build().unwrap();
    // The coupling force F on the mass works on its velocity v1 (the sign does not change the residual).
    let energy = EnergyMonitor::new(&sim, vec![PowerBond { force: 0, velocity: 2, sign: -1.0 }]).unwrap();
    (sim, energy)
}

/// The monolithic system's exact solution: x1 at t.
fn exact_x1(t: f64) -> f64 {
    let (m1, k1, m2, k2, kc) = (1.0, 10.0, 1.0, 1000.0, 100.0);
    let a = Matrix4::new(
        0.0,
        1.0,
        0.0,
        0.0,
        -(k1 + kc) / m1,
        0.0,
        kc / m1,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
        kc / m2,
        0.0,
        -(k2 + kc) / m2,
        0.0,
    );
    ((a * t).exp() * Vector4::new(0.1, 0.0, 0.0, 0.0))[0]
}

fn errors(fmus: &[Fmu; 2], scheme: &mut dyn CouplingScheme, h: f64) -> ErrorRow {
    let every = (0.04 / h).round() as usize;
    let (mut sim, mut energy) = system(fmus);
    let mut recorder = Recorder::in_memory(vec![Column::of(&sim, "mass.x1").unwrap()], every);
    let report = simulate(&mut sim, scheme, h, END, &mut [&mut recorder, &mut energy], |_, _| {}).unwrap();
    let error = recorder.rows().map(|r| (r[1] - exact_x1(r[0])).abs()).fold(0.0, f64::max);
    let (energy_residual, energy_scale) = energy.residual();
    ErrorRow { step: h, midspan_error: error, acceleration_error: error, report, energy_residual, energy_scale }
}

const STEPS: [f64; 5] = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];

#[test]
fn explicit_schemes_reach_the_order_of_their_polynomials() {
    let dir = tempfile::tempdir().unwrap();
    let fmus = fmus(dir.path());
    for degree in 0..=2usize {
        let makers: [(&str, SchemeFactory); 3] = [
            ("jacobi", Box::new(move || Box::new(Jacobi { degree }))),
            ("gauss-seidel, mass first", Box::new(move || Box::new(GaussSeidel::two(degree, 0)))),
            ("gauss-seidel, coupled first", Box::new(move || Box::new(GaussSeidel::two(degree, 1)))),
        ];
        for (name, make) in &makers {
            let rows: Vec<ErrorRow> = STEPS.iter().map(|&h| errors(&fmus, make().as_mut(), h)).collect();
            let order = observed_order(&rows, |r| r.midspan_error);
            println!(
                "{name}, degree {degree}: order {order:.2}, errors {:?}",
                rows.iter().map(|r| r.midspan_error).collect::<Vec<_>>()
            );
            assert!((order - (degree + 1) as f64).abs() <= 0.15, "{name}, degree {degree}: order {order:.2}");
        }
    }
}

#[test]
fn implicit_coupling_closes_the_interface_energy_balance() {
    let dir = tempfile::tempdir().unwrap();
    let fmus = fmus(dir.path());
    let implicit = errors(&fmus, &mut Implicit::new(2, Box::new(IqnIls::new(0.5, 4)), 1e-12, 50), 1e-3);
    let explicit = errors(&fmus, &mut Jacobi { degree: 2 }, 1e-3);
    let (residual, scale) = (implicit.energy_residual, implicit.energy_scale);
    let explicit_residual = explicit.energy_residual;
    println!(
        "implicit: {:.2} iterations, energy residual {residual:.3e} of {scale:.3e}; jacobi {explicit_residual:.3e}",
        implicit.report.mean_iterations()
    );
    assert!(residual <= 1e-10 * scale, "{residual:e} vs {scale:e}");
    assert!(explicit_residual > 1e3 * residual.max(1e-300));
    assert!(implicit.midspan_error < explicit.midspan_error);
}

/// The library's example couples the two FMUs in twenty lines, and its x₁ agrees with the monolithic
/// solution to the error of Gauss–Seidel of degree 1 at 1 ms.
#[test]
fn the_library_example_couples_two_fmus() {
    let dir = tempfile::tempdir().unwrap();
    let lib = library();
    let paths: Vec<PathBuf> = ["mass", "coupled"]
        .map(|role| {
            let config = format!("role = \"{role}\"\n[parameters]\n{P}");
            vbi::package::package("Oscillator", &lib, &config, &dir.path().join(role)).unwrap()
        })
        .into();
    common::cargo_build(&["-p", "vbi-cosim", "--example", "couple_two_fmus"]);
    let exe = common::example_of_workspace("couple_two_fmus");
    let out = std::process::Command::new(exe).args(&paths).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,mass.x1,coupled.x2"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 201);
    let worst = rows.iter().map(|r| (r[1] - exact_x1(r[0])).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-3 * 0.1, "worst |x1 − exact| {worst:e}");
}
