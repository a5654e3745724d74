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

    /// The highest input derivative order it accepts in fmi2SetRealInputDerivatives (0 when it cannot
    /// interpolate inputs; FMI 2.0 has no attribute for the order, so 2 when it can).
    fn max_input_derivative_order(&self) -> usize {
        if self.description().capabilities.interpolate_inputs { 2 } else { 0 }
    }
}
