//! Convergence of the co-simulation to the reference: errors at several macro steps and the observed
//! order of each coupling scheme (used by `vbi verify cosim` and the tests).

use anyhow::{Context, Result};
use vbi_reference::{SolveOptions, Tolerances, solve};
use vbi_scenario::Scenario;
use vbi_verification::scenario_reference::reference_problem;

use crate::master::coupling::CouplingScheme;
use crate::master::observer::Recorder;
use crate::master::run::{RunReport, ScenarioFmus, simulate};

/// Errors of one scheme at one macro step.
#[derive(Clone, Debug)]
pub struct ErrorRow {
    /// Macro step, s.
    pub step: f64,
    /// max |midspan deflection − reference| over the comparison times, m.
    pub midspan_error: f64,
    /// max |vehicle acceleration − reference|, m/s².
    pub acceleration_error: f64,
    /// The run's report (iterations, energy).
    pub report: RunReport,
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
    fmus: ScenarioFmus,
    reference_midspan: Vec<f64>,
    reference_acceleration: Vec<f64>,
    compare_every: f64,
    end: f64,
    /// Errors are taken at comparison times up to this one.
    pub until: f64,
}

impl Study {
    /// Prepares the FMUs and the reference for `text`, comparing every `compare_every` seconds.
    pub fn new(text: &str, compare_every: f64) -> Result<Self> {
        let scenario = Scenario::parse(text, "convergence study")?;
        let (crossing, _) = reference_problem(&scenario)?;
        let end = scenario.end_time();
        let options = SolveOptions { step: compare_every, end, tolerances: Tolerances { rtol: 1e-13, atol: 1e-18 } };
        let reference = solve(&crossing, &options).context("the reference solution")?;
        Ok(Study {
            fmus: ScenarioFmus::new(&scenario, text)?,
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
        let columns = self.fmus.columns(&[(1, "midspan.u".into()), (0, "body[1].a".into())])?;
        let mut recorder = Recorder::new(columns, every, 2, None)?;
        let mut sim = self.fmus.system(false)?;
        let report = simulate(&mut sim, scheme, h, self.end, &mut [&mut recorder], |_| {})?;
        let until = self.until;
        let error = |column: usize, reference: &[f64]| {
            recorder
                .rows
                .iter()
                .zip(reference)
                .filter(|(r, _)| r[0] <= until * (1.0 + 1e-12))
                .map(|(r, e)| (r[column] - e).abs())
                .fold(0.0, f64::max)
        };
        Ok(ErrorRow {
            step: h,
            midspan_error: error(1, &self.reference_midspan),
            acceleration_error: error(2, &self.reference_acceleration),
            report,
        })
    }
}
