//! The reference against the thesis author's Matlab results (App. E.1.3, E.2.3; Figs. 3.5, K.4–K.6).

use vbi_reference::{Crossing, SolveError, SolveOptions, Tolerances, peak, solve};

use crate::komen2016::{DataError, MatlabRun, single_mass_script, two_mass_script};
use crate::matlab_scripts::replicate;

/// How far one series is from a published one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// Peak |value| of the published series.
    pub published_peak: f64,
    /// (our peak − published peak) / published peak.
    pub peak_error: f64,
    /// RMS of the difference over the samples compared, divided by the published peak.
    pub rms_error: f64,
}

impl Difference {
    /// Compares `ours` with `published` over their common samples.
    pub fn between(ours: &[f64], published: &[f64]) -> Self {
        let n = ours.len().min(published.len());
        let published_peak = peak(&published[..n]);
        let sum: f64 = ours[..n].iter().zip(&published[..n]).map(|(a, b)| (a - b).powi(2)).sum();
        Difference {
            published_peak,
            peak_error: (peak(&ours[..n]) - published_peak) / published_peak,
            rms_error: (sum / n.max(1) as f64).sqrt() / published_peak,
        }
    }
}

/// A published run set against the reference (correct equations) and the script replica (slips).
#[derive(Clone, Debug, PartialEq)]
pub struct RunComparison {
    /// Run folder name under `matlab/`.
    pub run: String,
    /// Midspan deflection: reference vs published.
    pub midspan: Difference,
    /// Each mass's displacement: reference vs published, over the whole run.
    pub vehicles: Vec<Difference>,
    /// Each mass's displacement: reference vs published, while that mass is on the span.
    pub vehicles_on_span: Vec<Difference>,
    /// Midspan deflection: script replica vs published (what ode45's tolerance leaves).
    pub replica_midspan: Difference,
    /// Each mass's displacement: script replica vs published.
    pub replica_vehicles: Vec<Difference>,
}

/// Why a comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ComparisonError {
    /// The published data could not be read.
    #[error(transparent)]
    Data(#[from] DataError),
    /// The reference failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// The thesis's Matlab runs and the crossings of their scripts (first mode only).
pub fn thesis_runs() -> Vec<(String, Crossing)> {
    let mut runs: Vec<(String, Crossing)> =
        [50, 100, 250, 500].iter().map(|n| (format!("vel_100_nv_1_ne_{n}"), single_mass_script(1))).collect();
    for length in [25, 50, 75] {
        runs.push((format!("vel_100_nv_2_l_{length}"), two_mass_script(length as f64, 1)));
    }
    runs
}

/// Compares one run, sampled on the published time grid.
pub fn compare_run(run: &str, crossing: &Crossing) -> Result<RunComparison, ComparisonError> {
    let published = MatlabRun::read(run)?;
    let times = published.midspan.times();
    let end = *times.last().unwrap_or(&0.0);
    let options =
        SolveOptions { step: published.midspan.timestep, end, tolerances: Tolerances { rtol: 1e-11, atol: 1e-15 } };
    let ours = solve(crossing, &options)?;
    let (replica_midspan, replica_masses) = replicate(crossing, &times);
    let pub_mass = &published.vehicles.columns;
    let on_span = |r: usize| {
        let exit = (crossing.masses[r].offset + crossing.beam.length) / crossing.speed;
        times.partition_point(|&t| t <= exit)
    };
    Ok(RunComparison {
        run: run.to_string(),
        midspan: Difference::between(&ours.midspan_u, &published.midspan.columns[0]),
        vehicles: (0..pub_mass.len()).map(|r| Difference::between(&ours.bodies[r].u, &pub_mass[r])).collect(),
        vehicles_on_span: (0..pub_mass.len())
            .map(|r| Difference::between(&ours.bodies[r].u[..on_span(r)], &pub_mass[r][..on_span(r)]))
            .collect(),
        replica_midspan: Difference::between(&replica_midspan, &published.midspan.columns[0]),
        replica_vehicles: (0..pub_mass.len()).map(|r| Difference::between(&replica_masses[r], &pub_mass[r])).collect(),
    })
}
