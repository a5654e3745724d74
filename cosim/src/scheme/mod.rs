//! Coupling schemes, each a strategy of its own (the preCICE idea: names in a configuration, not
//! code paths): Jacobi, Gauss–Seidel in a given order, and implicit iteration with rollback and
//! acceleration. A scheme only steps; observers (the energy monitor among them) look afterwards.

mod gauss_seidel;
mod implicit;
mod interface_jacobian;
mod jacobi;

pub use gauss_seidel::GaussSeidel;
pub use implicit::{ConvergenceMeasure, Implicit};
pub use interface_jacobian::InterfaceJacobian;
pub use jacobi::Jacobi;

use crate::Result;
use crate::system::System;

/// What one macro step took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Iterations (1 for explicit schemes).
    pub iterations: usize,
    /// Final scaled residual of the interface (0 for explicit schemes).
    pub residual: f64,
}

/// Makes a fresh scheme (for studies that run one scheme at several steps).
pub type SchemeFactory = Box<dyn Fn() -> Box<dyn CouplingScheme>>;

/// A way to advance the coupled system by one macro step.
pub trait CouplingScheme {
    /// A name for reports.
    fn name(&self) -> String;
    /// The degree of the input polynomials it hands over.
    fn degree(&self) -> usize;
    /// Called once after initialization, before the first step: checks that it can run this system.
    fn prepare(&mut self, _sim: &mut System) -> Result<()> {
        Ok(())
    }
    /// Whether simulator k holds its sources' outputs at t_next after a step (not an extrapolation).
    fn settled(&self, k: usize) -> bool;
    /// Advances from t to t_next (the step is t_next − t; samples are taken at t_next exactly, so that
    /// the next step starts at the same floating-point time).
    fn step(&mut self, sim: &mut System, t: f64, t_next: f64) -> Result<StepReport>;
}
