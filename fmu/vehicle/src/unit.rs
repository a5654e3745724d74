//! A vehicle unit as a linear mechanical system: lumped masses, springs and dampers, some of whose
//! lower ends ride on the rail at the unit's contacts (thesis App. C.3, D.3–D.6). Plain Rust, no FFI.
//!
//! M ẍ + C ẋ + K x = K_r r + C_r ṙ, with x the degrees of freedom measured from static equilibrium
//! (upward positive) and r, ṙ the rail displacement and velocity under each contact.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A point of the unit: a linear combination of its degrees of freedom (e.g. u_c + ξ φ for a point of
/// a pitching body).
pub type Point = Vec<(usize, f64)>;

/// The lower end of a suspension.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Lower {
    /// A point of the unit.
    Point(Point),
    /// The rail under the unit's contact j.
    Rail(usize),
}

/// A spring and damper between a point of the unit and a lower end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// Upper end.
    pub upper: Point,
    /// Lower end.
    pub lower: Lower,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
}

/// What rides on one contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSupport {
    /// Static wheel load, N (the weight carried).
    pub static_load: f64,
    /// Unsprung mass that follows the rail, kg (wheelsets; for 1-DOF bogies also the frame).
    pub unsprung_mass: f64,
    /// The body point above the contact (thesis Fig. 3.22, point C); `None` for a bare force.
    pub body: Option<Point>,
}

/// A linear vehicle unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearUnit {
    /// Mass (or inertia) of each degree of freedom.
    pub masses: Vec<f64>,
    /// Suspensions.
    pub links: Vec<Link>,
    /// Per contact.
    pub contacts: Vec<ContactSupport>,
}

/// The assembled matrices of a unit.
#[derive(Clone, Debug)]
pub struct Matrices {
    /// M⁻¹ (diagonal).
    pub inverse_mass: DVector<f64>,
    /// K and C.
    pub stiffness: DMatrix<f64>,
    /// C.
    pub damping: DMatrix<f64>,
    /// K_r and C_r (dof × contacts).
    pub rail_stiffness: DMatrix<f64>,
    /// C_r.
    pub rail_damping: DMatrix<f64>,
}

fn dense(point: &Point, n: usize) -> DVector<f64> {
    let mut d = DVector::zeros(n);
    for (i, w) in point {
        d[*i] += w;
    }
    d
}

impl LinearUnit {
    /// Degrees of freedom.
    pub fn dofs(&self) -> usize {
        self.masses.len()
    }

    /// Assembles M, K, C, K_r, C_r from the links.
    pub fn matrices(&self) -> Matrices {
        let (n, nc) = (self.dofs(), self.contacts.len());
        let mut m = Matrices {
            inverse_mass: DVector::from_iterator(n, self.masses.iter().map(|m| 1.0 / m)),
            stiffness: DMatrix::zeros(n, n),
            damping: DMatrix::zeros(n, n),
            rail_stiffness: DMatrix::zeros(n, nc),
            rail_damping: DMatrix::zeros(n, nc),
        };
        for link in &self.links {
            let d = match &link.lower {
                Lower::Point(p) => dense(&link.upper, n) - dense(p, n),
                Lower::Rail(_) => dense(&link.upper, n),
            };
            m.stiffness += &d * d.transpose() * link.stiffness;
            m.damping += &d * d.transpose() * link.damping;
            if let Lower::Rail(j) = link.lower {
                let mut col = m.rail_stiffness.column_mut(j);
                col += &d * link.stiffness;
                let mut col = m.rail_damping.column_mut(j);
                col += &d * link.damping;
            }
        }
        m
    }

    /// The elongation of a link and its rate, given the state and the rail under the contacts.
    fn elongation(&self, link: &Link, x: &[f64], xd: &[f64], rail: &[(f64, f64)]) -> (f64, f64) {
        let at = |p: &Point, v: &[f64]| p.iter().map(|(i, w)| w * v[*i]).sum::<f64>();
        let (lo, lo_rate) = match &link.lower {
            Lower::Point(p) => (at(p, x), at(p, xd)),
            Lower::Rail(j) => rail[*j],
        };
        (at(&link.upper, x) - lo, at(&link.upper, xd) - lo_rate)
    }

    /// Accelerations ẍ = M⁻¹ (−Σ links' forces on the dofs), for the state and rail (r, ṙ) per
    /// contact, into `out` (resized, not reallocated once large enough).
    pub fn accelerations(&self, x: &[f64], xd: &[f64], rail: &[(f64, f64)], out: &mut Vec<f64>) {
        out.clear();
        out.resize(self.dofs(), 0.0);
        for link in &self.links {
            let (e, ed) = self.elongation(link, x, xd, rail);
            let tension = link.stiffness * e + link.damping * ed;
            for (i, w) in &link.upper {
                out[*i] -= w * tension;
            }
            if let Lower::Point(p) = &link.lower {
                for (i, w) in p {
                    out[*i] += w * tension;
                }
            }
        }
        for (f, m) in out.iter_mut().zip(&self.masses) {
            *f /= m;
        }
    }

    /// Wheel load on the rail at contact j, downward positive: static load + unsprung mass × rail
    /// acceleration − the tension of the links on that rail.
    pub fn contact_force(&self, j: usize, x: &[f64], xd: &[f64], rail: &[(f64, f64)], rail_acceleration: f64) -> f64 {
        let support = &self.contacts[j];
        let mut load = support.static_load + support.unsprung_mass * rail_acceleration;
        for link in self.links.iter().filter(|l| l.lower == Lower::Rail(j)) {
            let (e, ed) = self.elongation(link, x, xd, rail);
            load -= link.stiffness * e + link.damping * ed;
        }
        load
    }

    /// Kinetic and strain energy from static equilibrium, J: ½ ẋᵀ M ẋ + ½ Σ k e² over the links,
    /// and the unsprung masses' ½ m ṙ² (they follow the rail, r and ṙ per contact).
    pub fn energy(&self, x: &[f64], xd: &[f64], rail: &[(f64, f64)]) -> f64 {
        let kinetic: f64 = self.masses.iter().zip(xd).map(|(m, v)| 0.5 * m * v * v).sum();
        let strain: f64 =
            self.links.iter().map(|link| 0.5 * link.stiffness * self.elongation(link, x, xd, rail).0.powi(2)).sum();
        let wheelsets: f64 = self.contacts.iter().zip(rail).map(|(c, (_, v))| 0.5 * c.unsprung_mass * v * v).sum();
        kinetic + strain + wheelsets
    }

    /// Value of a point from a vector of dof values.
    pub fn point(p: &Point, v: &[f64]) -> f64 {
        p.iter().map(|(i, w)| w * v[*i]).sum()
    }

    /// Natural frequencies on rigid track, Hz, ascending (undamped: eigenvalues of M⁻¹K).
    pub fn natural_frequencies(&self) -> Vec<f64> {
        let m = self.matrices();
        let sqrt_inv = m.inverse_mass.map(f64::sqrt);
        // Symmetric form M^{-1/2} K M^{-1/2}.
        let n = self.dofs();
        let sym = DMatrix::from_fn(n, n, |i, j| sqrt_inv[i] * m.stiffness[(i, j)] * sqrt_inv[j]);
        let mut f: Vec<f64> = sym
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        f.sort_by(f64::total_cmp);
        f
    }
}
