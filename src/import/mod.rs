//! Importing FMI 2.0 Co-Simulation FMUs.

pub mod library;

pub use library::{Callbacks, Fmi2Library};
