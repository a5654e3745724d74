//! The bridge model of the Bridge FMU: a simply supported Euler–Bernoulli beam by modal superposition
//! under moving contacts ([`beam`]), each mode advanced exactly over a step ([`modal_step`]), with the
//! wheelsets' inertia when they ride on the bridge side ([`wheelsets`]), the rail outputs as a free
//! part plus a gain in the loads ([`rails`]), and its FMI variable table ([`fmu`]); and the finite-element tied arches of the Kuilenburgse spoorbrug: plane ([`frame`]) and
//! space frames ([`space`]), whose modes along the track ([`track`]) the same modal superposition
//! steps ([`arch`] builds them from a scenario), and HHT-α on their full systems as the second
//! method ([`hht`]), stepped by the FMU one communication step at a time ([`direct`]). The
//! exported FMU is the crate `vbi-bridge-fmu`.

pub mod arch;
pub mod beam;
pub mod direct;
pub mod fmu;
pub mod frame;
pub mod hht;
pub mod modal_step;
pub mod rails;
pub mod space;
pub mod track;
pub mod wheelsets;

pub use fmu::BridgeFmu;
