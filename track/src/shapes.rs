//! Deterministic rail shapes: harmonics (sleepers, cross girders, corrugation) and the shapes at a
//! bridge's ends where the embankment meets the abutment (a settled embankment's dip, a ramp, a step
//! and ramp), each with its value and three derivatives in x.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

/// The radius of the wheel that rolls over a step, m (thesis D.8.3: 0.46 m by default): the wheel's
/// centre goes over a step of depth d along √(2 R d), so a step is smoothed over that length.
pub const WHEEL_RADIUS: f64 = 0.46;

/// z = a sin(2π (x − from)/λ + φ) for x in [from, to] (everywhere by default), 0 outside; on a
/// stretch its ends are tapered over half a wavelength by a raised cosine, so that the rail has no
/// step and no kink there.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// `wavelength` λ, m.
    pub wavelength: f64,
    /// `amplitude` a, m.
    pub amplitude: f64,
    /// `phase` φ, rad (default 0).
    #[serde(default)]
    pub phase: f64,
    /// `from`, m (default: everywhere).
    pub from: Option<f64>,
    /// `to`, m (default: everywhere).
    pub to: Option<f64>,
}

/// The product f g of two functions given with three derivatives (Leibniz).
pub fn product(f: [f64; 4], g: [f64; 4]) -> [f64; 4] {
    [
        f[0] * g[0],
        f[1] * g[0] + f[0] * g[1],
        f[2] * g[0] + 2.0 * f[1] * g[1] + f[0] * g[2],
        f[3] * g[0] + 3.0 * f[2] * g[1] + 3.0 * f[1] * g[2] + f[0] * g[3],
    ]
}

/// A smooth rise from 0 at x = a to 1 at x = a + length (raised cosine), with its derivatives in x.
fn rise(x: f64, a: f64, length: f64) -> [f64; 4] {
    let w = smooth_rise((x - a) / length);
    [w[0], w[1] / length, w[2] / (length * length), w[3] / length.powi(3)]
}

impl Harmonic {
    /// z and its derivatives at x.
    pub fn at(&self, x: f64) -> [f64; 4] {
        let (from, to) = (self.from.unwrap_or(f64::NEG_INFINITY), self.to.unwrap_or(f64::INFINITY));
        if x < from || x > to {
            return [0.0; 4];
        }
        let k = 2.0 * PI / self.wavelength;
        let arg = k * (x - if from.is_finite() { from } else { 0.0 }) + self.phase;
        let (s, c) = arg.sin_cos();
        let a = self.amplitude;
        let mut z = [a * s, a * k * c, -a * k * k * s, -a * k * k * k * c];
        let taper = 0.5 * self.wavelength;
        if from.is_finite() {
            z = product(z, rise(x, from, taper));
        }
        if to.is_finite() {
            let w = rise(-x, -to, taper);
            z = product(z, [w[0], -w[1], w[2], -w[3]]);
        }
        z
    }
}

/// Which end of the bridge a transition is at: the embankment lies before x = 0 (entry) or after
/// x = L (exit).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum End {
    /// x = 0, the embankment at x < 0.
    #[default]
    Entry,
    /// x = L, the embankment at x > L.
    Exit,
}

/// The shape of the rail on the embankment next to an abutment, as a function of s, the distance
/// from the abutment into the embankment (the rail on the bridge is not moved). Each is smooth (no
/// step, no kink: a kink would jolt the unsprung masses with an impulse the rail's derivatives miss).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeKind {
    /// z = −d/2 (1 − cos 2π s/ℓ) for 0 ≤ s ≤ ℓ: a settled stretch beside a rigid abutment.
    CosineDip,
    /// z = −d/2 (1 − cos π s/ℓ) for s ≤ ℓ, −d beyond: the embankment settled by d, a run-off of
    /// length ℓ (a raised-cosine ramp).
    Ramp,
    /// z = −d/2 (1 + cos π s/ℓ) for 0 < s ≤ ℓ: the rail steps down by d off the abutment (the step
    /// rounded over the wheel's √(2 R d)) and climbs back over ℓ (a transition wedge that settled).
    StepRamp,
}

/// A shape at one end of the bridge.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Transition {
    /// `at`: entry | exit.
    #[serde(default)]
    pub at: End,
    /// `shape`: cosine-dip | ramp | step-ramp.
    pub shape: ShapeKind,
    /// `depth` d, m (> 0 for a dip).
    pub depth: f64,
    /// `length` ℓ, m.
    pub length: f64,
}

/// ½ (1 − cos π u) for u in [0, 1] and its derivatives in u: a smooth rise from 0 to 1.
fn smooth_rise(u: f64) -> [f64; 4] {
    if u <= 0.0 {
        return [0.0; 4];
    }
    if u >= 1.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    let (s, c) = (PI * u).sin_cos();
    [0.5 * (1.0 - c), 0.5 * PI * s, 0.5 * PI * PI * c, -0.5 * PI * PI * PI * s]
}

/// −d/2 (1 − cos 2π s/ℓ) for 0 ≤ s ≤ ℓ, 0 elsewhere, and its derivatives in s: a dip of depth d.
pub fn cosine_dip(s: f64, length: f64, depth: f64) -> [f64; 4] {
    if !(0.0..length).contains(&s) {
        return [0.0; 4];
    }
    let k = 2.0 * PI / length;
    let (sn, cs) = (k * s).sin_cos();
    let d = depth;
    [-0.5 * d * (1.0 - cs), -0.5 * d * k * sn, -0.5 * d * k * k * cs, 0.5 * d * k * k * k * sn]
}

impl Transition {
    /// z and its derivatives in s (distance into the embankment).
    fn in_s(&self, s: f64) -> [f64; 4] {
        let (d, l) = (self.depth, self.length);
        if s <= 0.0 {
            return [0.0; 4];
        }
        match self.shape {
            ShapeKind::CosineDip => cosine_dip(s, l, d),
            ShapeKind::Ramp => {
                let w = rise(s, 0.0, l);
                w.map(|v| -d * v)
            }
            ShapeKind::StepRamp => {
                if s >= l {
                    return [0.0; 4];
                }
                // −d (1 − w(s/ℓ)) · w(s/ℓ_s): the climb back times the rounded step.
                let ls = (2.0 * WHEEL_RADIUS * d.abs()).sqrt().min(0.5 * l).max(1e-6);
                let climb = rise(s, 0.0, l);
                let climb = [-d * (1.0 - climb[0]), d * climb[1], d * climb[2], d * climb[3]];
                product(climb, rise(s, 0.0, ls))
            }
        }
    }

    /// z and its derivatives in x, for a bridge of span L.
    pub fn at(&self, x: f64, span: f64) -> [f64; 4] {
        match self.at {
            End::Entry => {
                let z = self.in_s(-x);
                [z[0], -z[1], z[2], -z[3]]
            }
            End::Exit => self.in_s(x - span),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(f: impl Fn(f64) -> [f64; 4], xs: &[f64]) {
        let e = 1e-6;
        for &x in xs {
            let (lo, mid, hi) = (f(x - e), f(x), f(x + e));
            for k in 0..3 {
                let fd = (hi[k] - lo[k]) / (2.0 * e);
                assert!(
                    (fd - mid[k + 1]).abs() < 1e-5 * (1.0 + mid[k + 1].abs()),
                    "x = {x}, z^({}): {fd} vs {}",
                    k + 1,
                    mid[k + 1]
                );
            }
        }
    }

    /// Each shape's derivatives are those of its value, its depth is where it says, and the bridge
    /// is left alone.
    #[test]
    fn shapes_and_their_derivatives() {
        let dip = Transition { at: End::Entry, shape: ShapeKind::CosineDip, depth: 0.005, length: 10.0 };
        assert!((dip.at(-5.0, 100.0)[0] + 0.005).abs() < 1e-15);
        assert_eq!(dip.at(1.0, 100.0), [0.0; 4]);
        check_derivatives(|x| dip.at(x, 100.0), &[-1.0, -3.3, -7.9]);
        let ramp = Transition { at: End::Exit, shape: ShapeKind::Ramp, depth: 0.01, length: 20.0 };
        assert!((ramp.at(110.0, 100.0)[0] + 0.005).abs() < 1e-15 && ramp.at(150.0, 100.0)[0] == -0.01);
        check_derivatives(|x| ramp.at(x, 100.0), &[101.0, 110.0, 119.0]);
        let wedge = Transition { at: End::Entry, shape: ShapeKind::StepRamp, depth: 0.004, length: 8.0 };
        let ls = (2.0 * WHEEL_RADIUS * 0.004f64).sqrt();
        let climbed = 0.5 * (1.0 - (PI * ls / 8.0).cos());
        assert!((wedge.at(-ls, 50.0)[0] + 0.004 * (1.0 - climbed)).abs() < 1e-12);
        check_derivatives(|x| wedge.at(x, 50.0), &[-0.01, -0.03, -0.05, -2.0, -7.0]);
        let h = Harmonic { wavelength: 11.03, amplitude: 1e-3, phase: 0.3, from: Some(0.0), to: Some(154.42) };
        check_derivatives(|x| h.at(x), &[1.0, 4.0, 20.0, 150.0, 153.0]);
        assert_eq!(h.at(-1.0), [0.0; 4]);
        // No step and no kink anywhere: value and slope go to 0 at a shape's ends.
        for (z, x) in [(h.at(1e-9), 0.0), (h.at(154.42 - 1e-9), 154.42), (ramp.at(100.0 + 1e-9, 100.0), 100.0)] {
            assert!(z[0].abs() < 1e-12 && z[1].abs() < 1e-6, "at {x}: {z:?}");
        }
        assert!(wedge.at(-8.0 + 1e-9, 50.0)[1].abs() < 1e-6 && ramp.at(120.0 - 1e-9, 100.0)[1].abs() < 1e-6);
    }
}
