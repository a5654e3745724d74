//! The studies of the verification report, each a [`crate::report::Section`].

pub mod convergence;
pub mod mesh;
pub mod modes;
pub mod thesis;
