//! A crossing: a train of sprung masses and moving forces at constant speed over the beam.

use crate::beam::Beam;
use crate::error::{ParameterError, non_negative, positive};
use crate::vehicle::{MovingForce, SprungMass};

/// Standard gravity, m/s² (the thesis uses 9.81).
pub const GRAVITY: f64 = 9.81;

/// Sprung masses and moving forces crossing a simply supported beam at constant speed. Time 0 is when
/// the first of them (offset 0) reaches the left support x = 0; a contact at x < 0 or x > L is on
/// rigid track.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing {
    /// The bridge.
    pub beam: Beam,
    /// Train speed v, m/s.
    pub speed: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// The sprung masses.
    pub masses: Vec<SprungMass>,
    /// The moving constant forces.
    pub forces: Vec<MovingForce>,
}

impl Crossing {
    /// Checks every parameter; the error names it (`beam.length`, `masses[2].mass`, …).
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.beam.validate().map_err(|e| ParameterError::new(format!("beam.{}", e.parameter), e.reason))?;
        positive("speed", self.speed)?;
        non_negative("gravity", self.gravity)?;
        for (i, m) in self.masses.iter().enumerate() {
            m.validate(&format!("masses[{}]", i + 1))?;
        }
        for (i, f) in self.forces.iter().enumerate() {
            f.validate(&format!("forces[{}]", i + 1))?;
        }
        Ok(())
    }

    /// Position of a contact with the given offset at time t: x = v t − offset.
    pub fn position(&self, offset: f64, t: f64) -> f64 {
        self.speed * t - offset
    }

    /// Whether a contact at x bears on the beam (θ of eq. D.24: 0 ≤ x ≤ L).
    pub fn on_span(&self, x: f64) -> bool {
        (0.0..=self.beam.length).contains(&x)
    }

    fn offsets(&self) -> impl Iterator<Item = f64> + '_ {
        self.masses.iter().map(|m| m.offset).chain(self.forces.iter().map(|f| f.offset))
    }

    /// The time at which the last contact leaves the span, s.
    pub fn clearing_time(&self) -> f64 {
        let last = self.offsets().fold(0.0, f64::max);
        (last + self.beam.length) / self.speed
    }

    /// Entry and exit times of all contacts inside (0, end), ascending, without repeats: the right-hand
    /// side of the equations of motion jumps there, so integration stops at each.
    pub fn event_times(&self, end: f64) -> Vec<f64> {
        let mut events: Vec<f64> = self
            .offsets()
            .flat_map(|d| [d / self.speed, (d + self.beam.length) / self.speed])
            .filter(|&t| t > 0.0 && t < end)
            .collect();
        events.sort_by(f64::total_cmp);
        events.dedup();
        events
    }
}
