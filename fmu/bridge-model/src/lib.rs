//! The bridge model of the Bridge FMU: a simply supported Euler–Bernoulli beam by modal superposition
//! under moving contacts ([`beam`]), each mode advanced exactly over a step ([`modal_step`]), with the
//! wheelsets' inertia when they ride on the bridge side ([`wheelsets`]), and its FMI variable table
//! ([`fmu`]); and the plane-frame finite elements the tied-arch models are to be built of
//! ([`frame`]). The exported FMU is the crate `vbi-bridge-fmu`.

pub mod beam;
pub mod fmu;
pub mod frame;
pub mod modal_step;
pub mod wheelsets;

pub use fmu::BridgeFmu;
