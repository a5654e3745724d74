//! Implicit coupling: each macro step iterated to convergence. All simulators step from the same
//! guess of the interface at t + h (inputs interpolated through it), are rolled back with
//! fmi2SetFMUstate, and the guess is updated by an accelerator until the outputs reproduce it.

use crate::acceleration::Accelerator;
use crate::scheme::{CouplingScheme, StepReport};
use crate::simulator::StateId;
use crate::system::System;
use crate::{Error, Result};

/// How far the interface is from a fixed point: the largest change of any connection, each divided
/// by its scale. A connection's scale is given with it ([`crate::Connection::scale`], or the input's
/// nominal value), or else the largest magnitude the connection has carried so far (1 while it has
/// carried only zeros), frozen for the step.
#[derive(Clone, Debug, Default)]
pub struct ConvergenceMeasure {
    magnitudes: Vec<f64>,
    scale: Vec<f64>,
}

impl ConvergenceMeasure {
    /// Updates the scales at the start of a step from the newest samples and the first guess.
    pub fn start_step(&mut self, sim: &System, guess: &[f64]) {
        let m = sim.connections().len();
        self.magnitudes.resize(m, 0.0);
        self.scale.clear();
        for (c, conn) in sim.connections().iter().enumerate() {
            self.magnitudes[c] = self.magnitudes[c].max(sim.latest(c).abs()).max(guess[c].abs());
            let running = if self.magnitudes[c] > 0.0 { self.magnitudes[c] } else { 1.0 };
            self.scale.push(conn.scale.unwrap_or(running));
        }
    }

    /// The scales of this step.
    pub fn scale(&self) -> &[f64] {
        &self.scale
    }

    /// max over connections of |output − guess| / scale.
    pub fn residual(&self, guess: &[f64], output: &[f64]) -> f64 {
        let mut r = 0.0;
        for i in 0..guess.len() {
            r = f64::max(r, (output[i] - guess[i]).abs() / self.scale[i]);
        }
        r
    }
}

/// The implicit scheme.
pub struct Implicit {
    /// Interpolation degree of the inputs over the step.
    pub degree: usize,
    /// Fixed-point acceleration.
    pub accelerator: Box<dyn Accelerator>,
    /// Convergence tolerance on the scaled residual.
    pub tolerance: f64,
    /// Iteration limit per step.
    pub max_iterations: usize,
    measure: ConvergenceMeasure,
    states: Vec<StateId>,
    guess: Vec<f64>,
    output: Vec<f64>,
}

impl Implicit {
    /// An implicit scheme.
    pub fn new(degree: usize, accelerator: Box<dyn Accelerator>, tolerance: f64, max_iterations: usize) -> Self {
        Implicit {
            degree,
            accelerator,
            tolerance,
            max_iterations,
            measure: ConvergenceMeasure::default(),
            states: vec![],
            guess: vec![],
            output: vec![],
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

    /// Checks that every simulator can roll back, and makes a saved state for each.
    fn prepare(&mut self, sim: &mut System) -> Result<()> {
        if self.tolerance.is_nan() || self.tolerance <= 0.0 || self.max_iterations == 0 {
            return Err(Error::Invalid(format!(
                "implicit coupling needs a positive tolerance and at least one iteration (have {} and {})",
                self.tolerance, self.max_iterations
            )));
        }
        for k in 0..sim.len() {
            if !sim.simulator(k).description().capabilities.get_set_state {
                return Err(Error::Invalid(format!(
                    "implicit coupling repeats steps: `{}` cannot (canGetAndSetFMUstate is false); use an explicit scheme",
                    sim.names()[k]
                )));
            }
        }
        self.states = (0..sim.len()).map(|k| sim.simulator_mut(k).save_state()).collect::<Result<_>>()?;
        Ok(())
    }

    fn step(&mut self, sim: &mut System, t: f64, t_next: f64) -> Result<StepReport> {
        let h = t_next - t;
        let n = sim.len();
        for k in 0..n {
            sim.simulator_mut(k).save_state_into(self.states[k])?;
        }
        let m = sim.connections().len();
        // First guess: every connection extrapolated to t + h.
        sim.extrapolate(t, h, self.degree.max(1), &mut self.guess);
        self.measure.start_step(sim, &self.guess);
        self.accelerator.start_step();
        let mut residual = f64::INFINITY;
        for iteration in 1..=self.max_iterations {
            if iteration > 1 {
                for k in 0..n {
                    sim.simulator_mut(k).restore_state(self.states[k])?;
                }
            }
            sim.rollback_histories(t);
            sim.record(t_next, &self.guess);
            for k in 0..n {
                sim.set_inputs(k, t, self.degree)?;
                sim.do_step(k, t, h)?;
            }
            sim.rollback_histories(t);
            for k in 0..n {
                sim.read_outputs(k, t_next)?;
            }
            self.output.clear();
            self.output.extend((0..m).map(|c| sim.latest(c)));
            residual = self.measure.residual(&self.guess, &self.output);
            if residual <= self.tolerance {
                return Ok(StepReport { iterations: iteration, residual });
            }
            if !residual.is_finite() {
                return Err(Error::Diverged { t, iteration });
            }
            self.accelerator.update(&mut self.guess, &self.output, self.measure.scale());
        }
        Err(Error::NotConverged { t, residual, tolerance: self.tolerance, iterations: self.max_iterations })
    }
}
