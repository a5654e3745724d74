//! `vbi modes SCENARIO [--count K] [--max-frequency F] [--json]`.

use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi_scenario::{BridgeModel, Scenario};
use vbi_structure::arch::Arch;
use vbi_verification::scenario_reference::reference_problem;

/// The subcommand: the natural frequencies (Hz, ascending) with each mode's kind and effective
/// vertical mass (Γ² for mass-normalised modes, Chopra §13.2.5). The beam's f_n = (nπ/L)² √(EI/m) / 2π
/// (thesis eq. D.11) bend it vertically with effective mass 8 m L / (nπ)² for odd n and 0 for even
/// n; a finite-element bridge's come from its frame (the Bridge FMU's mesh): the lowest `count`, or
/// with `max_frequency` all up to it (refused if more than `count`).
pub fn run(path: &Path, count: Option<usize>, max_frequency: Option<f64>, json: bool) -> Result<()> {
    // Without --count: the lowest 10, or with --max-frequency every mode up to it (at most the
    // model's degrees of freedom and the most modes a scenario keeps).
    let given = count;
    let count = count.unwrap_or(if max_frequency.is_some() { vbi_scenario::MAX_MODES } else { 10 });
    if count == 0 {
        bail!("--count must be at least 1");
    }
    if let Some(f) = max_frequency
        && !(f > 0.0 && f <= 1000.0)
    {
        bail!("--max-frequency {f}: give a frequency between 0 and 1000 Hz");
    }
    let scenario = Scenario::load(path)?;
    let (frequencies, kinds, masses): (Vec<f64>, Vec<&str>, Vec<f64>) = match scenario.bridge.model {
        BridgeModel::Arch2d | BridgeModel::Arch3d => {
            let arch = if scenario.bridge.model == BridgeModel::Arch2d { Arch::Plane } else { Arch::Space };
            let (frame, _) = vbi_structure::arch::frame_of(arch);
            if given.is_some_and(|c| c > frame.dofs()) {
                bail!("--count {count}: the model has {} degrees of freedom", frame.dofs());
            }
            let count = count.min(frame.dofs());
            let modes = frame.modes(count, max_frequency).map_err(anyhow::Error::msg)?;
            let info = frame.describe(&modes).map_err(anyhow::Error::msg)?;
            (
                modes.frequencies(),
                info.iter().map(|i| i.kind.as_str()).collect(),
                info.iter().map(|i| i.vertical_mass).collect(),
            )
        }
        BridgeModel::Beam => {
            if max_frequency.is_some() {
                bail!(
                    "--max-frequency is for the finite-element bridges (arch2d, arch3d); the beam's modes are closed forms"
                );
            }
            // The beam's modes do not depend on the train or the rail.
            let mut beam_only = scenario.clone();
            (beam_only.track, beam_only.train.model) = (None, vbi_scenario::TrainModel::OneDof);
            beam_only.train.wheelbase = None;
            let (crossing, _) = reference_problem(&beam_only).with_context(|| path.display().to_string())?;
            let total = crossing.beam.mass_per_length * crossing.beam.length;
            let effective =
                |n: usize| if n % 2 == 1 { 8.0 * total / (n as f64 * std::f64::consts::PI).powi(2) } else { 0.0 };
            (
                (1..=count).map(|n| crossing.beam.natural_frequency(n)).collect(),
                vec!["vertical"; count],
                (1..=count).map(effective).collect(),
            )
        }
    };
    if json {
        println!(
            "{}",
            serde_json::json!({ "frequencies_hz": frequencies, "kinds": kinds, "effective_vertical_mass_kg": masses })
        );
    } else {
        println!("  n  frequency   kind          effective vertical mass");
        for (n, f) in frequencies.iter().enumerate() {
            println!("{:>3}  {f:>8.4} Hz  {:<12}  {:.4e} kg", n + 1, kinds[n], masses[n]);
        }
    }
    Ok(())
}
