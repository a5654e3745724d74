//! FMI 2.0 Co-Simulation export layer.
//!
//! A model is plain Rust implementing [`Model`]; [`export_fmi2!`] turns it into the 34 `fmi2*`
//! functions of a shared library, with the state machine of the standard in one table
//! ([`lifecycle`]), value and call checks in [`instance`], no panic crossing the C boundary
//! ([`entry`]), and its modelDescription.xml written from the model's variable table
//! ([`description`]).

pub mod describe;
pub mod description;
pub mod entry;
mod export;
pub mod ffi;
pub mod guid;
pub mod instance;
pub mod lifecycle;
pub mod model;
pub mod resources;
pub mod variable;

pub use model::{DefaultExperiment, MAX_INPUT_DERIVATIVE_ORDER, Model, same_step};
pub use variable::{Causality, Variability, Variable};
