//! The exact step of a linear unit over one communication step, for rail inputs that are polynomials
//! of degree 2 in time (value, first and second derivative at the step's start): one exponential of
//! the system augmented by the chain that generates the inputs, so the step is exact whatever its size.

use nalgebra::DMatrix;

use crate::unit::Matrices;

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
        let e = (a * h).exp();
        let phi = (0..states).flat_map(|i| (0..states).map(move |j| (i, j))).map(|(i, j)| e[(i, j)]).collect();
        let psi =
            (0..states).flat_map(|i| (0..3 * inputs).map(move |j| (i, j))).map(|(i, j)| e[(i, states + j)]).collect();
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
