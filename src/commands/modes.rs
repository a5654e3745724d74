//! `vbi modes SCENARIO [--count K] [--json]`.

use std::path::Path;

use anyhow::{Result, bail};
use vbi_scenario::{BridgeModel, Scenario};
use vbi_verification::scenario_reference::reference_problem;

/// The subcommand: the beam's natural frequencies f_n = (nπ/L)² √(EI/m) / 2π (thesis eq. D.11), or
/// a finite-element bridge's from its frame (the 2D tied arch of App. M: the Bridge FMU's mesh).
pub fn run(path: &Path, count: usize, json: bool) -> Result<()> {
    if count == 0 {
        bail!("--count must be at least 1");
    }
    let scenario = Scenario::load(path)?;
    let frequencies: Vec<f64> = match scenario.bridge.model {
        BridgeModel::Arch2d | BridgeModel::Arch3d => {
            let (frame, _) = vbi_bridge_model::arch::frame_of(scenario.bridge.model).map_err(anyhow::Error::msg)?;
            if count > frame.dofs() {
                bail!("--count {count}: the model has {} degrees of freedom", frame.dofs());
            }
            frame.modes(count, None).map_err(anyhow::Error::msg)?.frequencies()
        }
        BridgeModel::Beam => {
            let (crossing, _) = reference_problem(&scenario)?;
            (1..=count).map(|n| crossing.beam.natural_frequency(n)).collect()
        }
    };
    if json {
        println!("{}", serde_json::json!({ "frequencies_hz": frequencies }));
    } else {
        for (n, f) in frequencies.iter().enumerate() {
            println!("{:>3}  {f:.4} Hz", n + 1);
        }
    }
    Ok(())
}
