//! Convergence of the co-simulation to the reference: errors at several macro steps and the observed
//! order of each coupling scheme (used by `vbi verify cosim` and the tests). The co-simulated system
//! comes from a factory, so that this crate needs only the co-simulation library, not the application.

use anyhow::{Context, Result};
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::scheme::CouplingScheme;
use vbi_cosim::{RunReport, simulate};
use vbi_reference::{SolveOptions, Tolerances, solve};
use vbi_scenario::Scenario;

use crate::scenario_reference::reference_problem;

pub use vbi_system::coupled::SystemFactory;

/// Errors of one scheme at one macro step.
#[derive(Clone, Debug)]
pub struct ErrorRow {
    /// Macro step, s.
    pub step: f64,
    /// max |midspan deflection − reference| over the comparison times, m.
    pub midspan_error: f64,
    /// max |vehicle acceleration − reference|, m/s².
    pub acceleration_error: f64,
    /// The run's report (iterations).
    pub report: RunReport,
    /// |vehicle-side − bridge-side interface work|, J.
    pub energy_residual: f64,
    /// The largest |work| of one side, J (the residual's scale).
    pub energy_scale: f64,
}

/// The observed order: the least-squares slope of log(error) against log(step).
pub fn observed_order(rows: &[ErrorRow], error: impl Fn(&ErrorRow) -> f64) -> f64 {
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.step.ln(), error(r).ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// A convergence study of one scenario (a beam with 1-DOF masses, so that the reference covers it):
/// the reference once, at a tight tolerance, then each scheme at each step. Errors are taken at the
/// times of the coarsest step, for the midspan deflection and the first vehicle's acceleration.
pub struct Study {
    make: SystemFactory,
    reference_midspan: Vec<f64>,
    reference_acceleration: Vec<f64>,
    compare_every: f64,
    end: f64,
    /// Errors are taken at comparison times up to this one.
    pub until: f64,
}

impl Study {
    /// Prepares the reference for `scenario`, comparing every `compare_every` seconds with the
    /// systems `make` gives.
    pub fn new(scenario: &Scenario, compare_every: f64, make: SystemFactory) -> Result<Self> {
        let (crossing, _) = reference_problem(scenario)?;
        let end = scenario.end_time();
        let options = SolveOptions { step: compare_every, end, tolerances: Tolerances { rtol: 1e-13, atol: 1e-18 } };
        let reference = solve(&crossing, &options).context("the reference solution")?;
        Ok(Study {
            make,
            reference_midspan: reference.midspan_u,
            reference_acceleration: reference.bodies[0].a.clone(),
            compare_every,
            end,
            until: end,
        })
    }

    /// Runs `scheme` at macro step h and measures its errors.
    pub fn errors(&self, scheme: &mut dyn CouplingScheme, h: f64) -> Result<ErrorRow> {
        let every = (self.compare_every / h).round() as usize;
        let (mut sim, mut energy) = (self.make)()?;
        let columns = ["bridge.midspan.u", "vehicle.body[1].a"]
            .map(|n| Column::of(&sim, n))
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        let mut recorder = Recorder::in_memory(columns, every);
        let report = simulate(&mut sim, scheme, h, self.end, &mut [&mut recorder, &mut energy], |_, _| {})?;
        recorder.finish()?;
        let until = self.until;
        let error = |column: usize, reference: &[f64]| {
            recorder
                .rows()
                .zip(reference)
                .filter(|(r, _)| r[0] <= until * (1.0 + 1e-12))
                .map(|(r, e)| (r[column] - e).abs())
                // (A sample that is no number makes the error none: it must not pass as small.)
                .fold(0.0, |m: f64, d| if d.is_nan() || m.is_nan() { f64::NAN } else { m.max(d) })
        };
        Ok(ErrorRow {
            step: h,
            midspan_error: error(1, &self.reference_midspan),
            acceleration_error: error(2, &self.reference_acceleration),
            report,
            energy_residual: energy.residual().0,
            energy_scale: energy.residual().1,
        })
    }
}
