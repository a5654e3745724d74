//! Test fixture: the Bridge FMU whose fmi2DoStep fails from the parameter `fail_at` on, to test how the
//! master stops on an FMU error. Not a model to use.

use serde::{Deserialize, Serialize};
use vbi_bridge_model::BridgeFmu;
use vbi_fmi2::{DefaultExperiment, Model, Variable};

/// The bridge with an injected fault.
#[derive(Clone, Serialize, Deserialize)]
pub struct FaultyBridge {
    inner: BridgeFmu,
    fail_at: f64,
    count: usize,
}

impl Model for FaultyBridge {
    const IDENTIFIER: &'static str = "Bridge";
    const DESCRIPTION: &'static str = "test fixture: the Bridge FMU failing at fail_at";

    fn from_config(config: &str) -> Result<Self, String> {
        let inner = BridgeFmu::from_config(config)?;
        let count = inner.variables().len();
        Ok(FaultyBridge { inner, fail_at: 0.5, count })
    }
    fn variables(&self) -> Vec<Variable> {
        let mut v = self.inner.variables();
        v.push(Variable::parameter("fail_at", self.fail_at, "s", "time from which fmi2DoStep fails"));
        v
    }
    fn default_experiment(&self) -> DefaultExperiment {
        self.inner.default_experiment()
    }
    fn get_real(&mut self, vr: usize) -> f64 {
        if vr == self.count { self.fail_at } else { self.inner.get_real(vr) }
    }
    fn set_real(&mut self, vr: usize, value: f64) {
        if vr == self.count { self.fail_at = value } else { self.inner.set_real(vr, value) }
    }
    fn set_input_derivative(&mut self, vr: usize, order: usize, value: f64) -> Result<(), String> {
        self.inner.set_input_derivative(vr, order, value)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        self.inner.exit_initialization()
    }
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        if time >= self.fail_at {
            return Err(format!("injected fault at t = {time} s"));
        }
        self.inner.do_step(time, step)
    }
}

vbi_fmi2::export_fmi2!(crate::FaultyBridge);
