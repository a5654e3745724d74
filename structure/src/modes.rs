//! A frame's natural modes, the eigensolution every solver returns and the track's modes are taken
//! from.

use nalgebra::DMatrix;

/// Natural modes: circular frequencies (rad/s, ascending) and mode shapes (columns over all degrees
/// of freedom, fixed ones zero), mass-normalised (φᵀ M φ = 1).
#[derive(Clone, Debug)]
pub struct Modes {
    /// ω_n, rad/s.
    pub omega: Vec<f64>,
    /// Columns φ_n over every degree of freedom of the frame.
    pub shapes: DMatrix<f64>,
}

impl Modes {
    /// f_n, Hz.
    pub fn frequencies(&self) -> Vec<f64> {
        self.omega.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect()
    }
}
