//! The railway vehicle as an FMI 2.0 Co-Simulation FMU (modelIdentifier `Vehicle`): the train's
//! vehicles as linear units ([`unit`], [`train`]) advanced exactly over each step for polynomial rail
//! inputs ([`step`]), behind the FMI glue of [`fmu`].

pub mod fmu;
pub mod rail;
pub mod step;
pub mod train;
pub mod unit;

pub use fmu::VehicleFmu;

vbi_fmi2::export_fmi2!(crate::fmu::VehicleFmu);
