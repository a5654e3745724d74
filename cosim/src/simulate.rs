//! The run loop: initialize, prepare the scheme, step to the end, and let the observers look.

use std::time::{Duration, Instant};

use crate::observer::Observer;
use crate::scheme::CouplingScheme;
use crate::system::System;
use crate::{Error, Result};

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct RunReport {
    /// Scheme name.
    pub scheme: String,
    /// Macro steps.
    pub steps: usize,
    /// Iterations, summed.
    pub iterations: usize,
    /// Largest iterations in one step.
    pub max_iterations: usize,
    /// Largest final residual.
    pub max_residual: f64,
    /// Wall time.
    pub elapsed: Duration,
    /// The time reached, s.
    pub end: f64,
}

impl RunReport {
    /// Mean iterations per step.
    pub fn mean_iterations(&self) -> f64 {
        self.iterations as f64 / self.steps.max(1) as f64
    }
}

/// The number of macro steps to reach `end` with steps of h: t_k = k h, and, when `end` is not a
/// multiple of h (beyond rounding), a last shorter step to `end` itself.
pub fn step_count(h: f64, end: f64) -> Result<usize> {
    Ok(full_steps(h, end)? + usize::from(has_tail(h, end)?))
}

/// Whether the run ends with a step shorter than h (end − ⌊end/h⌋ h above a millionth of h).
fn has_tail(h: f64, end: f64) -> Result<bool> {
    Ok(end - full_steps(h, end)? as f64 * h > 1e-6 * h)
}

/// The macro steps of size h in [0, end] (a step that would end past `end` by more than rounding is
/// not among them): the samples at t_k = k h are these and t = 0.
pub fn full_steps(h: f64, end: f64) -> Result<usize> {
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::Invalid(format!("the macro step must be a positive number of seconds, not {h}")));
    }
    if !(end.is_finite() && end >= 0.0) {
        return Err(Error::Invalid(format!("the end time must be a non-negative number of seconds, not {end}")));
    }
    let steps = (end / h * (1.0 + 1e-12)).floor();
    if steps > MAX_STEPS {
        return Err(Error::Invalid(format!(
            "{steps:e} macro steps of {h:e} s to reach {end:e} s is more than {MAX_STEPS:e}: give a larger step or an earlier end"
        )));
    }
    Ok(steps as usize)
}

/// The most macro steps [`simulate`] takes in one run (a run that would not end is refused).
pub const MAX_STEPS: f64 = 1e9;

/// The simulators whose inputs `scheme` cannot hand over as polynomials of its degree (they cannot
/// interpolate inputs): their inputs are held constant over each step. A note per simulator.
pub fn held_inputs(sim: &System, scheme: &dyn CouplingScheme) -> Vec<String> {
    (0..sim.len())
        .filter(|&k| sim.accepts_degree(k) < scheme.degree())
        .map(|k| {
            format!(
                "{} cannot interpolate inputs (canInterpolateInputs = false): its inputs are held constant over each step",
                sim.names()[k]
            )
        })
        .collect()
}

/// Initializes the system at t = 0 and steps it to `end` with macro step `h` (t_k = k h, a last shorter
/// step to `end` if it is not a multiple of h, with extra
/// communication points at and just past each of the system's discontinuities, see
/// [`System::set_discontinuities`]), calling the observers after initialization and after each step; `progress` is told the steps done and the
/// steps in all. A connected output that is no longer finite stops the run ([`Error::NonFinite`]).
/// Observers are not finished here: the caller finishes them, also after an error.
pub fn simulate(
    sim: &mut System,
    scheme: &mut dyn CouplingScheme,
    h: f64,
    end: f64,
    observers: &mut [&mut dyn Observer],
    progress: impl FnMut(usize, usize),
) -> Result<RunReport> {
    simulate_from(sim, scheme, h, 0, end, observers, progress)
}

/// What [`simulate_from`] does before its first step: the steps counted and bounded, the system
/// initialized at t = −lead · h with its stop time, the scheme prepared. Returns the number of
/// steps, run-in included, and whether the last is a shorter one that ends at `end`.
pub fn begin(
    sim: &mut System,
    scheme: &mut dyn CouplingScheme,
    h: f64,
    lead: usize,
    end: f64,
) -> Result<(usize, bool)> {
    let (steps, tail) = (step_count(h, end)?, has_tail(h, end)?);
    if lead as f64 + steps as f64 > MAX_STEPS {
        return Err(Error::Invalid(format!("{lead} steps of run-in and {steps} more are more than {MAX_STEPS:e}")));
    }
    let last = if tail { end } else { steps as f64 * h };
    sim.initialize(-(lead as f64) * h, Some(last))?;
    scheme.prepare(sim)?;
    Ok((steps + lead, tail))
}

/// [`simulate`] from t = −lead · h: `lead` whole macro steps before t = 0 (a train's run-in on the
/// approach track), so that t = 0 is a communication point and t_k = (k − lead) h exactly.
pub fn simulate_from(
    sim: &mut System,
    scheme: &mut dyn CouplingScheme,
    h: f64,
    lead: usize,
    end: f64,
    observers: &mut [&mut dyn Observer],
    mut progress: impl FnMut(usize, usize),
) -> Result<RunReport> {
    let started = Instant::now();
    let (steps, tail) = begin(sim, scheme, h, lead, end)?;
    // t_k = (k − lead) h, and the end itself after a last shorter step.
    let time = |k: usize| if tail && k == steps { end } else { (k as f64 - lead as f64) * h };
    for o in observers.iter_mut() {
        o.run_length(steps);
        o.observe(0, time(0), sim)?;
    }
    let mut report = RunReport { scheme: scheme.name(), steps, ..RunReport::default() };
    // The short step past a discontinuity, and how near a step's end a discontinuity is taken to be
    // at it (a shorter step would make the divided differences of the samples noise).
    let (past, snap) = (1e-6 * h, 1e-3 * h);
    let mut now = time(0);
    for k in 0..steps {
        let (t, t_next) = (time(k), time(k + 1));
        let at = |e: Error| Error::AtStep { step: k + 1, t, error: Box::new(e) };
        // Discontinuities inside the step are communication points of their own (not observed).
        while now < t_next {
            now = crate::events::pass_discontinuities(sim, now, snap, past).map_err(at)?;
            let t1 = sim.next_discontinuity().filter(|&d| d < t_next - snap).unwrap_or(t_next);
            let s = scheme.step(sim, now, t1).map_err(at)?;
            report.iterations += s.iterations;
            report.max_iterations = report.max_iterations.max(s.iterations);
            report.max_residual = report.max_residual.max(s.residual);
            now = t1;
        }
        if let Some(c) = (0..sim.connections().len()).find(|&c| !sim.latest(c).is_finite()) {
            let output = sim.connections()[c].from.name.clone();
            return Err(at(Error::NonFinite { output, value: sim.latest(c) }));
        }
        if observers.iter().any(|o| o.looks_at(k + 1) && o.needs_consistent_interface()) {
            crate::communication::make_consistent(sim, |i| scheme.settled(i)).map_err(at)?;
        }
        for o in observers.iter_mut() {
            o.observe(k + 1, t_next, sim).map_err(at)?;
        }
        if k + 1 < steps {
            now = crate::events::pass_discontinuities(sim, t_next, snap, past).map_err(at)?;
        }
        if k % 256 == 0 {
            progress(k, steps);
        }
    }
    progress(steps, steps);
    report.elapsed = started.elapsed();
    report.end = time(steps);
    Ok(report)
}
