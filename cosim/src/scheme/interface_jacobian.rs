//! An explicit scheme whose interface is closed at every communication point (see
//! [`crate::interface`]): the inner scheme steps on extrapolated inputs, then the algebraic loops are
//! solved with the interface Jacobian, so that the samples the next step extrapolates from satisfy
//! the coupling conditions.

use crate::Result;
use crate::interface::AlgebraicLoop;
use crate::scheme::{CouplingScheme, StepReport};
use crate::system::System;

/// `inner`, with the interface closed after each of its steps.
pub struct InterfaceJacobian {
    inner: Box<dyn CouplingScheme>,
    lp: AlgebraicLoop,
    /// Relative tolerance of the coupling conditions at a communication point.
    pub tolerance: f64,
}

impl InterfaceJacobian {
    /// Wraps an explicit scheme.
    pub fn new(inner: Box<dyn CouplingScheme>) -> Self {
        InterfaceJacobian { inner, lp: AlgebraicLoop::default(), tolerance: 1e-12 }
    }
}

impl CouplingScheme for InterfaceJacobian {
    fn name(&self) -> String {
        format!("{}, interface jacobian", self.inner.name())
    }

    fn degree(&self) -> usize {
        self.inner.degree()
    }

    /// Prepares the inner scheme and closes the interface at the start (initialization passes
    /// outputs to inputs a fixed number of times, which does not solve a loop).
    fn prepare(&mut self, sim: &mut System) -> Result<()> {
        self.inner.prepare(sim)?;
        self.lp = sim.find_loop();
        if !self.lp.connections.is_empty() {
            sim.close_interface(&self.lp, sim.start_time(), self.tolerance, 4)?;
        }
        Ok(())
    }

    /// Every input holds its source's output after the interface is closed (without a loop, the
    /// inner scheme says).
    fn settled(&self, k: usize) -> bool {
        !self.lp.connections.is_empty() || self.inner.settled(k)
    }

    /// The inner scheme's step, then the loop closed; a system without a loop is the inner scheme's.
    fn step(&mut self, sim: &mut System, t: f64, t_next: f64) -> Result<StepReport> {
        let report = self.inner.step(sim, t, t_next)?;
        if self.lp.connections.is_empty() {
            return Ok(report);
        }
        let newton = sim.close_interface(&self.lp, t_next, self.tolerance, 4)?;
        Ok(StepReport { iterations: report.iterations + newton, residual: report.residual })
    }
}
