//! A train standing on the bridge, undamped, its weight put on at t = 0: the energy test of a
//! coupling (issue 12, item 3). Standing, because a moving train's total changes by the work of
//! what keeps its speed (F v ∂w/∂x per wheel), which neither FMU sees.

use anyhow::{Context, Result};
use vbi_cosim::observer::{Column, Recorder};
use vbi_cosim::{ModelDescription, simulate};
use vbi_scenario::Run;

use crate::coupled::{ScenarioFmus, scheme_of};
use crate::peak;

/// The energies of a standing run, one per communication point.
#[derive(Clone, Debug)]
pub struct StandingEnergy {
    /// Vehicle + bridge (the `energy` outputs; the vehicle's includes its static loads' potential,
    /// so the total starts at zero), J.
    pub total: Vec<f64>,
    /// The bridge's alone, J.
    pub bridge: Vec<f64>,
    /// The energy monitor's interface residual: |Σ over the contacts of the vehicle-side − the
    /// bridge-side work|, J.
    pub residual: f64,
}

impl StandingEnergy {
    /// The largest |total|, J (NaN if any sample is).
    pub fn worst(&self) -> f64 {
        peak(&self.total)
    }

    /// The bridge's largest energy, J (the scale of the exchange; NaN if any sample is).
    pub fn scale(&self) -> f64 {
        peak(&self.bridge)
    }

    /// The largest total, J (a dissipating scheme never gains; NaN if any sample is).
    pub fn gain(&self) -> f64 {
        self.total.iter().fold(0.0, |m: f64, e| if m.is_nan() || e.is_nan() { f64::NAN } else { m.max(*e) })
    }
}

/// The parameters that damp a model (the suspensions' `…damping`, the bridge's modal
/// `damping_ratio`; not Rayleigh damping, which is the configuration's), each with the value 0.
pub fn dampers_off(description: &ModelDescription) -> Vec<(String, f64)> {
    let dampers = description.variables.iter().filter(|v| v.name.ends_with("damping") || v.name == "damping_ratio");
    dampers.map(|v| (v.name.clone(), 0.0)).collect()
}

/// Runs `fmus` with the train standing (speed 0 in both FMUs) with its front at `start` (m), every
/// damper at 0 ([`dampers_off`]; Rayleigh damping stays the scenario's: give it none), with the
/// coupling of `run` at macro step `step` until `end`.
pub fn standing_energy(fmus: &ScenarioFmus, run: &Run, start: f64, step: f64, end: f64) -> Result<StandingEnergy> {
    // Standing, no wheel enters or leaves: none of the scenario's events.
    let mut sim = fmus.system_without_events(false)?;
    for k in 0..sim.len() {
        let simulator = sim.simulator_mut(k);
        let d = simulator.description();
        let mut set = dampers_off(d);
        set.extend(
            [("speed", 0.0), ("start", start)]
                .into_iter()
                .filter(|(n, _)| d.variable(n).is_ok())
                .map(|(n, v)| (n.to_string(), v)),
        );
        let vrs = set.iter().map(|(n, _)| d.variable(n).map(|v| v.value_reference)).collect::<Result<Vec<u32>, _>>()?;
        let values: Vec<f64> = set.iter().map(|(_, v)| *v).collect();
        simulator.set_real(&vrs, &values)?;
    }
    let columns = ["vehicle.energy", "bridge.energy"].iter().map(|n| Column::of(&sim, n)).collect::<Result<_, _>>()?;
    let mut recorder = Recorder::in_memory(columns, 1);
    let mut energy = fmus.energy_monitor(&sim)?;
    let mut scheme = scheme_of(run, sim.names())?;
    simulate(&mut sim, scheme.as_mut(), step, end, &mut [&mut recorder, &mut energy], |_, _| {})
        .context("the standing train's run")?;
    recorder.finish()?;
    let rows: Vec<&[f64]> = recorder.rows().collect();
    Ok(StandingEnergy {
        total: rows.iter().map(|r| r[1] + r[2]).collect(),
        bridge: rows.iter().map(|r| r[2]).collect(),
        residual: energy.residual().0,
    })
}
