//! Each coupling scheme on in-process linear oscillators: exactly the closed-form recurrence of its
//! data flow, and convergence to the monolithic solution with the order of its input polynomials.

mod common;

use common::*;
use nalgebra::DVector;
use vbi_cosim::acceleration::{Aitken, Constant, IqnIls};
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::scheme::{CouplingScheme, GaussSeidel, Implicit, Jacobi, SchemeFactory};
use vbi_cosim::{System, simulate};

/// The displacement of each oscillator after a run.
fn positions(sim: &mut System) -> Vec<f64> {
    (0..sim.len())
        .map(|k| {
            let vr = sim.simulator(k).description().variable("x").unwrap().value_reference;
            let mut x = [0.0];
            sim.simulator_mut(k).get_real(&[vr], &mut x).unwrap();
            x[0]
        })
        .collect()
}

const H: f64 = 0.01;
const N: usize = 150;

#[test]
fn jacobi_of_degree_0_is_its_closed_form_recurrence() {
    let mut sim = two_oscillators();
    simulate(&mut sim, &mut Jacobi { degree: 0 }, H, N as f64 * H, &mut [], |_, _| {}).unwrap();
    // z_a' = E z_a + G x_b, z_b' = E z_b + G x_a, both from the old states.
    let (e, g) = step_matrices(1.0, K + KC, &[KC], H);
    let (mut za, mut zb) = (DVector::from_column_slice(&[0.1, 0.0]), DVector::zeros(2));
    for _ in 0..N {
        let (xa, xb) = (za[0], zb[0]);
        za = &e * &za + &g * xb;
        zb = &e * &zb + &g * xa;
    }
    let got = positions(&mut sim);
    assert!((got[0] - za[0]).abs() < 1e-15 && (got[1] - zb[0]).abs() < 1e-15, "{got:?} vs {za} {zb}");
}

#[test]
fn gauss_seidel_of_degree_0_is_its_closed_form_recurrence_in_either_order() {
    let (e, g) = step_matrices(1.0, K + KC, &[KC], H);
    for first in [0, 1] {
        let mut sim = two_oscillators();
        simulate(&mut sim, &mut GaussSeidel::two(0, first), H, N as f64 * H, &mut [], |_, _| {}).unwrap();
        let mut z = [DVector::from_column_slice(&[0.1, 0.0]), DVector::zeros(2)];
        let second = 1 - first;
        for _ in 0..N {
            z[first] = &e * &z[first] + &g * z[second][0];
            z[second] = &e * &z[second] + &g * z[first][0];
        }
        let got = positions(&mut sim);
        assert!((got[0] - z[0][0]).abs() < 1e-15 && (got[1] - z[1][0]).abs() < 1e-15, "first {first}");
    }
}

#[test]
fn a_chain_of_three_steps_in_the_order_given() {
    let order = vec![2, 0, 1];
    let mut scheme = GaussSeidel::new(0, order);
    let mut sim = chain_of_three();
    simulate(&mut sim, &mut scheme, H, N as f64 * H, &mut [], |_, _| {}).unwrap();
    assert!(scheme.settled(1) && !scheme.settled(0) && !scheme.settled(2), "only m1 steps after all its sources");
    assert_eq!(scheme.name(), "gauss-seidel (m2 → m0 → m1), degree 0");
    let (e_end, g_end) = step_matrices(1.0, K + KC, &[KC], H);
    let (e_mid, g_mid) = step_matrices(1.0, K + 2.0 * KC, &[KC, KC], H);
    let mut z = [DVector::from_column_slice(&[0.1, 0.0]), DVector::zeros(2), DVector::from_column_slice(&[-0.05, 0.0])];
    for _ in 0..N {
        z[2] = &e_end * &z[2] + &g_end * z[1][0];
        z[0] = &e_end * &z[0] + &g_end * z[1][0];
        z[1] = &e_mid * &z[1] + &g_mid * DVector::from_column_slice(&[z[0][0], z[2][0]]);
    }
    let got = positions(&mut sim);
    for k in 0..3 {
        assert!((got[k] - z[k][0]).abs() < 1e-15, "m{k}: {} vs {}", got[k], z[k]);
    }
}

/// max |x_a − exact| over the run, sampled every 0.04 s.
fn error(scheme: &mut dyn CouplingScheme, h: f64) -> f64 {
    let mut sim = two_oscillators();
    let mut recorder = Recorder::in_memory(vec![Column::of(&sim, "a.x").unwrap()], (0.04 / h).round() as usize);
    simulate(&mut sim, scheme, h, 2.0, &mut [&mut recorder], |_, _| {}).unwrap();
    recorder.rows().map(|r| (r[1] - two_exact(r[0]).0).abs()).fold(0.0, f64::max)
}

const STEPS: [f64; 4] = [0.02, 0.01, 0.005, 0.0025];

#[test]
fn explicit_schemes_converge_with_the_order_of_their_polynomials() {
    for degree in 0..=2usize {
        let makers: [(&str, SchemeFactory); 3] = [
            ("jacobi", Box::new(move || Box::new(Jacobi { degree }))),
            ("gauss-seidel a first", Box::new(move || Box::new(GaussSeidel::two(degree, 0)))),
            ("gauss-seidel b first", Box::new(move || Box::new(GaussSeidel::two(degree, 1)))),
        ];
        for (name, make) in &makers {
            let errors: Vec<f64> = STEPS.iter().map(|&h| error(make().as_mut(), h)).collect();
            let p = order(&STEPS, &errors);
            assert!((p - (degree + 1) as f64).abs() < 0.2, "{name}, degree {degree}: order {p:.2}, errors {errors:?}");
        }
    }
}

#[test]
fn the_implicit_scheme_converges_with_its_order_and_beats_gauss_seidel() {
    for degree in [1usize, 2] {
        let errors: Vec<f64> = STEPS
            .iter()
            .map(|&h| error(&mut Implicit::new(degree, Box::new(IqnIls::new(0.5, 4)), 1e-13, 50), h))
            .collect();
        let p = order(&STEPS, &errors);
        assert!((p - (degree + 1) as f64).abs() < 0.2, "degree {degree}: order {p:.2}, {errors:?}");
        let explicit = error(&mut GaussSeidel::two(degree, 0), 0.005);
        assert!(errors[2] < explicit, "implicit {:e} vs gauss-seidel {explicit:e}", errors[2]);
    }
}

/// The converged implicit step is a property of the step, not of the accelerator: constant
/// relaxation, Aitken and IQN-ILS give the same trajectory to the tolerance.
#[test]
fn every_accelerator_reaches_the_same_implicit_step() {
    let run = |a: Box<dyn vbi_cosim::acceleration::Accelerator>| {
        let mut scheme = Implicit::new(1, a, 1e-13, 500);
        let mut sim = two_oscillators();
        let report = simulate(&mut sim, &mut scheme, 0.01, 1.0, &mut [], |_, _| {}).unwrap();
        (positions(&mut sim), report.mean_iterations())
    };
    let (reference, iqn) = run(Box::new(IqnIls::new(0.5, 4)));
    for (a, name) in [
        (Box::new(Constant { relaxation: 0.5 }) as Box<dyn vbi_cosim::acceleration::Accelerator>, "constant"),
        (Box::new(Aitken::new(0.5)), "aitken"),
    ] {
        let (got, iterations) = run(a);
        for k in 0..2 {
            assert!((got[k] - reference[k]).abs() < 1e-12, "{name}: {} vs {}", got[k], reference[k]);
        }
        assert!(iterations > iqn, "{name} {iterations} iterations per step vs iqn-ils {iqn}");
    }
}
