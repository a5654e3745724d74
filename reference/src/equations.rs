//! The equations of motion of the crossing in modal coordinates: thesis eqs. (D.32)–(D.33) for any
//! number of sprung masses, generalised to n modes, modal damping, a primary damper whose rate
//! includes the convective term v ∂w/∂x, and moving constant forces.
//!
//! With w(x, t) = Σ q_n(t) sin(β_n x) (D.14), a contact r at x_r(t) = v t − d_r on the span and its
//! spring elongation s_r = u_r − w(x_r, t):
//!
//! * beam, mode n: M (q̈_n + 2ζω_n q̇_n + ω_n² q_n) = Σ_r F_r sin(β_n x_r), with M = m_b L/2 and the
//!   upward force on the beam F_r = −m_r g + k_r s_r + c_r ṡ_r (D.26, D.39), or −P_r for a force;
//! * mass r: m_r ü_r = −k_r s_r − c_r ṡ_r (D.33), where ṡ_r = u̇_r − (∂w/∂t + v ∂w/∂x)(x_r, t).
//!
//! A contact off the span has w = 0 (rigid track) and does not load the beam. Three more states
//! integrate the energy flows: the work supplied by the prescribed horizontal motion, −F v ∂w/∂x, the
//! power dissipated in the primary dampers, c ṡ², and in the beam's modal damping.

use crate::crossing::Crossing;
use crate::dop853::OdeSystem;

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
    zeta: f64,
    inverse_mass: f64,
) {
    for (((((dq, dqd), q), qd), w), f) in dq.iter_mut().zip(dqd.iter_mut()).zip(q).zip(qd).zip(omegas).zip(force) {
        *dq = *qd;
        *dqd = f * inverse_mass - 2.0 * zeta * w * qd - w * w * q;
    }
}

/// Index ranges of the state vector: [q (M), q̇ (M), u (N), u̇ (N), work, vehicle loss, beam loss].
#[derive(Clone, Copy, Debug)]
pub struct StateLayout {
    /// Modes M.
    pub modes: usize,
    /// Sprung masses N.
    pub masses: usize,
}

impl StateLayout {
    /// Total state length 2M + 2N + 3.
    pub fn dimension(&self) -> usize {
        2 * self.modes + 2 * self.masses + 3
    }
    /// Index of q_1.
    pub fn q(&self) -> usize {
        0
    }
    /// Index of q̇_1.
    pub fn q_rate(&self) -> usize {
        self.modes
    }
    /// Index of u_1.
    pub fn u(&self) -> usize {
        2 * self.modes
    }
    /// Index of u̇_1.
    pub fn u_rate(&self) -> usize {
        2 * self.modes + self.masses
    }
    /// Index of the work supplied by the horizontal motion, J.
    pub fn drive_work(&self) -> usize {
        2 * self.modes + 2 * self.masses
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
}

impl RailState {
    /// The total time derivative under a contact moving at `speed`: ∂w/∂t + v ∂w/∂x.
    pub fn contact_velocity(&self, speed: f64) -> f64 {
        self.rate + speed * self.slope
    }
}

/// The right-hand side for one interval between events, where the set of contacts on the span is fixed.
pub struct CrossingOde<'a> {
    crossing: &'a Crossing,
    layout: StateLayout,
    mass_on_span: Vec<bool>,
    force_on_span: Vec<bool>,
    betas: Vec<f64>,
    omegas: Vec<f64>,
    modal_mass: f64,
    /// sin(β_n x) of the contact being evaluated (scratch).
    shape: Vec<f64>,
    /// cos(β_n x) of the contact being evaluated (scratch).
    shape_cos: Vec<f64>,
    /// Generalised forces (scratch).
    modal_force: Vec<f64>,
}

impl<'a> CrossingOde<'a> {
    /// The equations for the interval whose midpoint is `t_mid` (which decides who is on the span).
    pub fn new(crossing: &'a Crossing, t_mid: f64) -> Self {
        let beam = &crossing.beam;
        let m = beam.modes;
        let mass_on_span =
            crossing.masses.iter().map(|v| crossing.on_span(crossing.position(v.offset, t_mid))).collect();
        let force_on_span =
            crossing.forces.iter().map(|f| crossing.on_span(crossing.position(f.offset, t_mid))).collect();
        CrossingOde {
            crossing,
            layout: StateLayout { modes: m, masses: crossing.masses.len() },
            mass_on_span,
            force_on_span,
            betas: (1..=m).map(|n| beam.wavenumber(n)).collect(),
            omegas: (1..=m).map(|n| beam.circular_frequency(n)).collect(),
            modal_mass: beam.modal_mass(),
            shape: vec![0.0; m],
            shape_cos: vec![0.0; m],
            modal_force: vec![0.0; m],
        }
    }

    /// The state layout.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// Whether sprung mass r is on the span in this interval.
    pub fn mass_on_span(&self, r: usize) -> bool {
        self.mass_on_span[r]
    }

    /// Fills the mode shapes at x by the rotation sin((n+1)θ) = sin nθ cos θ + cos nθ sin θ.
    fn load_shapes(&mut self, x: f64) {
        let theta = self.betas[0] * x;
        let (s1, c1) = theta.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for (shape, shape_cos) in self.shape.iter_mut().zip(self.shape_cos.iter_mut()) {
            *shape = s;
            *shape_cos = c;
            (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
        }
    }

    /// The rail at x from the modal state; `shape` must hold the shapes at x.
    fn rail_from_shapes(&self, y: &[f64]) -> RailState {
        let l = self.layout;
        let q = &y[l.q()..l.q() + l.modes];
        let qd = &y[l.q_rate()..l.q_rate() + l.modes];
        let mut rail = RailState::default();
        for ((((q, qd), s), c), b) in q.iter().zip(qd).zip(&self.shape).zip(&self.shape_cos).zip(&self.betas) {
            rail.deflection += q * s;
            rail.rate += qd * s;
            rail.slope += q * b * c;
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

    /// The upward force of sprung mass r on the beam (were it on the span), and its spring elongation
    /// rate ṡ, from the rail under it.
    pub fn spring_force(&self, r: usize, y: &[f64], rail: RailState) -> (f64, f64) {
        let v = &self.crossing.masses[r];
        let l = self.layout;
        let elongation = y[l.u() + r] - rail.deflection;
        let rate = y[l.u_rate() + r] - rail.contact_velocity(self.crossing.speed);
        (v.stiffness * elongation + v.damping * rate, rate)
    }
}

impl OdeSystem for CrossingOde<'_> {
    fn dimension(&self) -> usize {
        self.layout.dimension()
    }

    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let l = self.layout;
        let speed = self.crossing.speed;
        let g = self.crossing.gravity;
        self.modal_force.fill(0.0);
        let mut drive_power = 0.0;
        let mut vehicle_loss = 0.0;
        for r in 0..l.masses {
            let vehicle = &self.crossing.masses[r];
            let on_span = self.mass_on_span[r];
            let rail = self.rail_at(self.crossing.position(vehicle.offset, t), on_span, y);
            let (spring, rate) = self.spring_force(r, y, rail);
            dydt[l.u() + r] = y[l.u_rate() + r];
            dydt[l.u_rate() + r] = -spring / vehicle.mass;
            vehicle_loss += vehicle.damping * rate * rate;
            if on_span {
                let force = -vehicle.mass * g + spring;
                for (f, s) in self.modal_force.iter_mut().zip(&self.shape) {
                    *f += force * s;
                }
                drive_power -= force * speed * rail.slope;
            }
        }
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
        let zeta = self.crossing.beam.damping_ratio;
        let mut beam_loss = 0.0;
        let (q, rest) = y.split_at(l.modes);
        let qd = &rest[..l.modes];
        let (dq, rest) = dydt.split_at_mut(l.modes);
        let dqd = &mut rest[..l.modes];
        let inverse_mass = 1.0 / self.modal_mass;
        update_modes(dq, dqd, q, qd, &self.omegas, &self.modal_force, zeta, inverse_mass);
        for (w, qd) in self.omegas.iter().zip(qd) {
            beam_loss += 2.0 * zeta * w * qd * qd;
        }
        beam_loss *= self.modal_mass;
        dydt[l.drive_work()] = drive_power;
        dydt[l.vehicle_loss()] = vehicle_loss;
        dydt[l.beam_loss()] = beam_loss;
    }
}
