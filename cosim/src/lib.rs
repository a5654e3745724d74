//! vbi-cosim: a co-simulation master for FMI 2.0 Co-Simulation FMUs, as a library.
//!
//! - [`Simulator`]: what the master needs of a model; an imported FMU [`Instance`] implements it, and
//!   so does the in-process [`LinearSimulator`] test double.
//! - [`System`]: N simulators joined by connections from outputs to inputs, built in code
//!   ([`SystemBuilder`]) or from an SSP archive ([`ssp`]).
//! - [`scheme`]: coupling schemes (Jacobi, Gauss–Seidel in a given order, implicit with rollback) as
//!   interchangeable strategies, with input extrapolation and the [`acceleration`]s of the implicit
//!   iteration (constant, Aitken, IQN-ILS).
//! - [`observer`]: what looks at the system after each step (the CSV recorder, the interface energy
//!   monitor); [`simulate`] runs the loop.
//! - [`Error`]: typed errors.
//!
//! It knows nothing of vehicles or bridges. `examples/couple_two_fmus.rs` couples two FMUs in twenty
//! lines.

#![warn(missing_docs)]

pub mod acceleration;
pub(crate) mod communication;
pub(crate) mod connection;
pub mod double;
pub mod error;
pub(crate) mod events;
pub(crate) mod extrapolation;
pub(crate) mod feedthrough;
pub mod import;
pub mod interface;
pub mod lifecycle;
pub mod observer;
pub mod scheme;
pub mod simulate;
pub mod simulator;
pub mod ssp;
pub mod system;
pub(crate) mod wiring;

pub use double::LinearSimulator;
pub use error::{Error, Result, Status};
pub use import::{Fmu, Instance, ModelDescription};
pub use simulate::{RunReport, simulate, simulate_from};
pub use simulator::{Simulator, StateId};
pub use system::{Connection, Discontinuity, Port, System, SystemBuilder};
