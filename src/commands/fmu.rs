//! `vbi fmu SCENARIO --out DIR`: writes Vehicle.fmu and Bridge.fmu.

use std::path::Path;

use anyhow::{Context, Result};
use vbi::package::{fmu_libraries, package};
use vbi_scenario::Scenario;

/// The subcommand.
pub fn run(scenario: &Path, out_dir: &Path, quiet: bool) -> Result<()> {
    let text = std::fs::read_to_string(scenario).with_context(|| format!("cannot read {}", scenario.display()))?;
    let parsed = Scenario::parse_in(&text, &scenario.display().to_string(), Scenario::folder_of(scenario))?;
    let inputs = Scenario::files_read_by(scenario);
    let inputs: Vec<&Path> = inputs.iter().map(|p| p.as_path()).collect();
    vbi::outputs::Outputs::new(&inputs).check_folder("--out", out_dir, &["Vehicle.fmu", "Bridge.fmu"])?;
    // An FMU carries its bridge's file inside its configuration.
    let text = parsed.self_contained_text(&text);
    for (identifier, library) in fmu_libraries()? {
        let path = package(&identifier, &library, &text, out_dir)?;
        if !quiet {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
