//! The classic two-mass oscillator co-simulation benchmark (force–displacement coupling), as two FMUs
//! made with vbi-fmi2: Jacobi and Gauss–Seidel converge with order p + 1 for input polynomials of
//! degree p, and the implicit scheme closes the interface energy balance.

mod common;

use std::path::{Path, PathBuf};

use nalgebra::{Matrix4, Vector4};
use vbi::import::{Fmu, Instance};
use vbi::master::acceleration::IqnIls;
use vbi::master::convergence::{ErrorRow, observed_order};
use vbi::master::coupling::{CouplingScheme, GaussSeidel, Implicit, Jacobi, SchemeFactory};
use vbi::master::observer::{Column, Recorder};
use vbi::master::run::simulate;
use vbi::master::system::{CoSimulation, Connection, Port, PowerBond};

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

fn system(fmus: &[Fmu; 2]) -> CoSimulation {
    let port = |k: usize, name: &str| Port {
        instance: k,
        vr: fmus[k].description.variable(name).unwrap().value_reference,
        name: format!("{k}.{name}"),
    };
    let connect = |from: Port, to: Port| Connection { from, to };
    let connections = vec![
        connect(port(1, "F"), port(0, "F")),
        connect(port(0, "x1"), port(1, "x1")),
        connect(port(0, "v1"), port(1, "v1")),
    ];
    let instances =
        vec![Instance::new(&fmus[0], "mass", false).unwrap(), Instance::new(&fmus[1], "coupled", false).unwrap()];
    CoSimulation::new(
        instances,
        vec!["mass".into(), "coupled".into()],
        vec![2, 2],
        connections,
        vec![PowerBond { force: 0, velocity: 2 }],
    )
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
    let x1 = Column { instance: 0, vr: fmus[0].description.variable("x1").unwrap().value_reference, name: "x1".into() };
    let mut recorder = Recorder::new(vec![x1], every, 2, None).unwrap();
    let mut sim = system(fmus);
    let report = simulate(&mut sim, scheme, h, END, &mut [&mut recorder], |_| {}).unwrap();
    let error = recorder.rows.iter().map(|r| (r[1] - exact_x1(r[0])).abs()).fold(0.0, f64::max);
    ErrorRow { step: h, midspan_error: error, acceleration_error: error, report }
}

const STEPS: [f64; 5] = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];

#[test]
fn explicit_schemes_reach_the_order_of_their_polynomials() {
    let dir = tempfile::tempdir().unwrap();
    let fmus = fmus(dir.path());
    for degree in 0..=2usize {
        let makers: [(&str, SchemeFactory); 3] = [
            ("jacobi", Box::new(move || Box::new(Jacobi { degree }))),
            ("gauss-seidel, mass first", Box::new(move || Box::new(GaussSeidel { degree, first: 0 }))),
            ("gauss-seidel, coupled first", Box::new(move || Box::new(GaussSeidel { degree, first: 1 }))),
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
    let (residual, scale) = implicit.report.energy_residual();
    let (explicit_residual, _) = explicit.report.energy_residual();
    println!(
        "implicit: {:.2} iterations, energy residual {residual:.3e} of {scale:.3e}; jacobi {explicit_residual:.3e}",
        implicit.report.mean_iterations()
    );
    assert!(residual <= 1e-10 * scale, "{residual:e} vs {scale:e}");
    assert!(explicit_residual > 1e3 * residual.max(1e-300));
    assert!(implicit.midspan_error < explicit.midspan_error);
}
