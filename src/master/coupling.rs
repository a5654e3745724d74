//! Coupling schemes, each a strategy of its own (the preCICE idea: names in a configuration, not code
//! paths): Jacobi, Gauss–Seidel, and implicit iteration with rollback and acceleration.

use anyhow::{Result, bail};

use crate::master::acceleration::Accelerator;
use crate::master::system::CoSimulation;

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
    /// Called once after initialization, before the first step.
    fn prepare(&mut self, _sim: &mut CoSimulation) -> Result<()> {
        Ok(())
    }
    /// Whether instance k holds its sources' outputs at t_next after a step (not an extrapolation).
    fn settled(&self, k: usize) -> bool;
    /// Advances from t to t_next (the step is t_next − t; samples are taken at t_next exactly, so that
    /// the next step starts at the same floating-point time).
    fn step(&mut self, sim: &mut CoSimulation, t: f64, t_next: f64) -> Result<StepReport>;
}

/// Both FMUs step in parallel from inputs extrapolated (degree 0, 1, 2) from past samples.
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

    fn step(&mut self, sim: &mut CoSimulation, t: f64, t_next: f64) -> Result<StepReport> {
        let h = t_next - t;
        let n = sim.instances.len();
        for k in 0..n {
            sim.set_inputs(k, t, self.degree)?;
        }
        for k in 0..n {
            sim.instances[k].do_step(t, h)?;
        }
        for k in 0..n {
            sim.read_outputs(k, t_next)?;
        }
        sim.account_energy(t, t_next);
        Ok(StepReport { iterations: 1, residual: 0.0 })
    }
}

/// One FMU steps first on extrapolated inputs; the other then interpolates the first's new outputs.
pub struct GaussSeidel {
    /// Polynomial degree.
    pub degree: usize,
    /// Index of the instance that steps first.
    pub first: usize,
}

impl CouplingScheme for GaussSeidel {
    fn name(&self) -> String {
        format!("gauss-seidel ({} first), degree {}", if self.first == 0 { "vehicle" } else { "bridge" }, self.degree)
    }

    fn degree(&self) -> usize {
        self.degree
    }

    fn settled(&self, k: usize) -> bool {
        k != self.first
    }

    fn step(&mut self, sim: &mut CoSimulation, t: f64, t_next: f64) -> Result<StepReport> {
        let h = t_next - t;
        let order = [self.first, 1 - self.first];
        for k in order {
            sim.set_inputs(k, t, self.degree)?;
            sim.instances[k].do_step(t, h)?;
            sim.read_outputs(k, t_next)?;
        }
        sim.account_energy(t, t_next);
        Ok(StepReport { iterations: 1, residual: 0.0 })
    }
}

/// Each macro step iterated to convergence: both FMUs step from the same guess of the interface at
/// t + h (inputs interpolated through it), are rolled back with fmi2SetFMUstate, and the guess is
/// updated by the accelerator until the outputs reproduce it.
pub struct Implicit {
    /// Interpolation degree of the inputs over the step.
    pub degree: usize,
    /// Fixed-point acceleration.
    pub accelerator: Box<dyn Accelerator>,
    /// Convergence tolerance on the scaled residual.
    pub tolerance: f64,
    /// Iteration limit per step.
    pub max_iterations: usize,
    states: Vec<crate::import::SavedState>,
    guess: Vec<f64>,
    output: Vec<f64>,
    scale: Vec<f64>,
    magnitudes: std::collections::HashMap<String, f64>,
}

impl Implicit {
    /// An implicit scheme.
    pub fn new(degree: usize, accelerator: Box<dyn Accelerator>, tolerance: f64, max_iterations: usize) -> Self {
        Implicit {
            degree,
            accelerator,
            tolerance,
            max_iterations,
            states: vec![],
            guess: vec![],
            output: vec![],
            scale: vec![],
            magnitudes: Default::default(),
        }
    }
}

impl CouplingScheme for Implicit {
    fn name(&self) -> String {
        format!("implicit ({}), degree {}", self.accelerator.name(), self.degree)
    }

    fn degree(&self) -> usize {
        self.degree
    }

    /// Converged: every input holds its source's output to the tolerance.
    fn settled(&self, _k: usize) -> bool {
        true
    }

    fn prepare(&mut self, sim: &mut CoSimulation) -> Result<()> {
        self.states = sim.instances.iter_mut().map(|i| i.save()).collect::<Result<_>>()?;
        Ok(())
    }

    fn step(&mut self, sim: &mut CoSimulation, t: f64, t_next: f64) -> Result<StepReport> {
        let h = t_next - t;
        let n = sim.instances.len();
        for k in 0..n {
            sim.instances[k].save_into(&mut self.states[k])?;
        }
        let m = sim.connections.len();
        // First guess: every connection extrapolated to t + h.
        sim.extrapolate(t, h, self.degree.max(1), &mut self.guess);
        // Scales, frozen for the step: per kind of variable (the part after the last '.', e.g. all
        // contact forces together), the largest magnitude seen so far.
        for (i, c) in sim.connections.iter().enumerate() {
            let kind = c.to.name.rsplit('.').next().unwrap_or("").to_string();
            let magnitude = sim.latest(i).abs().max(self.guess[i].abs());
            let entry = self.magnitudes.entry(kind).or_insert(0.0);
            *entry = entry.max(magnitude);
        }
        self.scale.clear();
        self.scale.extend(sim.connections.iter().map(|c| {
            let kind = c.to.name.rsplit('.').next().unwrap_or("");
            let m = self.magnitudes.get(kind).copied().unwrap_or(0.0);
            if m > 0.0 { m } else { 1.0 }
        }));
        self.accelerator.start_step();
        let mut residual = f64::INFINITY;
        for iteration in 1..=self.max_iterations {
            if iteration > 1 {
                for k in 0..n {
                    sim.instances[k].restore(&self.states[k])?;
                }
            }
            sim.rollback_histories(t);
            sim.record(t_next, &self.guess);
            for k in 0..n {
                sim.set_inputs(k, t, self.degree)?;
                sim.instances[k].do_step(t, h)?;
            }
            sim.rollback_histories(t);
            for k in 0..n {
                sim.read_outputs(k, t_next)?;
            }
            self.output.clear();
            self.output.extend((0..m).map(|c| sim.latest(c)));
            // Residual: the largest change of any connection, relative to its kind's scale.
            residual = 0.0;
            for i in 0..m {
                residual = f64::max(residual, (self.output[i] - self.guess[i]).abs() / self.scale[i]);
            }
            if residual <= self.tolerance {
                sim.account_energy(t, t_next);
                return Ok(StepReport { iterations: iteration, residual });
            }
            if !residual.is_finite() {
                bail!("implicit coupling diverged at t = {t} s (iteration {iteration})");
            }
            self.accelerator.update(&mut self.guess, &self.output, &self.scale);
        }
        bail!(
            "implicit coupling did not converge at t = {t} s: residual {residual:.3e} > tolerance {:.1e} after {} iterations (raise run.max_iterations, or try another acceleration)",
            self.tolerance,
            self.max_iterations
        )
    }
}
