//! The rail outputs split by their dependence on the wheel loads (modal superposition, thesis eq.
//! D.11, no wheelsets on the bridge side): at a communication point the displacements and velocities
//! do not depend on the loads, and the accelerations are a_i = a_free,i + Σ_j G_ij F_j with the gain
//! G_ij = −Σ_n φ_n(x_i) φ_n(x_j) / M_n. The part the state and the positions give is computed once per
//! point; the master's Newton steps on the loads then cost G F, and G is the interface Jacobian.

use faer::Mat;

use crate::beam::{ContactLoad, ModalBeam, Rail};
use crate::track::dot;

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
    /// A finite-element track's nodal values of Σ q φ, Σ q̇ φ, Σ q̈ φ, valid where `nodal_done`
    /// holds this evaluation's `stamp`.
    nodal: Vec<[[f64; 2]; 3]>,
    nodal_done: Vec<u64>,
    stamp: u64,
}

impl Default for RailResponse {
    fn default() -> Self {
        let empty = || Mat::<f64>::zeros(0, 0);
        RailResponse {
            free: vec![],
            gain: vec![],
            shapes: [empty(), empty(), empty()],
            states: empty(),
            nodal: vec![],
            nodal_done: vec![],
            stamp: 0,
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

/// Column k of an owned matrix as a slice (its columns are contiguous).
fn column_of(a: &Mat<f64>, k: usize) -> &[f64] {
    a.col(k).try_as_col_major().map(|c| c.as_slice()).unwrap_or_else(|| unreachable!("an owned column is contiguous"))
}

impl ModalBeam {
    /// The free rails under `contacts` (their positions and speeds; loads ignored) and at the fixed
    /// point `x`, and the gain G, into `out` (no allocation once it is large enough).
    pub fn rail_response(&self, contacts: &[ContactLoad], x: f64, out: &mut RailResponse) {
        let (modes, n) = (self.modes(), contacts.len());
        let RailResponse { free, gain, shapes, states, nodal, nodal_done, stamp } = out;
        let point = |k: usize| if k < n { contacts[k].x } else { x };
        // A row of G: the rail a contact reads is the span's, or the fixed point lies on it; a column:
        // the load acts on the span (the two differ within rounding of a support).
        let row = |k: usize| if k < n { self.rail_on_span(point(k)) } else { self.on_span(point(k)) };
        let column = |k: usize| self.on_span(point(k));
        // The beam's shapes (a finite-element track works from its nodal values instead).
        let columns = if self.track.is_none() { n + 1 } else { 0 };
        for shape in shapes.iter_mut() {
            shape.resize_with(modes, columns, |_, _| 0.0);
        }
        let [s0, s1, s2] = shapes;
        for k in 0..columns {
            let (Some(phi), Some(d1), Some(d2)) = (
                s0.col_mut(k).try_as_col_major_mut().map(|c| c.as_slice_mut()),
                s1.col_mut(k).try_as_col_major_mut().map(|c| c.as_slice_mut()),
                s2.col_mut(k).try_as_col_major_mut().map(|c| c.as_slice_mut()),
            ) else {
                unreachable!("an owned matrix's columns are contiguous")
            };
            if row(k) || column(k) {
                self.for_each_mode(point(k), |m, s, d, dd| {
                    phi[m] = s;
                    d1[m] = d;
                    d2[m] = dd;
                });
            } else {
                for c in [phi, d1, d2] {
                    c.fill(0.0);
                }
            }
        }
        states.resize_with(modes, 3, |_, _| 0.0);
        for m in 0..modes {
            let w = self.circular_frequency(m + 1);
            states[(m, 0)] = self.q[m];
            states[(m, 1)] = self.qd[m];
            states[(m, 2)] = -self.two_zeta_omega(m + 1) * self.qd[m] - w * w * self.q[m];
        }
        let (q, qd, qdd) = (column_of(states, 0), column_of(states, 1), column_of(states, 2));
        if let Some(track) = &self.track {
            nodal.resize(track.nodes(), [[0.0; 2]; 3]);
            nodal_done.resize(track.nodes(), 0);
            *stamp += 1;
        }
        let stamp = *stamp;
        // Per point: (w, ∂w/∂t, ∂²w/∂t²) along N and (w, ∂w/∂t) along N', w along N''.
        let mut derivatives = |k: usize| -> [f64; 6] {
            match &self.track {
                // From the nodal values of Σ q φ, Σ q̇ φ, Σ q̈ φ at the element's two nodes.
                Some(track) => {
                    let (e, [h0, h1, h2]) = track.weights(point(k));
                    let mut node = |j: usize| {
                        if nodal_done[j] != stamp {
                            nodal[j] = track.at_node(j, [q, qd, qdd]);
                            nodal_done[j] = stamp;
                        }
                        nodal[j]
                    };
                    let (a, b) = (node(e), node(e + 1));
                    let d = |i: usize| [a[i][0], a[i][1], b[i][0], b[i][1]];
                    let (dq, dqd, dqdd) = (d(0), d(1), d(2));
                    let c = |h: &[f64; 4], d: &[f64; 4]| h[0] * d[0] + h[1] * d[1] + h[2] * d[2] + h[3] * d[3];
                    [c(&h0, &dq), c(&h0, &dqd), c(&h0, &dqdd), c(&h1, &dq), c(&h1, &dqd), c(&h2, &dq)]
                }
                None => {
                    let (phi, d1, d2) = (column_of(&shapes[0], k), column_of(&shapes[1], k), column_of(&shapes[2], k));
                    [dot(phi, q), dot(phi, qd), dot(phi, qdd), dot(d1, q), dot(d1, qd), dot(d2, q)]
                }
            }
        };
        free.clear();
        for (k, c) in contacts.iter().enumerate() {
            if !self.rail_on_span(c.x) {
                free.push(Rail::default());
                continue;
            }
            let [w, w_t, w_tt, w_x, w_xt, w_xx] = derivatives(k);
            let v = c.speed;
            free.push(Rail { u: w, v: w_t + v * w_x, a: w_tt + 2.0 * v * w_xt + v * v * w_xx });
        }
        let at_x = if row(n) { derivatives(n)[2] } else { 0.0 };
        free.push(Rail { u: 0.0, v: 0.0, a: at_x });
        // G = −Φ Φᵀ / M_n over the load columns (symmetric among the contacts).
        let scale = -1.0 / self.modal_mass();
        gain.clear();
        gain.resize((n + 1) * n, 0.0);
        for i in (0..=n).filter(|&i| row(i)) {
            for j in (0..n).filter(|&j| column(j)) {
                let mirrored = j < i && i < n && row(j) && column(i);
                gain[i * n + j] = if mirrored {
                    gain[j * n + i]
                } else if let Some(track) = &self.track {
                    scale * track.flexibility(point(i), point(j))
                } else {
                    scale * dot(column_of(&shapes[0], i), column_of(&shapes[0], j))
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::RailScratch;

    /// Contacts at `xs` moving at `speed`, loads `base`, `base + step`, ….
    fn contacts(xs: &[f64], speed: f64, base: f64, step: f64) -> Vec<ContactLoad> {
        xs.iter()
            .enumerate()
            .map(|(i, &x)| ContactLoad { x, speed, force: [base + step * i as f64, 0.0, 0.0], unsprung_mass: 0.0 })
            .collect()
    }

    /// Asserts that the free part plus G F gives the direct evaluation's rails and acceleration at x,
    /// within `relative` of the larger (at least `floor`); returns both.
    fn split_against_direct(
        beam: &ModalBeam,
        contacts: &[ContactLoad],
        x: f64,
        relative: f64,
        floor: f64,
    ) -> (Vec<Rail>, RailResponse) {
        let (mut scratch, mut rails, mut response) = (RailScratch::default(), Vec::new(), RailResponse::default());
        let direct = beam.rails_and_acceleration(contacts, x, &mut scratch, &mut rails);
        beam.rail_response(contacts, x, &mut response);
        let f: Vec<f64> = contacts.iter().map(|c| c.force[0]).collect();
        let close = |a: f64, b: f64| (a - b).abs() <= relative * a.abs().max(b.abs()).max(floor);
        for (i, rail) in rails.iter().enumerate() {
            let (split, a) = (response.free[i], response.acceleration(i, &f));
            assert!(
                close(split.u, rail.u) && close(split.v, rail.v) && close(a, rail.a),
                "contact {i}: {split:?}, a {a}, against {rail:?}"
            );
        }
        assert!(close(response.acceleration(contacts.len(), &f), direct));
        (rails, response)
    }

    /// The split equals the direct evaluation (free part plus G F against the modal accelerations
    /// with the loads), contacts off, at and on the span.
    #[test]
    fn free_part_plus_gain_is_the_direct_evaluation() {
        let mut beam = ModalBeam::new(25.0, 7.0e9, 1.5e4, 0.02, 12);
        for n in 0..12 {
            beam.q[n] = 1e-3 * (0.7 * n as f64).sin() / (n as f64 + 1.0);
            beam.qd[n] = 1e-2 * (1.3 * n as f64).cos() / (n as f64 + 1.0);
        }
        let contacts = contacts(&[-3.0, 0.0, 4.1, 12.5, 24.9, 25.0, 27.0], 35.0, 1e5, 1e3);
        split_against_direct(&beam, &contacts, 12.5, 1e-12, 1e-3);
    }

    /// The same on a finite-element track (sine modes sampled at 9 nodes, Hermite between them),
    /// where the split takes other roads (the track's flexibility table, nodal sums): against the
    /// direct evaluation through the interpolated shapes, with contacts off the span, at both
    /// supports, within rounding past the far one, and between nodes.
    #[test]
    fn on_a_finite_element_track_the_split_is_the_direct_evaluation() {
        let (length, modes, nodes) = (24.0, 7, 9);
        let xs: Vec<f64> = (0..nodes).map(|k| length * k as f64 / (nodes - 1) as f64).collect();
        let values: Vec<f64> = xs
            .iter()
            .flat_map(|&x| {
                (1..=modes).flat_map(move |n| {
                    let beta = n as f64 * std::f64::consts::PI / length;
                    [(beta * x).sin() + 0.1 * (1.0 + x / length), beta * (beta * x).cos() + 0.1 / length]
                })
            })
            .collect();
        let omega: Vec<f64> = (1..=modes).map(|n| 10.0 * (n * n) as f64).collect();
        let track = crate::track::TrackModes::new(xs, values, omega).unwrap();
        let mut beam = ModalBeam::on_track(std::sync::Arc::new(track), 0.02);
        for n in 0..modes {
            beam.q[n] = 1e-3 * (0.9 * n as f64 + 0.3).sin();
            beam.qd[n] = 1e-2 * (1.7 * n as f64 + 0.2).cos();
        }
        let xs = [-2.0, 0.0, 4.1, 11.0, 12.0, 23.9, 24.0, 24.0 + 5e-13 * 24.0, 26.0];
        let contacts = contacts(&xs, 30.0, 9e4, 2e3);
        let (rails, response) = split_against_direct(&beam, &contacts, 12.0, 1e-11, 1e-6);
        // The rail at the left support reads the ground, the load there acts on the span.
        assert_eq!(rails[1], Rail::default());
        assert!(response.gain[2 * contacts.len() + 1] != 0.0, "a load at x = 0 moves the rail at 4.1 m");
    }
}
