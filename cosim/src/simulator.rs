//! What the master needs of a model: the FMI 2.0 Co-Simulation calls it makes, as a trait. An imported
//! FMU's [`crate::Instance`] implements it; so does the in-process [`crate::LinearSimulator`], so that
//! coupling schemes can be tested without loading a library.

use crate::Result;
use crate::import::ModelDescription;
use crate::lifecycle::Phase;

/// A saved state of one simulator (fmi2FMUstate), owned by the simulator that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateId(pub usize);

/// A co-simulation slave. Calls follow [`crate::lifecycle`]; an implementation refuses a call out of
/// sequence with [`crate::Error::CallSequence`] and a failure with [`crate::Error::Simulator`].
pub trait Simulator: Send {
    /// The instance name (the first part of `<instance>.<variable>`).
    fn name(&self) -> &str;
    /// Its variables, capabilities and output dependencies.
    fn description(&self) -> &ModelDescription;
    /// Where it is in the call sequence.
    fn phase(&self) -> Phase;
    /// fmi2SetupExperiment (no tolerance; the stop time if known) and fmi2EnterInitializationMode.
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<()>;
    /// fmi2ExitInitializationMode.
    fn exit_initialization(&mut self) -> Result<()>;
    /// fmi2SetReal.
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()>;
    /// fmi2GetReal.
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()>;
    /// fmi2SetRealInputDerivatives: `values[i]` is the `orders[i]`-th time derivative of input
    /// `vrs[i]` at the start of the next step.
    fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()>;
    /// fmi2DoStep from t over h (noSetFMUStatePriorToCurrentPoint = false).
    fn do_step(&mut self, t: f64, h: f64) -> Result<()>;
    /// fmi2GetFMUstate into a new saved state.
    fn save_state(&mut self) -> Result<StateId>;
    /// fmi2GetFMUstate into a saved state made before (no allocation).
    fn save_state_into(&mut self, state: StateId) -> Result<()>;
    /// fmi2SetFMUstate.
    fn restore_state(&mut self, state: StateId) -> Result<()>;
    /// fmi2Terminate.
    fn terminate(&mut self) -> Result<()>;

    /// fmi2GetDirectionalDerivative: `out` = (∂ unknowns / ∂ knowns) · `seed`, for outputs `unknowns`
    /// and inputs `knowns` at the current state and inputs. Without an implementation of its own
    /// (providesDirectionalDerivative = false) the master probes: it moves the inputs by a small
    /// multiple of the seed, reads the outputs again and puts the inputs back (exact for outputs affine
    /// in those inputs, up to rounding).
    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        probe_derivative(self, unknowns, knowns, seed, out)
    }

    /// The highest input derivative order it accepts in fmi2SetRealInputDerivatives (0 when it cannot
    /// interpolate inputs; FMI 2.0 has no attribute for the order, so 2 when it can).
    fn max_input_derivative_order(&self) -> usize {
        if self.description().capabilities.interpolate_inputs { 2 } else { 0 }
    }
}

/// The directional derivative by a difference quotient of the simulator's own outputs (see
/// [`Simulator::directional_derivative`]).
pub fn probe_derivative<S: Simulator + ?Sized>(
    sim: &mut S,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    out: &mut [f64],
) -> Result<()> {
    let mut held = vec![0.0; knowns.len()];
    sim.get_real(knowns, &mut held)?;
    let mut before = vec![0.0; unknowns.len()];
    sim.get_real(unknowns, &mut before)?;
    let size = held.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let largest = seed.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if largest == 0.0 {
        out.iter_mut().for_each(|o| *o = 0.0);
        return Ok(());
    }
    let delta = 1e-6 * size / largest;
    let moved: Vec<f64> = held.iter().zip(seed).map(|(u, s)| u + delta * s).collect();
    sim.set_real(knowns, &moved)?;
    sim.get_real(unknowns, out)?;
    sim.set_real(knowns, &held)?;
    for (o, b) in out.iter_mut().zip(&before) {
        *o = (*o - b) / delta;
    }
    Ok(())
}
