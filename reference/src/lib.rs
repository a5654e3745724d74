//! Independent reference solutions for vehicle–bridge interaction on a simply supported beam.
//!
//! * [`solve`]: any number of 1-DOF sprung masses, 2-DOF bogies and full coaches (with unsprung
//!   masses that follow the rail) and moving constant forces crossing the beam at constant speed, by
//!   modal superposition with n modes (Komen 2016, §2.6 and App. D.3–D.6, E.1–E.2, with the
//!   corrections listed in the crate README), integrated by [`dop853`] between the events where a
//!   contact enters or leaves the span.
//! * [`fryba`]: Frýba's closed-form series for moving constant forces, a second path with no ODE.
//!
//! This crate depends on nothing of the FMUs: it is the check they are measured against.

// Numerical kernels index several arrays in step; iterator chains would hide the equations.
#![allow(clippy::needless_range_loop)]

pub mod beam;
pub mod crossing;
pub mod dop853;
pub mod equations;
pub mod error;
pub mod fryba;
pub mod solution;
pub mod solve;
pub mod table;
pub mod vehicle;

pub use beam::Beam;
pub use crossing::{Crossing, GRAVITY};
pub use dop853::Tolerances;
pub use error::{ParameterError, SolveError};
pub use solution::{BodyHistory, EnergyHistory, Solution, peak};
pub use solve::{SolveOptions, solve};
pub use table::ModeTable;
pub use vehicle::{CoachBogie, Contact, FullCoach, MovingForce, Rider, SprungMass, Suspension, TwoDofBogie};
