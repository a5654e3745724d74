//! The bridge as an FMI 2.0 Co-Simulation FMU (modelIdentifier `Bridge`): a simply supported
//! Euler–Bernoulli beam by modal superposition under moving contacts ([`beam`]), each mode advanced
//! exactly over a step ([`modal_step`]), behind the FMI glue of [`fmu`].

pub mod beam;
pub mod fmu;
pub mod modal_step;

pub use fmu::BridgeFmu;

vbi_fmi2::export_fmi2!(crate::fmu::BridgeFmu);
