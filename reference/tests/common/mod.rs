//! Cases shared by the reference's tests.
#![allow(dead_code)]

use vbi_reference::{Beam, Crossing, GRAVITY, MovingForce, SprungMass};

/// The 25 m beam of App. E.1.3 (E = 2.87e9 N/m², I = 2.90 m⁴, 2303 kg/m).
pub fn beam_25m(modes: usize, damping_ratio: f64) -> Beam {
    Beam { table: None, length: 25.0, bending_stiffness: 2.87e9 * 2.90, mass_per_length: 2303.0, damping_ratio, modes }
}

/// The VIRM bogie of the scripts as a 1-DOF sprung mass.
pub fn bogie(offset: f64, damping: f64) -> SprungMass {
    SprungMass::new(offset, 5750.0, 1.595e6, damping)
}

/// Sprung masses over a beam.
pub fn with_masses(beam: Beam, speed: f64, masses: Vec<SprungMass>) -> Crossing {
    Crossing::of_masses(beam, speed, GRAVITY, masses, vec![])
}

/// Moving forces over a beam.
pub fn with_forces(beam: Beam, speed: f64, forces: Vec<MovingForce>) -> Crossing {
    Crossing::of_masses(beam, speed, GRAVITY, vec![], forces)
}

/// max |a − b| / max |b| (the plain max |a − b| where b is zero throughout).
pub fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale > 0.0 { diff / scale } else { diff }
}
