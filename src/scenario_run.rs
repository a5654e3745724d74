//! A scenario's co-simulation, as `vbi run` does it and the Python module calls it: the command
//! line's `[run]` keys laid over the file's and checked with them, the FMUs made ready, and the
//! stepping with its guards into a recorder.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::{Context, Result};
use vbi_cosim::observer::{Column, EnergyMonitor, Interrupt, Observer, RangeGuard, Recorder, StabilityGuard};
use vbi_cosim::scheme::CouplingScheme;
use vbi_cosim::simulate::{begin, held_inputs};
use vbi_cosim::{RunReport, System, simulate_from};
use vbi_scenario::{Run, Scenario};

use crate::coupled::{ScenarioFmus, scheme_of};

/// `run` with the `overrides` (`[run]` keys) laid over it, checked.
pub fn overridden(run: &Run, overrides: &toml::Table) -> Result<Run> {
    if overrides.contains_key("first") && overrides.contains_key("order") {
        anyhow::bail!("--first and --order both say who steps first: give one");
    }
    let mut table = toml::Table::try_from(run).context("cannot read the [run] settings")?;
    for (k, v) in overrides {
        table.insert(k.clone(), v.clone());
    }
    let run: Run = table.try_into().context("run settings")?;
    run.validate().map_err(|(key, reason)| anyhow::anyhow!("{key}: {reason}"))?;
    Ok(run)
}

/// The scenario of `path` with the command line's `[run]` settings, checked with the file's values
/// by the same code: a file that fails only for want of them (a creeping train's `end`) runs with
/// them.
pub fn with_overrides(path: &Path, overrides: &toml::Table) -> Result<Scenario> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {origin}"))?;
    let merged = || -> Option<String> {
        let mut table: toml::Table = toml::from_str(&text).ok()?;
        let run = table.entry("run").or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let run = run.as_table_mut()?;
        for (k, v) in overrides {
            run.insert(k.clone(), v.clone());
        }
        toml::to_string(&table).ok()
    };
    let folder = Scenario::folder_of(path);
    match Scenario::parse_in(&text, &origin, folder) {
        Ok(mut scenario) => {
            scenario.run = overridden(&scenario.run, overrides)
                .with_context(|| format!("{origin}: the command line's run settings"))?;
            scenario.check(&format!("{origin} with the command line's run settings"))?;
            Ok(scenario)
        }
        Err(e) if overrides.is_empty() => Err(e.into()),
        Err(e) => {
            match merged()
                .map(|m| Scenario::parse_in(&m, &format!("{origin} with the command line's run settings"), folder))
            {
                Some(Ok(scenario)) => Ok(scenario),
                Some(Err(with)) if matches!(e, vbi_scenario::ScenarioError::Invalid { .. }) => Err(with.into()),
                _ => Err(e.into()),
            }
        }
    }
}

/// A scenario made ready to step: its FMUs instantiated and initialized, the columns to record,
/// the monitors and the scheme.
pub struct Prepared {
    /// The FMUs (they outlive the system).
    pub fmus: ScenarioFmus,
    /// The coupled system.
    pub sim: System,
    /// The recorded columns.
    pub columns: Vec<Column>,
    /// The interface's energy balance.
    pub energy: EnergyMonitor,
    /// The physical-range guard of the interface signals.
    pub range: RangeGuard,
    /// The coupling scheme of `[run]`.
    pub scheme: Box<dyn CouplingScheme>,
}

/// Everything `vbi run` does to a checked scenario before the first step: `variables` (the
/// default columns if empty) checked against the FMUs, `log` echoing their messages.
pub fn prepare(scenario: &Scenario, variables: &[String], log: bool) -> Result<Prepared> {
    let fmus = ScenarioFmus::new(scenario)?;
    let sim = fmus.system(log)?;
    let names = if variables.is_empty() { fmus.default_column_names() } else { variables.to_vec() };
    if let Some(twice) = names.iter().enumerate().find_map(|(k, n)| names[..k].contains(n).then_some(n)) {
        anyhow::bail!("--variables: `{twice}` is named twice");
    }
    let columns = ScenarioFmus::columns(&sim, &names).context("--variables")?;
    let energy = fmus.energy_monitor(&sim)?;
    let range = fmus.range_guard(&sim)?;
    let scheme = scheme_of(&scenario.run, sim.names())?;
    Ok(Prepared { fmus, sim, columns, energy, range, scheme })
}

/// How the stepping reports: notes on held inputs unless `quiet`, `stop` set by a signal handler
/// ends it at the next communication point, `progress(done, all)` after each step.
pub struct Stepping<'a> {
    /// No notes.
    pub quiet: bool,
    /// Stops the run at the next communication point when set.
    pub stop: Arc<AtomicBool>,
    /// Called with (steps done, all steps).
    pub progress: &'a mut dyn FnMut(usize, usize),
}

/// Steps `sim` from `lead` steps before t = 0 to `end` with the guards, then finishes the recorder
/// whatever happened, so that what was recorded is written.
#[allow(clippy::too_many_arguments)]
pub fn step(
    sim: &mut System,
    run: &Run,
    mut scheme: Box<dyn CouplingScheme>,
    (lead, end): (usize, f64),
    recorder: &mut Recorder,
    energy: Option<&mut EnergyMonitor>,
    range: Option<&mut RangeGuard>,
    stepping: Stepping<'_>,
) -> Result<RunReport> {
    if !stepping.quiet {
        for note in held_inputs(sim, scheme.as_ref()) {
            eprintln!("note: {note}");
        }
    }
    let mut observers: Vec<&mut dyn Observer> = vec![recorder];
    // An explicit scheme that leaves the interface's loops open is checked for their gain.
    let sequential = run.coupling == vbi_scenario::Coupling::GaussSeidel && sim.len() == 2;
    let mut guard = StabilityGuard::new(5, run.extrapolation as usize, sequential);
    if run.coupling != vbi_scenario::Coupling::Implicit && !run.interface_jacobian {
        observers.push(&mut guard);
    }
    if let Some(e) = energy {
        observers.push(e);
    }
    if let Some(r) = range {
        observers.push(r);
    }
    let mut interrupt = Interrupt::new(stepping.stop, "SIGINT or SIGTERM");
    observers.push(&mut interrupt);
    let progress = stepping.progress;
    let result = simulate_from(sim, scheme.as_mut(), run.step, lead, end, &mut observers, progress);
    drop(observers);
    let finished = recorder.finish();
    let report = match result {
        Ok(report) => report,
        // A refusal before the first step (the system's initialization, the scheme's preparation)
        // reads as `vbi check` gives it.
        Err(e @ vbi_cosim::Error::AtStep { .. }) => {
            return Err(
                anyhow::Error::new(e).context("the co-simulation stopped; what was recorded until then is written")
            );
        }
        Err(e) => return Err(e.into()),
    };
    finished?;
    Ok(report)
}

/// What `vbi check` does after [`prepare`]: the system initialized and the scheme prepared at the
/// run's start, as the first step would find them (the same refusals), without stepping; the line
/// it prints (its contacts, the scheme, the steps).
pub fn ready(prepared: &mut Prepared, origin: &str, scenario: &Scenario) -> Result<String> {
    let (h, end) = (scenario.run.step, scenario.end_time());
    let (steps, _) = begin(&mut prepared.sim, prepared.scheme.as_mut(), h, lead_steps(scenario, 1), end)?;
    let n = scenario.contact_count();
    let what = format!("{n} contact{}, {}", if n == 1 { "" } else { "s" }, prepared.scheme.name());
    Ok(ready_line(origin, &what, steps, h, end))
}

/// The line `vbi check` prints of a system that would run: what it couples and how, and its steps.
pub fn ready_line(origin: &str, what: &str, steps: usize, h: f64, end: f64) -> String {
    format!(
        "{origin}: ok, {what}: {steps} steps of {} s to t = {} s",
        vbi_scenario::number(h),
        vbi_scenario::number(end)
    )
}

/// Refuses an end time that is not > 0, or that `h` steps reach in more than
/// [`vbi_scenario::MAX_STEPS`] steps, as a scenario's `run.end` is refused.
pub fn check_end(end: f64, h: f64) -> Result<()> {
    if !(end.is_finite() && end > 0.0) {
        anyhow::bail!("end: must be a number > 0, got {}", vbi_scenario::number(end));
    }
    if end / h > vbi_scenario::MAX_STEPS {
        anyhow::bail!(
            "end: {} s steps reach {} s in more than {:e} steps",
            vbi_scenario::number(h),
            vbi_scenario::number(end),
            vbi_scenario::MAX_STEPS
        );
    }
    Ok(())
}

/// A start time as whole steps of `h` before t = 0 (a scenario's run-in, an SSP's startTime).
pub fn lead_of(start: f64, h: f64) -> Result<usize> {
    let lead = (-start / h).round();
    if !(start.is_finite() && start <= 0.0 && (lead * h + start).abs() <= 1e-9 * h.max(start.abs()))
        || lead > vbi_scenario::MAX_STEPS
    {
        anyhow::bail!(
            "{} s is not 0 or a whole number of {} s steps before it (at most {:e})",
            vbi_scenario::number(start),
            vbi_scenario::number(h),
            vbi_scenario::MAX_STEPS
        );
    }
    Ok(lead as usize)
}

/// The run-in's steps before t = 0 in whole multiples of `every`, so that t = 0 is a recorded row.
pub fn lead_steps(scenario: &Scenario, every: usize) -> usize {
    whole_rows(scenario.lead_in_steps(), every)
}

/// `lead` steps of run-in rounded up to a whole multiple of `every`, so that t = 0 is a recorded row.
pub fn whole_rows(lead: usize, every: usize) -> usize {
    lead.div_ceil(every.max(1)) * every.max(1)
}
