//! The thesis's Matlab scripts as written (App. E.1.2 and E.2.2: first mode only, and two slips),
//! integrated tightly. Comparing the reference with this replica and the replica with the published
//! files separates what the slips change from what ode45's default tolerance (RelTol 1e-3,
//! AbsTol 1e-6) changes.
//!
//! The slips (DESIGN.md, "Known traps"):
//! * single mass, `odesolver.m` line 20: `B1 = Omega_vehicle^2 * sin(n*pi*L1/L)` has no θ, so the mass
//!   stays coupled to sin(πx/L) of the freely vibrating beam after it has left (x > L);
//! * two masses, `odesolver_mult.m` line 25: `A4` uses the second mass's position `L2` in place of `L1`.

use std::f64::consts::PI;

use vbi_reference::Crossing;
use vbi_reference::dop853::{Dop853, OdeSystem, Tolerances};

/// The scripts' one-mode equations for one or two masses, with their slips.
pub struct ScriptEquations<'a> {
    crossing: &'a Crossing,
}

impl<'a> ScriptEquations<'a> {
    /// The script for a crossing of one or two sprung masses (the first mode of its beam).
    pub fn new(crossing: &'a Crossing) -> Self {
        assert!(matches!(crossing.masses.len(), 1 | 2), "the scripts take one or two masses");
        ScriptEquations { crossing }
    }

    /// Matlab's `heaviside(L - x) - 1 + heaviside(x)` with heaviside(0) = 1/2.
    fn theta(&self, x: f64) -> f64 {
        let h = |a: f64| {
            if a > 0.0 {
                1.0
            } else if a == 0.0 {
                0.5
            } else {
                0.0
            }
        };
        h(self.crossing.beam.length - x) - 1.0 + h(x)
    }
}

impl OdeSystem for ScriptEquations<'_> {
    fn dimension(&self) -> usize {
        2 + 2 * self.crossing.masses.len()
    }

    fn derivative(&mut self, t: f64, y: &[f64], d: &mut [f64]) {
        let c = self.crossing;
        let (l, mb, g) = (c.beam.length, c.beam.mass_per_length, c.gravity);
        let w_bridge = c.beam.circular_frequency(1);
        let xs: Vec<f64> = c.masses.iter().map(|m| c.speed * t - m.offset).collect();
        let sines: Vec<f64> = xs.iter().map(|x| (PI * x / l).sin()).collect();
        let thetas: Vec<f64> = xs.iter().map(|&x| self.theta(x)).collect();
        let wv: Vec<f64> = c.masses.iter().map(|m| m.stiffness / m.mass).collect();
        d[0] = y[1];
        if c.masses.len() == 1 {
            let m = c.masses[0].mass;
            let a1 = 2.0 * wv[0] * m / (mb * l) * thetas[0] * sines[0].powi(2) + w_bridge.powi(2);
            let a2 = 2.0 * wv[0] * m / (mb * l) * thetas[0] * sines[0];
            let a3 = 2.0 * m * g / (mb * l) * thetas[0] * sines[0];
            d[1] = -a1 * y[0] + a2 * y[2] - a3;
            d[2] = y[3];
            d[3] = wv[0] * sines[0] * y[0] - wv[0] * y[2];
        } else {
            let (m1, m2) = (c.masses[0].mass, c.masses[1].mass);
            let a1 = w_bridge.powi(2);
            let a2 = 2.0 * m1 * g / (mb * l) * thetas[0] * sines[0];
            let a3 = 2.0 * wv[0] * m1 / (mb * l) * thetas[0] * sines[0];
            let a4 = 2.0 * wv[0] * m1 / (mb * l) * thetas[0] * sines[1].powi(2);
            let a5 = 2.0 * m2 * g / (mb * l) * thetas[1] * sines[1];
            let a6 = 2.0 * wv[1] * m2 / (mb * l) * thetas[1] * sines[1];
            let a7 = 2.0 * wv[1] * m2 / (mb * l) * thetas[1] * sines[1].powi(2);
            d[1] = -(a1 + a4 + a7) * y[0] + a3 * y[2] + a6 * y[4] - a2 - a5;
            d[2] = y[3];
            d[3] = wv[0] * thetas[0] * sines[0] * y[0] - wv[0] * y[2];
            d[4] = y[5];
            d[5] = wv[1] * thetas[1] * sines[1] * y[0] - wv[1] * y[4];
        }
    }
}

/// The scripts' outputs sampled at `times`: (midspan deflection, one displacement series per mass).
/// Integrated piecewise between the entry and exit times at rtol 1e-12, like the reference.
pub fn replicate(crossing: &Crossing, times: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut system = ScriptEquations::new(crossing);
    let n_masses = crossing.masses.len();
    let mut y = vec![0.0; system.dimension()];
    let mut dop = Dop853::new(Tolerances { rtol: 1e-12, atol: 1e-16 }, y.len());
    let t_end = *times.last().expect("sample times");
    let mut bounds = vec![0.0];
    bounds.extend(crossing.event_times(t_end));
    bounds.push(t_end);
    let mut midspan = vec![0.0; times.len()];
    let mut masses = vec![vec![0.0; times.len()]; n_masses];
    for w in bounds.windows(2) {
        let lo = times.partition_point(|&t| t <= w[0]);
        let hi = times.partition_point(|&t| t <= w[1]);
        dop.integrate(&mut system, w[0], &mut y, w[1], &times[lo..hi], |i, _, s| {
            midspan[lo + i] = s[0];
            for (r, series) in masses.iter_mut().enumerate() {
                series[lo + i] = s[2 + 2 * r];
            }
        })
        .expect("the scripts' equations are smooth between events");
    }
    (midspan, masses)
}
