//! The table `vbi modes` prints: a bridge's natural frequencies, Hz, ascending, with each mode's
//! kind and effective vertical mass (Γ² for mass-normalised modes, Chopra §13.2.5).

use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi_scenario::{BridgeModel, Scenario};
use vbi_structure::arch::Arch;
use vbi_structure::fe::Model;
use vbi_verification::scenario_reference::reference_problem;

/// The modes of a bridge.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeTable {
    /// Natural frequencies, Hz, ascending.
    pub frequencies: Vec<f64>,
    /// Each mode's kind (vertical, lateral, longitudinal, mixed, torsion, local; imported).
    pub kinds: Vec<&'static str>,
    /// Each mode's effective vertical mass, kg (unknown for imported modes).
    pub masses: Vec<Option<f64>>,
}

/// A finite-element bridge's frame and track nodes: the built-in arches' or the frame file's.
pub fn frame_of(scenario: &Scenario) -> Result<(Model, Vec<usize>)> {
    match scenario.bridge.model {
        BridgeModel::Arch2d => Ok(vbi_structure::arch::frame_of(Arch::Plane)),
        BridgeModel::Arch3d => Ok(vbi_structure::arch::frame_of(Arch::Space)),
        BridgeModel::Frame => {
            let file = scenario.bridge.frame_data.as_ref().context("no frame file")?;
            vbi_structure::frame_file::model_of(file).map_err(|f| anyhow::anyhow!("frame_file: {f}"))
        }
        _ => bail!("the bridge has no frame"),
    }
}

/// The beam's f_n = (nπ/L)² √(EI/m) / 2π (thesis eq. D.11) bend it vertically with effective mass
/// 8 m L / (nπ)² for odd n and 0 for even n; a finite-element bridge's come from its frame (the
/// Bridge FMU's mesh): the lowest `count` (default 10), or with `max_frequency` all up to it;
/// imported modes are the file's the cut-off keeps (their mass distribution unknown: no kind or
/// effective mass). `path` names the scenario in errors.
pub fn mode_table(
    scenario: &Scenario,
    path: &Path,
    count: Option<usize>,
    max_frequency: Option<f64>,
) -> Result<ModeTable> {
    check_max_frequency(max_frequency)?;
    if let Some(c) = count
        && !(1..=vbi_scenario::MAX_MODES).contains(&c)
    {
        bail!("--count {c}: give 1 to {} (the most modes a scenario keeps)", vbi_scenario::MAX_MODES);
    }
    let given = count;
    let count = count.unwrap_or(if max_frequency.is_some() { vbi_scenario::MAX_MODES } else { 10 });
    let (frequencies, kinds, masses): (Vec<f64>, Vec<&str>, Vec<Option<f64>>) = match scenario.bridge.model {
        BridgeModel::Arch2d | BridgeModel::Arch3d | BridgeModel::Frame => {
            let (frame, _) = frame_of(scenario)?;
            if given.is_some_and(|c| c > frame.dofs()) {
                bail!("--count {count}: the model has {} degrees of freedom", frame.dofs());
            }
            let count = count.min(frame.dofs());
            let modes = frame.modes(count, max_frequency).map_err(anyhow::Error::msg)?;
            let info = frame.describe(&modes).map_err(anyhow::Error::msg)?;
            (
                modes.frequencies(),
                info.iter().map(|i| i.kind.as_str()).collect(),
                info.iter().map(|i| Some(i.vertical_mass)).collect(),
            )
        }
        BridgeModel::Modes => {
            let data = scenario.bridge.modes_data.as_ref().context("no modes file")?;
            // Without --count or --max-frequency, the modes the scenario keeps.
            let b = &scenario.bridge;
            let (count, max_frequency) = match (given, max_frequency) {
                (None, None) => b.cut_off(),
                _ => (count, max_frequency),
            };
            let track = vbi_structure::imported::track_modes(data, count, max_frequency).map_err(anyhow::Error::msg)?;
            let n = track.modes();
            ((0..n).map(|k| track.omega(k) / std::f64::consts::TAU).collect(), vec!["imported"; n], vec![None; n])
        }
        BridgeModel::Beam => {
            if max_frequency.is_some() {
                bail!(
                    "--max-frequency is for the finite-element bridges and imported modes; the beam's modes are closed forms"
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
                (1..=count).map(|n| Some(effective(n))).collect(),
            )
        }
    };
    if let (Some(f), true) = (max_frequency, frequencies.is_empty()) {
        bail!("--max-frequency {f}: no mode of the bridge lies at or below {f} Hz");
    }
    Ok(ModeTable { frequencies, kinds, masses })
}

/// Refuses a `--max-frequency` outside (0, 1000] Hz.
pub fn check_max_frequency(max_frequency: Option<f64>) -> Result<()> {
    match max_frequency {
        Some(f) if !(f > 0.0 && f <= 1000.0) => bail!("--max-frequency {f}: give a frequency between 0 and 1000 Hz"),
        _ => Ok(()),
    }
}

/// `vbi modes SCENARIO --json` as text: `frequencies_hz`, `kinds`, `effective_vertical_mass_kg`.
pub fn modes_json(path: &Path, count: Option<usize>, max_frequency: Option<f64>) -> Result<String> {
    let scenario = Scenario::load(path)?;
    let table = mode_table(&scenario, path, count, max_frequency)?;
    Ok(serde_json::json!({
        "frequencies_hz": table.frequencies,
        "kinds": table.kinds,
        "effective_vertical_mass_kg": table.masses,
    })
    .to_string())
}
