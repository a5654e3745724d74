//! Which outputs of an FMU depend directly on which of its inputs, as its modelDescription declares.

use crate::import::{Dependencies, ModelDescription};

/// Which outputs of one FMU depend directly on which of its inputs: per output value reference,
/// its direct dependencies.
#[derive(Clone, Debug)]
pub struct Feedthrough(Vec<(u32, Dependencies)>);

impl Feedthrough {
    /// As the modelDescription declares it.
    pub fn of(description: &ModelDescription) -> Self {
        let outputs = description.variables.iter().filter(|v| v.causality == "output");
        Feedthrough(outputs.map(|v| (v.value_reference, description.dependencies(v.value_reference).clone())).collect())
    }

    /// Whether any output depends directly on the input `vr`.
    pub fn reaches_outputs(&self, vr: u32) -> bool {
        self.0.iter().any(|(_, d)| d.contains(vr))
    }

    /// Whether one of the outputs `outputs` depends directly on the input `vr`.
    pub fn reaches_any(&self, vr: u32, mut outputs: impl Iterator<Item = u32>) -> bool {
        outputs.any(|o| self.0.iter().any(|(out, d)| *out == o && d.contains(vr)))
    }
}
