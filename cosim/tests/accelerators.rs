//! The accelerators of the implicit iteration on a linear fixed-point problem x = M x + b with a known
//! solution x* = (I − M)⁻¹ b.

use nalgebra::{DMatrix, DVector};
use vbi_cosim::acceleration::{Accelerator, Aitken, Constant, IqnIls};

/// A contraction-free map: M has eigenvalues beyond −1, so the plain iteration x ← G(x) diverges.
fn problem() -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let m = DMatrix::from_row_slice(
        4,
        4,
        &[
            -1.5, 0.2, 0.0, 0.1, //
            0.3, -0.8, 0.1, 0.0, //
            0.0, 0.1, 0.4, 0.2, //
            0.1, 0.0, 0.2, -1.2,
        ],
    );
    let b = DVector::from_column_slice(&[1.0, -2.0, 0.5, 3.0]);
    let exact = (DMatrix::identity(4, 4) - &m).lu().solve(&b).unwrap();
    (m, b, exact)
}

/// Iterations until |G(x) − x| ≤ 1e-12 (None after 200), and the final x.
fn iterate(a: &mut dyn Accelerator, m: &DMatrix<f64>, b: &DVector<f64>, start: &[f64]) -> (Option<usize>, Vec<f64>) {
    a.start_step();
    let mut x = start.to_vec();
    let scale = vec![1.0; x.len()];
    for k in 1..=200 {
        let g = m * DVector::from_column_slice(&x) + b;
        if (&g - DVector::from_column_slice(&x)).amax() <= 1e-12 {
            return (Some(k), x);
        }
        a.update(&mut x, g.as_slice(), &scale);
    }
    (None, x)
}

#[test]
fn plain_iteration_diverges_but_constant_relaxation_converges() {
    let (m, b, exact) = problem();
    let (none, _) = iterate(&mut Constant { relaxation: 1.0 }, &m, &b, &[0.0; 4]);
    assert_eq!(none, None, "ω = 1 is the plain iteration, which diverges here");
    let (k, x) = iterate(&mut Constant { relaxation: 0.5 }, &m, &b, &[0.0; 4]);
    assert!(k.is_some() && (DVector::from_vec(x) - &exact).amax() < 1e-11, "{k:?}");
}

#[test]
fn aitken_converges_faster_than_constant_relaxation() {
    let (m, b, exact) = problem();
    let (constant, _) = iterate(&mut Constant { relaxation: 0.5 }, &m, &b, &[0.0; 4]);
    let (aitken, x) = iterate(&mut Aitken::new(0.5), &m, &b, &[0.0; 4]);
    assert!(aitken.unwrap() < constant.unwrap(), "aitken {aitken:?}, constant {constant:?}");
    assert!((DVector::from_vec(x) - &exact).amax() < 1e-11);
}

/// On a linear map of dimension n, the least-squares inverse Jacobian of n secant columns is exact:
/// IQN-ILS converges in at most n + 2 evaluations; reusing the last step's columns it needs 2 in the
/// next step of the same map (one to evaluate, one to confirm).
#[test]
fn iqn_ils_is_exact_on_a_linear_map_after_n_columns_and_reuses_them() {
    let (m, b, exact) = problem();
    let mut iqn = IqnIls::new(0.5, 1);
    let (k, x) = iterate(&mut iqn, &m, &b, &[0.0; 4]);
    assert!(k.unwrap() <= 4 + 2, "{k:?} evaluations");
    assert!((DVector::from_vec(x) - &exact).amax() < 1e-11);
    let (again, _) = iterate(&mut iqn, &m, &b, &[5.0, -1.0, 2.0, 0.0]);
    assert!(again.unwrap() <= 2, "with reuse: {again:?}");
    let (fresh, _) = iterate(&mut IqnIls::new(0.5, 0), &m, &b, &[5.0, -1.0, 2.0, 0.0]);
    assert!(fresh.unwrap() > again.unwrap(), "without reuse {fresh:?}");
}
