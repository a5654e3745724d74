//! Errors of the reference solutions.

use crate::dop853::IntegrationError;

/// A parameter outside its physical range, named as the caller knows it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{parameter}: {reason}")]
pub struct ParameterError {
    /// The parameter's name, e.g. `masses[1].stiffness`.
    pub parameter: String,
    /// What is wrong with it.
    pub reason: String,
}

impl ParameterError {
    /// A new error for `parameter`.
    pub fn new(parameter: impl Into<String>, reason: impl Into<String>) -> Self {
        ParameterError { parameter: parameter.into(), reason: reason.into() }
    }
}

/// Checks that `value` is finite and > 0.
pub fn positive(parameter: &str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(parameter, format!("must be a finite number > 0, got {value}")))
    }
}

/// Checks that `value` is finite and ≥ 0.
pub fn non_negative(parameter: &str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(parameter, format!("must be a finite number >= 0, got {value}")))
    }
}

/// Checks that `value` is finite.
pub fn finite(parameter: &str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParameterError::new(parameter, format!("must be a finite number, got {value}")))
    }
}

/// Why a reference solution could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A physical or numerical parameter is out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The integrator failed.
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrationError),
}
