//! What crosses the beam: 1-DOF sprung masses and constant forces (thesis §2.6.2, App. D.4).

use crate::error::{ParameterError, finite, non_negative, positive};

/// A 1-DOF sprung mass (thesis Fig. D.3): a mass on a spring and a damper whose lower end follows the
/// rail. Its displacement is measured from its static equilibrium.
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
}

impl SprungMass {
    /// Checks the parameters; `name` prefixes the parameter names in the error.
    pub fn validate(&self, name: &str) -> Result<(), ParameterError> {
        non_negative(&format!("{name}.offset"), self.offset)?;
        positive(&format!("{name}.mass"), self.mass)?;
        positive(&format!("{name}.stiffness"), self.stiffness)?;
        non_negative(&format!("{name}.damping"), self.damping)
    }

    /// Natural frequency on rigid track, √(k/m) / 2π, Hz (eq. D.28).
    pub fn natural_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt() / (2.0 * std::f64::consts::PI)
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
