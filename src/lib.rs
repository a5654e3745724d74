//! vbi: vehicle–bridge interaction by FMI co-simulation. This crate holds the command line and what
//! it shares: results tables and the presentation of the reference solution.

pub mod accelerations;
pub mod bridge_response;
pub mod comfort_report;
pub mod mode_shapes;
pub mod mode_table;
pub mod outputs;
pub mod plot;
pub mod record_names;
pub mod reference_table;
pub mod ride;
pub mod ride_report;
pub mod scenario_run;
pub mod summary;
pub mod table;
pub mod vtk;

pub use vbi_system::{coupled, package, standing, sweep};
