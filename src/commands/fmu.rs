//! `vbi fmu SCENARIO --out-dir DIR`: writes Vehicle.fmu and Bridge.fmu.

use std::path::Path;

use anyhow::{Context, Result};
use vbi::package::{fmu_libraries, package};
use vbi_scenario::Scenario;

/// The subcommand.
pub fn run(scenario: &Path, out_dir: &Path) -> Result<()> {
    vbi::outputs::Outputs::new(&[scenario]).check_folder("--out-dir", out_dir, &["Vehicle.fmu", "Bridge.fmu"])?;
    let text = std::fs::read_to_string(scenario).with_context(|| format!("cannot read {}", scenario.display()))?;
    Scenario::parse(&text, &scenario.display().to_string())?;
    for (identifier, library) in fmu_libraries()? {
        let path = package(&identifier, &library, &text, out_dir)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
