//! The equations of motion of the crossing in modal coordinates: thesis eqs. (D.32)–(D.33) for any
//! number of sprung masses, (D.45)–(D.47) for 2-DOF bogies and (D.48)–(D.51) for full coaches,
//! generalised to n modes, modal damping, primary dampers whose rate includes the convective term
//! v ∂w/∂x, unsprung masses, and moving constant forces.
//!
//! With w(x, t) = Σ q_n(t) sin(β_n x) (D.14), a contact r at x_r(t) = v t − d_r on the span, the
//! primary suspension's elongation s_r = u_r − w(x_r, t) (u_r the dof above it) and its tension
//! P_r = k_r s_r + c_r ṡ_r:
//!
//! * beam, mode n: M (q̈_n + 2ζω_n q̇_n + ω_n² q_n) = Σ_r F_r sin(β_n x_r), with M = m_b L/2 and the
//!   upward force on the beam F_r = −m_r g − m_w,r ẅ_r + P_r (D.26, D.39, D.48), or −P for a force;
//! * the unsprung mass m_w,r follows the rail, so its acceleration is the total second derivative
//!   ẅ_r = Σ_n [sin(β_n x_r) q̈_n + 2 v β_n cos(β_n x_r) q̇_n − v² β_n² sin(β_n x_r) q_n]. D.48 writes
//!   ∂²u_b/∂t²; the convective terms are what a wheel moving along a deflected rail feels. Its q̈ part
//!   makes the modal mass matrix M I + Σ_r m_w,r φ_r φ_rᵀ, which changes as the contacts move;
//! * the vehicles' own equations are in [`crate::vehicle`], driven by the tensions P_r.
//!
//! A contact off the span has w = 0 (rigid track) and does not load the beam. Three more states
//! integrate the energy flows: the work supplied by the prescribed horizontal motion, −F v ∂w/∂x, the
//! power dissipated in the vehicles' dampers, and in the beam's modal damping.

use crate::crossing::Crossing;
use crate::dop853::OdeSystem;
use crate::vehicle::{Contact, Rider};

/// q̈_n = Q_n / M − 2ζω_n q̇_n − ω_n² q_n (elementwise; compiled also for wider vector units, with
/// the same arithmetic in each).
#[allow(clippy::too_many_arguments)]
#[multiversion::multiversion(targets("x86_64+avx512f+avx2", "x86_64+avx2", "aarch64+neon"))]
fn update_modes(
    dq: &mut [f64],
    dqd: &mut [f64],
    q: &[f64],
    qd: &[f64],
    omegas: &[f64],
    force: &[f64],
    zetas: &[f64],
    inverse_mass: f64,
) {
    let modes = dq.iter_mut().zip(dqd.iter_mut()).zip(q).zip(qd).zip(omegas).zip(force).zip(zetas);
    for ((((((dq, dqd), q), qd), w), f), zeta) in modes {
        *dq = *qd;
        *dqd = f * inverse_mass - 2.0 * zeta * w * qd - w * w * q;
    }
}

/// Solves A x = b in place (b becomes x) for a symmetric positive definite n × n matrix A, row-major,
/// by Cholesky factorisation (A is overwritten by its factor).
fn solve_symmetric_positive(a: &mut [f64], b: &mut [f64], n: usize) {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut v = a[i * n + j];
            for k in 0..j {
                v -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = v / d;
        }
    }
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            v -= a[i * n + k] * b[k];
        }
        b[i] = v / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in i + 1..n {
            v -= a[k * n + i] * b[k];
        }
        b[i] = v / a[i * n + i];
    }
}

/// Index ranges of the state vector: [q (M), q̇ (M), y (N), ẏ (N), work, vehicle loss, beam loss],
/// with y the vehicles' degrees of freedom in contact order.
#[derive(Clone, Copy, Debug)]
pub struct StateLayout {
    /// Modes M.
    pub modes: usize,
    /// Vehicle degrees of freedom N.
    pub dofs: usize,
}

impl StateLayout {
    /// The layout of a crossing.
    pub fn of(crossing: &Crossing) -> Self {
        StateLayout { modes: crossing.beam.modes, dofs: crossing.riders().map(|r| r.dofs()).sum() }
    }
    /// Total state length 2M + 2N + 3.
    pub fn dimension(&self) -> usize {
        2 * self.modes + 2 * self.dofs + 3
    }
    /// Index of q_1.
    pub fn q(&self) -> usize {
        0
    }
    /// Index of q̇_1.
    pub fn q_rate(&self) -> usize {
        self.modes
    }
    /// Index of the first vehicle dof.
    pub fn u(&self) -> usize {
        2 * self.modes
    }
    /// Index of the first vehicle dof's rate.
    pub fn u_rate(&self) -> usize {
        2 * self.modes + self.dofs
    }
    /// Index of the work supplied by the horizontal motion, J.
    pub fn drive_work(&self) -> usize {
        2 * self.modes + 2 * self.dofs
    }
    /// Index of the energy dissipated in the vehicle dampers, J.
    pub fn vehicle_loss(&self) -> usize {
        self.drive_work() + 1
    }
    /// Index of the energy dissipated by the beam's modal damping, J.
    pub fn beam_loss(&self) -> usize {
        self.drive_work() + 2
    }
}

/// The rail under a contact: deflection, its partial time derivative and its slope.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailState {
    /// w(x, t), m.
    pub deflection: f64,
    /// ∂w/∂t, m/s.
    pub rate: f64,
    /// ∂w/∂x.
    pub slope: f64,
    /// The convective part of the acceleration under the moving contact, 2v ∂²w/∂x∂t + v² ∂²w/∂x², m/s².
    pub convective_acceleration: f64,
}

impl RailState {
    /// The total time derivative under a contact moving at `speed`: ∂w/∂t + v ∂w/∂x.
    pub fn contact_velocity(&self, speed: f64) -> f64 {
        self.rate + speed * self.slope
    }
}

/// What [`OdeSystem::derivative`] found at a vehicle contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactState {
    /// The rail under it.
    pub rail: RailState,
    /// Whether it is on the span.
    pub on_span: bool,
    /// Primary suspension elongation s and its rate ṡ.
    pub elongation: (f64, f64),
    /// Upward force on the track F (D.48; the wheel load on the rail is −F). It loads the beam only
    /// when on the span.
    pub force_on_track: f64,
    /// Total acceleration of the rail under it (of the unsprung mass), m/s².
    pub rail_acceleration: f64,
}

/// A vehicle with its place in the state vector and in the contact list.
struct Placed<'a> {
    rider: &'a dyn Rider,
    dof: usize,
    contact: usize,
    contacts: usize,
}

/// The right-hand side for one interval between events, where the set of contacts on the span is fixed.
pub struct CrossingOde<'a> {
    crossing: &'a Crossing,
    layout: StateLayout,
    riders: Vec<Placed<'a>>,
    contacts: Vec<Contact>,
    /// Index among the vehicle dofs of the dof above each contact.
    primary_dofs: Vec<usize>,
    contact_on_span: Vec<bool>,
    force_on_span: Vec<bool>,
    betas: Vec<f64>,
    omegas: Vec<f64>,
    /// Each mode's damping ratio.
    zetas: Vec<f64>,
    modal_mass: f64,
    /// Whether an unsprung mass is on the span (the modal mass matrix is then full).
    unsprung_on_span: bool,
    /// sin(β_n x) of the contact being evaluated (scratch).
    shape: Vec<f64>,
    /// φ_n'(x) of the contact being evaluated (scratch).
    slope: Vec<f64>,
    /// φ_n''(x) of the contact being evaluated (scratch).
    curvature: Vec<f64>,
    /// sin(β_n x_r) of every vehicle contact, contact-major (scratch).
    contact_shapes: Vec<f64>,
    /// Generalised forces (scratch).
    modal_force: Vec<f64>,
    /// Modal mass matrix (scratch).
    mass_matrix: Vec<f64>,
    /// Per vehicle contact, from the last evaluation.
    states: Vec<ContactState>,
    /// Primary tensions (scratch).
    tensions: Vec<f64>,
}

impl<'a> CrossingOde<'a> {
    /// The equations for the interval whose midpoint is `t_mid` (which decides who is on the span).
    pub fn new(crossing: &'a Crossing, t_mid: f64) -> Self {
        let beam = &crossing.beam;
        let m = beam.modes;
        let mut riders = Vec::new();
        let mut primary_dofs = Vec::new();
        let (mut dof, mut contact) = (0, 0);
        for rider in crossing.riders() {
            let own = rider.contacts();
            primary_dofs.extend(own.iter().map(|c| dof + c.primary_dof));
            let contacts = own.len();
            riders.push(Placed { rider, dof, contact, contacts });
            dof += rider.dofs();
            contact += contacts;
        }
        let contacts = crossing.vehicle_contacts();
        let on_span = |offset: f64| crossing.on_span(crossing.position(offset, t_mid));
        let contact_on_span: Vec<bool> = contacts.iter().map(|c| on_span(c.offset)).collect();
        let unsprung_on_span = contacts.iter().zip(&contact_on_span).any(|(c, on)| *on && c.unsprung_mass > 0.0);
        CrossingOde {
            crossing,
            layout: StateLayout::of(crossing),
            riders,
            force_on_span: crossing.forces.iter().map(|f| on_span(f.offset)).collect(),
            betas: (1..=m).map(|n| beam.wavenumber(n)).collect(),
            omegas: (1..=m).map(|n| beam.circular_frequency(n)).collect(),
            zetas: (1..=m).map(|n| beam.damping(n)).collect(),
            modal_mass: beam.modal_mass(),
            unsprung_on_span,
            shape: vec![0.0; m],
            slope: vec![0.0; m],
            curvature: vec![0.0; m],
            contact_shapes: vec![0.0; m * contacts.len()],
            modal_force: vec![0.0; m],
            mass_matrix: vec![0.0; m * m],
            states: vec![ContactState::default(); contacts.len()],
            tensions: vec![0.0; contacts.len()],
            contacts,
            primary_dofs,
            contact_on_span,
        }
    }

    /// The state layout.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// The vehicle contacts, in order.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// What the last [`OdeSystem::derivative`] call found at vehicle contact r.
    pub fn contact_state(&self, r: usize) -> ContactState {
        self.states[r]
    }

    /// The car-body point above each vehicle contact, from a slice of dof values (displacements,
    /// velocities or accelerations), into `out`.
    pub fn body_points(&self, dofs: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for p in &self.riders {
            let values = &dofs[p.dof..p.dof + p.rider.dofs()];
            out.extend((0..p.contacts).map(|j| p.rider.body_point(j, values)));
        }
    }

    /// Kinetic and strain energy of the vehicles, with the unsprung masses' kinetic energy and the
    /// gravity potential Σ m_r g w(x_r) of the carried masses, J; valid after a derivative call on `y`.
    pub fn vehicle_energy(&self, y: &[f64]) -> f64 {
        let l = self.layout;
        let (x, xd) = (&y[l.u()..l.u() + l.dofs], &y[l.u_rate()..l.u_rate() + l.dofs]);
        let speed = self.crossing.speed;
        let g = self.crossing.gravity;
        let mut e: f64 = self
            .riders
            .iter()
            .map(|p| p.rider.internal_energy(&x[p.dof..p.dof + p.rider.dofs()], &xd[p.dof..p.dof + p.rider.dofs()]))
            .sum();
        for (c, s) in self.contacts.iter().zip(&self.states) {
            let rail_velocity = s.rail.contact_velocity(speed);
            e += 0.5 * c.primary.stiffness * s.elongation.0.powi(2)
                + 0.5 * c.unsprung_mass * rail_velocity * rail_velocity
                + c.carried_mass * g * s.rail.deflection;
        }
        e
    }

    /// Fills the mode shapes and their first two derivatives at x: a table's, or the sines' by the
    /// rotation sin((n+1)θ) = sin nθ cos θ + cos nθ sin θ.
    fn load_shapes(&mut self, x: f64) {
        if let Some(table) = &self.crossing.beam.table {
            for n in 0..self.shape.len() {
                [self.shape[n], self.slope[n], self.curvature[n]] = table.shape(n + 1, x);
            }
            return;
        }
        let theta = self.betas[0] * x;
        let (s1, c1) = theta.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for n in 0..self.shape.len() {
            let b = self.betas[n];
            (self.shape[n], self.slope[n], self.curvature[n]) = (s, b * c, -b * b * s);
            (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
        }
    }

    /// The rail at x from the modal state; `shape` must hold the shapes at x.
    fn rail_from_shapes(&self, y: &[f64]) -> RailState {
        let l = self.layout;
        let v = self.crossing.speed;
        let q = &y[l.q()..l.q() + l.modes];
        let qd = &y[l.q_rate()..l.q_rate() + l.modes];
        let mut rail = RailState::default();
        for ((((q, qd), s), d), dd) in q.iter().zip(qd).zip(&self.shape).zip(&self.slope).zip(&self.curvature) {
            rail.deflection += q * s;
            rail.rate += qd * s;
            rail.slope += q * d;
            rail.convective_acceleration += 2.0 * v * d * qd + v * v * dd * q;
        }
        rail
    }

    /// The rail under a contact at x (w = 0 off the span).
    pub fn rail_at(&mut self, x: f64, on_span: bool, y: &[f64]) -> RailState {
        if !on_span {
            return RailState::default();
        }
        self.load_shapes(x);
        self.rail_from_shapes(y)
    }

    /// Rails, primary tensions and the forces on the beam that do not depend on q̈, per contact; the
    /// generalised forces of those, and the modal mass matrix if an unsprung mass is on the span.
    fn load_beam(&mut self, t: f64, y: &[f64]) -> (f64, f64) {
        let l = self.layout;
        let m = l.modes;
        let speed = self.crossing.speed;
        let g = self.crossing.gravity;
        self.modal_force.fill(0.0);
        if self.unsprung_on_span {
            self.mass_matrix.fill(0.0);
            for n in 0..m {
                self.mass_matrix[n * m + n] = self.modal_mass;
            }
        }
        let mut vehicle_loss = 0.0;
        for r in 0..self.contacts.len() {
            let c = self.contacts[r];
            let on_span = self.contact_on_span[r];
            let rail = self.rail_at(self.crossing.position(c.offset, t), on_span, y);
            let dof = self.primary_dofs[r];
            let upper = (y[l.u() + dof], y[l.u_rate() + dof]);
            let elongation = (upper.0 - rail.deflection, upper.1 - rail.contact_velocity(speed));
            let tension = c.primary.tension(elongation.0, elongation.1);
            vehicle_loss += c.primary.damping * elongation.1 * elongation.1;
            self.tensions[r] = tension;
            let partial_force = -c.carried_mass * g + tension - c.unsprung_mass * rail.convective_acceleration;
            self.states[r] = ContactState {
                rail,
                on_span,
                elongation,
                force_on_track: partial_force,
                rail_acceleration: rail.convective_acceleration,
            };
            if on_span {
                for (f, s) in self.modal_force.iter_mut().zip(&self.shape) {
                    *f += partial_force * s;
                }
                self.contact_shapes[r * m..(r + 1) * m].copy_from_slice(&self.shape);
                if c.unsprung_mass > 0.0 {
                    for i in 0..m {
                        for j in 0..m {
                            self.mass_matrix[i * m + j] += c.unsprung_mass * self.shape[i] * self.shape[j];
                        }
                    }
                }
            }
        }
        let mut drive_power = 0.0;
        for j in 0..self.crossing.forces.len() {
            if !self.force_on_span[j] {
                continue;
            }
            let load = &self.crossing.forces[j];
            let rail = self.rail_at(self.crossing.position(load.offset, t), true, y);
            for (f, s) in self.modal_force.iter_mut().zip(&self.shape) {
                *f -= load.force * s;
            }
            drive_power += load.force * speed * rail.slope;
        }
        (drive_power, vehicle_loss)
    }
}

impl OdeSystem for CrossingOde<'_> {
    fn dimension(&self) -> usize {
        self.layout.dimension()
    }

    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let l = self.layout;
        let m = l.modes;
        let speed = self.crossing.speed;
        let (mut drive_power, mut vehicle_loss) = self.load_beam(t, y);
        for p in &self.riders {
            let (a, b) = (p.dof, p.dof + p.rider.dofs());
            dydt[l.u() + a..l.u() + b].copy_from_slice(&y[l.u_rate() + a..l.u_rate() + b]);
            let (x, xd) = (&y[l.u() + a..l.u() + b], &y[l.u_rate() + a..l.u_rate() + b]);
            p.rider.accelerations(
                x,
                xd,
                &self.tensions[p.contact..p.contact + p.contacts],
                &mut dydt[l.u_rate() + a..l.u_rate() + b],
            );
            vehicle_loss += p.rider.internal_dissipation(x, xd);
        }
        let (q, rest) = y.split_at(m);
        let qd = &rest[..m];
        let (dq, rest) = dydt.split_at_mut(m);
        let dqd = &mut rest[..m];
        if self.unsprung_on_span {
            // (M I + Σ m_w φ φᵀ) q̈ = Q − M (2ζω q̇ + ω² q).
            dq.copy_from_slice(qd);
            for n in 0..m {
                let w = self.omegas[n];
                dqd[n] = self.modal_force[n] - self.modal_mass * (2.0 * self.zetas[n] * w * qd[n] + w * w * q[n]);
            }
            solve_symmetric_positive(&mut self.mass_matrix, dqd, m);
        } else {
            update_modes(dq, dqd, q, qd, &self.omegas, &self.modal_force, &self.zetas, 1.0 / self.modal_mass);
        }
        for (r, s) in self.states.iter_mut().enumerate() {
            if !s.on_span {
                continue;
            }
            let shapes = &self.contact_shapes[r * m..(r + 1) * m];
            let modal_acceleration: f64 = shapes.iter().zip(dqd.iter()).map(|(s, a)| s * a).sum();
            s.rail_acceleration += modal_acceleration;
            s.force_on_track -= self.contacts[r].unsprung_mass * modal_acceleration;
            drive_power -= s.force_on_track * speed * s.rail.slope;
        }
        let beam_loss: f64 =
            self.omegas.iter().zip(qd).zip(&self.zetas).map(|((w, qd), z)| 2.0 * z * w * qd * qd).sum::<f64>()
                * self.modal_mass;
        dydt[l.drive_work()] = drive_power;
        dydt[l.vehicle_loss()] = vehicle_loss;
        dydt[l.beam_loss()] = beam_loss;
    }
}
