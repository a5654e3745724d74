//! Wheel defects as a displacement of the axle against the rail, a function of the distance the
//! wheel has rolled (its contact's position x): out of round after thesis eq. D.55, u = dR sin(n x / R
//! + φ), and a flat that lifts the wheel over a smooth dip once per revolution.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::shapes::WHEEL_RADIUS;

/// The kind of defect.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DefectKind {
    /// Eq. D.55 with n = 1: an axle not centred.
    Eccentric,
    /// Eq. D.55 with n = 2: an elliptical wheel.
    Oval,
    /// A flat of length ℓ: once per revolution 2πR the axle drops by d over ℓ along
    /// −d/2 (1 − cos 2π s/ℓ), d = ℓ² / 16 R unless given: the depth of a rounded (worn) flat, half
    /// the sagitta ℓ² / 8 R of a fresh one (the usual rounded-flat model).
    Flat,
}

/// `[[track.wheel]]`: a defect on the wheels of some contacts.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WheelDefect {
    /// `defect`: eccentric | oval | flat.
    pub defect: DefectKind,
    /// `depth`: dR of eq. D.55, or the flat's depth, m (a flat's default ℓ² / 16 R, a rounded flat).
    pub depth: Option<f64>,
    /// `length` of a flat, m.
    pub length: Option<f64>,
    /// `radius` R, m (default 0.46, thesis D.8.3).
    #[serde(default = "wheel_radius")]
    pub radius: f64,
    /// `phase` φ, rad (eq. D.55), or for a flat its first contact's position in the revolution as an
    /// angle (default 0).
    #[serde(default)]
    pub phase: f64,
    /// `contacts`: which contacts' wheels (from 1; default every one).
    pub contacts: Option<Vec<usize>>,
}

fn wheel_radius() -> f64 {
    WHEEL_RADIUS
}

impl WheelDefect {
    /// The depth: given, or a flat's chord depth ℓ² / 16 R.
    pub fn depth(&self) -> f64 {
        self.depth.unwrap_or_else(|| self.length.map_or(0.0, |l| l * l / (16.0 * self.radius)))
    }

    /// Whether contact `i` (from 1) has it.
    pub fn on(&self, i: usize) -> bool {
        self.contacts.as_ref().is_none_or(|c| c.contains(&i))
    }

    /// The axle's displacement against the rail and its derivatives in x.
    pub fn at(&self, x: f64) -> [f64; 4] {
        let (r, d) = (self.radius, self.depth());
        match self.defect {
            DefectKind::Eccentric | DefectKind::Oval => {
                let n = if self.defect == DefectKind::Eccentric { 1.0 } else { 2.0 };
                let k = n / r;
                let (s, c) = (k * x + self.phase).sin_cos();
                [d * s, d * k * c, -d * k * k * s, -d * k * k * k * c]
            }
            DefectKind::Flat => {
                let l = self.length.unwrap_or(0.0);
                let circumference = 2.0 * PI * r;
                let s = (x - self.phase * r).rem_euclid(circumference);
                crate::shapes::cosine_dip(s, l, d)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. D.55 repeats once (eccentric) or twice (oval) per revolution; a 50 mm flat on a 0.46 m
    /// wheel is 0.34 mm deep and comes round every 2.89 m.
    #[test]
    fn defects_repeat_with_the_wheel() {
        let c = 2.0 * PI * WHEEL_RADIUS;
        let oval = WheelDefect {
            defect: DefectKind::Oval,
            depth: Some(1e-4),
            length: None,
            radius: WHEEL_RADIUS,
            phase: 0.0,
            contacts: None,
        };
        assert!((oval.at(0.3)[0] - oval.at(0.3 + 0.5 * c)[0]).abs() < 1e-15);
        let flat = WheelDefect { defect: DefectKind::Flat, depth: None, length: Some(0.05), ..oval.clone() };
        assert!((flat.depth() - 0.05f64.powi(2) / (16.0 * 0.46)).abs() < 1e-15);
        assert!((flat.at(0.025)[0] + flat.depth()).abs() < 1e-15);
        assert!((flat.at(c + 0.025)[0] + flat.depth()).abs() < 1e-12);
        assert_eq!(flat.at(0.5), [0.0; 4]);
    }
}
