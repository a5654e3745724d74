//! The exact step of a linear unit over one communication step, for rail inputs that are polynomials
//! of degree 2 in time (value, first and second derivative at the step's start): one exponential of
//! the system augmented by the chain that generates the inputs, so the step is exact whatever its size.
//! A step of a length met once (cut short at a discontinuity) is not worth the matrix: for it, the
//! exponential's action on the state alone ([`UnitGenerator`]).

use nalgebra::DMatrix;

use crate::unit::Matrices;

/// The generator of the augmented system y = (x, ẋ, w, w', w''), w = (r, ṙ) per contact:
/// ẋ, M⁻¹(−K x − C ẋ + K_r r + C_r ṙ), and the chain w' = w', (w')' = w'', (w'')' = 0.
fn augmented(m: &Matrices) -> DMatrix<f64> {
    let n = m.inverse_mass.len();
    let nc = m.rail_stiffness.ncols();
    let (states, inputs) = (2 * n, 2 * nc);
    let size = states + 3 * inputs;
    let mut a = DMatrix::<f64>::zeros(size, size);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -m.inverse_mass[i] * m.stiffness[(i, j)];
            a[(n + i, n + j)] = -m.inverse_mass[i] * m.damping[(i, j)];
        }
        for j in 0..nc {
            a[(n + i, states + j)] = m.inverse_mass[i] * m.rail_stiffness[(i, j)];
            a[(n + i, states + nc + j)] = m.inverse_mass[i] * m.rail_damping[(i, j)];
        }
    }
    for k in 0..2 {
        for j in 0..inputs {
            a[(states + k * inputs + j, states + (k + 1) * inputs + j)] = 1.0;
        }
    }
    a
}

/// Rows `rows` and columns `columns` of a matrix, row-major.
fn row_major(a: &DMatrix<f64>, rows: std::ops::Range<usize>, columns: std::ops::Range<usize>) -> Vec<f64> {
    rows.flat_map(|i| columns.clone().map(move |j| (i, j))).map(|(i, j)| a[(i, j)]).collect()
}

/// Φ (state) and Ψ (inputs and their derivatives) of one unit for one step length.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitStep {
    states: usize,
    inputs: usize,
    /// Row-major states × states.
    phi: Vec<f64>,
    /// Row-major states × (3 · inputs): columns [w, w', w''].
    psi: Vec<f64>,
}

impl UnitStep {
    /// For first-order state z = (x, ẋ) and inputs w = (r, ṙ) per contact.
    pub fn new(m: &Matrices, h: f64) -> Self {
        let (states, inputs) = (2 * m.inverse_mass.len(), 2 * m.rail_stiffness.ncols());
        let e = (augmented(m) * h).exp();
        let (phi, psi) = (row_major(&e, 0..states, 0..states), row_major(&e, 0..states, states..states + 3 * inputs));
        UnitStep { states, inputs, phi, psi }
    }

    /// z ← Φ z + Ψ [w, w', w''], with `scratch` as long as z.
    pub fn apply(&self, z: &mut [f64], w: &[f64], scratch: &mut [f64]) {
        debug_assert_eq!((z.len(), w.len()), (self.states, 3 * self.inputs));
        scratch.copy_from_slice(z);
        // Input derivatives that are all zero (inputs held, or of degree 1) add nothing: skip them.
        let m = self.inputs;
        let used = if w[m..].iter().all(|v| *v == 0.0) {
            m
        } else if w[2 * m..].iter().all(|v| *v == 0.0) {
            2 * m
        } else {
            3 * m
        };
        for (i, zi) in z.iter_mut().enumerate() {
            let row = &self.phi[i * self.states..(i + 1) * self.states];
            let mut v: f64 = row.iter().zip(scratch.iter()).map(|(a, b)| a * b).sum();
            let row = &self.psi[i * 3 * m..i * 3 * m + used];
            v += row.iter().zip(w).map(|(a, b)| a * b).sum::<f64>();
            *zi = v;
        }
    }
}

/// The step of any length as the action of the augmented system's exponential on (z, w), by its
/// Taylor series in s sub-steps (after the truncated-Taylor method of Al-Mohy & Higham, SIAM J. Sci.
/// Comput. 33 (2011) 488–511, simplified: s from d₄ = ‖A⁴‖₁^¼ so that each sub-step has h d₄ / s ≤ ½,
/// and terms summed until two in a row fall below rounding):
/// the same exact step as [`UnitStep`] to rounding, at the cost of a few products with A.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitGenerator {
    size: usize,
    states: usize,
    /// Row-major size × size.
    a: Vec<f64>,
    /// ‖A⁴‖₁^¼, 1/s.
    d4: f64,
}

/// Taylor terms at most per sub-step (with h d₄ / s ≤ ½ the terms fall below rounding after ~20).
const MAX_TERMS: usize = 60;

impl UnitGenerator {
    /// The generator of a unit.
    pub fn new(m: &Matrices) -> Self {
        let a = augmented(m);
        let a2 = &a * &a;
        let a4 = &a2 * &a2;
        let d4 = a4.column_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max).powf(0.25);
        let size = a.nrows();
        UnitGenerator { size, states: 2 * m.inverse_mass.len(), a: row_major(&a, 0..size, 0..size), d4 }
    }

    /// The sub-steps a step of length h takes (h d₄ / ½, at least 1): the work grows with it, so that
    /// a stiff unit over a long step is better served by the matrix exponential's squarings.
    pub fn parts(&self, h: f64) -> f64 {
        (h.abs() * self.d4 / 0.5).ceil().max(1.0)
    }

    /// z ← the state at t + h from z and inputs `w` = [w, w', w''] at t, with `scratch` of 3 × the
    /// augmented size (resized here once).
    pub fn advance(&self, z: &mut [f64], w: &[f64], h: f64, scratch: &mut Vec<f64>) {
        debug_assert_eq!(z.len() + w.len(), self.size);
        let n = self.size;
        scratch.resize(3 * n, 0.0);
        let (y, rest) = scratch.split_at_mut(n);
        let (term, next) = rest.split_at_mut(n);
        y[..self.states].copy_from_slice(z);
        y[self.states..].copy_from_slice(w);
        let parts = self.parts(h);
        let tau = h / parts;
        for _ in 0..parts as usize {
            term.copy_from_slice(y);
            let mut previous = f64::INFINITY;
            for k in 1..=MAX_TERMS {
                let scale = tau / k as f64;
                for (i, t) in next.iter_mut().enumerate() {
                    let row = &self.a[i * n..(i + 1) * n];
                    *t = scale * row.iter().zip(term.iter()).map(|(a, b)| a * b).sum::<f64>();
                }
                term.copy_from_slice(next);
                y.iter_mut().zip(term.iter()).for_each(|(s, t)| *s += t);
                // Converged when two terms in a row are below rounding of the state (the inputs'
                // chain ends after three terms by itself).
                let largest = |v: &[f64]| v[..self.states].iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let (size, total) = (largest(term), largest(y));
                // Not before the inputs' chain (three terms) has reached the state.
                if k > 3 && size + previous <= f64::EPSILON * total {
                    break;
                }
                previous = size;
            }
        }
        z.copy_from_slice(&y[..self.states]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::units;
    use vbi_scenario::Scenario;

    fn unit_matrices(model: &str) -> Vec<Matrices> {
        let text = format!(
            "[bridge]\nlength = 25.0\nEI = 1e10\nmass_per_length = 1e4\n[train]\nspeed = 34.7\nmodel = \"{model}\"\npreset = \"virm6\"\n"
        );
        let specs = units(&Scenario::parse(&text, "t").unwrap()).unwrap().0;
        specs.iter().map(|u| u.build(9.81).matrices()).collect()
    }

    /// The action agrees with Φ z + Ψ w (Padé exponential of the same augmented matrix) to rounding,
    /// for every VIRM-6 unit, from steps of a nanosecond to a tenth of a second (s > 1 there).
    #[test]
    fn the_action_equals_the_matrix_step() {
        for model in ["1dof", "2dof", "coach"] {
            for m in unit_matrices(model) {
                let generator = UnitGenerator::new(&m);
                let (states, inputs) = (2 * m.inverse_mass.len(), 6 * m.rail_stiffness.ncols());
                let z0: Vec<f64> = (0..states).map(|i| 1e-3 * ((i as f64 * 1.7).sin() + 0.3)).collect();
                let w: Vec<f64> = (0..inputs).map(|i| 1e-3 * (i as f64 * 0.9).cos() * (1.0 + i as f64)).collect();
                for h in [1e-9, 3.7e-5, 1e-3, 2e-3, 0.1] {
                    let (mut by_matrix, mut by_action, mut scratch) = (z0.clone(), z0.clone(), vec![0.0; states]);
                    UnitStep::new(&m, h).apply(&mut by_matrix, &w, &mut scratch);
                    generator.advance(&mut by_action, &w, h, &mut Vec::new());
                    let scale = by_matrix.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    let gap = by_matrix.iter().zip(&by_action).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                    assert!(gap <= 1e-13 * scale, "{model}, h = {h}: {gap:e} of {scale:e}");
                }
            }
        }
    }
}
