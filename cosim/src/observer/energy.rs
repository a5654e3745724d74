//! The interface energy monitor: for each power bond (a force and the velocity it works on, each an
//! output on one side and an input on the other), the work each side saw over each step, by the
//! trapezoidal rule from its own output and the input polynomial it was handed. A consistent coupling
//! makes both sides agree; the difference is the energy the coupling creates or destroys.

use crate::observer::Observer;
use crate::system::System;
use crate::{Error, Result};

/// A force connection and the velocity connection it works on, with the sign of the power the force
/// puts into its destination: P = sign · force · velocity (−1 when the force is positive downward
/// and the velocity positive upward).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerBond {
    /// Connection carrying the force (an output of the side that pushes).
    pub force: usize,
    /// Connection carrying the velocity (an output of the side that is pushed).
    pub velocity: usize,
    /// Sign of the power into the force's destination.
    pub sign: f64,
}

/// Work across one bond, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InterfaceWork {
    /// As the force's destination saw it (the force it was handed, its own velocity).
    pub at_force_input: f64,
    /// As the force's source saw it (its own force, the velocity it was handed).
    pub at_force_output: f64,
    /// Largest |difference| in one step.
    pub worst_step: f64,
}

/// Adds up the interface work of power bonds, every step, and stops the run when the interface
/// residual passes a limit relative to the largest work exchanged so far (counted from a few steps
/// after work is first exchanged, so that the first step's held inputs do not count).
#[derive(Clone, Debug, Default)]
pub struct EnergyMonitor {
    bonds: Vec<PowerBond>,
    work: Vec<InterfaceWork>,
    last: Option<f64>,
    limit: Option<f64>,
    peak_scale: f64,
    steps: usize,
}

/// Steps before the energy limit is checked.
const SETTLING_STEPS: usize = 20;

impl EnergyMonitor {
    /// A monitor of `bonds` of `sim` (checked: each names a connection).
    pub fn new(sim: &System, bonds: Vec<PowerBond>) -> Result<Self> {
        let m = sim.connections().len();
        if let Some(b) = bonds.iter().find(|b| b.force >= m || b.velocity >= m || !b.sign.is_finite()) {
            return Err(Error::Invalid(format!("power bond {b:?} does not name two of the {m} connections")));
        }
        Ok(EnergyMonitor { work: vec![InterfaceWork::default(); bonds.len()], bonds, ..EnergyMonitor::default() })
    }

    /// Stops the run with [`Error::EnergyDrift`] when the residual exceeds `limit` times the largest
    /// work exchanged so far (a stable coupling stays orders of magnitude below 1).
    pub fn with_limit(mut self, limit: f64) -> Self {
        self.limit = Some(limit);
        self
    }

    /// Work per bond so far.
    pub fn work(&self) -> &[InterfaceWork] {
        &self.work
    }

    /// |Σ (force-output side − force-input side)| over all bonds, and the largest |work| for scale.
    pub fn residual(&self) -> (f64, f64) {
        let residual: f64 = self.work.iter().map(|w| w.at_force_output - w.at_force_input).sum();
        let scale = self.work.iter().map(|w| w.at_force_input.abs().max(w.at_force_output.abs())).fold(0.0, f64::max);
        (residual.abs(), scale)
    }
}

impl Observer for EnergyMonitor {
    fn needs_consistent_interface(&self) -> bool {
        false
    }

    fn observe(&mut self, _step: usize, t_next: f64, sim: &mut System) -> Result<()> {
        let Some(t) = self.last.replace(t_next) else { return Ok(()) };
        let h = t_next - t;
        for (bond, work) in self.bonds.iter().zip(&mut self.work) {
            // A step split at a discontinuity has no one polynomial over it: its work is left out,
            // on both sides alike.
            if sim.sent_at(bond.force) != t || sim.sent_at(bond.velocity) != t {
                continue;
            }
            let (f_sent, v_sent) = (sim.sent(bond.force), sim.sent(bond.velocity));
            let (f0, f1) = sim.step_ends(bond.force, t, t_next);
            let (v0, v1) = sim.step_ends(bond.velocity, t, t_next);
            let f_end = f_sent[0] + f_sent[1] * h + 0.5 * f_sent[2] * h * h;
            let v_end = v_sent[0] + v_sent[1] * h + 0.5 * v_sent[2] * h * h;
            let input_side = bond.sign * 0.5 * h * (f_sent[0] * v0 + f_end * v1);
            let output_side = bond.sign * 0.5 * h * (f0 * v_sent[0] + f1 * v_end);
            work.at_force_input += input_side;
            work.at_force_output += output_side;
            work.worst_step = work.worst_step.max((input_side - output_side).abs());
        }
        if let Some(limit) = self.limit {
            let (residual, scale) = self.residual();
            self.peak_scale = self.peak_scale.max(scale);
            if self.peak_scale > 0.0 {
                self.steps += 1;
            }
            if !residual.is_finite() || (self.steps > SETTLING_STEPS && residual > limit * self.peak_scale) {
                return Err(Error::EnergyDrift { residual, scale: self.peak_scale, limit });
            }
        }
        Ok(())
    }
}
