//! The rail outputs split by their dependence on the wheel loads (modal superposition, thesis eq.
//! D.11, no wheelsets on the bridge side): at a communication point the displacements and velocities
//! do not depend on the loads, and the accelerations are a_i = a_free,i + Σ_j G_ij F_j with the gain
//! G_ij = −Σ_n φ_n(x_i) φ_n(x_j) / M_n. The part the state and the positions give is computed once per
//! point; the master's Newton steps on the loads then cost G F, and G is the interface Jacobian.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

use crate::beam::{ContactLoad, ModalBeam, Rail};

/// The rails under the contacts and the acceleration at one fixed point, as free part plus gain.
#[derive(Clone, Debug)]
pub struct RailResponse {
    /// Without loads: per contact, then the fixed point's acceleration as the last entry's `a`.
    pub free: Vec<Rail>,
    /// G, row-major: rows the contacts then the fixed point, columns the contacts, m/s² per N.
    pub gain: Vec<f64>,
    /// φ, φ' and φ'' of every mode (rows) at the points (columns).
    shapes: [Mat<f64>; 3],
    /// The modal states q, q̇ and the free modal accelerations as columns.
    states: Mat<f64>,
    products: [Mat<f64>; 3],
    gain_matrix: Mat<f64>,
}

impl Default for RailResponse {
    fn default() -> Self {
        let empty = || Mat::<f64>::zeros(0, 0);
        RailResponse {
            free: vec![],
            gain: vec![],
            shapes: [empty(), empty(), empty()],
            states: empty(),
            products: [empty(), empty(), empty()],
            gain_matrix: empty(),
        }
    }
}

impl RailResponse {
    /// The contacts.
    pub fn contacts(&self) -> usize {
        self.free.len().saturating_sub(1)
    }

    /// Row `i` of G times the loads `f` (one per contact), added to the free acceleration.
    pub fn acceleration(&self, i: usize, f: &[f64]) -> f64 {
        self.free[i].a + self.gain_times(i, f)
    }

    /// Row `i` of G times `f`.
    pub fn gain_times(&self, i: usize, f: &[f64]) -> f64 {
        let n = self.contacts();
        self.gain[i * n..(i + 1) * n].iter().zip(f).map(|(g, f)| g * f).sum()
    }
}

impl ModalBeam {
    /// The free rails under `contacts` (their positions and speeds; loads ignored) and at the fixed
    /// point `x`, and the gain G, into `out` (no allocation once it is large enough). The sums over
    /// the modes are matrix products (faer, sequential: the same bits every run).
    pub fn rail_response(&self, contacts: &[ContactLoad], x: f64, out: &mut RailResponse) {
        let (modes, n) = (self.modes(), contacts.len());
        let RailResponse { free, gain, shapes, states, products, gain_matrix } = out;
        let point = |k: usize| if k < n { contacts[k].x } else { x };
        // A row of G: the rail a contact reads is the span's, or the fixed point lies on it; a column:
        // the load acts on the span (the two differ within rounding of a support).
        let row = |k: usize| if k < n { self.rail_on_span(point(k)) } else { self.on_span(point(k)) };
        let column = |k: usize| self.on_span(point(k));
        for shape in shapes.iter_mut() {
            shape.resize_with(modes, n + 1, |_, _| 0.0);
            shape.fill(0.0);
        }
        for k in (0..=n).filter(|&k| row(k) || column(k)) {
            self.for_each_mode(point(k), |m, s, d, dd| {
                shapes[0][(m, k)] = s;
                shapes[1][(m, k)] = d;
                shapes[2][(m, k)] = dd;
            });
        }
        states.resize_with(modes, 3, |_, _| 0.0);
        for m in 0..modes {
            let w = self.circular_frequency(m + 1);
            states[(m, 0)] = self.q[m];
            states[(m, 1)] = self.qd[m];
            states[(m, 2)] = -2.0 * self.damping_ratio * w * self.qd[m] - w * w * self.q[m];
        }
        // Φ [q q̇ q̈_free], Φ' [q q̇], Φ'' q.
        for (k, product) in products.iter_mut().enumerate() {
            let columns = 3 - k;
            product.resize_with(n + 1, columns, |_, _| 0.0);
            let phi = shapes[k].transpose();
            matmul(product.as_mut(), Accum::Replace, phi, states.subcols(0, columns), 1.0, Par::Seq);
        }
        let [p0, p1, p2] = &*products;
        free.clear();
        free.extend(contacts.iter().enumerate().map(|(k, c)| {
            if !self.rail_on_span(c.x) {
                return Rail::default();
            }
            let v = c.speed;
            Rail {
                u: p0[(k, 0)],
                v: p0[(k, 1)] + v * p1[(k, 0)],
                a: p0[(k, 2)] + 2.0 * v * p1[(k, 1)] + v * v * p2[(k, 0)],
            }
        }));
        free.push(Rail { u: 0.0, v: 0.0, a: if row(n) { p0[(n, 2)] } else { 0.0 } });
        // G = −Φ Φᵀ / M_n over the load columns.
        gain_matrix.resize_with(n + 1, n, |_, _| 0.0);
        let phi = shapes[0].as_ref();
        let scale = -1.0 / self.modal_mass();
        matmul(gain_matrix.as_mut(), Accum::Replace, phi.transpose(), phi.subcols(0, n), scale, Par::Seq);
        gain.clear();
        gain.extend(
            (0..=n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| if row(i) && column(j) { gain_matrix[(i, j)] } else { 0.0 }),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::RailScratch;

    /// The split equals the direct evaluation (free part plus G F against the modal accelerations
    /// with the loads), contacts off, at and on the span.
    #[test]
    fn free_part_plus_gain_is_the_direct_evaluation() {
        let mut beam = ModalBeam::new(25.0, 7.0e9, 1.5e4, 0.02, 12);
        for n in 0..12 {
            beam.q[n] = 1e-3 * (0.7 * n as f64).sin() / (n as f64 + 1.0);
            beam.qd[n] = 1e-2 * (1.3 * n as f64).cos() / (n as f64 + 1.0);
        }
        let contacts: Vec<ContactLoad> = [-3.0, 0.0, 4.1, 12.5, 24.9, 25.0, 27.0]
            .iter()
            .enumerate()
            .map(|(i, &x)| ContactLoad { x, speed: 35.0, force: [1e5 + 1e3 * i as f64, 0.0, 0.0], unsprung_mass: 0.0 })
            .collect();
        let (mut scratch, mut rails, mut response) = (RailScratch::default(), Vec::new(), RailResponse::default());
        let direct_midspan = beam.rails_and_acceleration(&contacts, 12.5, &mut scratch, &mut rails);
        beam.rail_response(&contacts, 12.5, &mut response);
        let f: Vec<f64> = contacts.iter().map(|c| c.force[0]).collect();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-3);
        for (i, rail) in rails.iter().enumerate() {
            assert!(close(response.free[i].u, rail.u) && close(response.free[i].v, rail.v), "contact {i}");
            assert!(
                close(response.acceleration(i, &f), rail.a),
                "contact {i}: {} vs {}",
                response.acceleration(i, &f),
                rail.a
            );
        }
        assert!(close(response.acceleration(contacts.len(), &f), direct_midspan));
    }
}
