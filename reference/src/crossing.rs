//! A crossing: a train of vehicles and moving forces at constant speed over the beam.

use crate::beam::Beam;
use crate::error::{ParameterError, non_negative, positive};
use crate::vehicle::{Contact, FullCoach, MovingForce, Rider, SprungMass, TwoDofBogie};

/// Standard gravity, m/s² (the thesis uses 9.81).
pub const GRAVITY: f64 = 9.81;

/// Vehicles and moving forces crossing a simply supported beam at constant speed. Time 0 is when
/// the first of them (offset 0) reaches the left support x = 0; a contact at x < 0 or x > L is on
/// rigid track. The vehicles' contacts are numbered masses first, then bogies, then coaches (front
/// bogie before rear).
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing {
    /// The bridge.
    pub beam: Beam,
    /// Train speed v, m/s.
    pub speed: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// 1-DOF sprung masses (App. D.3–D.4).
    pub masses: Vec<SprungMass>,
    /// 2-DOF bogies (App. D.5).
    pub bogies: Vec<TwoDofBogie>,
    /// Full coaches with bounce and pitch (App. D.6).
    pub coaches: Vec<FullCoach>,
    /// The moving constant forces.
    pub forces: Vec<MovingForce>,
    /// Output points along the span, m: the solution records each one's deflection and acceleration.
    pub points: Vec<f64>,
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
        for (i, b) in self.bogies.iter().enumerate() {
            b.validate(&format!("bogies[{}]", i + 1))?;
        }
        for (i, c) in self.coaches.iter().enumerate() {
            c.validate(&format!("coaches[{}]", i + 1))?;
        }
        for (i, f) in self.forces.iter().enumerate() {
            f.validate(&format!("forces[{}]", i + 1))?;
        }
        Ok(())
    }

    /// A crossing of moving forces and 1-DOF sprung masses only.
    pub fn of_masses(beam: Beam, speed: f64, gravity: f64, masses: Vec<SprungMass>, forces: Vec<MovingForce>) -> Self {
        Crossing { beam, speed, gravity, masses, bogies: vec![], coaches: vec![], forces, points: vec![] }
    }

    /// Every vehicle, in contact order.
    pub fn riders(&self) -> impl Iterator<Item = &dyn Rider> {
        let masses = self.masses.iter().map(|m| m as &dyn Rider);
        let bogies = self.bogies.iter().map(|b| b as &dyn Rider);
        masses.chain(bogies).chain(self.coaches.iter().map(|c| c as &dyn Rider))
    }

    /// Every vehicle contact, in order.
    pub fn vehicle_contacts(&self) -> Vec<Contact> {
        self.riders().flat_map(|r| r.contacts()).collect()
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
        self.vehicle_contacts().into_iter().map(|c| c.offset).chain(self.forces.iter().map(|f| f.offset))
    }

    /// The time at which the last contact leaves the span, s.
    pub fn clearing_time(&self) -> f64 {
        let last = self.offsets().fold(0.0, f64::max);
        (last + self.beam.length) / self.speed
    }

    /// Entry and exit times of all contacts inside (0, end), ascending, without repeats: the right-hand
    /// side of the equations of motion jumps there, so integration stops at each; on tabulated modes
    /// also each time a contact passes a station (where the Hermite cubics' curvature may jump).
    pub fn event_times(&self, end: f64) -> Vec<f64> {
        let mut events: Vec<f64> = self
            .offsets()
            .flat_map(|d| [d / self.speed, (d + self.beam.length) / self.speed])
            .filter(|&t| t > 0.0 && t < end)
            .collect();
        if let Some(table) = &self.beam.table {
            let offsets: Vec<f64> = self.offsets().collect();
            for d in offsets {
                events.extend(table.crossings(-d, self.speed).filter(|&t| t > 0.0 && t < end));
            }
        }
        events.sort_by(f64::total_cmp);
        events.dedup();
        events
    }
}
