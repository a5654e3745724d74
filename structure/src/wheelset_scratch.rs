//! Scratch space of the wheelsets' solves ([`crate::wheelsets`]), kept by the beam's caller so that
//! nothing is allocated per step.

use crate::modal_step::FORCE_TERMS;

/// A contact at one instant.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Instant {
    pub(crate) x: f64,
    pub(crate) speed: f64,
    pub(crate) force: f64,
    pub(crate) mass: f64,
}

/// Scratch space of the instantaneous solve, kept by the caller (nothing is allocated once it is
/// large enough).
#[derive(Clone, Debug, Default)]
pub struct InstantScratch {
    pub(crate) instants: Vec<Instant>,
    pub(crate) shape: Vec<f64>,
    pub(crate) wheel_shapes: Vec<f64>,
    pub(crate) wheel_masses: Vec<f64>,
    pub(crate) small: Vec<f64>,
    pub(crate) small_rhs: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
}

/// Scratch space of a step with wheelsets, kept in the [`crate::beam::StepCache`].
#[derive(Clone, Debug, Default)]
pub struct StepScratch {
    pub(crate) instant: InstantScratch,
    pub(crate) start: Vec<f64>,
    pub(crate) on: Vec<usize>,
    pub(crate) wheels: Vec<usize>,
    pub(crate) coefficients: Vec<[f64; FORCE_TERMS]>,
    pub(crate) unit: Vec<[f64; FORCE_TERMS]>,
    /// Per node (middle, end): q then q̇ of the known part.
    pub(crate) bases: Vec<f64>,
    /// Per unknown, per node: q then q̇ of its response from rest.
    pub(crate) responses: Vec<f64>,
    /// Per node, per contact on the span: its mode shapes there.
    pub(crate) shapes: Vec<f64>,
    pub(crate) matrix: Vec<f64>,
    pub(crate) rhs: Vec<f64>,
}
