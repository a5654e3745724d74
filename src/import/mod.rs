//! Importing FMI 2.0 Co-Simulation FMUs.

pub mod description;
pub mod fmu;
pub mod instance;
pub mod library;

pub use description::ModelDescription;
pub use fmu::Fmu;
pub use instance::{Instance, Phase, SavedState};
pub use library::{Callbacks, Fmi2Library};
