//! The studies of the verification report, each a [`crate::report::Section`].

pub mod convergence;
pub mod energy;
pub mod interop;
pub mod mesh;
pub mod modes;
pub mod passages;
pub mod rings;
pub mod studies;
pub mod thesis;
