//! The co-simulation master: the coupled system, input extrapolation, coupling schemes with their
//! accelerations, observers, and the run loop.

pub mod acceleration;
pub mod communication;
pub mod convergence;
pub mod coupling;
pub mod extrapolation;
pub mod observer;
pub mod run;
pub mod system;
pub mod wiring;
