//! Verification of vbi: the reference solution of a scenario, studies of convergence, and comparisons
//! with the thesis author's published results (Komen 2016).

pub mod amplification;
pub mod cosim_convergence;
pub mod komen2016;
pub mod matlab_comparison;
pub mod matlab_scripts;
pub mod mode_convergence;
pub mod plot;
pub mod report;
pub mod scenario_reference;
pub mod sections;
pub mod shipped;
pub mod suite;
