//! The coupling conditions at a communication point, for what observers read. After a step the FMUs
//! that stepped on extrapolated inputs hold inputs that differ from their sources' new outputs, and so
//! do their outputs with direct feedthrough (ModelStructure/Outputs dependencies): a vehicle's wheel
//! load and body acceleration depend on the rail under it, a bridge's accelerations on the wheel
//! loads. Before observers look, the master sets each such FMU's inputs to its sources' values at the
//! point and reads its outputs again, passing changes on in sweeps until no input changes, so that
//! u = y(x, u) holds where results are recorded (cf. Arnold, Clauß & Schierz 2013). The histories
//! that the next step extrapolates from are left alone, and the next step sets every input again, so
//! the trajectory does not depend on what is recorded. An algebraic loop (an output that depends on
//! itself through the other FMUs) is swept n + 1 times, not solved: the implicit scheme solves it.

pub use crate::feedthrough::Feedthrough;

use crate::Result;
use crate::system::System;

impl System {
    /// Makes the inputs consistent at communication point t (the newest samples are at t) for the
    /// observers: `settled(k)` says instance k already holds its sources' values at t (the second FMU
    /// of Gauss–Seidel, a converged implicit step). Returns the sweeps taken (0: nothing to do).
    pub fn make_consistent(&mut self, settled: impl Fn(usize) -> bool) -> Result<usize> {
        for c in 0..self.connections().len() {
            self.point[c] = self.latest(c);
            self.held[c] = if settled(self.connections()[c].to.instance) { self.point[c] } else { f64::NAN };
        }
        let n = self.len();
        for sweep in 0..=n {
            let mut changed = false;
            for k in 0..n {
                // An input whose change reaches no output is left for the next step to set; a change
                // within rounding (4 ulp: two FMUs computing one position) is none.
                // Outputs that no other FMU reads are left to the observers, which read them after.
                let (mut set, mut read) = (false, false);
                for &c in &self.wiring.inputs[k] {
                    let (held, point) = (self.held[c], self.point[c]);
                    let rounding = 4.0 * f64::EPSILON * held.abs().max(point.abs());
                    if held.is_nan() || (held - point).abs() > rounding {
                        set |= self.reaches[c];
                        read |= self.reaches_connected[c];
                        self.held[c] = self.point[c];
                    }
                }
                if set {
                    self.set_point_inputs(k)?;
                }
                if read {
                    self.read_point_outputs(k)?;
                    changed = true;
                }
            }
            if !changed {
                return Ok(sweep);
            }
        }
        Ok(n + 1)
    }
}
