//! The bridge as an FMI 2.0 Co-Simulation FMU (modelIdentifier `Bridge`): the model of
//! `vbi-bridge-model` behind the 34 functions of `vbi-fmi2`.

pub use vbi_bridge_model::BridgeFmu;

vbi_fmi2::export_fmi2!(vbi_bridge_model::BridgeFmu);
