//! The sampled result of a reference solution.

use crate::dop853::Statistics;

/// Sampled histories of the car-body point above one vehicle contact, and of that contact's load.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodyHistory {
    /// Displacement from static equilibrium, m (upward positive).
    pub u: Vec<f64>,
    /// Velocity, m/s.
    pub v: Vec<f64>,
    /// Acceleration from the equations of motion (not by differencing), m/s².
    pub a: Vec<f64>,
    /// Wheel load on the rail, N, downward positive (m g at rest).
    pub contact_force: Vec<f64>,
}

impl BodyHistory {
    /// Empty histories with room for `n` samples.
    pub fn with_capacity(n: usize) -> Self {
        BodyHistory {
            u: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            a: Vec::with_capacity(n),
            contact_force: Vec::with_capacity(n),
        }
    }
}

/// Sampled energy terms, J. Their balance, [`EnergyHistory::residual`], is zero for the exact solution.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnergyHistory {
    /// Beam: Σ (M/2)(q̇_n² + ω_n² q_n²).
    pub beam: Vec<f64>,
    /// Vehicles: kinetic energy, strain energy of the suspensions (elongation from static), the
    /// unsprung masses' ½ m_w ẇ², and Σ m_r g w(x_r) of the mass each contact carries.
    pub vehicles: Vec<f64>,
    /// Potential of the moving forces, Σ P w(x_j).
    pub loads: Vec<f64>,
    /// Work supplied by the prescribed horizontal motion, ∫ Σ F v ∂w/∂x dt (F the downward wheel load).
    pub drive_work: Vec<f64>,
    /// Energy dissipated by the primary dampers and the beam's modal damping.
    pub dissipated: Vec<f64>,
}

impl EnergyHistory {
    /// Stored energy at sample k.
    pub fn stored(&self, k: usize) -> f64 {
        self.beam[k] + self.vehicles[k] + self.loads[k]
    }

    /// Energy balance at sample k: stored(k) − stored(0) + dissipated(k) − drive_work(k).
    pub fn residual(&self, k: usize) -> f64 {
        self.stored(k) - self.stored(0) + self.dissipated[k] - self.drive_work[k]
    }
}

/// The sampled solution of a crossing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Solution {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Midspan deflection, m (upward positive).
    pub midspan_u: Vec<f64>,
    /// Quarter-span deflection (x = L/4), m.
    pub quarter_u: Vec<f64>,
    /// Midspan acceleration, m/s².
    pub midspan_a: Vec<f64>,
    /// Per output point of the crossing ([`crate::Crossing::points`]): its deflection, m, and its
    /// acceleration, m/s².
    pub points: Vec<[Vec<f64>; 2]>,
    /// One history per vehicle contact, in the crossing's contact order.
    pub bodies: Vec<BodyHistory>,
    /// Energy terms.
    pub energy: EnergyHistory,
    /// Integrator work.
    pub statistics: Statistics,
}

/// The largest absolute value of a series (0 for an empty one).
pub fn peak(series: &[f64]) -> f64 {
    series.iter().fold(0.0, |m, v| m.max(v.abs()))
}
