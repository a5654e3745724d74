//! How the peak responses converge with the number of beam modes kept (the thesis kept one).

use vbi_reference::{Crossing, SolveError, SolveOptions, peak, solve};

/// Peaks of one solution with a given number of modes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeRow {
    /// Modes kept.
    pub modes: usize,
    /// Peak |midspan deflection|, m.
    pub peak_midspan_u: f64,
    /// Peak |acceleration| of the first sprung mass, m/s² (0 without masses).
    pub peak_body_a: f64,
    /// Accepted integrator steps.
    pub steps: usize,
}

/// Solves the crossing once for each mode count and reports the peaks.
pub fn mode_convergence(
    crossing: &Crossing,
    options: &SolveOptions,
    modes: &[usize],
) -> Result<Vec<ModeRow>, SolveError> {
    modes
        .iter()
        .map(|&n| {
            let mut c = crossing.clone();
            c.beam.modes = n;
            let s = solve(&c, options)?;
            Ok(ModeRow {
                modes: n,
                peak_midspan_u: peak(&s.midspan_u),
                peak_body_a: s.bodies.first().map_or(0.0, |b| peak(&b.a)),
                steps: s.statistics.accepted,
            })
        })
        .collect()
}
