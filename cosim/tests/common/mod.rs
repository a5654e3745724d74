//! Oscillators as in-process test doubles, and their exact solutions.

#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use vbi_cosim::{LinearSimulator, System};

/// Mass m on a spring k to ground, coupled by springs `kc[j]` to the neighbours whose displacements
/// are its inputs: ẍ = (−k x − Σ kc_j (x − x_j)) / m. States (x, v); outputs x.
pub fn oscillator(name: &str, m: f64, k: f64, couplings: &[(f64, &str)], x0: f64) -> LinearSimulator {
    let ktot = k + couplings.iter().map(|c| c.0).sum::<f64>();
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -ktot / m, 0.0]);
    let mut b = DMatrix::zeros(2, couplings.len());
    for (j, (kc, _)) in couplings.iter().enumerate() {
        b[(1, j)] = kc / m;
    }
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let d = DMatrix::zeros(1, couplings.len());
    let inputs: Vec<String> = couplings.iter().map(|(_, from)| format!("x_{from}")).collect();
    let inputs: Vec<&str> = inputs.iter().map(String::as_str).collect();
    LinearSimulator::new(name, [a, b, c, d], &[x0, 0.0], &inputs, &["x"]).unwrap()
}

/// Two unit masses on springs k, joined by a spring kc; the first starts displaced by 0.1 m.
pub const K: f64 = 10.0;
/// The coupling spring.
pub const KC: f64 = 5.0;

/// The two-oscillator system.
pub fn two_oscillators() -> System {
    let mut b = System::builder();
    b.add(oscillator("a", 1.0, K, &[(KC, "b")], 0.1));
    b.add(oscillator("b", 1.0, K, &[(KC, "a")], 0.0));
    b.connect("a.x", "b.x_a").connect("b.x", "a.x_b");
    b.build().unwrap()
}

/// The monolithic solution of the two oscillators: (x_a, x_b) at t.
pub fn two_exact(t: f64) -> (f64, f64) {
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[0.0, 1.0, 0.0, 0.0, -(K + KC), 0.0, KC, 0.0, 0.0, 0.0, 0.0, 1.0, KC, 0.0, -(K + KC), 0.0],
    );
    let z = (a * t).exp() * DVector::from_column_slice(&[0.1, 0.0, 0.0, 0.0]);
    (z[0], z[2])
}

/// A chain of three unit masses: 0 – 1 – 2, springs K to ground and KC between neighbours.
pub fn chain_of_three() -> System {
    let mut b = System::builder();
    b.add(oscillator("m0", 1.0, K, &[(KC, "m1")], 0.1));
    b.add(oscillator("m1", 1.0, K, &[(KC, "m0"), (KC, "m2")], 0.0));
    b.add(oscillator("m2", 1.0, K, &[(KC, "m1")], -0.05));
    b.connect("m0.x", "m1.x_m0").connect("m2.x", "m1.x_m2").connect("m1.x", "m0.x_m1").connect("m1.x", "m2.x_m1");
    b.build().unwrap()
}

/// One step of a mass with held input u: (E, G) with z(h) = E z + G u, from exp([[A, B], [0, 0]] h).
pub fn step_matrices(m: f64, ktot: f64, b: &[f64], h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = 2 + b.len();
    let mut big = DMatrix::zeros(n, n);
    big[(0, 1)] = 1.0;
    big[(1, 0)] = -ktot / m;
    for (j, bj) in b.iter().enumerate() {
        big[(1, 2 + j)] = *bj;
    }
    let e = (big * h).exp();
    (e.view((0, 0), (2, 2)).into_owned(), e.view((0, 2), (2, b.len())).into_owned())
}

/// The least-squares slope of log(error) against log(h).
pub fn order(steps: &[f64], errors: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = steps.iter().zip(errors).map(|(h, e)| (h.ln(), e.ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}
