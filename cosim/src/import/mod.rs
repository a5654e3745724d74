//! Importing FMI 2.0 Co-Simulation FMUs: the archive, its modelDescription.xml, its binary, and a safe
//! instance that implements [`crate::Simulator`].

pub mod description;
pub mod fmu;
pub mod instance;
pub mod library;

pub use description::{Capabilities, Dependencies, ModelDescription, ScalarVariable};
pub use fmu::{Fmu, platform, unpack};
pub use instance::Instance;
pub use library::{Callbacks, Fmi2Library};
