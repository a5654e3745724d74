//! What a model must provide to become an FMU: plain Rust, no FFI.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::variable::Variable;

/// The highest order of input derivatives accepted by fmi2SetRealInputDerivatives (the FMUs declare
/// canInterpolateInputs).
pub const MAX_INPUT_DERIVATIVE_ORDER: usize = 2;

/// Whether step size `b` is step size `a` up to rounding, so that a model reuses the exact step it
/// made for `a`: 1e-12 relative, plus the rounding of a master's t_{k+1} − t_k at time `time` (8 ulp
/// of t), which grows with t. The difference it ignores is far below any integrator's truncation error.
pub fn same_step(a: f64, b: f64, time: f64) -> bool {
    let size = a.abs().max(b.abs());
    (a - b).abs() <= 1e-12 * size + 8.0 * f64::EPSILON * (time.abs() + size)
}

/// The DefaultExperiment of modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// startTime, s.
    pub start: f64,
    /// stopTime, s.
    pub stop: f64,
    /// stepSize, s.
    pub step: f64,
}

/// A co-simulation model. The layer checks value references, causality, finiteness and the call
/// sequence before it calls these, so they only do physics.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The modelIdentifier (also the binary's file stem).
    const IDENTIFIER: &'static str;
    /// One line for the modelDescription's description attribute.
    const DESCRIPTION: &'static str;

    /// Builds the model from its configuration (the text of `resources/config.toml`).
    fn from_config(config: &str) -> Result<Self, String>;

    /// The model as far as its description needs it (variables, default experiment): for the
    /// packager, which must not pay for tables only a simulation uses. Default: [`Model::from_config`].
    fn for_description(config: &str) -> Result<Self, String> {
        Self::from_config(config)
    }

    /// The part of a configuration that fixes the model's variables, sizes and equations: the GUID
    /// is made of it, so that configurations that differ only in their parameters' start values
    /// share one. Default: the whole configuration.
    fn structure_of(config: &str) -> String {
        config.to_string()
    }
    /// The variable table; a variable's value reference is its index.
    fn variables(&self) -> Vec<Variable>;
    /// The default experiment.
    fn default_experiment(&self) -> DefaultExperiment;
    /// The value of variable `vr` (outputs are computed from the current state and inputs).
    fn get_real(&mut self, vr: usize) -> f64;
    /// Sets a parameter or an input (finite, of the right causality).
    fn set_real(&mut self, vr: usize, value: f64);
    /// Sets the `order`-th time derivative (1 ≤ order ≤ [`MAX_INPUT_DERIVATIVE_ORDER`]) of input `vr`
    /// at the current communication point, valid for the next step. Derivatives not set are zero. An
    /// error says why the model cannot take it.
    fn set_input_derivative(&mut self, vr: usize, order: usize, value: f64) -> Result<(), String>;
    /// fmi2SetupExperiment's start time, before initialization (a model whose outputs depend on
    /// the time, such as a train's positions, takes it here). Default: nothing.
    fn setup_experiment(&mut self, _start: f64) {}
    /// Checks the parameters and sets up the simulation; an error names the parameter at fault.
    fn exit_initialization(&mut self) -> Result<(), String>;
    /// Advances from `time` by `step` > 0; the input derivatives are cleared after the step.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String>;
    /// Hands a restored state what this configuration fixes and a serialized state does not carry
    /// (tables computed from the configuration); called before the state replaces the instance's.
    fn keep_configuration(&self, _restored: &mut Self) {}

    /// Whether `saved`, a state of this configuration (its GUID checked), fits this instance: every
    /// size its configuration fixes, values finite and parameters valid. A state's bytes are sealed
    /// by a checksum, which finds damage but not a forgery; this keeps a forged state from reaching
    /// the physics. The default accepts every state.
    fn fits(&self, _saved: &Self) -> Result<(), String> {
        Ok(())
    }

    /// Whether the FMU answers fmi2GetDirectionalDerivative (providesDirectionalDerivative).
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;
    /// The directional derivative (∂ outputs `unknowns` / ∂ inputs `knowns`) · `seed` in closed form,
    /// where the model has one for these variables; None leaves it to the layer (see
    /// [`Model::affine_in`]).
    fn directional_derivative(
        &mut self,
        _unknowns: &[usize],
        _knowns: &[usize],
        _seed: &[f64],
        _out: &mut [f64],
    ) -> Option<Result<(), String>> {
        None
    }
    /// Whether output `output` is affine in input `input` at a fixed state (then the layer's
    /// directional derivative in it is exact: the difference of the outputs at u + seed and at u).
    fn affine_in(&self, _output: usize, _input: usize) -> bool {
        false
    }
}
