//! One module per subcommand.

pub mod cache;
pub mod comfort;
pub mod demo;
pub mod fmu;
pub mod modes;
pub mod reference;
pub mod run;
pub mod sweep;
pub mod verify;
pub mod verify_energy;
pub mod verify_interop;
pub mod verify_passages;
pub mod verify_report;
pub mod verify_rings;
pub mod verify_studies;
