//! Jacobi: every simulator steps at once from inputs extrapolated from past samples.

use crate::Result;
use crate::scheme::{CouplingScheme, StepReport};
use crate::system::System;

/// All simulators step in parallel from inputs extrapolated (degree 0, 1, 2) from past samples.
#[derive(Clone, Debug)]
pub struct Jacobi {
    /// Extrapolation degree.
    pub degree: usize,
}

impl CouplingScheme for Jacobi {
    fn name(&self) -> String {
        format!("jacobi, extrapolation {}", self.degree)
    }

    fn degree(&self) -> usize {
        self.degree
    }

    fn settled(&self, _k: usize) -> bool {
        false
    }

    fn step(&mut self, sim: &mut System, t: f64, t_next: f64) -> Result<StepReport> {
        let h = t_next - t;
        for k in 0..sim.len() {
            sim.set_inputs(k, t, self.degree)?;
        }
        for k in 0..sim.len() {
            sim.do_step(k, t, h)?;
        }
        for k in 0..sim.len() {
            sim.read_outputs(k, t_next)?;
        }
        Ok(StepReport { iterations: 1, residual: 0.0 })
    }
}
