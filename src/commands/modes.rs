//! `vbi modes SCENARIO [--count K] [--json]`.

use std::path::Path;

use anyhow::{Result, bail};
use vbi_scenario::Scenario;
use vbi_verification::scenario_reference::reference_problem;

/// The subcommand: the beam's natural frequencies f_n = (nπ/L)² √(EI/m) / 2π (thesis eq. D.11).
pub fn run(path: &Path, count: usize, json: bool) -> Result<()> {
    if count == 0 {
        bail!("--count must be at least 1");
    }
    let scenario = Scenario::load(path)?;
    let (crossing, _) = reference_problem(&scenario)?;
    let frequencies: Vec<f64> = (1..=count).map(|n| crossing.beam.natural_frequency(n)).collect();
    if json {
        println!("{}", serde_json::json!({ "frequencies_hz": frequencies }));
    } else {
        for (n, f) in frequencies.iter().enumerate() {
            println!("{:>3}  {f:.4} Hz", n + 1);
        }
    }
    Ok(())
}
