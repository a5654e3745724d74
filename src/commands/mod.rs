//! One module per subcommand.

pub mod cache;
pub mod comfort;
pub mod demo;
pub mod fmu;
pub mod man;
pub mod modes;
pub mod profile;
pub mod reference;
pub mod ride;
pub mod run;
pub mod sweep;
pub mod verify;
pub mod verify_report;
