//! The simply supported Euler–Bernoulli beam by its modes (thesis App. D.3, eqs. D.11–D.14, D.20).

use std::f64::consts::PI;

use crate::error::{ParameterError, non_negative, positive};

/// A simply supported Euler–Bernoulli beam, described by its first `modes` modes
/// φ_n(x) = sin(nπx/L), n = 1..=modes, with the same damping ratio in every mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Beam {
    /// Span L, m.
    pub length: f64,
    /// Bending stiffness EI, N m².
    pub bending_stiffness: f64,
    /// Mass per unit length m_b, kg/m.
    pub mass_per_length: f64,
    /// Modal damping ratio ζ (0 ≤ ζ < 1), the same in each mode.
    pub damping_ratio: f64,
    /// Number of modes kept.
    pub modes: usize,
    /// Tabulated modes instead of the sines (a modes file; mass-normalised, the span their
    /// last station); `bending_stiffness` and `mass_per_length` then play no part.
    pub table: Option<std::sync::Arc<crate::table::ModeTable>>,
}

impl Beam {
    /// Checks that every parameter is in its physical range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("length", self.length)?;
        if let Some(table) = &self.table {
            non_negative("damping_ratio", self.damping_ratio)?;
            if self.modes == 0 || self.modes > table.modes() {
                return Err(ParameterError::new(
                    "modes",
                    format!("must be 1 to the table's {}, got {}", table.modes(), self.modes),
                ));
            }
            if (table.span() - self.length).abs() > 1e-9 * self.length {
                return Err(ParameterError::new("length", format!("is not the table's span {}", table.span())));
            }
            return Ok(());
        }
        positive("bending_stiffness", self.bending_stiffness)?;
        positive("mass_per_length", self.mass_per_length)?;
        non_negative("damping_ratio", self.damping_ratio)?;
        if self.damping_ratio >= 1.0 {
            return Err(ParameterError::new("damping_ratio", format!("must be < 1, got {}", self.damping_ratio)));
        }
        if self.modes == 0 {
            return Err(ParameterError::new("modes", "must be at least 1, got 0"));
        }
        let (first, last) = (self.circular_frequency(1), self.circular_frequency(self.modes));
        if !(first.is_finite() && first > 0.0 && last.is_finite()) {
            return Err(ParameterError::new(
                "length",
                format!(
                    "the modal frequencies are not finite numbers (ω₁ = {first:e}, ω_n = {last:e} rad/s): check length, bending_stiffness and mass_per_length"
                ),
            ));
        }
        Ok(())
    }

    /// β_n = nπ/L, 1/m (eq. D.13).
    pub fn wavenumber(&self, n: usize) -> f64 {
        n as f64 * PI / self.length
    }

    /// ω_n = β_n² √(EI/m_b), rad/s (eq. D.11); a table's own.
    pub fn circular_frequency(&self, n: usize) -> f64 {
        match &self.table {
            Some(t) => t.circular_frequency(n),
            None => self.wavenumber(n).powi(2) * (self.bending_stiffness / self.mass_per_length).sqrt(),
        }
    }

    /// Mode n's (from 1) damping ratio: a tabulated mode's own, else the beam's.
    pub fn damping(&self, n: usize) -> f64 {
        self.table.as_ref().and_then(|t| t.damping(n)).unwrap_or(self.damping_ratio)
    }

    /// φ_n, φ_n', φ_n'' at x (n from 1).
    pub fn shape_derivatives(&self, n: usize, x: f64) -> [f64; 3] {
        match &self.table {
            Some(t) => t.shape(n, x),
            None => {
                let b = self.wavenumber(n);
                let (s, c) = (b * x).sin_cos();
                [s, b * c, -b * b * s]
            }
        }
    }

    /// f_n = ω_n / 2π, Hz.
    pub fn natural_frequency(&self, n: usize) -> f64 {
        self.circular_frequency(n) / (2.0 * PI)
    }

    /// Modal mass ∫ m_b φ_n² dx = m_b L / 2, kg (from eq. D.20); 1 for a table's mass-normalised modes.
    pub fn modal_mass(&self) -> f64 {
        if self.table.is_some() { 1.0 } else { self.mass_per_length * self.length / 2.0 }
    }

    /// φ_n(x) = sin(nπx/L) (eq. D.12); a table's interpolant.
    pub fn mode_shape(&self, n: usize, x: f64) -> f64 {
        match &self.table {
            Some(t) => t.shape(n, x)[0],
            None => (self.wavenumber(n) * x).sin(),
        }
    }

    /// Static deflection at x under a downward load P at `x_load`, by the sum over the modes kept
    /// (upward positive, so negative for P > 0): −Σ 2P φ_n(a) φ_n(x) / (m_b L ω_n²).
    pub fn static_deflection(&self, load: f64, x_load: f64, x: f64) -> f64 {
        (1..=self.modes)
            .map(|n| {
                -load * self.mode_shape(n, x_load) * self.mode_shape(n, x)
                    / (self.modal_mass() * self.circular_frequency(n).powi(2))
            })
            .sum()
    }

    /// The exact static midspan deflection under a midspan load, −P L³ / (48 EI).
    pub fn static_midspan_deflection_exact(&self, load: f64) -> f64 {
        -load * self.length.powi(3) / (48.0 * self.bending_stiffness)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis_25m() -> Beam {
        Beam {
            table: None,
            length: 25.0,
            bending_stiffness: 2.87e9 * 2.90,
            mass_per_length: 2303.0,
            damping_ratio: 0.0,
            modes: 50,
        }
    }

    /// App. G.1, eq. (G.2): ω₁ = 29.95 rad/s, 4.77 Hz, for the scripts' I = (1/12)·1.63·2.77³ m⁴.
    /// (With the text's I = 2.90 m⁴ it is 4.78 Hz.)
    #[test]
    fn first_frequency_of_the_thesis_beam() {
        let beam = Beam { table: None, bending_stiffness: 2.87e9 * 1.63 * 2.77f64.powi(3) / 12.0, ..thesis_25m() };
        approx::assert_abs_diff_eq!(beam.circular_frequency(1), 29.95, epsilon = 0.005);
        approx::assert_abs_diff_eq!(beam.natural_frequency(1), 4.77, epsilon = 0.005);
        approx::assert_abs_diff_eq!(thesis_25m().natural_frequency(1), 4.78, epsilon = 0.005);
    }

    /// The modal sum of the static deflection converges to P L³/48EI (error ∝ n⁻³).
    #[test]
    fn modal_static_deflection_converges_to_closed_form() {
        let b = thesis_25m();
        let exact = b.static_midspan_deflection_exact(1e5);
        let modal = b.static_deflection(1e5, 12.5, 12.5);
        approx::assert_relative_eq!(modal, exact, max_relative = 2e-6);
    }
}
