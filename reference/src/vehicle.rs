//! What crosses the beam: 1-DOF sprung masses (thesis App. D.3–D.4), 2-DOF bogies (D.5), full coaches
//! with bounce and pitch (D.6), and constant forces. Displacements are measured upward from static
//! equilibrium; the wheelsets (unsprung masses) follow the rail.
//!
//! Every vehicle is a [`Rider`]: its own equations of motion, written out per model as in the thesis,
//! driven by the tension of the primary suspension at each of its contacts.

use crate::error::{ParameterError, finite, non_negative, positive};

/// A spring and a viscous damper in parallel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Suspension {
    /// Stiffness k, N/m.
    pub stiffness: f64,
    /// Damping c, N s/m.
    pub damping: f64,
}

impl Suspension {
    /// Tension k e + c ė for elongation e and its rate ė (positive when stretched).
    pub fn tension(&self, elongation: f64, rate: f64) -> f64 {
        self.stiffness * elongation + self.damping * rate
    }

    fn validate(&self, name: &str) -> Result<(), ParameterError> {
        positive(&format!("{name}.stiffness"), self.stiffness)?;
        non_negative(&format!("{name}.damping"), self.damping)
    }
}

/// Where a rider touches the rail, and what rides there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Distance behind the first vehicle, m.
    pub offset: f64,
    /// Mass whose weight this contact carries, kg (the static wheel load over g).
    pub carried_mass: f64,
    /// The part of it that follows the rail (wheelsets), kg.
    pub unsprung_mass: f64,
    /// The suspension between the rail and the rider.
    pub primary: Suspension,
    /// The degree of freedom at the upper end of that suspension.
    pub primary_dof: usize,
}

/// A vehicle model with its own degrees of freedom, loaded by the primary suspensions.
pub trait Rider {
    /// Degrees of freedom.
    fn dofs(&self) -> usize;
    /// Contacts, front first.
    fn contacts(&self) -> Vec<Contact>;
    /// Value of the car-body point above contact j (thesis Fig. 3.22, point C), from dof values.
    fn body_point(&self, j: usize, dofs: &[f64]) -> f64;
    /// Accelerations of the dofs, given the primary tension at each contact (D.33, D.46–D.47, D.49–D.51).
    fn accelerations(&self, y: &[f64], yd: &[f64], primary_tension: &[f64], out: &mut [f64]);
    /// Kinetic energy of the dofs and the strain energy of the suspensions between them (not the
    /// primary ones), J.
    fn internal_energy(&self, y: &[f64], yd: &[f64]) -> f64;
    /// Power dissipated by the dampers between the dofs, W.
    fn internal_dissipation(&self, y: &[f64], yd: &[f64]) -> f64;
    /// An estimate of its largest circular frequency on rigid track, rad/s (for the first step size).
    fn fastest_circular_frequency(&self) -> f64;
    /// Checks the parameters; `name` prefixes the parameter names in the error.
    fn validate(&self, name: &str) -> Result<(), ParameterError>;
}

/// A 1-DOF sprung mass (thesis Fig. D.3): a mass on a spring and a damper over an unsprung mass that
/// follows the rail (0 in App. D.3–D.4; frame and wheelsets for the VIRM's 1-DOF model, App. C.3.2).
#[derive(Clone, Debug, PartialEq)]
pub struct SprungMass {
    /// Distance behind the first vehicle, m (its contact reaches x = 0 at t = offset / v).
    pub offset: f64,
    /// Mass m_v, kg.
    pub mass: f64,
    /// Spring stiffness k_p, N/m.
    pub stiffness: f64,
    /// Damping c_p, N s/m.
    pub damping: f64,
    /// Unsprung mass under the spring, kg.
    pub unsprung_mass: f64,
}

impl SprungMass {
    /// A sprung mass with no unsprung mass under it (App. D.3).
    pub fn new(offset: f64, mass: f64, stiffness: f64, damping: f64) -> Self {
        SprungMass { offset, mass, stiffness, damping, unsprung_mass: 0.0 }
    }

    /// Natural frequency on rigid track, √(k/m) / 2π, Hz (eq. D.28).
    pub fn natural_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt() / (2.0 * std::f64::consts::PI)
    }
}

impl Rider for SprungMass {
    fn dofs(&self) -> usize {
        1
    }
    fn contacts(&self) -> Vec<Contact> {
        vec![Contact {
            offset: self.offset,
            carried_mass: self.mass + self.unsprung_mass,
            unsprung_mass: self.unsprung_mass,
            primary: Suspension { stiffness: self.stiffness, damping: self.damping },
            primary_dof: 0,
        }]
    }
    fn body_point(&self, _: usize, dofs: &[f64]) -> f64 {
        dofs[0]
    }
    /// m_v ü_v = −(k_p s + c_p ṡ) (D.33).
    fn accelerations(&self, _: &[f64], _: &[f64], primary_tension: &[f64], out: &mut [f64]) {
        out[0] = -primary_tension[0] / self.mass;
    }
    fn internal_energy(&self, _: &[f64], yd: &[f64]) -> f64 {
        0.5 * self.mass * yd[0] * yd[0]
    }
    fn internal_dissipation(&self, _: &[f64], _: &[f64]) -> f64 {
        0.0
    }
    fn fastest_circular_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }
    fn validate(&self, name: &str) -> Result<(), ParameterError> {
        non_negative(&format!("{name}.offset"), self.offset)?;
        positive(&format!("{name}.mass"), self.mass)?;
        positive(&format!("{name}.stiffness"), self.stiffness)?;
        non_negative(&format!("{name}.damping"), self.damping)?;
        non_negative(&format!("{name}.unsprung_mass"), self.unsprung_mass)
    }
}

/// A 2-DOF bogie (thesis Fig. D.5, App. C.3.1): a body mass on the secondary suspension over a frame
/// on the primary suspension over the wheelsets. Dofs: body u_v (0), frame u_bog (1).
#[derive(Clone, Debug, PartialEq)]
pub struct TwoDofBogie {
    /// Distance behind the first vehicle, m.
    pub offset: f64,
    /// Body mass m_v (half a coach), kg.
    pub body_mass: f64,
    /// Frame mass m_bog, kg.
    pub frame_mass: f64,
    /// Wheelset mass (unsprung), kg.
    pub wheelset_mass: f64,
    /// Wheelsets to frame.
    pub primary: Suspension,
    /// Frame to body.
    pub secondary: Suspension,
}

impl Rider for TwoDofBogie {
    fn dofs(&self) -> usize {
        2
    }
    fn contacts(&self) -> Vec<Contact> {
        vec![Contact {
            offset: self.offset,
            carried_mass: self.body_mass + self.frame_mass + self.wheelset_mass,
            unsprung_mass: self.wheelset_mass,
            primary: self.primary,
            primary_dof: 1,
        }]
    }
    fn body_point(&self, _: usize, dofs: &[f64]) -> f64 {
        dofs[0]
    }
    /// D.47: m_v ü_v = −S; D.46: m_bog ü_bog = S − P, with S the secondary tension k_s (u_v − u_bog) +
    /// c_s (u̇_v − u̇_bog) and P the primary one.
    fn accelerations(&self, y: &[f64], yd: &[f64], primary_tension: &[f64], out: &mut [f64]) {
        let secondary = self.secondary.tension(y[0] - y[1], yd[0] - yd[1]);
        out[0] = -secondary / self.body_mass;
        out[1] = (secondary - primary_tension[0]) / self.frame_mass;
    }
    fn internal_energy(&self, y: &[f64], yd: &[f64]) -> f64 {
        0.5 * self.body_mass * yd[0] * yd[0]
            + 0.5 * self.frame_mass * yd[1] * yd[1]
            + 0.5 * self.secondary.stiffness * (y[0] - y[1]).powi(2)
    }
    fn internal_dissipation(&self, _: &[f64], yd: &[f64]) -> f64 {
        self.secondary.damping * (yd[0] - yd[1]).powi(2)
    }
    fn fastest_circular_frequency(&self) -> f64 {
        let frame = ((self.primary.stiffness + self.secondary.stiffness) / self.frame_mass).sqrt();
        frame.max((self.secondary.stiffness / self.body_mass).sqrt())
    }
    fn validate(&self, name: &str) -> Result<(), ParameterError> {
        non_negative(&format!("{name}.offset"), self.offset)?;
        positive(&format!("{name}.body_mass"), self.body_mass)?;
        positive(&format!("{name}.frame_mass"), self.frame_mass)?;
        non_negative(&format!("{name}.wheelset_mass"), self.wheelset_mass)?;
        self.primary.validate(&format!("{name}.primary"))?;
        self.secondary.validate(&format!("{name}.secondary"))
    }
}

/// One bogie of a [`FullCoach`]: frame, wheelsets and the two suspensions.
#[derive(Clone, Debug, PartialEq)]
pub struct CoachBogie {
    /// Frame mass m_f, kg.
    pub frame_mass: f64,
    /// Wheelset mass m_w (unsprung), kg.
    pub wheelset_mass: f64,
    /// Wheelsets to frame.
    pub primary: Suspension,
    /// Frame to body.
    pub secondary: Suspension,
}

/// A full coach (thesis Fig. D.6, App. C.3.3): a body with bounce u_v and pitch φ_v (front up) on two
/// bogies l_h ahead of and behind its centre. Dofs: u_v (0), φ_v (1), frames u_f1 (2), u_f2 (3).
#[derive(Clone, Debug, PartialEq)]
pub struct FullCoach {
    /// Distance of the front bogie behind the first vehicle, m; the rear one is 2 l_h further.
    pub offset: f64,
    /// Body mass m_v, kg.
    pub body_mass: f64,
    /// Pitch moment of inertia I_v, kg m².
    pub pitch_inertia: f64,
    /// Centre-to-bogie distance l_h, m.
    pub half_bogie_distance: f64,
    /// Front and rear bogie.
    pub bogies: [CoachBogie; 2],
}

impl FullCoach {
    /// +l_h for the front bogie (i = 1 in D.49–D.51), −l_h for the rear one.
    fn arm(&self, j: usize) -> f64 {
        if j == 0 { self.half_bogie_distance } else { -self.half_bogie_distance }
    }

    /// Elongation of secondary suspension j, u_v ± φ_v l_h − u_fj, from dof values.
    fn secondary_elongation(&self, j: usize, v: &[f64]) -> f64 {
        v[0] + self.arm(j) * v[1] - v[2 + j]
    }
}

impl Rider for FullCoach {
    fn dofs(&self) -> usize {
        4
    }
    fn contacts(&self) -> Vec<Contact> {
        (0..2)
            .map(|j| {
                let b = &self.bogies[j];
                Contact {
                    offset: self.offset + j as f64 * 2.0 * self.half_bogie_distance,
                    carried_mass: 0.5 * self.body_mass + b.frame_mass + b.wheelset_mass,
                    unsprung_mass: b.wheelset_mass,
                    primary: b.primary,
                    primary_dof: 2 + j,
                }
            })
            .collect()
    }
    fn body_point(&self, j: usize, dofs: &[f64]) -> f64 {
        dofs[0] + self.arm(j) * dofs[1]
    }
    /// D.50: m_v ü_v = −Σ S_i; D.51: I_v φ̈_v = −Σ ±l_h S_i; D.49: m_fi ü_fi = S_i − P_i.
    fn accelerations(&self, y: &[f64], yd: &[f64], primary_tension: &[f64], out: &mut [f64]) {
        let (mut force, mut moment) = (0.0, 0.0);
        for j in 0..2 {
            let b = &self.bogies[j];
            let s = b.secondary.tension(self.secondary_elongation(j, y), self.secondary_elongation(j, yd));
            force += s;
            moment += self.arm(j) * s;
            out[2 + j] = (s - primary_tension[j]) / b.frame_mass;
        }
        out[0] = -force / self.body_mass;
        out[1] = -moment / self.pitch_inertia;
    }
    fn internal_energy(&self, y: &[f64], yd: &[f64]) -> f64 {
        let mut e = 0.5 * self.body_mass * yd[0] * yd[0] + 0.5 * self.pitch_inertia * yd[1] * yd[1];
        for j in 0..2 {
            let b = &self.bogies[j];
            e += 0.5 * b.frame_mass * yd[2 + j].powi(2)
                + 0.5 * b.secondary.stiffness * self.secondary_elongation(j, y).powi(2);
        }
        e
    }
    fn internal_dissipation(&self, _: &[f64], yd: &[f64]) -> f64 {
        (0..2).map(|j| self.bogies[j].secondary.damping * self.secondary_elongation(j, yd).powi(2)).sum()
    }
    fn fastest_circular_frequency(&self) -> f64 {
        let ks: f64 = self.bogies.iter().map(|b| b.secondary.stiffness).sum();
        let body =
            (ks / self.body_mass).sqrt().max((ks * self.half_bogie_distance.powi(2) / self.pitch_inertia).sqrt());
        self.bogies
            .iter()
            .map(|b| ((b.primary.stiffness + b.secondary.stiffness) / b.frame_mass).sqrt())
            .fold(body, f64::max)
    }
    fn validate(&self, name: &str) -> Result<(), ParameterError> {
        non_negative(&format!("{name}.offset"), self.offset)?;
        positive(&format!("{name}.body_mass"), self.body_mass)?;
        positive(&format!("{name}.pitch_inertia"), self.pitch_inertia)?;
        positive(&format!("{name}.half_bogie_distance"), self.half_bogie_distance)?;
        for (j, b) in self.bogies.iter().enumerate() {
            let bogie = format!("{name}.bogies[{}]", j + 1);
            positive(&format!("{bogie}.frame_mass"), b.frame_mass)?;
            non_negative(&format!("{bogie}.wheelset_mass"), b.wheelset_mass)?;
            b.primary.validate(&format!("{bogie}.primary"))?;
            b.secondary.validate(&format!("{bogie}.secondary"))?;
        }
        Ok(())
    }
}

/// A constant vertical force moving with the train (Frýba's moving load), downward positive.
#[derive(Clone, Debug, PartialEq)]
pub struct MovingForce {
    /// Distance behind the first vehicle, m.
    pub offset: f64,
    /// Force P, N, downward positive.
    pub force: f64,
}

impl MovingForce {
    /// Checks the parameters; `name` prefixes the parameter names in the error.
    pub fn validate(&self, name: &str) -> Result<(), ParameterError> {
        non_negative(&format!("{name}.offset"), self.offset)?;
        finite(&format!("{name}.force"), self.force)
    }
}
