//! Wheelsets on the bridge side of the partition: unsprung masses that follow the rail under their
//! contacts, so that their inertia m ẅ loads the beam here (thesis eq. D.48) and no acceleration
//! crosses the interface to the vehicle.
//!
//! * Instantaneously the modal accelerations solve (M I + Σ m_r φ_r φ_rᵀ) q̈ = −Σ φ_r (F_r + m_r c_r)
//!   − M (2ζω q̇ + ω² q), with c_r = 2ẋ ∂²w/∂x∂t + ẋ² ∂²w/∂x² the convective part of ẅ_r; by the
//!   Woodbury identity only a system of the size of the wheelsets on the span is solved.
//! * Over a step, ẅ_r(σ) is the quadratic through its value at the start and its unknown values at
//!   the middle and the end (Lobatto collocation). The beam is advanced exactly under
//!   F_r(σ) + m_r ẅ_r(σ) ([`crate::modal_step`]); the states at both nodes are affine in the unknowns,
//!   so the collocation conditions are one linear system of two rows per wheelset on the span. The
//!   quadratic is an interpolation, not an extrapolation, so the fast modes are not amplified.

use crate::beam::{ContactLoad, ModalBeam, StepCache, same_step};
use crate::modal_step::{FORCE_TERMS, ModeStep};
use crate::track::dot;
use crate::wheelset_scratch::{Instant, InstantScratch, StepScratch};

/// Solves A x = b (n × n, row-major, overwritten) by Gaussian elimination with partial pivoting; b
/// becomes x. Small systems only (one row per wheelset on the span).
fn solve_small(a: &mut [f64], b: &mut [f64], n: usize) {
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs())).unwrap_or(k);
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] -= f * a[k * n + j];
            }
            b[i] -= f * b[k];
        }
    }
    for k in (0..n).rev() {
        let mut v = b[k];
        for j in k + 1..n {
            v -= a[k * n + j] * b[j];
        }
        b[k] = v / a[k * n + k];
    }
}

impl ModalBeam {
    /// φ_n(x) of every mode into `out`.
    fn shapes_into(&self, x: f64, out: &mut [f64]) {
        self.for_each_mode(x, |n, s, _, _| out[n] = s);
    }

    /// The convective part of the rail acceleration under a contact at x moving at ẋ, from the state
    /// (q, q̇): Σ (2ẋ φ' q̇ + ẋ² φ'' q) (for the beam φ' = β cos βx, φ'' = −β² sin βx).
    fn convective(&self, x: f64, speed: f64, q: &[f64], qd: &[f64]) -> f64 {
        let mut c = 0.0;
        self.for_each_mode(x, |n, _, d, dd| c += 2.0 * speed * d * qd[n] + speed * speed * dd * q[n]);
        c
    }

    /// Modal accelerations of the state (q, q̇) under contacts at one instant (`s.instants`), with
    /// the wheelsets' inertia (module docs), into `qdd`.
    fn instant_accelerations(&self, q: &[f64], qd: &[f64], qdd: &mut [f64], s: &mut InstantScratch) {
        let modes = self.modes();
        let m = self.modal_mass();
        s.shape.resize(modes, 0.0);
        s.wheel_shapes.clear();
        s.wheel_masses.clear();
        for n in 0..modes {
            let w = self.circular_frequency(n + 1);
            qdd[n] = -m * (self.two_zeta_omega(n + 1) * qd[n] + w * w * q[n]);
        }
        for c in s.instants.iter().filter(|c| self.on_span(c.x)) {
            self.shapes_into(c.x, &mut s.shape);
            let load = c.force + c.mass * self.convective(c.x, c.speed, q, qd);
            for (r, sh) in qdd.iter_mut().zip(&s.shape) {
                *r -= sh * load;
            }
            if c.mass > 0.0 {
                s.wheel_shapes.extend_from_slice(&s.shape);
                s.wheel_masses.push(c.mass);
            }
        }
        self.solve_mass_matrix(&s.wheel_shapes, &s.wheel_masses, qdd, &mut s.small, &mut s.small_rhs);
    }

    /// Solves (M I + U D Uᵀ) y = r in place (r becomes y), with U's columns the wheelsets' mode shapes
    /// (`shapes`, wheelset-major) and D their masses: y = (r − U (M D⁻¹ + UᵀU)⁻¹ Uᵀ r) / M.
    fn solve_mass_matrix(&self, shapes: &[f64], masses: &[f64], r: &mut [f64], a: &mut Vec<f64>, b: &mut Vec<f64>) {
        let modes = self.modes();
        let m = self.modal_mass();
        let k = masses.len();
        if k > 0 {
            let column = |j: usize| &shapes[j * modes..(j + 1) * modes];
            a.clear();
            b.clear();
            b.extend((0..k).map(|j| dot(column(j), r)));
            for (i, mi) in masses.iter().enumerate() {
                a.extend((0..k).map(|j| dot(column(i), column(j)) + if i == j { m / mi } else { 0.0 }));
            }
            solve_small(a, b, k);
            for (j, bj) in b.iter().enumerate() {
                for (rn, s) in r.iter_mut().zip(column(j)) {
                    *rn -= s * bj;
                }
            }
        }
        r.iter_mut().for_each(|v| *v /= m);
    }

    /// Modal accelerations now, with the forces F₀ and the wheelsets' inertia, into `qdd`.
    pub fn modal_accelerations(&self, contacts: &[ContactLoad], qdd: &mut Vec<f64>, scratch: &mut InstantScratch) {
        qdd.clear();
        qdd.resize(self.modes(), 0.0);
        scratch.instants.clear();
        scratch.instants.extend(contacts.iter().map(|c| Instant {
            x: c.x,
            speed: c.speed,
            force: c.force[0],
            mass: c.unsprung_mass,
        }));
        self.instant_accelerations(&self.q, &self.qd, qdd, scratch);
    }

    /// The modal accelerations that forces `seed[j]` (downward) at the contacts `forced[j]` add, with
    /// the wheelsets' inertia: (M I + Σ m φφᵀ)⁻¹ (−Σ_j φ(x_j) seed_j) (a force off the span adds
    /// nothing), from the contacts' mode shapes ([`ModalBeam::shapes_at`], contact-major).
    pub fn modal_force_derivative(
        &self,
        contacts: &[ContactLoad],
        shapes: &[f64],
        forced: &[usize],
        seed: &[f64],
    ) -> Vec<f64> {
        let modes = self.modes();
        let shape = |j: usize| &shapes[j * modes..(j + 1) * modes];
        let mut d = vec![0.0; modes];
        for (&j, &s) in forced.iter().zip(seed) {
            if self.on_span(contacts[j].x) {
                d.iter_mut().zip(shape(j)).for_each(|(dn, sn)| *dn -= sn * s);
            }
        }
        let mut wheels = Vec::new();
        let mut masses = Vec::new();
        for (j, c) in contacts.iter().enumerate().filter(|(_, c)| c.unsprung_mass > 0.0 && self.on_span(c.x)) {
            wheels.extend_from_slice(shape(j));
            masses.push(c.unsprung_mass);
        }
        self.solve_mass_matrix(&wheels, &masses, &mut d, &mut vec![], &mut vec![]);
        d
    }

    /// Rail accelerations under the contacts with a wheelset at τ = a of a step (their positions and
    /// forces then), from the current state, into `out`: 0 for contacts off the span or without one.
    fn wheelset_accelerations_at(&self, a: f64, contacts: &[ContactLoad], out: &mut Vec<f64>, s: &mut InstantScratch) {
        s.instants.clear();
        s.instants.extend(contacts.iter().map(|c| {
            let [f0, f1, f2] = c.force;
            Instant { x: c.x + c.speed * a, speed: c.speed, force: f0 + f1 * a + f2 * a * a, mass: c.unsprung_mass }
        }));
        let mut qdd = std::mem::take(&mut s.qdd);
        qdd.resize(self.modes(), 0.0);
        self.instant_accelerations(&self.q, &self.qd, &mut qdd, s);
        out.clear();
        // A contact that enters at τ = a may sit a rounding error left of the support.
        let tolerance = 1e-12 * self.length;
        out.extend(s.instants.iter().map(|c| {
            if c.mass > 0.0 && (-tolerance..=self.length).contains(&c.x) {
                let mut phi_qdd = 0.0;
                self.for_each_mode(c.x, |n, sh, _, _| phi_qdd += sh * qdd[n]);
                phi_qdd + self.convective(c.x, c.speed, &self.q, &self.qd)
            } else {
                0.0
            }
        }));
        s.qdd = qdd;
    }

    /// [`ModalBeam::advance`] with wheelsets on the span (module docs).
    pub(crate) fn advance_with_wheelsets(
        &mut self,
        time: f64,
        h: f64,
        parts: usize,
        contacts: &[ContactLoad],
        cache: &mut StepCache,
    ) {
        let mut cuts = std::mem::take(&mut cache.cuts);
        let uniform = self.cuts_into(h, parts, contacts, &mut cuts);
        let mut scratch = std::mem::take(&mut cache.wheelsets);
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if same_step(uniform, b - a, time + a) {
                let (steps, half) = self.cached_steps_and_halves(time + a, uniform, cache);
                self.advance_part_with_wheelsets(a, b, contacts, &steps, &half, &mut scratch);
                cache.put_back(uniform, time + a, steps);
                cache.put_back_halves(uniform, time + a, half);
            } else {
                let (steps, half) = (self.mode_steps(b - a), self.mode_steps(0.5 * (b - a)));
                self.advance_part_with_wheelsets(a, b, contacts, &steps, &half, &mut scratch);
            }
        }
        cache.wheelsets = scratch;
        cache.cuts = cuts;
    }

    /// The mode steps of a full step and of its half, from the cache or new (taken out of it).
    fn cached_steps_and_halves(&self, time: f64, h: f64, cache: &mut StepCache) -> (Vec<ModeStep>, Vec<ModeStep>) {
        let steps = self.cached_steps(time, h, cache);
        let half = match cache.take_halves(h, time) {
            Some(half) if half.len() == steps.len() => half,
            _ => self.mode_steps(0.5 * h),
        };
        (steps, half)
    }

    /// One part [a, b] where no contact enters or leaves, by collocation of the wheelsets' inertia at
    /// the Lobatto points σ = 0, hp/2, hp of the part: ẅ_j(σ) = S_j ℓ₀ + E_j ℓ₁ + G_j ℓ₂ with S_j the
    /// value at the start and the unknowns E_j, G_j fixed by ẅ_j(hp/2) = E_j, ẅ_j(hp) = G_j.
    #[allow(clippy::too_many_arguments)]
    fn advance_part_with_wheelsets(
        &mut self,
        a: f64,
        b: f64,
        contacts: &[ContactLoad],
        steps: &[ModeStep],
        half: &[ModeStep],
        s: &mut StepScratch,
    ) {
        let modes = self.modes();
        let hp = b - a;
        let mid = 0.5 * (a + b);
        self.wheelset_accelerations_at(a, contacts, &mut s.start, &mut s.instant);
        s.on.clear();
        s.on.extend((0..contacts.len()).filter(|&j| self.on_span(contacts[j].x + contacts[j].speed * mid)));
        s.wheels.clear();
        s.wheels.extend(s.on.iter().copied().filter(|&j| contacts[j].unsprung_mass > 0.0));
        let k = s.wheels.len();
        let n = 2 * k;
        // Lagrange polynomials of the nodes 0, hp/2, hp, as coefficients of 1, σ, σ².
        let l0 = [1.0, -3.0 / hp, 2.0 / (hp * hp)];
        let lagrange = [[0.0, 4.0 / hp, -4.0 / (hp * hp)], [0.0, -1.0 / hp, 2.0 / (hp * hp)]];
        let force_at = |c: &ContactLoad, sigma: f64| {
            let t = a + sigma;
            c.force[0] + c.force[1] * t + c.force[2] * t * t
        };
        // The forcing known before the solve: the loads and each wheelset's start value.
        s.coefficients.clear();
        s.coefficients.resize(modes, [0.0; FORCE_TERMS]);
        for &j in &s.on {
            let c = &contacts[j];
            let [f0, f1, f2] = c.force;
            let mut g = [f0 + f1 * a + f2 * a * a, f1 + 2.0 * f2 * a, f2];
            for (gk, lk) in g.iter_mut().zip(l0) {
                *gk += c.unsprung_mass * s.start[j] * lk;
            }
            self.add_modal_forcing(c.x + c.speed * a, c.speed, hp, g, &mut s.coefficients);
        }
        // State blocks: [node][q | q̇][mode]; the known part from the current state.
        let block = 4 * modes;
        s.bases.clear();
        s.bases.resize(block, 0.0);
        for (node, propagators) in [half, steps].into_iter().enumerate() {
            for (mode, step) in propagators.iter().enumerate() {
                let (mut q, mut qd) = (self.q[mode], self.qd[mode]);
                step.apply(&mut q, &mut qd, &s.coefficients[mode]);
                s.bases[node * 2 * modes + mode] = q;
                s.bases[node * 2 * modes + modes + mode] = qd;
            }
        }
        // Responses at both nodes to each unknown u = node · k + r (node 0: E, node 1: G), from rest.
        s.responses.clear();
        s.responses.resize(n * block, 0.0);
        for (l, weights) in lagrange.iter().enumerate() {
            for r in 0..k {
                let c = &contacts[s.wheels[r]];
                s.unit.clear();
                s.unit.resize(modes, [0.0; FORCE_TERMS]);
                self.add_modal_forcing(
                    c.x + c.speed * a,
                    c.speed,
                    hp,
                    weights.map(|v| c.unsprung_mass * v),
                    &mut s.unit,
                );
                let response = &mut s.responses[(l * k + r) * block..(l * k + r + 1) * block];
                for (node, propagators) in [half, steps].into_iter().enumerate() {
                    for (mode, step) in propagators.iter().enumerate() {
                        let (mut q, mut qd) = (0.0, 0.0);
                        step.apply(&mut q, &mut qd, &s.unit[mode]);
                        response[node * 2 * modes + mode] = q;
                        response[node * 2 * modes + modes + mode] = qd;
                    }
                }
            }
        }
        // Mode shapes at both nodes of every contact on the span.
        let on_count = s.on.len();
        s.shapes.clear();
        s.shapes.resize(2 * on_count * modes, 0.0);
        for (node, sigma) in [0.5 * hp, hp].into_iter().enumerate() {
            for (p, &j) in s.on.iter().enumerate() {
                let x = contacts[j].x + contacts[j].speed * (a + sigma);
                let at = (node * on_count + p) * modes;
                self.for_each_mode(x, |mode, sh, _, _| s.shapes[at + mode] = sh);
            }
        }
        // Collocation at each node: ẅ_i = φ_i·q̈ + c_i, with M q̈ = −Σ φ (F + m ẅ) − M (2ζω q̇ + ω² q).
        let m = self.modal_mass();
        s.matrix.clear();
        s.matrix.resize(n * n, 0.0);
        s.rhs.clear();
        s.rhs.resize(n, 0.0);
        let position = |on: &[usize], j: usize| on.iter().position(|&o| o == j).expect("a wheelset on the span");
        for (node, sigma) in [0.5 * hp, hp].into_iter().enumerate() {
            let shape = |p: usize| &s.shapes[(node * on_count + p) * modes..(node * on_count + p + 1) * modes];
            // L_i(q, q̇) = φ_i·(−2ζω q̇ − ω² q) + c_i(q, q̇), on the node's block of a state vector.
            let state_term = |i: usize, state: &[f64]| {
                let phi = shape(position(&s.on, i));
                let (q, qd) = state[node * 2 * modes..(node + 1) * 2 * modes].split_at(modes);
                let mut v = 0.0;
                for mode in 0..modes {
                    let w = self.circular_frequency(mode + 1);
                    v -= phi[mode] * (self.two_zeta_omega(mode + 1) * qd[mode] + w * w * q[mode]);
                }
                v + self.convective(contacts[i].x + contacts[i].speed * (a + sigma), contacts[i].speed, q, qd)
            };
            for r in 0..k {
                let i = s.wheels[r];
                let row = node * k + r;
                let phi_i = shape(position(&s.on, i));
                let mut value = state_term(i, &s.bases);
                for (p, &j) in s.on.iter().enumerate() {
                    value -= dot(phi_i, shape(p)) * force_at(&contacts[j], sigma) / m;
                }
                s.rhs[row] = value;
                for u in 0..n {
                    let mut coupling = state_term(i, &s.responses[u * block..(u + 1) * block]);
                    if u / k == node {
                        let j = s.wheels[u % k];
                        coupling -= dot(phi_i, shape(position(&s.on, j))) * contacts[j].unsprung_mass / m;
                    }
                    s.matrix[row * n + u] = if row == u { 1.0 } else { 0.0 } - coupling;
                }
            }
        }
        solve_small(&mut s.matrix, &mut s.rhs, n);
        for mode in 0..modes {
            let (mut q, mut qd) = (s.bases[2 * modes + mode], s.bases[3 * modes + mode]);
            for (u, z) in s.rhs.iter().enumerate() {
                let response = &s.responses[u * block..(u + 1) * block];
                q += z * response[2 * modes + mode];
                qd += z * response[3 * modes + mode];
            }
            self.q[mode] = q;
            self.qd[mode] = qd;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_systems_are_solved_with_pivoting() {
        let mut a = vec![0.0, 2.0, 1.0, 1.0];
        let mut b = vec![4.0, 3.0];
        solve_small(&mut a, &mut b, 2);
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15, "{b:?}");
    }
}
